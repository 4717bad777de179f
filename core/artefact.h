// Writing trackride's artefacts: atomic files, exact numbers, hashes and provenance.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/enum_names.h"
#include "core/error.h"

namespace trackride {

using Json = nlohmann::ordered_json;  // keeps keys in insertion order: stable, readable output

// Reads a JSON file. Throws InputError naming the file if it is unreadable or not JSON.
Json ReadJsonFile(const std::filesystem::path& path);

// A required member `key` of the artefact object `j` read from `file`, as a T. Throws
// InputError naming the file and the field (`prefix` + key) if it is absent or mistyped.
template <typename T>
T JsonMember(const Json& j, const char* key, const std::string& file, const std::string& prefix = "") {
  if (!j.is_object() || !j.contains(key)) {
    throw InputError({.file = file, .field = prefix + key}, "expected this member");
  }
  const Json& v = j.at(key);
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    // nlohmann converts a float or an out-of-range integer with a plain cast (undefined
    // behaviour for 1e300): only an integer in T's range is one.
    using Limits = std::numeric_limits<T>;
    bool fits = false;
    if (v.is_number_unsigned()) {
      fits = v.get<std::uint64_t>() <= static_cast<std::uint64_t>(Limits::max());
    } else if (v.is_number_integer()) {
      const std::int64_t i = v.get<std::int64_t>();
      if (i >= 0) {
        fits = static_cast<std::uint64_t>(i) <= static_cast<std::uint64_t>(Limits::max());
      } else if constexpr (std::is_signed_v<T>) {
        fits = i >= static_cast<std::int64_t>(Limits::min());
      }
    }
    if (!fits) {
      throw InputError({.file = file, .field = prefix + key},
                       "expected an integer from " + std::to_string(Limits::min()) + " to " +
                           std::to_string(Limits::max()));
    }
    return v.is_number_unsigned() ? static_cast<T>(v.get<std::uint64_t>()) : static_cast<T>(v.get<std::int64_t>());
  } else {
    try {
      return v.get<T>();
    } catch (const Json::exception&) {
      throw InputError({.file = file, .field = prefix + key}, "has the wrong type");
    }
  }
}

// A required member `key` of `j` that is a finite number in [lo, hi] (`what` says what it is,
// with its unit). Throws InputError naming the file and the field (`prefix` + key) otherwise.
double JsonNumber(const Json& j, const char* key, const std::string& file, const std::string& prefix, double lo,
                  double hi, const std::string& what);

// A required member `key` of `j` that counts something (samples, bins): a whole number from 0
// to `max`, checked before it can size anything (-1, 2.5 or 1e18 are refused, not converted).
// Throws InputError naming the file and the field (`prefix` + key) otherwise.
std::uint64_t JsonCount(const Json& j, const char* key, const std::string& file, const std::string& prefix = "",
                        std::uint64_t max = std::uint64_t{1} << 53);

// A required member `key` of `j` that is one of the names of `names`, as its value. Throws
// InputError naming the file and the field (`prefix` + key), "expected a | b", for another.
template <typename E, std::size_t N>
E JsonEnum(const Json& j, const char* key, const std::string& file, const std::string& prefix,
           const EnumNames<E, N>& names) {
  const auto value = names.Parse(JsonMember<std::string>(j, key, file, prefix));
  if (!value) {
    throw InputError({.file = file, .field = prefix + key}, "expected " + names.Alternatives());
  }
  return *value;
}

// A file that does not belong where it is read from: a name leading out of its artefact's
// folder, a file of another write than the folder's index, or a CSV other than the one its
// JSON was written with. The folder as a whole is refused (exit 2), never skipped as one item.
class ForeignFileError : public InputError {
 public:
  using InputError::InputError;
};

// The path of `name` in `dir`, for a file an artefact names (an index item, a CSV): `name` must
// be a plain file name (no folder part, not "." or "..") and, if it is a link, lead to a file
// in `dir`. Throws ForeignFileError naming `file` and `field` otherwise, without opening it.
std::filesystem::path FileInFolder(const std::filesystem::path& dir, const std::string& name,
                                   const std::string& file, const std::string& field);

// trackride's version ("0.1.0"), recorded in every artefact.
std::string_view TrackrideVersion();

// Writes `contents` to `path` (replacing a file of that name), checking every step, without
// flushing it to disk: for the files of an OutputFolder's staging folder, which its Commit
// flushes. Throws InputError (field "--out") naming the file and the system's reason.
void WriteFile(const std::filesystem::path& path, std::string_view contents);

// Writes `contents` to `path` so that a reader sees either the old file or the whole new
// one: it writes "<path>.tmp-<pid>" in the same folder, flushes it and renames it over
// `path`; a temporary of `path` left by a killed process (its pid gone) is removed. For a
// single output file; a folder is written with OutputFolder. Throws InputError (field
// "--out") if the folder cannot be written.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

// Creates `dir` (and parents) if missing; throws InputError naming `option` otherwise.
void EnsureOutputDir(const std::filesystem::path& dir, const std::string& option = "--out");

// Shortest decimal text that reads back to exactly `value` (std::to_chars); locale-free,
// so the same number always prints the same bytes.
std::string FormatDouble(double value);
// Appends FormatDouble(value) to `out` without a temporary string.
void AppendDouble(std::string& out, double value);

// `value` with `decimals` digits after the point (printf's "%.*f"), for tables.
std::string FormatFixed(double value, int decimals);

// `value` for people (text output, messages): about `significant` significant digits with
// trailing zeros dropped, fixed notation from 1e-4 to 1e6 ("0.9", "1.389", "236"), else
// scientific without "+" or leading zeros ("3.14e-8"). A magnitude below `zero_below` (a
// round-off residue on the scale of its quantity, e.g. 1e-9 for a damping ratio) and a
// negative zero print as "0", never "-0" or "-0.000". Artefacts keep FormatDouble.
std::string RoundForPeople(double value, int significant = 4, double zero_below = 0);

// Incremental SHA-256 (OpenSSL EVP), for the input hashes in provenance.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void Update(const void* data, std::size_t size);
  std::string HexDigest();  // lower-case hex; finalises the hash

 private:
  void* ctx_;  // EVP_MD_CTX*
};

// SHA-256 of a whole file, as lower-case hex. Throws InputError if it cannot be read.
std::string Sha256File(const std::filesystem::path& path);
// SHA-256 of `bytes`, as lower-case hex.
std::string Sha256Hex(std::string_view bytes);

// A new file written as it is made, for a file too large to build whole in memory (a channel's
// CSV): Append() collects text and writes it out a block at a time, hashing it on the way.
//   StreamedFile f(dir / "ch.csv");
//   f.Append("a,b\n");  AppendDouble(f.text(), x);  f.WriteFullBlocks();
//   const std::string sha256 = f.Finish();
// Errors as WriteFile's (InputError, field "--out"); a file not finished is removed.
class StreamedFile {
 public:
  explicit StreamedFile(const std::filesystem::path& path);
  ~StreamedFile();
  StreamedFile(const StreamedFile&) = delete;
  StreamedFile& operator=(const StreamedFile&) = delete;

  std::string& text() { return text_; }  // append here; call WriteFullBlocks() now and then
  void Append(std::string_view s) {
    text_ += s;
    WriteFullBlocks();
  }
  void WriteFullBlocks() {
    if (text_.size() >= kBlockBytes) WriteOut();
  }
  std::string Finish();  // writes the rest and closes; the SHA-256 (hex) of every byte written

 private:
  static constexpr std::size_t kBlockBytes = std::size_t{1} << 20;
  void WriteOut();

  std::filesystem::path path_;
  int fd_ = -1;
  std::string text_;
  Sha256 hash_;
};

// The provenance block every artefact carries: what made it, from what, with which options.
struct InputFile {
  std::string path;    // as recorded: relative to the survey folder or input folder
  std::string sha256;  // of the file's bytes
};
struct Provenance {
  std::string command;          // e.g. "ingest"
  Json options;                 // every option that affects the result, with its value
  std::vector<InputFile> inputs;
};
Json ToJson(const Provenance& p);  // adds "trackride_version"

// Test hook: sleeps TRACKRIDE_TEST_WRITE_DELAY_MS milliseconds (if that variable is set) after
// each file written and each step of a folder's commit, so that a test's kill lands mid-write.
void WriteDelayForTests();

// Makes a file-name-safe stem from a channel name: keeps [A-Za-z0-9._-], maps others to '_'.
std::string SafeFileStem(std::string_view name);

}  // namespace trackride
