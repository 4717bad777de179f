#include "core/data_dir.h"

#include <cstdlib>
#include <mutex>
#include <string>
#include <system_error>

#include "core/error.h"

namespace trackride {
namespace {

namespace fs = std::filesystem;

std::mutex& OverrideMutex() {
  static std::mutex m;
  return m;
}
fs::path& Override() {
  static fs::path p;
  return p;
}

fs::path ExecutableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

bool IsDir(const fs::path& p) {
  std::error_code ec;
  return !p.empty() && fs::is_directory(p, ec);
}

}  // namespace

void SetDataDir(const fs::path& dir) {
  std::lock_guard<std::mutex> lock(OverrideMutex());
  Override() = dir;
}

fs::path DataPath(DataKind kind) {
  const std::string sub(kDataKindNames.Name(kind));
  fs::path chosen;
  {
    std::lock_guard<std::mutex> lock(OverrideMutex());
    chosen = Override();
  }
  std::string origin = "--data-dir";
  if (chosen.empty()) {
    if (const char* env = std::getenv("TRACKRIDE_DATA"); env != nullptr && *env != 0) {
      chosen = env;
      origin = "TRACKRIDE_DATA";
    }
  }
  if (!chosen.empty()) {
    if (IsDir(chosen / sub)) return chosen / sub;
    throw InputError(InputLocation{.field = "--data-dir"},
                     origin + " names \"" + chosen.string() + "\", which has no " + sub + "/ folder");
  }
  // An installed tree has bin/trackride and share/trackride/; a build tree has the same
  // share/trackride/ at its top (links into the source tree, made by CMake), a level or two
  // above its executables (app/, tests/<stage>/, bench/<name>/).
  if (fs::path dir = ExecutableDir(); !dir.empty()) {
    for (int up = 0; up < 3 && dir.has_parent_path() && dir != dir.parent_path(); ++up) {
      dir = dir.parent_path();
      if (IsDir(dir / "share" / "trackride" / sub)) return dir / "share" / "trackride" / sub;
    }
  }
  throw InputError(InputLocation{.field = "--data-dir"},
                   "cannot find trackride's " + sub + " data; give --data-dir or set TRACKRIDE_DATA to the "
                   "folder that holds " + sub + "/ (an installed tree has it in share/trackride/)");
}

}  // namespace trackride
