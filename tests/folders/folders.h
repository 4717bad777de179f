// What the output-folder tests share: running the built trackride (TRACKRIDE_BINARY) as a
// child that can be killed, limited or given an environment; a folder's exact contents; the
// temporaries beside a target; synthetic survey runs of a chosen size.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace trackride::folders {

namespace fs = std::filesystem;

inline std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// A fresh folder under the system's temporary folder, unique to this process.
inline fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("trackride_folders_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Launch {
  std::vector<std::string> args;      // after the executable
  std::vector<std::string> env;       // "NAME=value", put before the inherited environment
  std::optional<rlim_t> file_size;    // RLIMIT_FSIZE [bytes], with SIGXFSZ ignored: writes fail
  fs::path err;                       // stderr goes here (stdout to /dev/null)
};

// Starts trackride as described; returns its pid.
inline pid_t Spawn(const Launch& l) {
  std::vector<std::string> strings{TRACKRIDE_BINARY};
  strings.insert(strings.end(), l.args.begin(), l.args.end());
  std::vector<char*> argv, envp;
  for (std::string& s : strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::vector<std::string> env = l.env;
  for (char** e = environ; *e != nullptr; ++e) env.emplace_back(*e);
  for (std::string& s : env) envp.push_back(s.data());
  envp.push_back(nullptr);
  const std::string err = l.err.empty() ? "/dev/null" : l.err.string();
  const pid_t pid = ::fork();
  if (pid == 0) {  // only async-signal-safe calls from here to exec
    const int out = ::open("/dev/null", O_WRONLY);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out, 1);
    ::dup2(e, 2);
    if (l.file_size) {
      const struct rlimit r{*l.file_size, *l.file_size};
      ::setrlimit(RLIMIT_FSIZE, &r);
      ::signal(SIGXFSZ, SIG_IGN);
    }
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for `pid`: its exit code, or -signal if a signal ended it.
inline int Wait(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? -WTERMSIG(status) : -1000;
}

struct Result {
  int code = -1;
  std::string err;
};

// Runs trackride to the end.
inline Result Trackride(Launch l, const fs::path& scratch) {
  if (l.err.empty()) l.err = scratch / "stderr.txt";
  Result r;
  r.code = Wait(Spawn(l));
  r.err = ReadAll(l.err);
  return r;
}

// Every regular file below `dir` (hidden ones too), by relative path, with its bytes; nullopt
// if `dir` is not a folder.
using Snapshot = std::map<std::string, std::string>;
inline std::optional<Snapshot> SnapshotOf(const fs::path& dir) {
  if (!fs::is_directory(dir)) return std::nullopt;
  Snapshot s;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) s[e.path().lexically_relative(dir).generic_string()] = ReadAll(e.path());
  }
  return s;
}

// The names beside `target` that trackride's writers make: ".<name>.trackride-*".
inline std::vector<std::string> Temporaries(const fs::path& target) {
  std::vector<std::string> out;
  const std::string prefix = "." + target.filename().string() + ".trackride-";
  for (const auto& e : fs::directory_iterator(target.parent_path())) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(prefix)) out.push_back(name);
  }
  return out;
}

// A synth spec of `channels` logged channels measured directly, each `samples` samples 0.1 m
// apart, with seed `seed`.
inline std::string SynthSpec(int channels, int samples, int seed, const std::string& road = "Test road") {
  std::string s = "seed = " + std::to_string(seed) +
                  "\n[survey]\ncolliery = \"Test\"\nroad = \"" + road + "\"\ndate = 1983-10-04\ngauge_m = 0.762\n";
  for (int c = 1; c <= channels; ++c) {
    s += "\n[[channel]]\nname = \"ch" + std::to_string(c) + "\"\nquantity = \"" +
         (c % 2 ? "vertical_profile" : "lateral_alignment") +
         "\"\ninstrument = \"direct\"\na = 1e-7\nn = 3\nomega_min_cpm = 0.01\nformat = \"logged\"\nsample_step = 0.1\n"
         "length_m = " +
         std::to_string(samples / 10) + "\n";
  }
  return s;
}

// Writes SynthSpec(...) into `dir`/name.toml and synthesises the survey run into `dir`/name.
inline fs::path MakeSurvey(const fs::path& dir, const std::string& name, int channels, int samples, int seed) {
  WriteText(dir / (name + ".toml"), SynthSpec(channels, samples, seed));
  const fs::path spec = dir / (name + ".toml");
  const Result r = Trackride({.args = {"synth", spec.string(), "--out", (dir / name).string()}}, dir);
  EXPECT_EQ(r.code, 0) << r.err;
  return dir / name;
}

}  // namespace trackride::folders
