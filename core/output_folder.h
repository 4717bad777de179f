// An output folder written whole or not at all: every command that writes a folder builds it
// in a staging folder beside the target and swaps it in with one rename when it is complete.
// Behaviour for users, and what a kill, a full disk or a second writer leaves: docs/output-folders.md.
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"

namespace trackride {

// The file in every folder OutputFolder commits: its write id and the files it holds, so that a
// later write knows the folder is trackride's to replace (docs/output-folders.md).
inline constexpr char kFolderMarker[] = ".trackride-folder.json";

// The write id of a folder written from `basis` (command, options, and the inputs with their
// hashes, as in provenance): the first 16 hex digits of the SHA-256 of ToJson(basis). The same
// inputs give the same id, so the same bytes; another input, option or version another id.
std::string WriteIdOf(const Provenance& basis);

// Where a stage writes its folder's files: a folder of its own (OutputFolder), or a folder inside
// another one's staging (SubFolder: trackride process writes every stage's folder inside its own).
class FolderWriter {
 public:
  virtual ~FolderWriter() = default;
  virtual const std::filesystem::path& staging() const = 0;  // write every file here
  // Sets write_id() to WriteIdOf(basis). Call once, before writing any file.
  virtual void SetWriteBasis(const Provenance& basis) = 0;
  virtual const std::string& write_id() const = 0;
};

// Writes the marker of the folder `dir` (kFolderMarker: its write id and every file below it),
// as OutputFolder::Commit does before the swap.
void WriteFolderMarker(const std::filesystem::path& dir, const std::string& write_id);

// A stage's folder inside another folder's staging, byte for byte what the stage's own command
// would write: created empty; Finish() writes its marker. Flushing and the swap are the
// enclosing OutputFolder's.
class SubFolder : public FolderWriter {
 public:
  explicit SubFolder(std::filesystem::path dir);  // creates it; InputError if it exists
  const std::filesystem::path& staging() const override { return dir_; }
  void SetWriteBasis(const Provenance& basis) override;
  const std::string& write_id() const override;
  void Finish();  // writes the marker; std::logic_error before SetWriteBasis

 private:
  std::filesystem::path dir_;
  std::string write_id_;
};

// How long a second writer waits for a folder's lock before it gives up (exit 2), and what
// the message says sets it.
struct LockWait {
  std::chrono::milliseconds time;
  // What the message says set it: "TRACKRIDE_LOCK_WAIT_S, default 10", "--wait waits for it",
  // "--wait, TRACKRIDE_LOCK_WAIT_S, default 3600".
  std::string set_by;
  // TRACKRIDE_LOCK_WAIT_S seconds (0 to 3600; OptionError naming it otherwise), else 10 s.
  static LockWait FromEnvironment();
};

// An output folder written whole or not at all.
//
//   OutputFolder out(out_dir, {input_dir});   // lock, refuse an overlap, staging folder
//   out.SetWriteBasis(provenance);            // write id, before writing
//   WriteSomething(out.staging(), out.write_id());
//   out.Commit();                             // flush, swap in; without it the target is untouched
class OutputFolder : public FolderWriter {
 public:
  // Takes an advisory lock (flock) for `target` (a second writer waits `lock_wait`, by default
  // LockWait::FromEnvironment(), then throws InputError naming the holder's pid, exit 2);
  // removes stale temporaries beside `target` left by killed writers (and puts back a
  // previous folder a killed two-rename swap had moved aside); refuses (InputError, field
  // `option`) a target that is, contains or lies inside any of `inputs` (survey folder, data
  // files, previous artefact folders; compared as canonical paths and as files, symlinks
  // resolved), a target that is a file, and a folder holding anything trackride did not write
  // there (a user's file is never deleted); creates an empty staging folder beside `target`.
  // A target that is a symbolic link to a folder: the folder it leads to is replaced, the
  // link kept.
  OutputFolder(const std::filesystem::path& target, const std::vector<std::filesystem::path>& inputs,
               const std::string& option = "--out", const std::optional<LockWait>& lock_wait = std::nullopt);
  ~OutputFolder();  // releases the lock; not committed: first removes the staging folder
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& target() const { return target_; }  // absolute, links resolved
  const std::filesystem::path& staging() const override { return staging_; }  // write every file here
  // Sets write_id() to WriteIdOf(basis). Call once, before writing any file.
  void SetWriteBasis(const Provenance& basis) override;
  // Unique per write (per distinct inputs and options); goes into every file's metadata.
  // std::logic_error before SetWriteBasis.
  const std::string& write_id() const override;
  // Writes the folder marker, fsyncs every file and folder in staging(), then replaces
  // `target` so that any kill leaves the old or the new folder: on Linux by exchanging the two
  // names in one renameat2(RENAME_EXCHANGE), elsewhere (or on a file system without it) by
  // old -> "<.name>.trackride-old", new -> target, the old one restored by the next writer if a
  // kill fell between the two. Then removes the old folder. Throws InputError (target
  // untouched) if a file cannot be flushed or the target has gained a file trackride did not
  // write; std::logic_error if called twice or before SetWriteBasis. The lock is kept until
  // destruction, so that what a writer does after its commit (run's clean-up) is still its own.
  void Commit();

 private:
  class Lock;
  void CheckReplaceable() const;
  void Swap();

  std::string display_;   // the target as the user gave it, for messages
  std::string option_;    // "--out"
  std::filesystem::path target_, parent_, staging_, backup_;
  std::string write_id_;
  std::unique_ptr<Lock> lock_;
  bool committed_ = false;
};

}  // namespace trackride
