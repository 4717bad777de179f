// OutputFolder in-process: a folder is replaced whole or not at all, what killed writers left
// is cleared, a user's file or an input is never replaced, a second writer waits or names the
// holder; and the checks readers make of the files an artefact names.
#include "core/output_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/channel_io.h"
#include "core/error.h"
#include "files.h"

namespace trackride {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::Slurp;

void Put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

Provenance Basis(const std::string& option) {
  return {.command = "test", .options = Json{{"x", option}}, .inputs = {{"a.csv", std::string(64, '0')}}};
}

// Writes `files` (name -> text) through an OutputFolder into `target` and commits.
void WriteFolder(const fs::path& target, const std::map<std::string, std::string>& files,
                 const std::string& option = "1") {
  OutputFolder out(target, {});
  out.SetWriteBasis(Basis(option));
  for (const auto& [name, text] : files) WriteFile(out.staging() / name, text);
  out.Commit();
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(OutputFolder, CommitReplacesTheFolderWholeAndLeavesNothingBeside) {
  const fs::path dir = FreshDir("outfolder_commit");
  WriteFolder(dir / "out", {{"a.json", "old"}, {"b.json", "old"}});
  EXPECT_EQ(Names(dir / "out"), (std::vector<std::string>{kFolderMarker, "a.json", "b.json"}));
  WriteFolder(dir / "out", {{"c.json", "new"}}, "2");
  EXPECT_EQ(Names(dir / "out"), (std::vector<std::string>{kFolderMarker, "c.json"}));
  EXPECT_EQ(Slurp(dir / "out" / "c.json"), "new");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"out"});  // no lock, staging or old folder left
  const Json marker = ReadJsonFile(dir / "out" / kFolderMarker);
  EXPECT_EQ(marker["write_id"], WriteIdOf(Basis("2")));
  EXPECT_EQ(marker["files"], Json::array({"c.json"}));
}

TEST(OutputFolder, WithoutCommitTheTargetIsUntouched) {
  const fs::path dir = FreshDir("outfolder_abandon");
  WriteFolder(dir / "out", {{"a.json", "old"}});
  {
    OutputFolder out(dir / "out", {});
    out.SetWriteBasis(Basis("2"));
    WriteFile(out.staging() / "a.json", "new, never committed");
    EXPECT_EQ(out.staging().parent_path(), dir);  // beside the target, on its file system
  }
  EXPECT_EQ(Slurp(dir / "out" / "a.json"), "old");
  EXPECT_EQ(Names(dir), std::vector<std::string>{"out"});
}

TEST(OutputFolder, WriteIdIsAHashOfWhatIsWrittenFromWhat) {
  EXPECT_EQ(WriteIdOf(Basis("1")), WriteIdOf(Basis("1")));
  EXPECT_NE(WriteIdOf(Basis("1")), WriteIdOf(Basis("2")));
  Provenance other = Basis("1");
  other.inputs[0].sha256 = std::string(64, '1');
  EXPECT_NE(WriteIdOf(Basis("1")), WriteIdOf(other));
  EXPECT_EQ(WriteIdOf(Basis("1")).size(), 16u);
  const fs::path dir = FreshDir("outfolder_id");
  OutputFolder out(dir / "out", {});
  EXPECT_THROW(out.write_id(), std::logic_error);
  EXPECT_THROW(out.Commit(), std::logic_error);
}

TEST(OutputFolder, RemovesWhatKilledWritersLeftAndPutsBackAFolderMovedAside) {
  const fs::path dir = FreshDir("outfolder_leftovers");
  WriteFolder(dir / "out", {{"a.json", "old"}});
  fs::create_directories(dir / ".out.trackride-new-Ab3dE6g8");  // a killed writer's staging
  Put(dir / ".out.trackride-new-Ab3dE6g8" / "a.json", "half");
  fs::create_directories(dir / ".out.trackride-old");  // killed after the swap's second rename
  fs::create_directories(dir / ".out.trackride-new-notours");  // not our pattern: kept
  { OutputFolder out(dir / "out", {}); }
  EXPECT_EQ(Names(dir), (std::vector<std::string>{".out.trackride-new-notours", "out"}));
  EXPECT_EQ(Slurp(dir / "out" / "a.json"), "old");
  // Killed between the two renames: no target, the old folder aside; it goes back.
  fs::rename(dir / "out", dir / ".out.trackride-old");
  { OutputFolder out(dir / "out", {}); }
  EXPECT_EQ(Slurp(dir / "out" / "a.json"), "old");
  EXPECT_FALSE(fs::exists(dir / ".out.trackride-old"));
}

TEST(OutputFolder, TheTwoRenameSwapReplacesTheFolderToo) {
  const fs::path dir = FreshDir("outfolder_two_renames");
  WriteFolder(dir / "out", {{"a.json", "old"}});
  ::setenv("TRACKRIDE_TEST_SWAP", "rename", 1);
  WriteFolder(dir / "out", {{"b.json", "new"}}, "2");
  ::unsetenv("TRACKRIDE_TEST_SWAP");
  EXPECT_EQ(Names(dir / "out"), (std::vector<std::string>{kFolderMarker, "b.json"}));
  EXPECT_EQ(Names(dir), std::vector<std::string>{"out"});
}

TEST(OutputFolder, ReplacesOnlyAnEmptyFolderOrOneTrackrideWrote) {
  const fs::path dir = FreshDir("outfolder_strangers");
  fs::create_directories(dir / "empty");
  WriteFolder(dir / "empty", {{"a.json", "x"}});  // an empty folder is fine
  fs::create_directories(dir / "mine");
  Put(dir / "mine" / "thesis.tex", "years of work");
  EXPECT_NE(ErrorOf([&] { OutputFolder out(dir / "mine", {}); })
                .find("mine: --out: expected an empty folder or one trackride wrote; it holds \"thesis.tex\""),
            std::string::npos);
  EXPECT_EQ(Slurp(dir / "mine" / "thesis.tex"), "years of work");
  // A user's file added to a folder trackride wrote.
  Put(dir / "empty" / "notes.txt", "mine");
  EXPECT_NE(ErrorOf([&] { OutputFolder out(dir / "empty", {}); }).find("\"notes.txt\""), std::string::npos);
  // A file, not a folder.
  EXPECT_NE(ErrorOf([&] { OutputFolder out(dir / "mine" / "thesis.tex", {}); }).find("it is a file"),
            std::string::npos);
  // A stage folder of an older trackride (no marker): its index, its artefacts, their CSVs and
  // the temporaries its killed writers left.
  fs::create_directories(dir / "older");
  Put(dir / "older" / "index.json", R"({"artefact": "trackride.stage_index", "items": ["a.json"]})");
  Put(dir / "older" / "a.json", R"({"artefact": "trackride.channel", "csv": "a.csv"})");
  Put(dir / "older" / "a.csv", "distance_m\n");
  Put(dir / "older" / "stale.json", R"({"artefact": "trackride.channel", "csv": "stale.csv"})");
  Put(dir / "older" / "stale.csv", "distance_m\n");
  Put(dir / "older" / "a.csv.tmp-12345", "half");
  WriteFolder(dir / "older", {{"b.json", "new"}});
  EXPECT_EQ(Names(dir / "older"), (std::vector<std::string>{kFolderMarker, "b.json"}));
}

TEST(OutputFolder, RefusesATargetThatIsContainsOrLiesInsideAnInput) {
  const fs::path dir = FreshDir("outfolder_overlap");
  fs::create_directories(dir / "in" / "deep");
  Put(dir / "in" / "data.csv", "x\n");
  fs::create_symlink(dir / "in", dir / "alias");
  const auto refused = [&](const fs::path& target, const fs::path& input, const std::string& relation) {
    const std::string e = ErrorOf([&] { OutputFolder out(target, {input}, "--dest"); });
    EXPECT_NE(e.find("--dest: expected a folder apart from the inputs; " + relation), std::string::npos)
        << target << " vs " << input << ": " << e;
  };
  refused(dir / "in", dir / "in", "it is the input");
  refused(dir / "in" / ".", dir / "in", "it is the input");
  refused(dir / "alias", dir / "in", "it is the input");
  refused(dir / "in" / "deep", dir / "in", "it lies inside the input");
  refused(dir / "in" / "new" / "x", dir / "alias", "it lies inside the input");
  refused(dir, dir / "in" / "data.csv", "it contains the input");
  refused(dir / "in" / "data.csv" / "x", dir / "in" / "data.csv", "it lies inside the input");
  EXPECT_FALSE(fs::exists(dir / "in" / "new"));  // refused before anything is created
  EXPECT_EQ(Names(dir), (std::vector<std::string>{"alias", "in"}));
  { OutputFolder ok(dir / "out", {dir / "in", dir / "in" / "data.csv"}); }  // beside the input is fine
}

TEST(OutputFolder, ASecondWriterWaitsForTheFirstOrNamesIt) {
  const fs::path dir = FreshDir("outfolder_lock");
  auto first = std::make_unique<OutputFolder>(dir / "out", std::vector<fs::path>{});
  ::setenv("TRACKRIDE_LOCK_WAIT_S", "0.1", 1);
  const std::string e = ErrorOf([&] { OutputFolder second(dir / "out", {}); });
  EXPECT_NE(e.find("out: --out: is being written by another trackride process (pid " + std::to_string(::getpid()) +
                   "); waited 0.1 s"),
            std::string::npos)
      << e;
  ::setenv("TRACKRIDE_LOCK_WAIT_S", "5", 1);
  std::thread holder([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    first->SetWriteBasis(Basis("1"));
    WriteFile(first->staging() / "first.json", "1");
    first->Commit();
    first.reset();
  });
  const auto start = std::chrono::steady_clock::now();
  {
    OutputFolder second(dir / "out", {});  // waits for the first to finish
    EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(150));
    EXPECT_TRUE(fs::exists(dir / "out" / "first.json"));
    second.SetWriteBasis(Basis("2"));
    WriteFile(second.staging() / "second.json", "2");
    second.Commit();
  }
  holder.join();
  ::unsetenv("TRACKRIDE_LOCK_WAIT_S");
  EXPECT_EQ(Names(dir / "out"), (std::vector<std::string>{kFolderMarker, "second.json"}));
  EXPECT_EQ(Names(dir), std::vector<std::string>{"out"});
  ::setenv("TRACKRIDE_LOCK_WAIT_S", "forever", 1);
  EXPECT_NE(ErrorOf([&] { OutputFolder out(dir / "out", {}); }).find("TRACKRIDE_LOCK_WAIT_S"), std::string::npos);
  ::unsetenv("TRACKRIDE_LOCK_WAIT_S");
}

TEST(FileInFolder, AcceptsOnlyPlainNamesThatStayInTheFolder) {
  const fs::path dir = FreshDir("outfolder_names");
  Put(dir / "a.csv", "x");
  fs::create_symlink(dir / "a.csv", dir / "b.csv");
  fs::create_symlink("/etc/passwd", dir / "c.csv");
  EXPECT_EQ(FileInFolder(dir, "a.csv", "j", "csv"), dir / "a.csv");
  EXPECT_EQ(FileInFolder(dir, "b.csv", "j", "csv"), dir / "b.csv");
  EXPECT_EQ(FileInFolder(dir, "missing.csv", "j", "csv"), dir / "missing.csv");  // its reader says so
  for (const char* bad : {"/etc/passwd", "../a.csv", "sub/a.csv", ".", "..", "", "c.csv"}) {
    EXPECT_THROW(FileInFolder(dir, bad, "j", "csv"), ForeignFileError) << bad;
  }
}

TEST(JsonCount, RefusesWhatIsNotACountBeforeItSizesAnything) {
  const Json j = Json::parse(R"({"a": 3, "b": 3.0, "c": -1, "d": 1e18, "e": 2.5, "f": "3", "g": 1e300})");
  EXPECT_EQ(JsonCount(j, "a", "f"), 3u);
  EXPECT_EQ(JsonCount(j, "b", "f"), 3u);
  for (const char* key : {"c", "d", "e", "f", "g", "missing"}) EXPECT_THROW(JsonCount(j, key, "f"), InputError) << key;
  EXPECT_THROW(JsonCount(j, "a", "f", "", 2), InputError);
  EXPECT_EQ(JsonCount(Json{{"n", 5}}, "n", "f"), 5u);  // a signed integer made in memory
  EXPECT_THROW(JsonCount(Json{{"n", -5}}, "n", "f"), InputError);
}

TEST(ReadJsonFile, DoesNotEchoTheContentsOfAFileThatIsNotJson) {
  const fs::path dir = FreshDir("outfolder_echo");
  Put(dir / "x.json", "root:x:0:0:secret-words:/root:/bin/bash\n");
  const std::string e = ErrorOf([&] { ReadJsonFile(dir / "x.json"); });
  EXPECT_NE(e.find("expected valid JSON: parse error at line 1, column"), std::string::npos) << e;
  EXPECT_EQ(e.find("secret"), std::string::npos) << e;
  EXPECT_EQ(e.find("root"), std::string::npos) << e;
}

TEST(StageIndex, ItemsMustBeDistinctFilesOfTheFolderAndOfItsWrite) {
  const fs::path dir = FreshDir("outfolder_index_items");
  const SurveyInfo s{"A", "B", "1983-01-01", 0.762, ""};
  WriteStageIndex(dir, {.stage = "psd", .survey = s, .items = {"x.json", "x.json"}, .write_id = "1"});
  EXPECT_NE(ErrorOf([&] { ReadStageIndex(dir, "psd"); }).find("listed twice"), std::string::npos);
  WriteStageIndex(dir, {.stage = "psd", .survey = s, .items = {"/etc/hostname"}, .write_id = "1"});
  EXPECT_THROW(ReadStageIndex(dir, "psd"), ForeignFileError);
  WriteStageIndex(dir, {.stage = "psd", .survey = s, .items = {"x.json"}, .write_id = "1"});
  const StageIndex index = ReadStageIndex(dir, "psd");
  EXPECT_EQ(index.write_id, "1");
  EXPECT_NO_THROW(CheckSameWrite(index, "1", "x.json"));
  EXPECT_THROW(CheckSameWrite(index, "2", "x.json"), ForeignFileError);
}

}  // namespace
}  // namespace trackride
