#include "pipeline/run.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <mutex>
#include <set>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

#include "core/data_dir.h"
#include "core/error.h"
#include "core/output_folder.h"
#include "ingest/manifest.h"
#include "pipeline/model_store.h"
#include "pipeline/run_tables.h"
#include "pipeline/run_threads.h"
#include "reports/roads_html.h"
#include "vehicle_response/catalogue.h"

namespace trackride::pipeline {
namespace {

namespace fs = std::filesystem;

constexpr char kStateArtefact[] = "trackride.run_state";
constexpr int kStateFormat = 1;

// ---------------------------------------------------------------------------------------------
// The archive

struct DirId {
  dev_t dev;
  ino_t ino;
  bool operator<(const DirId& o) const { return dev != o.dev ? dev < o.dev : ino < o.ino; }
  bool operator==(const DirId& o) const { return dev == o.dev && ino == o.ino; }
};

std::optional<DirId> IdOfDir(const fs::path& p) {
  struct stat st;
  if (::stat(p.c_str(), &st) != 0) return std::nullopt;
  return DirId{st.st_dev, st.st_ino};
}

void Scan(const fs::path& dir, const std::string& relative, std::vector<DirId>& path, ArchiveScan& out) {
  std::error_code ec;
  if (fs::is_regular_file(dir / "survey.toml", ec)) {
    out.runs.push_back({RunIdOf(relative), relative, dir});
    return;  // a survey folder's sub-folders belong to it
  }
  fs::directory_iterator it(dir, ec);
  if (ec) {
    out.problems.push_back(relative + ": could not be read (" + ec.message() + "); its survey runs are not processed");
    ++out.unreadable;
    return;
  }
  std::vector<std::string> names;
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const std::string name = it->path().filename().string();
    if (name.empty() || name.front() == '.') continue;
    std::error_code e2;
    if (it->is_directory(e2)) names.push_back(name);
  }
  if (ec) {
    out.problems.push_back(relative + ": could not be listed whole (" + ec.message() + ")");
    ++out.unreadable;
  }
  std::sort(names.begin(), names.end());
  for (const std::string& name : names) {
    const fs::path sub = dir / name;
    const std::string rel = relative == "." ? name : relative + "/" + name;
    const std::optional<DirId> id = IdOfDir(sub);
    if (!id) {
      out.problems.push_back(rel + ": could not be read; its survey runs are not processed");
      ++out.unreadable;
      continue;
    }
    if (std::find(path.begin(), path.end(), *id) != path.end()) {
      out.problems.push_back(rel + ": a link back to a folder above it (a loop); not followed");
      continue;
    }
    path.push_back(*id);
    Scan(sub, rel, path, out);
    path.pop_back();
  }
}

// ---------------------------------------------------------------------------------------------
// File hashes, with file times and sizes only as a cache (as git's index): an entry is used only
// if the file's size, inode, modification and change times are those recorded and it was last
// changed well before it was hashed (a change within the same clock tick is not missed).

std::int64_t Ns(const timespec& t) { return static_cast<std::int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec; }

std::int64_t NowNs() {
  timespec t{};
  ::clock_gettime(CLOCK_REALTIME, &t);
  return Ns(t);
}

class HashCache {
 public:
  explicit HashCache(const Json& previous) {
    if (!previous.is_array()) return;
    for (const Json& e : previous) {
      if (!e.is_object() || !e.contains("path") || !e["path"].is_string()) continue;
      old_[e["path"].get<std::string>()] = e;
    }
  }

  // The SHA-256 of `p`; InputError if it cannot be read.
  std::string Hash(const fs::path& p) {
    const std::string key = fs::absolute(p).lexically_normal().string();
    struct stat st;
    if (::stat(key.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return Sha256File(p);  // its error names the file
    const Json stamp{{"size", static_cast<std::int64_t>(st.st_size)},
                     {"inode", static_cast<std::uint64_t>(st.st_ino)},
                     {"mtime_ns", Ns(st.st_mtim)},
                     {"ctime_ns", Ns(st.st_ctim)}};
    {
      std::lock_guard<std::mutex> lock(m_);
      if (auto u = used_.find(key); u != used_.end() && u->second["stamp"] == stamp) {
        return u->second["sha256"].get<std::string>();
      }
      if (auto o = old_.find(key); o != old_.end() && o->second.value("stamp", Json()) == stamp &&
                                    o->second.value("hashed_at_ns", std::int64_t{0}) > Ns(st.st_mtim) + kSlackNs &&
                                    o->second.value("hashed_at_ns", std::int64_t{0}) > Ns(st.st_ctim) + kSlackNs) {
        used_[key] = o->second;
        return o->second["sha256"].get<std::string>();
      }
    }
    const std::int64_t at = NowNs();
    const std::string sha = Sha256File(p);
    std::lock_guard<std::mutex> lock(m_);
    used_[key] = Json{{"path", key}, {"stamp", stamp}, {"hashed_at_ns", at}, {"sha256", sha}};
    return sha;
  }

  Json ToJson() const {
    std::lock_guard<std::mutex> lock(m_);
    Json a = Json::array();
    for (const auto& [k, e] : used_) a.push_back(e);
    return a;
  }

 private:
  static constexpr std::int64_t kSlackNs = 2'000'000'000;  // coarser than any file system's clock
  mutable std::mutex m_;
  std::map<std::string, Json> old_, used_;
};

// ---------------------------------------------------------------------------------------------
// A run's key: everything its result depends on, as content hashes.

// An error with its file relative to the archive where it lies in it (no absolute paths in the
// tables: the same archive elsewhere gives the same bytes).
Json ErrorJson(const InputError& e, const fs::path& archive) {
  InputLocation w = e.where();
  if (!w.file.empty()) {  // an error may name only an option or a field
    const std::string root = fs::absolute(archive).lexically_normal().string();
    const std::string file = fs::absolute(w.file).lexically_normal().string();
    if (file.size() > root.size() && file.compare(0, root.size(), root) == 0 &&
        (file[root.size()] == '/' || root.back() == '/')) {
      w.file = file.substr(root.size() + (root.back() == '/' ? 0 : 1));
    }
  }
  return Json{{"file", w.file},   {"line", w.line},         {"column", w.column},
              {"field", w.field}, {"message", e.problem()}, {"text", FormatLocation(w) + e.problem()}};
}

Json ErrorJson(const std::string& message) {
  return Json{{"file", ""}, {"line", 0}, {"column", 0}, {"field", ""}, {"message", message}, {"text", message}};
}

// The data file a speeds or fit provenance names ("classes/NAME.toml", "catalogue/NAME.toml",
// "criteria/NAME.toml", "references/NAME.toml", or a path as given), where it is found now.
fs::path DataFileNow(const std::string& name, const ProcessOptions& o) {
  const auto under = [&](const char* prefix) { return name.rfind(prefix, 0) == 0 ? name.substr(std::char_traits<char>::length(prefix)) : std::string(); };
  if (std::string s = under("classes/"); !s.empty()) return DataPath(DataKind::kClasses) / s;
  if (std::string s = under("criteria/"); !s.empty()) return DataPath(DataKind::kCriteria) / s;
  if (std::string s = under("catalogue/"); !s.empty()) return fs::path(vehicle_response::CatalogueDir()) / s;
  if (std::string s = under("references/"); !s.empty()) return o.references / s;
  return name;
}

// The data files a processed run used, with the hashes they had when it read them: its speeds
// provenance (classes, vehicles, criteria) and its fit's (references), from its speeds.json and
// 4-fit/fits.json.
Json UsedDataFiles(const Json& speeds, const Json& fits) {
  std::map<std::string, std::string> files;
  const auto add = [&](const Json& provenance, bool references_only) {
    for (const Json& f : provenance.at("inputs")) {
      const std::string path = f.at("path").get<std::string>();
      const bool reference = path.rfind("references/", 0) == 0;
      if (references_only ? !reference : (path.rfind("fit/", 0) == 0 || path.rfind("ingest/", 0) == 0)) continue;
      files[path] = f.at("sha256").get<std::string>();
    }
  };
  try {
    add(speeds.at("provenance"), false);
    add(fits.at("provenance"), true);
  } catch (const Json::exception& e) {
    throw std::logic_error(std::string("a processed folder without its provenance: ") + e.what());
  }
  Json a = Json::array();
  for (const auto& [p, h] : files) a.push_back({{"path", p}, {"sha256", h}});
  return a;
}

struct Context {
  fs::path archive, out, runs_dir;
  const RunOptions* o = nullptr;
  std::string options_sha256;
  HashCache* cache = nullptr;
  std::vector<fs::path> data_inputs;  // folders a run's folder may not overlap
};

// A survey run's files as its manifest names them, hashed; the survey it says it is.
Json InputsKey(const FoundRun& run, Context& c, Json& survey) {
  const ingest::Survey s = ingest::ReadManifest(run.dir);
  survey = Json{{"colliery", s.info.colliery}, {"road", s.info.road}, {"date", s.info.date}};
  Json files = Json::array();
  files.push_back({{"path", "survey.toml"}, {"sha256", c.cache->Hash(s.manifest)}});
  std::set<std::string> seen;
  for (const ingest::ChannelSpec& ch : s.channels) {
    if (!seen.insert(ch.file_relative).second) continue;
    files.push_back({{"path", ch.file_relative}, {"sha256", c.cache->Hash(ch.file)}});
  }
  return files;
}

Json RehashDataFiles(const Json& recorded, Context& c) {
  Json a = Json::array();
  for (const Json& f : recorded) {
    const std::string name = f.at("path").get<std::string>();
    std::string sha = "missing";
    try {
      sha = c.cache->Hash(DataFileNow(name, c.o->process));
    } catch (const InputError&) {
      // gone or unreadable: the run is processed again, and says why if it fails
    }
    a.push_back({{"path", name}, {"sha256", sha}});
  }
  return a;
}

// The write id a committed folder's marker names ("" if it has none): a run folder removed or
// replaced by hand since is written again.
std::string FolderWriteId(const fs::path& dir) {
  try {
    const Json m = ReadJsonFile(dir / kFolderMarker);
    return m.value("write_id", "");
  } catch (const InputError&) {
    return "";
  } catch (const Json::exception&) {
    return "";
  }
}

enum class Outcome { kProcessed, kUnchanged, kFailed };

struct Done {
  Json entry;
  Outcome outcome = Outcome::kFailed;
  double seconds = 0;
};

// The state entry of a run that failed now: its last good result kept (the road shows it, STALE).
Json FailedEntry(const FoundRun& run, const Json& previous, const Json& survey, Json error, const Json& key) {
  Json e{{"id", run.id},
         {"path", run.relative},
         {"status", "failed"},
         {"survey", survey.is_null() && previous.is_object() ? previous.value("survey", Json()) : survey},
         {"key", previous.is_object() ? previous.value("key", Json()) : Json()},
         {"result", previous.is_object() ? previous.value("result", Json()) : Json()},
         {"write_id", previous.is_object() ? previous.value("write_id", Json()) : Json()},
         {"error", std::move(error)},
         {"failed_key", key}};
  return e;
}

Done ProcessRun(const FoundRun& run, const Json& previous, Context& c) {
  Done d;
  const auto t0 = std::chrono::steady_clock::now();
  Json survey, key;
  try {
    Json inputs = InputsKey(run, c, survey);
    const Json& last_key = previous.is_object() ? previous.value("key", Json()) : Json();
    key = Json{{"trackride_version", std::string(TrackrideVersion())},
               {"options_sha256", c.options_sha256},
               {"inputs", std::move(inputs)},
               {"data_files", last_key.is_object() ? RehashDataFiles(last_key.at("data_files"), c) : Json()}};
    const std::string status = previous.is_object() ? previous.value("status", "") : "";
    if (!c.o->force && status == "ok" && last_key == key && FolderWriteId(c.runs_dir / run.id) == previous.value("write_id", "")) {
      d.entry = previous;
      d.entry["survey"] = survey;
      d.outcome = Outcome::kUnchanged;
      return d;
    }
    if (!c.o->force && status == "failed" && previous.value("failed_key", Json()) == key) {
      d.entry = previous;  // the same inputs fail the same way: not tried again
      d.outcome = Outcome::kFailed;
      return d;
    }
    std::vector<fs::path> inputs_dirs{run.dir};
    inputs_dirs.insert(inputs_dirs.end(), c.data_inputs.begin(), c.data_inputs.end());
    OutputFolder folder(c.runs_dir / run.id, inputs_dirs, "--out", c.o->lock_wait);
    std::vector<InputError> others;
    ProcessSurvey(run.dir, c.o->process, folder, nullptr, &others);
    // speeds.json and fits.json, parsed once for both the state entry and the data-file list.
    const fs::path speeds_file = folder.staging() / "speeds.json";
    const Json speeds = ReadJsonFile(speeds_file);
    const Json fits = ReadJsonFile(folder.staging() / kProcessStageFolders[3] / "fits.json");
    Json result = RunResultOf(speeds, fits, speeds_file.string());
    Json done_key = key;
    done_key["data_files"] = UsedDataFiles(speeds, fits);
    const std::string write_id = folder.write_id();
    folder.Commit();
    d.entry = Json{{"id", run.id},         {"path", run.relative}, {"status", "ok"},
                   {"survey", survey},     {"key", done_key},      {"result", std::move(result)},
                   {"write_id", write_id}, {"error", nullptr},     {"failed_key", nullptr}};
    d.outcome = Outcome::kProcessed;
  } catch (const InputError& e) {
    // A data error fails the same way on the same inputs: remembered with them. An error of
    // the output folder (a disk, a lock) is not.
    const bool about_out = e.where().field == "--out";
    d.entry = FailedEntry(run, previous, survey, ErrorJson(e, c.archive), about_out ? Json() : key);
    d.outcome = Outcome::kFailed;
  } catch (const std::exception& e) {
    d.entry = FailedEntry(run, previous, survey, ErrorJson(std::string("could not be processed: ") + e.what()), Json());
    d.outcome = Outcome::kFailed;
  }
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return d;
}

// ---------------------------------------------------------------------------------------------
// DIR

bool IsOurs(const std::string& name) {
  if (name == kRunCurrentFolder || name == kRunRunsFolder || name == kRunSummaryFile) return true;
  for (const char* t : kRunTableFiles) {
    if (name == t) return true;
  }
  const std::string current = std::string(".") + kRunCurrentFolder + ".trackride-";
  return name.rfind(current, 0) == 0 || (name.front() == '.' && name.size() > 16 &&
                                         name.compare(name.size() - 15, 15, ".trackride-link") == 0);
}

// DIR: created if missing; refused if it holds anything trackride run does not write there.
void CheckRunFolder(const fs::path& out) {
  EnsureOutputDir(out);
  std::error_code ec;
  std::vector<std::string> foreign;
  for (const auto& e : fs::directory_iterator(out, ec)) {
    const std::string name = e.path().filename().string();
    if (!IsOurs(name)) foreign.push_back(name);
  }
  if (ec) throw InputError({.file = out.string(), .field = "--out"}, "expected a folder that can be read (" + ec.message() + ")");
  if (!foreign.empty()) {
    std::sort(foreign.begin(), foreign.end());
    throw InputError({.file = out.string(), .field = "--out"},
                     "expected an empty folder or one trackride run wrote; it holds \"" + foreign.front() + "\"");
  }
}

// DIR/roads.csv ... as links into DIR/current/, so that the tables change all at once with it.
void LinkTables(const fs::path& out) {
  std::vector<std::string> names(std::begin(kRunTableFiles), std::end(kRunTableFiles));
  names.emplace_back(kRunSummaryFile);
  for (const std::string& name : names) {
    const fs::path link = out / name;
    const fs::path to = fs::path(kRunCurrentFolder) / name;
    const fs::path tmp = out / ("." + name + ".trackride-link");
    std::error_code ec;
    fs::remove(tmp, ec);  // a killed run's
    if (fs::is_symlink(link, ec) && fs::read_symlink(link, ec) == to) continue;
    fs::create_symlink(to, tmp, ec);
    if (!ec) fs::rename(tmp, link, ec);
    if (ec) throw InputError({.file = link.string(), .field = "--out"}, "could not link the table (" + ec.message() + ")");
  }
}

// Leftovers of a killed writer in DIR/runs/ (".<id>.trackride-new-...", "-old", "-lock") are
// cleared by the folder's own writer, which takes its lock; a run that is not written again
// gets one that writes nothing.
void ClearRunLeftovers(const fs::path& runs_dir, const std::vector<fs::path>& inputs, const LockWait& wait) {
  std::set<std::string> owners;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(runs_dir, ec)) {
    const std::string name = e.path().filename().string();
    const auto at = name.find(".trackride-");
    if (name.front() == '.' && at != std::string::npos && at > 1) owners.insert(name.substr(1, at - 1));
  }
  for (const std::string& id : owners) {
    try {
      OutputFolder clear(runs_dir / id, inputs, "--out", wait);
    } catch (const InputError&) {
      // a folder holding a user's file, or another writer: left alone
    }
  }
}

std::string ShardText(const RunOptions& o) { return std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count); }

Json ReadState(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return Json();
  try {
    Json s = ReadJsonFile(file);
    if (s.value("artefact", "") == kStateArtefact && s.value("format_version", 0) == kStateFormat) return s;
  } catch (const InputError&) {
  }
  return Json();  // another version's state: every run is processed again
}

std::string Counts(std::size_t done, std::size_t total) {
  return "[" + std::to_string(done) + "/" + std::to_string(total) + "]";
}

Json SummaryJson(const RunOptions& o, const Json& runs, const std::map<std::string, Outcome>& outcomes,
                 const ArchiveScan* scan, const RunOutcome& r) {
  Json failures = Json::array(), list = Json::array();
  for (const Json& e : runs) {
    const std::string id = e.at("id").get<std::string>();
    const auto it = outcomes.find(id);
    const char* what = it == outcomes.end() ? (e.at("status") == "ok" ? "ok" : "failed")
                       : it->second == Outcome::kProcessed ? "processed"
                       : it->second == Outcome::kUnchanged ? "unchanged"
                                                           : "failed";
    list.push_back({{"id", id}, {"path", e.at("path")}, {"survey", e.at("survey")}, {"outcome", what}});
    if (e.at("status") == "failed") {
      failures.push_back({{"id", id},
                          {"path", e.at("path")},
                          {"survey", e.at("survey")},
                          {"error", e.at("error")},
                          {"last_good_result", !e.at("result").is_null()}});
    }
  }
  return Json{{"artefact", "trackride.run_summary"},
              {"format_version", 1},
              {"trackride_version", std::string(TrackrideVersion())},
              {"shard", ShardText(o)},
              {"runs_found", r.found},
              {"processed", r.processed},
              {"unchanged", r.skipped},
              {"failed", r.failed},
              {"archive_problems", scan != nullptr ? Json(scan->problems) : Json::array()},
              {"exit_code", r.exit_code},
              {"failures", failures},
              {"runs", list}};
}

// Writes the tables, the summary and the state into `current`'s staging and commits it.
void CommitTables(OutputFolder& current, const RunOptions& o, const Json& runs, const Json& cache,
                  const std::map<std::string, Outcome>& outcomes, const ArchiveScan* scan, const RunOutcome& r,
                  bool merged) {
  const RoadTables t = BuildRoadTables(runs, o.posted_limits_mph);
  Provenance basis{.command = merged ? "run --merge" : "run", .options = Json{{"process", o.process.ToJson()}}, .inputs = {}};
  basis.options["posted_limits_mph"] = o.posted_limits_mph;
  basis.options["shard"] = ShardText(o);
  basis.inputs.push_back({"roads.json", Sha256Hex(t.json)});
  current.SetWriteBasis(basis);
  const fs::path& dir = current.staging();
  WriteFile(dir / "roads.csv", t.csv);
  WriteFile(dir / "roads.json", t.json);
  WriteFile(dir / "roads.md", t.md);
  WriteFile(dir / "roads.html", reports::RoadsHtml(t.roads));
  WriteFile(dir / kRunSummaryFile, SummaryJson(o, runs, outcomes, scan, r).dump(2) + "\n");
  const Json state{{"artefact", kStateArtefact},
                   {"format_version", kStateFormat},
                   {"trackride_version", std::string(TrackrideVersion())},
                   {"shard", ShardText(o)},
                   {"shard_index", o.shard_index},
                   {"shard_count", o.shard_count},
                   {"options_sha256", Sha256Hex(o.process.ToJson().dump())},
                   {"merged", merged},
                   {"runs", runs},
                   {"file_hash_cache", cache}};
  WriteFile(dir / kRunStateFile, state.dump(1) + "\n");
  current.Commit();
}

int ExitCodeOf(const RunOutcome& r) {
  if (r.found > 0 && r.failed == r.found) return static_cast<int>(ExitCode::kBadInput);
  if (r.failed > 0 || r.archive_problems > 0) return static_cast<int>(ExitCode::kPartialBatch);
  return 0;
}

bool Overlap(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  const fs::path x = fs::weakly_canonical(fs::absolute(a), ec), y = fs::weakly_canonical(fs::absolute(b), ec);
  const auto within = [](const fs::path& i, const fs::path& o) {
    return std::mismatch(i.begin(), i.end(), o.begin(), o.end()).second == o.end();
  };
  return within(x, y) || within(y, x);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

ArchiveScan ScanArchive(const fs::path& archive) {
  std::error_code ec;
  if (!fs::is_directory(archive, ec)) {
    throw InputError({.file = archive.string(), .field = "ARCHIVE"}, "expected a folder of survey runs");
  }
  ArchiveScan out;
  std::vector<DirId> path;
  if (auto id = IdOfDir(archive)) path.push_back(*id);
  Scan(archive, ".", path, out);
  if (out.unreadable > 0 && out.runs.empty() && out.problems.size() == 1 && out.problems.front().rfind(".:", 0) == 0) {
    throw InputError({.file = archive.string(), .field = "ARCHIVE"}, "expected a folder that can be read");
  }
  std::sort(out.runs.begin(), out.runs.end(), [](const FoundRun& a, const FoundRun& b) { return a.id < b.id; });
  return out;
}

std::string RunIdOf(const std::string& relative) {
  std::string stem;
  for (char ch : relative == "." ? std::string("archive") : relative) {
    const bool keep = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '.' ||
                      ch == '_' || ch == '-';
    stem += keep ? ch : ch == '/' ? '~' : '_';
    if (stem.size() == 60) break;
  }
  if (stem.front() == '.') stem.insert(stem.begin(), '_');
  return stem + "-" + Sha256Hex(relative).substr(0, 10);
}

bool InShard(const std::string& id, int index, int count) {
  const std::string h = Sha256Hex(id).substr(0, 16);
  const std::uint64_t v = std::stoull(h, nullptr, 16);
  return static_cast<int>(v % static_cast<std::uint64_t>(count)) == index - 1;
}

void RunOptions::Validate() const {
  if (jobs > 1024) throw ValueError("jobs", "expected 0 (the cores) to 1024, got " + std::to_string(jobs));
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count) {
    throw ValueError("shard", "expected I/N with 1 <= I <= N, got " + std::to_string(shard_index) + "/" +
                                  std::to_string(shard_count));
  }
  if (posted_limits_mph.empty()) throw ValueError("posted_limits_mph", "expected at least one speed");
  for (std::size_t i = 0; i < posted_limits_mph.size(); ++i) {
    if (!(posted_limits_mph[i] > 0 && posted_limits_mph[i] < 200) || (i > 0 && !(posted_limits_mph[i] > posted_limits_mph[i - 1]))) {
      throw ValueError("posted_limits_mph", "expected rising speeds above 0 and below 200 mph, got " +
                                                FormatDouble(posted_limits_mph[i]) + " mph at place " +
                                                std::to_string(i + 1));
    }
  }
  process.psd.Validate();
  process.speeds.Validate();
}

RunOutcome RunArchive(const fs::path& archive, const fs::path& out, const RunOptions& o, const RunLog& log) {
  if (Overlap(archive, out)) {
    throw InputError({.file = out.string(), .field = "--out"},
                     "expected a folder apart from the archive; it overlaps ARCHIVE " + archive.string());
  }
  ArchiveScan scan = ScanArchive(archive);
  if (scan.runs.empty()) {
    throw InputError({.file = archive.string(), .field = "ARCHIVE"},
                     "expected survey runs (folders holding a survey.toml); found none");
  }
  CheckRunFolder(out);
  std::vector<fs::path> data_inputs{archive, o.process.references};
  for (DataKind k : {DataKind::kClasses, DataKind::kCriteria}) {
    try {
      data_inputs.push_back(DataPath(k));
    } catch (const InputError&) {
    }
  }
  // The lock of DIR for the whole run: the writer of DIR/current, committed last.
  OutputFolder current(out / kRunCurrentFolder, data_inputs, "--out", o.lock_wait);
  log("holding " + out.string() + " (pid " + std::to_string(::getpid()) + ")");
  LinkTables(out);
  const fs::path runs_dir = out / kRunRunsFolder;
  EnsureOutputDir(runs_dir);
  const Json state = ReadState(out / kRunCurrentFolder / kRunStateFile);
  std::map<std::string, Json> previous;
  if (state.is_object()) {
    for (const Json& e : state.at("runs")) previous[e.at("id").get<std::string>()] = e;
  }
  HashCache cache(state.is_object() ? state.value("file_hash_cache", Json()) : Json());

  std::vector<FoundRun> runs;
  for (FoundRun& r : scan.runs) {
    if (InShard(r.id, o.shard_index, o.shard_count)) runs.push_back(std::move(r));
  }
  for (const std::string& p : scan.problems) log("archive: " + p);
  RunOutcome outcome;
  outcome.found = runs.size();
  outcome.archive_problems = scan.unreadable;

  // One model store for every survey run of this call: the runs share the vehicle models and
  // what they have computed (a model is keyed by its file's content, so an edited file is a new one).
  ModelStore models;
  RunOptions with_models = o;
  with_models.process.speeds.models = &models;
  Context c{.archive = archive, .out = out, .runs_dir = runs_dir, .o = &with_models,
            .options_sha256 = Sha256Hex(o.process.ToJson().dump()), .cache = &cache, .data_inputs = data_inputs};
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const unsigned jobs = o.jobs == 0 ? cores : o.jobs;
  const unsigned workers = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(jobs, runs.size())));
  SetStageThreads(std::max(1u, jobs / workers));

  std::vector<Done> done(runs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < runs.size(); i = next++) {
      const auto p = previous.find(runs[i].id);
      done[i] = ProcessRun(runs[i], p == previous.end() ? Json() : p->second, c);
      const std::size_t k = ++finished;
      char secs[32];
      std::snprintf(secs, sizeof secs, "%.2f", done[i].seconds);
      switch (done[i].outcome) {
        case Outcome::kProcessed:
          log(Counts(k, runs.size()) + " " + runs[i].relative + ": processed in " + secs + " s");
          break;
        case Outcome::kUnchanged:
          log(Counts(k, runs.size()) + " " + runs[i].relative + ": unchanged");
          break;
        case Outcome::kFailed:
          log(Counts(k, runs.size()) + " " + runs[i].relative +
              ": FAILED: " + done[i].entry.at("error").at("text").get<std::string>());
          break;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < workers; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  SetStageThreads(0);

  Json entries = Json::array();
  std::map<std::string, Outcome> outcomes;
  for (Done& d : done) {
    outcomes[d.entry.at("id").get<std::string>()] = d.outcome;
    if (d.outcome == Outcome::kProcessed) ++outcome.processed;
    if (d.outcome == Outcome::kUnchanged) ++outcome.skipped;
    if (d.outcome == Outcome::kFailed) ++outcome.failed;
    entries.push_back(std::move(d.entry));
  }
  outcome.exit_code = ExitCodeOf(outcome);
  CommitTables(current, o, entries, cache.ToJson(), outcomes, &scan, outcome, false);
  log("committed the tables of " + std::to_string(entries.size()) + " survey runs (pid " + std::to_string(::getpid()) + ")");

  // After the commit: folders of runs no longer in the archive (or in this shard) go, and what
  // killed writers left in DIR/runs/.
  ClearRunLeftovers(runs_dir, {archive}, o.lock_wait);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(runs_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.front() == '.' || outcomes.count(name) != 0) continue;
    if (fs::exists(e.path() / kFolderMarker)) fs::remove_all(e.path(), ec);
  }
  return outcome;
}

RunOutcome MergeShards(const std::vector<fs::path>& shards, const fs::path& out, const RunOptions& o,
                       const RunLog& log) {
  if (shards.empty()) throw ValueError("shards", "expected the shard folders to merge");
  std::map<std::string, Json> runs;
  std::set<int> seen;
  int count = 0;
  std::string options;
  for (const fs::path& shard : shards) {
    const fs::path file = shard / kRunCurrentFolder / kRunStateFile;
    const Json s = ReadState(file);
    if (!s.is_object()) {
      throw InputError({.file = file.string()}, "expected the state of a trackride run --shard of this version");
    }
    const int n = s.at("shard_count").get<int>(), i = s.at("shard_index").get<int>();
    if (count == 0) {
      count = n;
      options = s.at("options_sha256").get<std::string>();
    }
    if (n != count) throw InputError({.file = file.string(), .field = "shard"}, "expected a shard of " + std::to_string(count));
    if (s.at("options_sha256") != options) {
      throw InputError({.file = file.string(), .field = "options_sha256"}, "expected shards run with the same options");
    }
    if (!seen.insert(i).second) throw InputError({.file = file.string(), .field = "shard"}, "shard " + std::to_string(i) + " given twice");
    for (const Json& e : s.at("runs")) runs[e.at("id").get<std::string>()] = e;
    log("merged shard " + std::to_string(i) + "/" + std::to_string(n) + " from " + shard.string() + ": " +
        std::to_string(s.at("runs").size()) + " survey runs");
  }
  for (int i = 1; i <= count; ++i) {
    if (seen.count(i) == 0) {
      throw ValueError("shards", "expected every shard of " + std::to_string(count) + "; shard " + std::to_string(i) +
                                     " is missing");
    }
  }
  CheckRunFolder(out);
  std::vector<fs::path> inputs(shards.begin(), shards.end());
  OutputFolder current(out / kRunCurrentFolder, inputs, "--out", o.lock_wait);
  LinkTables(out);
  Json entries = Json::array();
  RunOutcome r;
  for (auto& [id, e] : runs) {
    ++r.found;
    if (e.at("status") == "failed") ++r.failed;
    entries.push_back(e);
  }
  r.exit_code = ExitCodeOf(r);
  CommitTables(current, o, entries, Json::array(), {}, nullptr, r, true);
  return r;
}

}  // namespace trackride::pipeline
