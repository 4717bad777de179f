// trackride run: every survey run of an archive processed as `trackride process` does, into
// DIR/runs/<id>/, and the per-road tables built from the latest survey of each road
// (docs/nightly.md). Incremental by content hashes, a failing run isolated, every write of DIR
// whole or not at all (core/output_folder.h), the tables and the state committed last.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/output_folder.h"
#include "pipeline/process.h"

namespace trackride::pipeline {

// A survey run found in an archive: a folder holding survey.toml.
struct FoundRun {
  std::string id;        // RunIdOf(relative)
  std::string relative;  // the folder relative to the archive, '/'-separated ("." for the archive itself)
  std::filesystem::path dir;
};

struct ArchiveScan {
  std::vector<FoundRun> runs;         // in id order
  std::vector<std::string> problems;  // folders not read or not followed (loops), one line each
  std::size_t unreadable = 0;         // of those, folders that could not be read
};

// Every folder under `archive` (at any depth, following links to folders) that holds a
// survey.toml; a survey folder's own sub-folders are not searched, nor hidden folders (".git").
// A link that leads back to a folder already on the path (a loop) and a folder that cannot be
// read are reported in `problems`, not followed. Throws InputError (field "ARCHIVE") if
// `archive` is not a readable folder.
ArchiveScan ScanArchive(const std::filesystem::path& archive);

// A run's id: its relative path with every character other than [A-Za-z0-9._-] as '_' and '/'
// as '~', cut to 60 characters, then '-' and the first 10 hex digits of the SHA-256 of the
// relative path: stable, readable, distinct for distinct paths, a plain file name.
std::string RunIdOf(const std::string& relative);

// Whether the run `id` belongs to shard `index` of `count` (1-based): the first 8 bytes of the
// SHA-256 of the id, as a number, modulo count, equals index - 1.
bool InShard(const std::string& id, int index, int count);

struct RunOptions {
  ProcessOptions process;
  unsigned jobs = 0;  // survey runs processed at once; 0: the machine's cores
  bool force = false;  // process every run, whatever the state says
  int shard_index = 1, shard_count = 1;
  // How long to wait for DIR's lock if another run holds it (0: exit 2 at once, naming it).
  LockWait lock_wait{std::chrono::milliseconds(0), "--wait waits for it"};
  // The posted speed limits [mph] a road's speed is signposted at: the trend's "next lower
  // limit" is the highest of these below the one the road holds now.
  std::vector<double> posted_limits_mph{5, 10, 15, 20, 25, 30, 35, 40};
  void Validate() const;  // names --jobs, --shard, --trend.limits-mph
};

// What a run of the archive did, for the command's message and exit code.
struct RunOutcome {
  std::size_t found = 0, processed = 0, skipped = 0, failed = 0;
  std::size_t archive_problems = 0;  // unreadable folders
  int exit_code = 0;                 // 0 all good, 3 some failed, 2 none could be read
};

// One line per event (a run started, done, skipped, failed), for stderr or the log.
using RunLog = std::function<void(const std::string& line)>;

// Processes the archive into `out` (RunOptions: which runs, how many at once, how long to wait
// for DIR's lock, which is that of DIR/current's OutputFolder, held from the start to the end).
// Throws InputError for a DIR that cannot be used.
RunOutcome RunArchive(const std::filesystem::path& archive, const std::filesystem::path& out, const RunOptions& o,
                      const RunLog& log);

// Builds the tables of `out` from the states of shard folders written by RunArchive with
// --shard (each shard's DIR/current/state.json): the same bytes as one unsharded run.
RunOutcome MergeShards(const std::vector<std::filesystem::path>& shards, const std::filesystem::path& out,
                       const RunOptions& o, const RunLog& log);

// The files of DIR: the folder committed last (tables, summary, state) and the links to it.
inline constexpr char kRunCurrentFolder[] = "current";
inline constexpr char kRunRunsFolder[] = "runs";
inline constexpr char kRunStateFile[] = "state.json";
inline constexpr char kRunSummaryFile[] = "summary.json";
inline constexpr const char* kRunTableFiles[] = {"roads.csv", "roads.json", "roads.md", "roads.html"};

}  // namespace trackride::pipeline
