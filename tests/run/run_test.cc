// trackride run over an archive of survey runs (docs/nightly.md): discovery, the same bytes as
// trackride process, incremental by content, a failing run isolated (STALE), kills at seeded
// moments, one writer at a time, shards merged, and road trends against a known rate.
#include "tests/common/trackride_run.h"
#include "tests/folders/folders.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/file.h>

#include <chrono>
#include <cmath>
#include <random>
#include <thread>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Json = nlohmann::json;
using trackride::folders::Launch;
using trackride::folders::Spawn;
using trackride::folders::Wait;
using trackride::testing::CommandRun;
using trackride::testing::Slurp;
using trackride::testing::Trackride;

const fs::path kSamples = fs::path(TRACKRIDE_SOURCE_DIR) / "samples";
constexpr const char* kTables[] = {"roads.csv", "roads.json", "roads.md", "roads.html"};

std::map<std::string, std::string> Tables(const fs::path& dir) {
  std::map<std::string, std::string> t;
  for (const char* name : kTables) t[name] = Slurp(dir / name);
  return t;
}

// The failures `dir`/summary.json records, each with its run and error.
Json Failures(const fs::path& dir) { return Json::parse(Slurp(dir / "summary.json"))["failures"]; }

// Every file below `dir`, by relative path, with its bytes.
std::map<std::string, std::string> Tree(const fs::path& dir) {
  std::map<std::string, std::string> t;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) t[fs::relative(e.path(), dir).generic_string()] = Slurp(e.path());
  }
  return t;
}

// Names anywhere below `dir` that a killed writer leaves: staging, moved-aside and lock files.
std::vector<std::string> Temporaries(const fs::path& dir) {
  std::vector<std::string> t;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".trackride-new") != std::string::npos || name.find(".trackride-old") != std::string::npos ||
        name.find(".trackride-lock") != std::string::npos || name.find(".trackride-link") != std::string::npos ||
        name.find(".tmp-") != std::string::npos) {
      t.push_back(fs::relative(e.path(), dir).string());
    }
  }
  return t;
}

// "N survey runs: P processed, U unchanged, F failed" -> {P, U, F}.
std::array<int, 3> Counts(const std::string& out) {
  std::array<int, 3> c{-1, -1, -1};
  const auto at = out.find("survey runs: ");
  if (at != std::string::npos) {
    std::sscanf(out.c_str() + at, "survey runs: %d processed, %d unchanged, %d failed", &c[0], &c[1], &c[2]);
  }
  return c;
}

// A chart's text with the last digit of its first reading changed (the header is the first line
// that is not a comment).
std::string OneReadingChanged(std::string text) {
  std::size_t line = 0;
  while (text[line] == '#') line = text.find('\n', line) + 1;
  const std::size_t end = text.find('\n', text.find('\n', line) + 1) - 1;  // the first reading's last character
  text[end] = text[end] == '9' ? '8' : static_cast<char>(text[end] + 1);
  return text;
}

std::string Quote(const fs::path& p) { return "'" + p.string() + "'"; }

// The four samples at two depths, and a cold run of them, made once for the whole binary.
class RunArchive : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("trackride_run_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "archive" / "north");
    fs::create_directories(root_ / "archive" / "south" / "1983");
    for (const char* s : {"ellington-main-arterial", "ellington-ballasted-road"}) {
      fs::copy(kSamples / s, root_ / "archive" / "north" / s);
    }
    for (const char* s : {"shireoaks-drift-road", "blidworth-abdy-seam"}) {
      fs::copy(kSamples / s, root_ / "archive" / "south" / "1983" / s);
    }
    // The cold run is made once per build of trackride and shared by the test processes (ctest
    // runs each test in its own), under a lock: its folder is copied, never written by a test.
    const fs::path shared = fs::path(TRACKRIDE_BINARY).parent_path().parent_path() / "tests" / "run" /
                            ("reference-" + std::to_string(fs::last_write_time(TRACKRIDE_BINARY).time_since_epoch().count()));
    fs::create_directories(shared.parent_path());
    const int fd = ::open((shared.string() + ".lock").c_str(), O_RDWR | O_CREAT, 0644);
    ASSERT_GE(fd, 0);
    ::flock(fd, LOCK_EX);
    if (!fs::exists(shared / "done")) {
      fs::remove_all(shared);
      fs::create_directories(shared);
      fs::copy(root_ / "archive", shared / "archive", fs::copy_options::recursive);
      const CommandRun cold = Trackride("run " + Quote(shared / "archive") + " --out " + Quote(shared / "out") + " --jobs 2");
      trackride::folders::WriteText(shared / "cold.txt", cold.out);
      trackride::folders::WriteText(shared / "done", std::to_string(cold.code));
    }
    ::close(fd);
    cold_.out = Slurp(shared / "cold.txt");
    cold_.code = std::stoi(Slurp(shared / "done"));
    fs::copy(shared / "out", root_ / "reference", fs::copy_options::recursive | fs::copy_options::copy_symlinks);
    reference_ = Tables(root_ / "reference");
  }
  static void TearDownTestSuite() {
    if (std::getenv("TRACKRIDE_KEEP_TEST_DIRS") == nullptr) fs::remove_all(root_);
  }
  void SetUp() override {
    dir_ = root_ / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  // A copy of the archive and of the reference run's folder, to change.
  void CopyArchiveAndOut() {
    fs::copy(root_ / "archive", dir_ / "archive", fs::copy_options::recursive);
    fs::copy(root_ / "reference", dir_ / "out", fs::copy_options::recursive | fs::copy_options::copy_symlinks);
  }
  CommandRun Run(const std::string& extra = "") const {
    return Trackride("run " + Quote(dir_ / "archive") + " --out " + Quote(dir_ / "out") + " " + extra);
  }
  static inline fs::path root_;
  static inline CommandRun cold_;
  static inline std::map<std::string, std::string> reference_;
  fs::path dir_;
};

TEST_F(RunArchive, ColdRunProcessesEverySampleAsProcessDoes) {
  ASSERT_EQ(cold_.code, 0) << cold_.out;
  EXPECT_EQ(Counts(cold_.out), (std::array<int, 3>{4, 0, 0})) << cold_.out;
  const Json roads = Json::parse(reference_["roads.json"]);
  std::set<std::string> names;
  for (const Json& r : roads["roads"]) names.insert(r["colliery"].get<std::string>() + "/" + r["road"].get<std::string>());
  EXPECT_EQ(names.size(), 4u);
  // Each road: one row per class the sample's speeds.json has, with its speed.
  const fs::path run = root_ / "reference" / "runs";
  std::size_t folders = 0;
  for (const auto& e : fs::directory_iterator(run)) folders += e.is_directory() ? 1 : 0;
  EXPECT_EQ(folders, 4u);
  // The same bytes as trackride process of that survey.
  const std::string id = "north~ellington-main-arterial-";
  fs::path folder;
  for (const auto& e : fs::directory_iterator(run)) {
    if (e.path().filename().string().rfind(id, 0) == 0) folder = e.path();
  }
  ASSERT_FALSE(folder.empty());
  const CommandRun p = Trackride("process " + Quote(kSamples / "ellington-main-arterial") + " --out " +
                                 Quote(dir_ / "process") + " --quiet");
  ASSERT_EQ(p.code, 0) << p.out;
  EXPECT_TRUE(Tree(folder) == Tree(dir_ / "process"));
  const Json speeds = Json::parse(Slurp(folder / "speeds.json"));
  for (const Json& road : roads["roads"]) {
    if (road["road"] != "Main arterial road") continue;
    ASSERT_EQ(road["rows"].size(), speeds["classes"].size());
    for (std::size_t i = 0; i < speeds["classes"].size(); ++i) {
      EXPECT_EQ(road["rows"][i]["class"], speeds["classes"][i]["class"]["name"]);
      EXPECT_EQ(road["rows"][i]["permissible_mph"], speeds["classes"][i]["permissible"]["mph"]);
      EXPECT_EQ(road["rows"][i]["survey_date"], "1983-10-04");
    }
  }
  // No temporaries, and the tables are links into the folder committed last.
  EXPECT_EQ(Temporaries(root_ / "reference"), std::vector<std::string>{});
  EXPECT_TRUE(fs::is_symlink(root_ / "reference" / "roads.csv"));
}

TEST_F(RunArchive, UnchangedArchiveRecomputesNothingAndWritesTheSameTables) {
  CopyArchiveAndOut();
  const auto marker_time = [&] {
    std::map<std::string, fs::file_time_type> t;
    for (const auto& e : fs::directory_iterator(dir_ / "out" / "runs")) {
      t[e.path().filename().string()] = fs::last_write_time(e.path() / ".trackride-folder.json");
    }
    return t;
  };
  const auto before = marker_time();
  const CommandRun r = Run();
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(Counts(r.out), (std::array<int, 3>{0, 4, 0})) << r.out;
  EXPECT_EQ(Tables(dir_ / "out"), reference_);
  EXPECT_EQ(marker_time(), before);  // no run folder was written again
}

TEST_F(RunArchive, OneChangedDataFileRecomputesExactlyThatRun) {
  CopyArchiveAndOut();
  // One reading of one chart changed by a thousandth of a degree; size and mtime restored, so
  // only the content says it changed (a touch-only change is not a change either).
  const fs::path csv = dir_ / "archive" / "north" / "ellington-main-arterial" / "gradient.csv";
  const auto mtime = fs::last_write_time(csv);
  trackride::folders::WriteText(csv, OneReadingChanged(Slurp(csv)));
  fs::last_write_time(csv, mtime);
  fs::last_write_time(dir_ / "archive" / "south" / "1983" / "blidworth-abdy-seam" / "gradient.csv",
                      fs::file_time_type::clock::now());
  const CommandRun r = Run("--log " + Quote(dir_ / "log.txt"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(Counts(r.out), (std::array<int, 3>{1, 3, 0})) << r.out;
  EXPECT_THAT(Slurp(dir_ / "log.txt"), HasSubstr("north/ellington-main-arterial: processed"));
  EXPECT_THAT(Slurp(dir_ / "log.txt"), HasSubstr("south/1983/blidworth-abdy-seam: unchanged"));
}

TEST_F(RunArchive, ChangedCriteriaFileRecomputesEveryRunUsingIt) {
  CopyArchiveAndOut();
  const fs::path data = dir_ / "data";
  fs::copy(fs::path(TRACKRIDE_SOURCE_DIR) / "data", data, fs::copy_options::recursive);
  fs::copy(fs::path(TRACKRIDE_SOURCE_DIR) / "vehicle_response" / "catalogue", data / "vehicles", fs::copy_options::recursive);
  // The same files in another folder: nothing to do.
  CommandRun r = Run("--data-dir " + Quote(data));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(Counts(r.out), (std::array<int, 3>{0, 4, 0})) << r.out;
  // A class file only some roads use (the survey names its vehicles, or every manriding class).
  {
    std::ofstream(data / "criteria" / "kinematic.toml", std::ios::app) << "# checked against the printed standard\n";
  }
  r = Run("--data-dir " + Quote(data) + " --jobs 2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(Counts(r.out), (std::array<int, 3>{4, 0, 0})) << r.out;
  EXPECT_EQ(Tables(dir_ / "out"), reference_);  // a comment changes no speed
}

TEST_F(RunArchive, CorruptRunFailsAloneAndItsRoadKeepsItsResultFlaggedStale) {
  CopyArchiveAndOut();
  const fs::path csv = dir_ / "archive" / "south" / "1983" / "blidworth-abdy-seam" / "cross-level.csv";
  std::string text = Slurp(csv);
  std::size_t at = 0;
  for (int line = 1; line < 10; ++line) at = text.find('\n', at) + 1;  // the start of line 10
  text.replace(at, text.find('\n', at) - at, "1.5,abc");
  trackride::folders::WriteText(csv, text);
  const CommandRun r = Run();
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_EQ(Counts(r.out), (std::array<int, 3>{0, 3, 1})) << r.out;
  const Json failures = Failures(dir_ / "out");
  ASSERT_EQ(failures.size(), 1u);
  const Json& e = failures[0]["error"];
  EXPECT_EQ(e["file"], "south/1983/blidworth-abdy-seam/cross-level.csv");
  EXPECT_EQ(e["line"], 10);
  EXPECT_EQ(e["field"], "column \"roll\"");
  const Json before = Json::parse(reference_["roads.json"]), after = Json::parse(Slurp(dir_ / "out" / "roads.json"));
  ASSERT_EQ(before["roads"].size(), after["roads"].size());
  for (std::size_t i = 0; i < before["roads"].size(); ++i) {
    const Json &b = before["roads"][i], &a = after["roads"][i];
    const bool blidworth = a["colliery"] == "Blidworth";
    EXPECT_EQ(a["stale"], blidworth);
    for (std::size_t k = 0; k < a["rows"].size(); ++k) {
      EXPECT_EQ(a["rows"][k]["permissible_mph"], b["rows"][k]["permissible_mph"]);
      if (blidworth) {
        EXPECT_EQ(a["rows"][k]["flags"][0], "STALE");
        EXPECT_THAT(a["rows"][k]["stale_reason"].get<std::string>(), HasSubstr("cross-level.csv:10:2"));
      } else {
        EXPECT_EQ(a["rows"][k], b["rows"][k]);
      }
    }
  }
  EXPECT_THAT(Slurp(dir_ / "out" / "roads.md"), HasSubstr("STALE"));
  // Mended: the road is current again, and the tables are the reference's.
  fs::copy_file(kSamples / "blidworth-abdy-seam" / "cross-level.csv", csv, fs::copy_options::overwrite_existing);
  const CommandRun m = Run();
  EXPECT_EQ(m.code, 0) << m.out;
  EXPECT_EQ(Tables(dir_ / "out"), reference_);
}

TEST_F(RunArchive, NothingReadableIsExitTwo) {
  fs::create_directories(dir_ / "archive" / "empty");
  CommandRun r = Run();
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("found none"));
  EXPECT_FALSE(fs::exists(dir_ / "out"));  // left as it was
  // Every run bad: exit 2, the summary says why.
  fs::create_directories(dir_ / "archive" / "bad");
  trackride::folders::WriteText(dir_ / "archive" / "bad" / "survey.toml", "[survey]\ncolliery = 3\n");
  r = Run();
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(Failures(dir_ / "out").at(0)["error"]["file"], "bad/survey.toml");
}

TEST_F(RunArchive, AnErrorThatNamesNoFileFailsTheRunItsSummarySaysWhy) {
  // A data folder without the vehicle catalogue: every run's speeds stage fails with an error
  // that names the option, not a file.
  const fs::path data = dir_ / "data", installed = fs::path(TRACKRIDE_BINARY).parent_path().parent_path() / "share" / "trackride";
  fs::create_directories(data);
  for (const char* sub : {"classes", "criteria", "references"}) fs::create_directory_symlink(fs::canonical(installed / sub), data / sub);
  fs::create_directories(dir_ / "archive");
  fs::copy(kSamples / "shireoaks-drift-road", dir_ / "archive" / "shireoaks", fs::copy_options::recursive);
  const CommandRun r = Run("--data-dir " + Quote(data));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(Counts(r.out), (std::array<int, 3>{0, 0, 1})) << r.out;
  const Json failures = Failures(dir_ / "out");
  ASSERT_EQ(failures.size(), 1u);
  const Json& e = failures[0]["error"];
  EXPECT_EQ(e["file"], "");
  EXPECT_EQ(e["field"], "--data-dir");
  EXPECT_THAT(e["message"].get<std::string>(), HasSubstr("no vehicles/ folder"));
}

TEST_F(RunArchive, FindsRunsAtAnyDepthAndReportsLinkLoops) {
  fs::create_directories(dir_ / "archive" / "a" / "b" / "c");
  fs::copy(kSamples / "shireoaks-drift-road", dir_ / "archive" / "a" / "b" / "c" / "run");
  fs::create_directory_symlink("../..", dir_ / "archive" / "a" / "b" / "loop");
  fs::create_directories(dir_ / "archive" / ".hidden");
  fs::copy(kSamples / "shireoaks-drift-road", dir_ / "archive" / ".hidden" / "run");
  const CommandRun r = Run("--log " + Quote(dir_ / "log.txt"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(Counts(r.out), (std::array<int, 3>{1, 0, 0})) << r.out;
  EXPECT_THAT(Slurp(dir_ / "log.txt"), HasSubstr("a/b/loop: a link back to a folder above it (a loop); not followed"));
  const Json summary = Json::parse(Slurp(dir_ / "out" / "summary.json"));
  EXPECT_EQ(summary["runs"][0]["path"], "a/b/c/run");
  EXPECT_EQ(summary["runs"][0]["id"].get<std::string>().rfind("a~b~c~run-", 0), 0u);
  // DIR holding a user's file is refused.
  trackride::folders::WriteText(dir_ / "out" / "notes.txt", "mine");
  const CommandRun refused = Run();
  EXPECT_EQ(refused.code, 2) << refused.out;
  EXPECT_THAT(refused.out, HasSubstr("notes.txt"));
}

TEST_F(RunArchive, SecondRunOnTheSameFolderExitsNamingTheHolderOrWaits) {
  CopyArchiveAndOut();
  // Hold DIR's lock as a run does.
  const fs::path lock = dir_ / "out" / ".current.trackride-lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  const std::string pid = std::to_string(::getpid()) + "\n";
  ASSERT_EQ(::write(fd, pid.data(), pid.size()), static_cast<ssize_t>(pid.size()));
  const auto t0 = std::chrono::steady_clock::now();
  const CommandRun busy = Run();
  EXPECT_EQ(busy.code, 2) << busy.out;
  EXPECT_THAT(busy.out, HasSubstr("pid " + std::to_string(::getpid())));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));  // at once, not after a wait
  EXPECT_THAT(busy.out, HasSubstr("waited 0 s for it (--wait waits for it)"));
  // --wait with TRACKRIDE_LOCK_WAIT_S: it waits that long, then exits 2 saying what set the wait.
  const pid_t bounded = Spawn(Launch{.args = {"run", (dir_ / "archive").string(), "--out", (dir_ / "out").string(), "--wait"},
                                     .env = {"TRACKRIDE_LOCK_WAIT_S=0.5"}, .err = dir_ / "bounded.txt"});
  EXPECT_EQ(Wait(bounded), 2);
  EXPECT_THAT(Slurp(dir_ / "bounded.txt"), HasSubstr("waited 0.5 s for it (--wait, TRACKRIDE_LOCK_WAIT_S, default 3600)"));
  // --wait: it waits until the holder lets go.
  const pid_t waiter = Spawn(Launch{.args = {"run", (dir_ / "archive").string(), "--out", (dir_ / "out").string(), "--wait"},
                                    .err = dir_ / "waiter.txt"});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_EQ(::waitpid(waiter, nullptr, WNOHANG), 0);  // still waiting
  ::unlink(lock.c_str());
  ::close(fd);
  EXPECT_EQ(Wait(waiter), 0) << Slurp(dir_ / "waiter.txt");
  EXPECT_EQ(Tables(dir_ / "out"), reference_);
}

TEST_F(RunArchive, TwoConcurrentRunsNeverInterleave) {
  CopyArchiveAndOut();
  const fs::path log = dir_ / "log.txt";
  std::vector<pid_t> pids;
  for (int i = 0; i < 2; ++i) {
    // The first slowed in every write and commit step: the second would write while it does, if
    // the lock let it.
    const std::vector<std::string> args{"run", (dir_ / "archive").string(), "--out", (dir_ / "out").string(), "--wait",
                                        "--log", log.string()};
    pids.push_back(Spawn(Launch{.args = args,
                                .env = {i == 0 ? "TRACKRIDE_TEST_WRITE_DELAY_MS=100" : "TRACKRIDE_TEST_WRITE_DELAY_MS=0"},
                                .err = dir_ / ("err" + std::to_string(i) + ".txt")}));
  }
  for (pid_t p : pids) EXPECT_EQ(Wait(p), 0);
  // The log: one run's lines, from holding DIR to committing its tables, then the other's.
  std::istringstream lines(Slurp(log));
  std::vector<std::string> order;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("holding ", 0) == 0) order.push_back("hold " + line.substr(line.find("(pid")));
    if (line.rfind("committed ", 0) == 0) order.push_back("commit " + line.substr(line.find("(pid")));
    if (line.find(": processed") != std::string::npos || line.find(": unchanged") != std::string::npos) {
      order.push_back("work");
    }
  }
  ASSERT_EQ(order.size(), 12u) << Slurp(log);
  for (int k = 0; k < 2; ++k) {
    const std::string pid = order[6 * k].substr(5);
    EXPECT_EQ(order[6 * k], "hold " + pid) << Slurp(log);
    for (int w = 1; w <= 4; ++w) EXPECT_EQ(order[6 * k + w], "work") << Slurp(log);
    EXPECT_EQ(order[6 * k + 5], "commit " + pid) << Slurp(log);
  }
  EXPECT_NE(order[0], order[6]);
  EXPECT_EQ(Tables(dir_ / "out"), reference_);
}

TEST_F(RunArchive, KilledAtSeededMomentsLeavesThePreviousOrTheNewStateAndTheRerunCompletesIt) {
  // One class, so that a run takes a fraction of a second and 20 kills land all over it.
  fs::copy(root_ / "archive", dir_ / "archive", fs::copy_options::recursive);
  const fs::path out = dir_ / "out";
  const std::string options = " --speeds.class two_axle_car --quiet";
  const CommandRun a = Trackride("run " + Quote(dir_ / "archive") + " --out " + Quote(out) + " --jobs 2" + options);
  ASSERT_EQ(a.code, 0) << a.out;
  const std::map<std::string, std::string> reference_a = Tables(out);
  // Two states of the archive: as the samples are (the reference), and with one reading of one
  // chart changed (its tables made here, uninterrupted, timed). Each kill falls in a run that
  // goes from the tables in place to the other ones.
  const fs::path csv = dir_ / "archive" / "north" / "ellington-main-arterial" / "gradient.csv";
  const std::string original = Slurp(csv), changed = OneReadingChanged(original);
  trackride::folders::WriteText(csv, changed);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::string> args{"run",   (dir_ / "archive").string(), "--out", out.string(), "--quiet",
                                      "--speeds.class", "two_axle_car"};
  const Launch slowed{.args = args, .env = {"TRACKRIDE_TEST_WRITE_DELAY_MS=3"}, .err = dir_ / "killed.txt"};
  ASSERT_EQ(Wait(Spawn(slowed)), 0) << Slurp(dir_ / "killed.txt");
  const auto took = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0);
  const std::map<std::string, std::string> reference_b = Tables(out);
  ASSERT_NE(reference_b, reference_a);
  std::mt19937_64 rng(20261218);
  std::uniform_real_distribution<double> moment(0, 1.5);  // of `took`: over the whole run and past it
  int old_at_kill = 0, new_at_kill = 0, kills = 0;
  // 20 seeded kills; then, only while every kill so far fell on one side of the commit (the
  // machine slower or faster than when `took` was timed), more, over a range that widens, until
  // both sides are seen.
  for (; kills < 20 || ((old_at_kill == 0 || new_at_kill == 0) && kills < 60); ++kills) {
    const double stretch = kills < 20 ? 1 : 1 + 0.25 * (kills - 19);
    const auto before = Tables(out);
    const bool to_b = before == reference_a;
    trackride::folders::WriteText(csv, to_b ? changed : original);
    const pid_t pid = Spawn(slowed);
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<long>(moment(rng) * stretch * took.count())));
    ::kill(pid, SIGKILL);
    Wait(pid);
    // At any moment the tables are whole: those before this run, or those after it.
    const auto now = Tables(out);
    EXPECT_TRUE(now == before || now == (to_b ? reference_b : reference_a))
        << "kill " << kills << ": the tables are neither the previous nor the new ones";
    (now == before ? old_at_kill : new_at_kill)++;
  }
  trackride::folders::WriteText(csv, original);
  const CommandRun r = Trackride("run " + Quote(dir_ / "archive") + " --out " + Quote(out) + options);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(Tables(out), reference_a);
  EXPECT_EQ(Temporaries(out), std::vector<std::string>{});
  // Every run folder is whole: its files are those its marker lists.
  for (const auto& e : fs::directory_iterator(out / "runs")) {
    const Json marker = Json::parse(Slurp(e.path() / ".trackride-folder.json"));
    std::vector<std::string> files;
    for (const auto& f : fs::recursive_directory_iterator(e.path())) {
      const std::string rel = fs::relative(f.path(), e.path()).generic_string();
      if (f.is_regular_file() && rel != ".trackride-folder.json") files.push_back(rel);
    }
    std::sort(files.begin(), files.end());
    EXPECT_EQ(Json(files), marker["files"]) << e.path();
  }
  std::cout << kills << " kills: " << old_at_kill << " left the previous tables, " << new_at_kill << " the new ones\n";
  EXPECT_GT(old_at_kill, 0);
  EXPECT_GT(new_at_kill, 0);
}

TEST_F(RunArchive, ShardsMergedEqualOneUnshardedRun) {
  fs::copy(root_ / "archive", dir_ / "archive", fs::copy_options::recursive);
  std::string merge;
  int total = 0;
  for (int i = 1; i <= 3; ++i) {
    const fs::path shard = dir_ / ("shard" + std::to_string(i));
    const CommandRun r = Trackride("run " + Quote(dir_ / "archive") + " --out " + Quote(shard) + " --quiet --shard " +
                                   std::to_string(i) + "/3");
    ASSERT_TRUE(r.code == 0) << r.out;
    total += Counts(r.out)[0];
    merge += " " + Quote(shard);
  }
  EXPECT_EQ(total, 4);
  CommandRun m = Trackride("run --merge" + merge + " --out " + Quote(dir_ / "merged"));
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_EQ(Tables(dir_ / "merged"), reference_);
  // A shard missing is refused.
  m = Trackride("run --merge " + Quote(dir_ / "shard1") + " " + Quote(dir_ / "shard2") + " --out " + Quote(dir_ / "m2"));
  EXPECT_EQ(m.code, 2) << m.out;
  EXPECT_THAT(m.out, HasSubstr("shard 3 is missing"));
}

}  // namespace
