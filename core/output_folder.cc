#include "core/output_folder.h"

#include <fcntl.h>
#include <stdio.h>  // renameat2
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>

namespace trackride {

namespace fs = std::filesystem;

namespace {

// Names beside the target "<parent>/<name>": ".<name>.trackride-lock" (the lock file),
// ".<name>.trackride-new-XXXXXXXX" (a staging folder, or after the exchange the old folder on
// its way out) and ".<name>.trackride-old" (the old folder during a two-rename swap).
constexpr char kLockSuffix[] = ".trackride-lock";
constexpr char kStagingInfix[] = ".trackride-new-";
constexpr char kBackupSuffix[] = ".trackride-old";
constexpr std::size_t kStagingSuffixLength = 8;
constexpr char kAlphanumeric[] = "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";

std::string Errno() { return std::strerror(errno); }

// Test hook: TRACKRIDE_TEST_SWAP=rename takes the two-rename swap of file systems without an
// atomic exchange, so that its recovery is tested where the exchange exists.
bool ExchangeAllowed() {
  const char* v = std::getenv("TRACKRIDE_TEST_SWAP");
  return v == nullptr || std::string_view(v) != "rename";
}

// `path` absolute, lexically normal, without a trailing separator, links resolved where it exists.
fs::path Resolve(const fs::path& path) {
  fs::path p = fs::absolute(path).lexically_normal();
  if (!p.has_filename() && p.has_relative_path()) p = p.parent_path();
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p : c;
}

// `inner` is `outer` or lies below it, by their names.
bool Within(const fs::path& inner, const fs::path& outer) {
  const auto [i, o] = std::mismatch(inner.begin(), inner.end(), outer.begin(), outer.end());
  return o == outer.end();
}

struct FileId {
  dev_t dev;
  ino_t ino;
  bool operator==(const FileId&) const = default;
};
std::optional<FileId> IdOf(const fs::path& p) {
  struct stat st;
  if (::stat(p.c_str(), &st) != 0) return std::nullopt;
  return FileId{st.st_dev, st.st_ino};
}

// Whether `id` is `path` or one of its ancestors; which one is the first of the pair.
bool AmongAncestors(const fs::path& path, const std::optional<FileId>& id, bool& at_path) {
  if (!id) return false;
  for (fs::path p = path;; p = p.parent_path()) {
    if (IdOf(p) == id) {
      at_path = p == path;
      return true;
    }
    if (p == p.parent_path()) return false;
  }
}

// Refuses a target that is, contains or lies inside `input`: by canonical names, and by the
// files themselves (a bind mount or a second name for a folder is the same folder).
void CheckApart(const fs::path& target, const fs::path& input, const std::string& display, const std::string& option) {
  const fs::path in = Resolve(input);
  bool is = target == in, inside = !is && Within(target, in), contains = !is && !inside && Within(in, target);
  bool at_path = false;
  if (!is && !inside && !contains) {
    if (AmongAncestors(target, IdOf(in), at_path)) {
      (at_path ? is : inside) = true;
    } else if (AmongAncestors(in, IdOf(target), at_path)) {
      (at_path ? is : contains) = true;
    }
  }
  if (!is && !inside && !contains) return;
  const std::string what = is       ? "it is the input " + input.string() + " (writing it would replace that input)"
                           : inside ? "it lies inside the input " + input.string() + " (writing it would change it)"
                                    : "it contains the input " + input.string() + " (replacing it would delete it)";
  throw InputError({.file = display, .field = option}, "expected a folder apart from the inputs; " + what);
}

// Parses a regular file as JSON; null if it is not one or not JSON.
Json ParseQuietly(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(p, ec))) return Json();
  std::ifstream in(p);
  return Json::parse(in, nullptr, /*allow_exceptions=*/false);
}

// "<name>.tmp-<digits>": a file a writer of an older trackride left when it was killed.
bool IsOldTemporary(const std::string& name) {
  const auto at = name.rfind(".tmp-");
  return at != std::string::npos && at > 0 && at + 5 < name.size() &&
         std::all_of(name.begin() + static_cast<std::ptrdiff_t>(at + 5), name.end(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

// The names (relative, '/'-separated) that trackride wrote in `dir`: those its marker lists,
// with their folders; in a folder written before markers, its stage index.json, every
// trackride artefact (a JSON whose "artefact" is "trackride.*"), the CSV each names, and the
// temporaries of killed writers.
std::set<std::string> NamesWritten(const fs::path& dir) {
  std::set<std::string> known;
  const Json marker = ParseQuietly(dir / kFolderMarker);
  if (marker.is_object() && marker.value("artefact", "") == "trackride.output_folder" &&
      marker.contains("files") && marker["files"].is_array()) {
    known.insert(kFolderMarker);
    for (const Json& f : marker["files"]) {
      if (!f.is_string()) continue;
      for (fs::path p = f.get<std::string>(); !p.empty(); p = p.parent_path()) known.insert(p.generic_string());
    }
    return known;
  }
  const Json index = ParseQuietly(dir / "index.json");
  if (!index.is_object() || index.value("artefact", "") != "trackride.stage_index") return known;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (IsOldTemporary(name)) known.insert(name);
    if (!name.ends_with(".json")) continue;
    const Json a = ParseQuietly(it->path());
    if (!a.is_object() || !a.contains("artefact") || !a["artefact"].is_string() ||
        !a["artefact"].get<std::string>().starts_with("trackride.")) {
      continue;
    }
    known.insert(name);
    if (a.contains("csv") && a["csv"].is_string()) known.insert(a["csv"].get<std::string>());
  }
  return known;
}

// The first entry of `dir` (relative path) that trackride did not write there; empty if none.
std::string FirstStranger(const fs::path& dir) {
  const std::set<std::string> known = NamesWritten(dir);
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().lexically_relative(dir).generic_string();
    if (!known.contains(name)) return name;
  }
  if (ec) return "(an entry that cannot be read: " + ec.message() + ")";
  return "";
}

// Flushes `path` (a file, or with O_DIRECTORY a folder) to disk.
void Sync(const fs::path& path, int flags, const std::string& display, const std::string& option) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | flags);
  const bool ok = fd >= 0 && ::fsync(fd) == 0;
  const std::string reason = ok ? "" : Errno();
  if (fd >= 0) ::close(fd);
  if (!ok) {
    throw InputError({.file = display, .field = option},
                     "could not flush " + path.string() + " to disk: " + reason + " (the folder is unchanged)");
  }
}

// Starts writing every file of `paths` to disk at once, so that the fsync of each that follows
// mostly waits for writes already under way (Linux; elsewhere the fsyncs do it all).
void StartWriteback(const std::vector<fs::path>& paths) {
#ifdef SYNC_FILE_RANGE_WRITE
  for (const fs::path& p : paths) {
    const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;
    ::sync_file_range(fd, 0, 0, SYNC_FILE_RANGE_WRITE);
    ::close(fd);
  }
#else
  (void)paths;
#endif
}

// The regular files below `dir`, relative and '/'-separated, in name order.
std::vector<std::string> FilesBelow(const fs::path& dir) {
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files.push_back(e.path().lexically_relative(dir).generic_string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

std::string WriteIdOf(const Provenance& basis) { return Sha256Hex(ToJson(basis).dump()).substr(0, 16); }

void WriteFolderMarker(const fs::path& dir, const std::string& write_id) {
  const Json marker{{"artefact", "trackride.output_folder"},
                    {"format_version", 1},
                    {"write_id", write_id},
                    {"files", FilesBelow(dir)}};
  WriteFile(dir / kFolderMarker, marker.dump(2) + "\n");
}

SubFolder::SubFolder(fs::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  if (!fs::create_directory(dir_, ec) || ec) {
    throw InputError({.file = dir_.string(), .field = "--out"}, "could not create this folder: " +
                                                                   (ec ? ec.message() : std::string("it exists")));
  }
}

void SubFolder::SetWriteBasis(const Provenance& basis) {
  if (!write_id_.empty()) throw std::logic_error("SubFolder::SetWriteBasis: called twice");
  write_id_ = WriteIdOf(basis);
}

const std::string& SubFolder::write_id() const {
  if (write_id_.empty()) throw std::logic_error("SubFolder::write_id: SetWriteBasis was not called");
  return write_id_;
}

void SubFolder::Finish() { WriteFolderMarker(dir_, write_id()); }

LockWait LockWait::FromEnvironment() {
  const LockWait fallback{std::chrono::seconds(10), "TRACKRIDE_LOCK_WAIT_S, default 10"};
  const char* v = std::getenv("TRACKRIDE_LOCK_WAIT_S");
  if (v == nullptr || *v == '\0') return fallback;
  char* end = nullptr;
  const double s = std::strtod(v, &end);
  if (*end != '\0' || !(s >= 0 && s <= 3600)) {
    throw OptionError("TRACKRIDE_LOCK_WAIT_S", "expected seconds from 0 to 3600, got \"" + std::string(v) + "\"");
  }
  return {std::chrono::milliseconds(static_cast<long long>(s * 1000)), fallback.set_by};
}

// The advisory lock: flock on "<parent>/.<name>.trackride-lock", which holds the holder's pid.
// The holder removes the file before it lets go; a waiter that then gets the lock on the
// removed file sees it is no longer the file at that name and locks again.
class OutputFolder::Lock {
 public:
  Lock(fs::path path, const std::string& display, const std::string& option, const LockWait& wait)
      : path_(std::move(path)) {
    const auto deadline = std::chrono::steady_clock::now() + wait.time;
    for (;;) {
      fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd_ < 0) {
        throw InputError({.file = display, .field = option},
                         "expected a folder whose parent can be written (cannot create the lock file " +
                             path_.string() + ": " + Errno() + ")");
      }
      if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) {
        if (IdOf(path_) == FdId()) break;
        ::close(fd_);  // the previous holder removed this file as it finished: lock the new one
        continue;
      }
      if (errno != EWOULDBLOCK && errno != EINTR) {
        const std::string reason = Errno();
        ::close(fd_);
        throw InputError({.file = display, .field = option},
                         "could not lock " + path_.string() + ": " + reason);
      }
      const std::string holder = HolderPid();
      ::close(fd_);
      fd_ = -1;
      if (std::chrono::steady_clock::now() >= deadline) {
        throw InputError({.file = display, .field = option},
                         "is being written by another trackride process (pid " + holder + "); waited " +
                             FormatDouble(static_cast<double>(wait.time.count()) / 1000) + " s for it (" +
                             wait.set_by + ")");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const std::string pid = std::to_string(static_cast<long>(::getpid())) + "\n";
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
      // The pid is only for a waiter's message; the lock holds without it.
    }
  }
  ~Lock() {
    ::unlink(path_.c_str());
    ::close(fd_);
  }
  Lock(const Lock&) = delete;
  Lock& operator=(const Lock&) = delete;

 private:
  std::optional<FileId> FdId() const {
    struct stat st;
    if (::fstat(fd_, &st) != 0) return std::nullopt;
    return FileId{st.st_dev, st.st_ino};
  }
  std::string HolderPid() const {
    char buf[32] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    std::string pid(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
    while (!pid.empty() && (pid.back() < '0' || pid.back() > '9')) pid.pop_back();
    return pid.empty() || !std::all_of(pid.begin(), pid.end(), [](char c) { return c >= '0' && c <= '9'; })
               ? "unknown"
               : pid;
  }

  fs::path path_;
  int fd_ = -1;
};

OutputFolder::OutputFolder(const fs::path& target, const std::vector<fs::path>& inputs, const std::string& option,
                           const std::optional<LockWait>& lock_wait)
    : display_(target.string()), option_(option) {
  if (target.empty()) throw OptionError(option, "expected a folder name");
  target_ = Resolve(target);
  if (!target_.has_filename() || target_ == target_.root_path()) {
    throw InputError({.file = display_, .field = option}, "expected a folder that can be replaced, not the root");
  }
  for (const fs::path& input : inputs) CheckApart(target_, input, display_, option_);
  parent_ = target_.parent_path();
  const std::string name = target_.filename().string();
  backup_ = parent_ / ("." + name + kBackupSuffix);
  std::error_code ec;
  fs::create_directories(parent_, ec);
  if (ec) {
    throw InputError({.file = display_, .field = option},
                     "expected a folder that can be created (" + parent_.string() + ": " + ec.message() + ")");
  }
  lock_ = std::make_unique<Lock>(parent_ / ("." + name + kLockSuffix), display_, option_,
                                 lock_wait ? *lock_wait : LockWait::FromEnvironment());

  // Under the lock, whatever else carries our names beside the target is a killed writer's.
  if (fs::exists(fs::symlink_status(backup_, ec))) {
    if (!fs::exists(fs::symlink_status(target_, ec))) {
      fs::rename(backup_, target_, ec);  // killed between the two renames: the old folder goes back
    } else {
      fs::remove_all(backup_, ec);
    }
    if (ec) {
      throw InputError({.file = backup_.string(), .field = option},
                       "could not clear what an interrupted write left: " + ec.message());
    }
  }
  const std::string staging_prefix = "." + name + kStagingInfix;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(parent_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    if (entry.size() == staging_prefix.size() + kStagingSuffixLength && entry.starts_with(staging_prefix) &&
        entry.find_first_not_of(kAlphanumeric, staging_prefix.size()) == std::string::npos) {
      stale.push_back(it->path());
    }
  }
  for (const fs::path& p : stale) {
    fs::remove_all(p, ec);
    if (ec) {
      throw InputError({.file = p.string(), .field = option},
                       "could not remove a temporary folder an interrupted write left: " + ec.message());
    }
  }
  CheckReplaceable();

  std::random_device random;
  for (int attempt = 0; staging_.empty(); ++attempt) {
    std::string suffix;
    for (std::size_t i = 0; i < kStagingSuffixLength; ++i) suffix += kAlphanumeric[random() % 62];
    const fs::path p = parent_ / (staging_prefix + suffix);
    if (::mkdir(p.c_str(), 0777) == 0) {
      staging_ = p;
    } else if (errno != EEXIST || attempt > 100) {
      throw InputError({.file = display_, .field = option},
                       "expected a folder whose parent can be written (cannot create " + p.string() + ": " +
                           Errno() + ")");
    }
  }
  WriteDelayForTests();
}

OutputFolder::~OutputFolder() {
  if (!staging_.empty()) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void OutputFolder::SetWriteBasis(const Provenance& basis) { write_id_ = WriteIdOf(basis); }

const std::string& OutputFolder::write_id() const {
  if (write_id_.empty()) throw std::logic_error("OutputFolder::write_id: SetWriteBasis was not called");
  return write_id_;
}

void OutputFolder::CheckReplaceable() const {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target_, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_directory(st)) {
    throw InputError({.file = display_, .field = option_},
                     fs::is_symlink(st) ? "expected a folder; it is a link that leads nowhere"
                                        : "expected a folder (or a name not yet used); it is a file");
  }
  if (const std::string stranger = FirstStranger(target_); !stranger.empty()) {
    throw InputError({.file = display_, .field = option_},
                     "expected an empty folder or one trackride wrote; it holds \"" + stranger +
                         "\", which trackride did not write there (move it away, or choose another folder)");
  }
}

void OutputFolder::Commit() {
  if (committed_) throw std::logic_error("OutputFolder::Commit: called twice");
  WriteFolderMarker(staging_, write_id());
  std::vector<fs::path> files_and_folders;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(staging_)) {
    if (e.is_regular_file() || e.is_directory()) files_and_folders.push_back(e.path());
  }
  StartWriteback(files_and_folders);
  for (const fs::path& p : files_and_folders) Sync(p, fs::is_directory(p) ? O_DIRECTORY : 0, display_, option_);
  Sync(staging_, O_DIRECTORY, display_, option_);
  WriteDelayForTests();
  CheckReplaceable();  // a file put into the target while we wrote is not lost either
  Swap();
  committed_ = true;
}

void OutputFolder::Swap() {
  // The renames are done once they return; flushing the parent only makes them survive a power
  // cut, so its failure must not turn a finished swap into an error.
  const auto sync_parent = [&] {
    const int fd = ::open(parent_.c_str(), O_RDONLY | O_CLOEXEC | O_DIRECTORY);
    if (fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
  };
  std::error_code ec;
  const auto fail = [&](const std::string& what) {
    throw InputError({.file = display_, .field = option_}, what + ": " + Errno());
  };
  if (!fs::exists(fs::symlink_status(target_, ec))) {
#ifdef RENAME_NOREPLACE
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_NOREPLACE) != 0 &&
        (errno != EINVAL || ::rename(staging_.c_str(), target_.c_str()) != 0)) {
      fail("could not move the new folder into place");
    }
#else
    if (::rename(staging_.c_str(), target_.c_str()) != 0) fail("could not move the new folder into place");
#endif
    staging_.clear();
    sync_parent();
    return;
  }
  struct stat st;
  if (::stat(target_.c_str(), &st) == 0) ::chmod(staging_.c_str(), st.st_mode & 07777);
#ifdef RENAME_EXCHANGE
  if (ExchangeAllowed()) {
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
      // staging_ now names the old folder; a kill before it is gone leaves it for the next writer.
      sync_parent();
      WriteDelayForTests();
      fs::remove_all(staging_, ec);
      staging_.clear();
      return;
    }
    if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP) fail("could not swap the new folder into place");
  }
#endif
  // No atomic exchange: the old folder steps aside under the name the next writer restores.
  if (::rename(target_.c_str(), backup_.c_str()) != 0) fail("could not move the old folder aside");
  sync_parent();
  WriteDelayForTests();
  if (::rename(staging_.c_str(), target_.c_str()) != 0) {
    const std::string reason = Errno();
    ::rename(backup_.c_str(), target_.c_str());
    throw InputError({.file = display_, .field = option_}, "could not move the new folder into place: " + reason);
  }
  staging_.clear();
  sync_parent();
  WriteDelayForTests();
  fs::remove_all(backup_, ec);
}

}  // namespace trackride
