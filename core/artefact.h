// Writing trackride's artefacts: atomic files, exact numbers, hashes and provenance.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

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
  try {
    return j.at(key).get<T>();
  } catch (const Json::exception&) {
    throw InputError({.file = file, .field = prefix + key}, "has the wrong type");
  }
}

// trackride's version ("0.1.0"), recorded in every artefact.
std::string_view TrackrideVersion();

// Writes `contents` to `path` so that a reader sees either the old file or the whole new
// one: it writes "<path>.tmp-<pid>" in the same folder, flushes it and renames it over
// `path`. Throws InputError (field "--out") if the folder cannot be written.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

// Creates `dir` (and parents) if missing; throws InputError naming `option` otherwise.
void EnsureOutputDir(const std::filesystem::path& dir, const std::string& option = "--out");

// Shortest decimal text that reads back to exactly `value` (std::to_chars); locale-free,
// so the same number always prints the same bytes.
std::string FormatDouble(double value);
// Appends FormatDouble(value) to `out` without a temporary string.
void AppendDouble(std::string& out, double value);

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

// Makes a file-name-safe stem from a channel name: keeps [A-Za-z0-9._-], maps others to '_'.
std::string SafeFileStem(std::string_view name);

}  // namespace trackride
