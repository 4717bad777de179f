#include "core/artefact.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "core/error.h"
#include "core/version.h"

namespace trackride {

std::string_view TrackrideVersion() { return kTrackrideVersionString; }

namespace {

// The parser's message without its "[json.exception...]" tag and without the bytes it last
// read: a file that is not what it claims to be must not have its contents echoed.
std::string ParseProblem(const Json::parse_error& e) {
  std::string what = e.what();
  if (const auto tag = what.find("] "); what.starts_with("[json.exception") && tag != std::string::npos) {
    what.erase(0, tag + 2);
  }
  if (const auto last = what.find("; last read"); last != std::string::npos) what.erase(last);
  return what;
}

// Writes all of `contents` to `fd`; false with errno set on failure.
bool WriteAll(int fd, std::string_view contents) {
  while (!contents.empty()) {
    const ssize_t n = ::write(fd, contents.data(), contents.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    contents.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

// Creates (or truncates) `path` for writing; InputError naming it and the system's reason.
int CreateOutputFile(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    throw InputError({.file = path.string(), .field = "--out"},
                     std::string("expected a writable output folder (cannot create the file: ") +
                         std::strerror(errno) + ")");
  }
  return fd;
}

// A file that could not be written whole: removes what there is of it, and the error to throw.
InputError IncompleteFile(const std::filesystem::path& path, int error) {
  ::unlink(path.c_str());
  return InputError({.file = path.string(), .field = "--out"},
                    std::string("could not write the file completely: ") + std::strerror(error));
}

// Writes `contents` to a new `path`, and with `sync` flushes it to disk. Throws InputError.
void WriteNewFile(const std::filesystem::path& path, std::string_view contents, bool sync) {
  const int fd = CreateOutputFile(path);
  bool ok = WriteAll(fd, contents) && (!sync || ::fsync(fd) == 0);
  const int error = errno;
  ok = ::close(fd) == 0 && ok;
  if (!ok) throw IncompleteFile(path, error ? error : errno);
  WriteDelayForTests();
}

}  // namespace

Json ReadJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError({.file = path.string()}, "expected a readable JSON file");
  std::error_code ec;
  const bool regular = std::filesystem::is_regular_file(path, ec);
  try {
    if (!regular) return Json::parse(in);  // a pipe or a device: parsed as it comes
    // A file is read whole, then parsed from memory: from a stream the parser takes a character
    // at a time through the stream's buffer, several times slower. A read error comes out of
    // sgetn as std::ios_base::failure, as it did out of the parser's reads.
    std::string text;
    std::array<char, 1 << 16> buf;
    for (std::streamsize n; (n = in.rdbuf()->sgetn(buf.data(), buf.size())) > 0;) {
      text.append(buf.data(), static_cast<std::size_t>(n));
    }
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw InputError({.file = path.string()}, "expected valid JSON: " + ParseProblem(e));
  } catch (const Json::out_of_range&) {  // a number beyond the range of a double: 1e400
    throw InputError({.file = path.string()}, "expected valid JSON with numbers within the range of a double");
  }
}

double JsonNumber(const Json& j, const char* key, const std::string& file, const std::string& prefix, double lo,
                  double hi, const std::string& what) {
  const double v = JsonMember<double>(j, key, file, prefix);
  if (!(std::isfinite(v) && v >= lo && v <= hi)) {
    throw InputError({.file = file, .field = prefix + key},
                     "expected " + what + " in [" + FormatDouble(lo) + ", " + FormatDouble(hi) + "], got " +
                         FormatDouble(v));
  }
  return v;
}

std::uint64_t JsonCount(const Json& j, const char* key, const std::string& file, const std::string& prefix,
                        std::uint64_t max) {
  const InputError bad({.file = file, .field = prefix + key},
                       "expected a whole number from 0 to " + std::to_string(max));
  if (!j.is_object() || !j.contains(key)) {
    throw InputError({.file = file, .field = prefix + key}, "expected this member");
  }
  const Json& v = j.at(key);
  if (v.is_number_unsigned()) {
    if (v.get<std::uint64_t>() > max) throw bad;
    return v.get<std::uint64_t>();
  }
  if (v.is_number_integer()) {  // signed: a parsed file stores only negative numbers so
    if (v.get<std::int64_t>() < 0 || static_cast<std::uint64_t>(v.get<std::int64_t>()) > max) throw bad;
    return static_cast<std::uint64_t>(v.get<std::int64_t>());
  }
  if (v.is_number_float()) {
    // 1e3 is a whole number written as a float; compare as doubles, convert only in range.
    const double d = v.get<double>();
    if (!(d >= 0 && d <= static_cast<double>(max) && d == std::floor(d))) throw bad;
    return static_cast<std::uint64_t>(d);
  }
  throw bad;
}

std::filesystem::path FileInFolder(const std::filesystem::path& dir, const std::string& name,
                                   const std::string& file, const std::string& field) {
  constexpr std::size_t kMaxName = 255;  // NAME_MAX on Linux
  if (name.size() > kMaxName) {
    throw ForeignFileError({.file = file, .field = field},
                           "expected a file name of at most " + std::to_string(kMaxName) + " bytes; got one of " +
                               std::to_string(name.size()) + " (\"" + name.substr(0, 40) + "...\")");
  }
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\0') != std::string::npos) {
    throw ForeignFileError({.file = file, .field = field},
                           "expected a file name in the artefact's folder (no folder part); got \"" + name + "\"");
  }
  const std::filesystem::path path = dir / name;
  std::error_code ec;
  if (std::filesystem::is_symlink(std::filesystem::symlink_status(path, ec))) {
    const std::filesystem::path real = std::filesystem::canonical(path, ec);
    if (ec == std::errc::too_many_symbolic_link_levels) {
      throw ForeignFileError({.file = file, .field = field},
                             "expected a file in the artefact's folder; \"" + name + "\" is a loop of symbolic links");
    }
    const std::filesystem::path folder = std::filesystem::canonical(dir, ec);
    if (ec || real.parent_path() != folder) {
      throw ForeignFileError({.file = file, .field = field},
                             "expected a file in the artefact's folder; \"" + name + "\" links out of it");
    }
  }
  return path;
}

void WriteDelayForTests() {
  static const long delay_ms = [] {
    const char* v = std::getenv("TRACKRIDE_TEST_WRITE_DELAY_MS");
    return v == nullptr ? 0L : std::strtol(v, nullptr, 10);
  }();
  if (delay_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
}

void EnsureOutputDir(const std::filesystem::path& dir, const std::string& option) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError({.file = dir.string(), .field = option},
                     "expected a folder that can be created and written (" + ec.message() + ")");
  }
}

StreamedFile::StreamedFile(const std::filesystem::path& path)
    : path_(path), fd_(CreateOutputFile(path)) {
  text_.reserve(kBlockBytes + 4096);
}

StreamedFile::~StreamedFile() {
  if (fd_ >= 0) {  // not finished: an error on the way, so no part of it stays
    ::close(fd_);
    ::unlink(path_.c_str());
  }
}

void StreamedFile::WriteOut() {
  hash_.Update(text_.data(), text_.size());
  if (!WriteAll(fd_, text_)) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    throw IncompleteFile(path_, error);
  }
  text_.clear();
}

std::string StreamedFile::Finish() {
  if (fd_ < 0) throw std::logic_error("StreamedFile::Finish: called twice");
  WriteOut();
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw IncompleteFile(path_, errno);
  WriteDelayForTests();
  return hash_.HexDigest();
}

void WriteFile(const std::filesystem::path& path, std::string_view contents) {
  WriteNewFile(path, contents, /*sync=*/false);
}

void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents) {
  namespace fs = std::filesystem;
  const std::string prefix = path.filename().string() + ".tmp-";
  std::error_code ec;
  for (fs::directory_iterator it(path.parent_path().empty() ? "." : path.parent_path(), ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!name.starts_with(prefix)) continue;
    long pid = 0;
    const char* digits = name.data() + prefix.size();
    const auto [last, err] = std::from_chars(digits, name.data() + name.size(), pid);
    if (err == std::errc() && last == name.data() + name.size() && pid > 0 && ::kill(pid, 0) != 0 &&
        errno == ESRCH) {
      std::error_code ignored;
      fs::remove(it->path(), ignored);  // left by a killed writer
    }
  }
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(static_cast<long>(::getpid()));
  try {
    WriteNewFile(tmp, contents, /*sync=*/true);
  } catch (const InputError& e) {
    throw InputError({.file = path.string(), .field = "--out"}, e.problem());
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError({.file = path.string(), .field = "--out"},
                     "could not rename the finished file into place: " + ec.message());
  }
}

void AppendDouble(std::string& out, double value) {
  std::array<char, 32> buf;
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  out.append(buf.data(), ec == std::errc() ? end : buf.data());
}

std::string FormatDouble(double value) {
  std::string out;
  AppendDouble(out, value);
  return out;
}

std::string FormatFixed(double value, int decimals) {
  char buf[352];  // DBL_MAX in "%.17f" is 327 characters
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

std::string RoundForPeople(double v, int significant, double zero_below) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : v < 0 ? "-inf" : "nan";
  const double mag = std::abs(v);
  if (mag == 0 || mag < zero_below) return "0";
  char buf[64];
  const auto trim = [](std::string m) {
    if (m.find('.') != std::string::npos) {
      while (m.back() == '0') m.pop_back();
      if (m.back() == '.') m.pop_back();
    }
    return m;
  };
  if (mag >= 1e-4 && mag < 1e6) {
    const int digits = static_cast<int>(std::floor(std::log10(mag)));
    const int decimals = std::max(0, significant - 1 - digits);
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    std::string out = trim(buf);
    return out == "-0" ? "0" : out;
  }
  std::snprintf(buf, sizeof buf, "%.*e", significant - 1, v);
  const std::string text = buf;
  const auto e = text.find('e');
  const int exponent = std::stoi(text.substr(e + 1));
  return trim(text.substr(0, e)) + "e" + std::to_string(exponent);
}

Sha256::Sha256() : ctx_(EVP_MD_CTX_new()) {
  if (ctx_ == nullptr ||
      EVP_DigestInit_ex(static_cast<EVP_MD_CTX*>(ctx_), EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("OpenSSL: cannot initialise SHA-256");
  }
}

Sha256::~Sha256() { EVP_MD_CTX_free(static_cast<EVP_MD_CTX*>(ctx_)); }

void Sha256::Update(const void* data, std::size_t size) {
  EVP_DigestUpdate(static_cast<EVP_MD_CTX*>(ctx_), data, size);
}

std::string Sha256::HexDigest() {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest;
  unsigned int length = 0;
  EVP_DigestFinal_ex(static_cast<EVP_MD_CTX*>(ctx_), digest.data(), &length);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * length);
  for (unsigned int i = 0; i < length; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 0xf];
  }
  return hex;
}

std::string Sha256Hex(std::string_view bytes) {
  Sha256 hash;
  hash.Update(bytes.data(), bytes.size());
  return hash.HexDigest();
}

std::string Sha256File(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({.file = path.string()}, "expected a readable file");
  Sha256 hash;
  std::array<char, 1 << 16> buf;
  while (in) {
    in.read(buf.data(), buf.size());
    hash.Update(buf.data(), static_cast<std::size_t>(in.gcount()));
  }
  return hash.HexDigest();
}

Json ToJson(const Provenance& p) {
  Json inputs = Json::array();
  for (const InputFile& f : p.inputs) inputs.push_back({{"path", f.path}, {"sha256", f.sha256}});
  return Json{{"trackride_version", std::string(TrackrideVersion())},
              {"command", p.command},
              {"options", p.options.is_null() ? Json::object() : p.options},
              {"inputs", inputs}};
}

std::string SafeFileStem(std::string_view name) {
  std::string out;
  for (char c : name) {
    const bool keep = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '-';
    out += keep ? c : '_';
  }
  if (out.empty() || out.front() == '.') out.insert(out.begin(), '_');
  return out;
}

}  // namespace trackride
