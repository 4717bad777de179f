// What the command-line tests share: running the built trackride and reading files whole.
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

namespace trackride::testing {

struct CommandRun {
  int code = -1;    // exit code
  std::string out;  // stdout and stderr together
};

// Runs `TRACKRIDE_BINARY args` through the shell and captures its output.
inline CommandRun Trackride(const std::string& args) {
  const std::string cmd = std::string(TRACKRIDE_BINARY) + " " + args + " 2>&1";
  CommandRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) r.out += buf.data();
  r.code = WEXITSTATUS(pclose(p));
  return r;
}

inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace trackride::testing
