// What the libFuzzer harnesses share: a scratch folder of their own, the input written into it as
// one or more files, and the rule they check. A reader given any bytes either returns or throws
// InputError (exit 2 in trackride); any other exception, a crash, a leak or undefined behaviour
// is a finding (libFuzzer aborts on an uncaught exception, ASan/UBSan on the rest).
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace trackride::fuzz {

// A folder for this process's files, made once and removed at exit.
inline const std::filesystem::path& Scratch() {
  static const std::filesystem::path dir = [] {
    std::string t = (std::filesystem::temp_directory_path() / "trackride-fuzz-XXXXXX").string();
    if (::mkdtemp(t.data()) == nullptr) std::abort();
    static const std::string keep = t;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(keep, ec);
    });
    return std::filesystem::path(t);
  }();
  return dir;
}

inline void Write(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// The parts of an input that holds several files, separated by lines "--8<--" (a JSON and its
// CSV): at most `n` parts, the last taking the rest; missing parts are empty.
inline std::vector<std::string_view> Parts(const std::uint8_t* data, std::size_t size, std::size_t n) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kCut = "\n--8<--\n";
  std::vector<std::string_view> parts;
  while (parts.size() + 1 < n) {
    const auto at = rest.find(kCut);
    if (at == std::string_view::npos) break;
    parts.push_back(rest.substr(0, at));
    rest.remove_prefix(at + kCut.size());
  }
  parts.push_back(rest);
  parts.resize(n);
  return parts;
}

// Runs `read`; an InputError is the expected answer to bad bytes, and its message must be one
// line without control characters (what trackride prints).
template <typename F>
void ExpectReadOrInputError(F read) {
  try {
    read();
  } catch (const InputError& e) {
    for (const char c : std::string_view(e.what())) {
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) std::abort();  // a raw control character
    }
  }
}

}  // namespace trackride::fuzz
