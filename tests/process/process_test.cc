// trackride process on the bundled samples: exit 0, fits that cover each sample's truth, a speed
// for every class where the survey gives its inputs; the stage folders are byte for byte those of
// the single commands; a failure half way leaves the output folder as it was.
#include "tests/common/trackride_run.h"

#include <gtest/gtest.h>
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Json = nlohmann::json;

using trackride::testing::CommandRun;
using trackride::testing::Slurp;
using trackride::testing::Trackride;

// Every file below `dir`, by relative path, with its bytes.
std::map<std::string, std::string> Tree(const fs::path& dir) {
  std::map<std::string, std::string> t;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) t[fs::relative(e.path(), dir).generic_string()] = Slurp(e.path());
  }
  return t;
}

const fs::path kSamples = fs::path(TRACKRIDE_SOURCE_DIR) / "samples";

class Process : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("trackride_process_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    if (std::getenv("TRACKRIDE_KEEP_TEST_DIRS") == nullptr) fs::remove_all(root_);
  }
  std::string Dir(const std::string& name) const { return (root_ / name).string(); }
  fs::path root_;
};

TEST_F(Process, EverySampleEndToEnd) {
  for (const auto& e : fs::directory_iterator(kSamples)) {
    if (!fs::exists(e.path() / "survey.toml")) continue;
    const std::string name = e.path().filename().string();
    SCOPED_TRACE(name);
    const CommandRun r = Trackride("process " + e.path().string() + " --out " + Dir(name) + " --quiet");
    ASSERT_EQ(r.code, 0) << r.out;
    const Json truth = Json::parse(Slurp(e.path() / "truth.json"));
    const Json speeds = Json::parse(Slurp(root_ / name / "speeds.json"));
    // Every measured channel's fitted A: its 95 % interval holds the truth the sample was made with.
    for (const Json& ch : truth["channels"]) {
      bool found = false;
      for (const Json& in : speeds["inputs"]) {
        if (in["source"].get<std::string>().find("[" + ch["name"].get<std::string>() + "]") == std::string::npos ||
            in["estimated"].get<bool>()) {
          continue;
        }
        found = true;
        const double a = ch["law"]["a"];
        const double hi = in["conservative_inputs"][0]["A"];
        const Json fits = Json::parse(Slurp(root_ / name / "4-fit" / "fits.json"));
        for (const Json& f : fits["fits"]) {
          if (f["channel"] == ch["name"] && !f["estimated"].get<bool>()) {
            EXPECT_LE(f["A_ci95"][0].get<double>(), a) << ch["name"];
            EXPECT_GE(f["A_ci95"][1].get<double>(), a) << ch["name"];
            EXPECT_DOUBLE_EQ(f["A_ci95"][1].get<double>(), hi);  // the speeds use the interval's upper end
            EXPECT_EQ(f["quality"]["verdict"], "good") << ch["name"];
          }
        }
      }
      EXPECT_TRUE(found) << ch["name"];
    }
    // A speed for every class, unless the survey lacks a quantity a class's model needs (the
    // Shireoaks drift road has no vertical-profile record: every class says so, none guesses).
    bool has_vertical = false;
    for (const Json& in : speeds["inputs"]) has_vertical |= in["quantity"] == "vertical_profile";
    for (const Json& c : speeds["classes"]) {
      if (has_vertical) {
        EXPECT_FALSE(c["permissible"].is_null()) << c["class"]["name"] << ": " << c["gap"];
      } else {
        EXPECT_TRUE(c["permissible"].is_null()) << c["class"]["name"];
        EXPECT_THAT(c["gap"].get<std::string>(), HasSubstr("no vertical_profile roughness"));
      }
    }
    // The speed table at the top is the speeds stage's.
    for (const char* f : {"speeds.csv", "speeds.json", "speeds.md"}) {
      EXPECT_EQ(Slurp(root_ / name / f), Slurp(root_ / name / "5-speeds" / f)) << f;
    }
  }
}

TEST_F(Process, IsTheChainOfSingleCommandsByteForByte) {
  const std::string s = (kSamples / "blidworth-abdy-seam").string();
  ASSERT_EQ(Trackride("process " + s + " --out " + Dir("p") + " --quiet --psd.segment-m 50 --speeds.class unit_train").code, 0);
  const std::string c = Dir("c");
  for (const std::string& step :
       {"ingest " + s + " --out " + c + "/1-ingest", "psd " + c + "/1-ingest --out " + c + "/2-psd --segment-m 50",
        "invert " + c + "/2-psd --out " + c + "/3-invert", "fit " + c + "/3-invert --out " + c + "/4-fit",
        "speeds " + c + "/4-fit --ingest " + c + "/1-ingest --out " + c + "/5-speeds --class unit_train"}) {
    const CommandRun r = Trackride(step);
    ASSERT_EQ(r.code, 0) << step << "\n" << r.out;
  }
  for (const char* stage : {"1-ingest", "2-psd", "3-invert", "4-fit", "5-speeds"}) {
    const auto a = Tree(root_ / "p" / stage), b = Tree(root_ / "c" / stage);
    ASSERT_FALSE(a.empty()) << stage;
    EXPECT_TRUE(a == b) << stage << " differs";
  }
}

TEST_F(Process, AFailureHalfWayLeavesTheFolderAsItWas) {
  const std::string s = (kSamples / "ellington-main-arterial").string();
  ASSERT_EQ(Trackride("process " + s + " --out " + Dir("p") + " --quiet").code, 0);
  const auto before = Tree(root_ / "p");
  // A fit band above every bin: the fit stage cannot be made, after ingest, psd and invert ran.
  const CommandRun r = Trackride("process " + s + " --out " + Dir("p") + " --quiet --fit.band-cpm 50,60");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--fit.band-cpm"));
  EXPECT_TRUE(Tree(root_ / "p") == before);
  for (const auto& e : fs::directory_iterator(root_)) {
    EXPECT_EQ(e.path().filename().string().find(".p.trackride"), std::string::npos) << e.path();
  }
}

TEST_F(Process, OptionsAreNamedByStage) {
  const std::string s = (kSamples / "ellington-main-arterial").string();
  const CommandRun r = Trackride("process " + s + " --out " + Dir("p") + " --psd.overlap 2");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("--psd.overlap"));
  EXPECT_FALSE(fs::exists(root_ / "p"));
  const CommandRun h = Trackride("process --help");
  EXPECT_EQ(h.code, 0);
  for (const char* o : {"--ingest.resample", "--psd.segment-m", "--invert.water-level", "--fit.n ", "--speeds.class"}) {
    EXPECT_THAT(h.out, HasSubstr(o));
  }
}

TEST_F(Process, ProgressGoesToStderrOneLinePerStage) {
  const std::string s = (kSamples / "ellington-main-arterial").string();
  const std::string cmd = std::string(TRACKRIDE_BINARY) + " process " + s + " --out " + Dir("p") + " 2>&1 >/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string err;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) err += buf.data();
  ASSERT_EQ(WEXITSTATUS(pclose(p)), 0) << err;
  for (const char* stage : {"ingest", "psd", "invert", "fit", "speeds"}) {
    EXPECT_THAT(err, HasSubstr(std::string("trackride process: ") + stage + " done in ")) << err;
  }
}

}  // namespace
