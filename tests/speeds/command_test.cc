// trackride speeds as a user runs it: a sample survey end to end, a design study, reproducible
// bytes, and exit 2 with one line for every kind of bad input.
#include "tests/common/trackride_run.h"

#include <gtest/gtest.h>
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using trackride::testing::CommandRun;
using trackride::testing::Slurp;
using trackride::testing::Trackride;

int Lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// One sample survey taken through ingest, psd, invert and fit once for the whole suite.
class SpeedsCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("trackride_speeds_cmd_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    const std::string s = (fs::path(TRACKRIDE_SOURCE_DIR) / "samples" / "blidworth-abdy-seam").string();
    for (const std::string& step : {"ingest " + s + " --out " + Dir("ingest"), "psd " + Dir("ingest") + " --out " + Dir("psd"),
                                    "invert " + Dir("psd") + " --out " + Dir("invert"),
                                    "fit " + Dir("invert") + " --out " + Dir("fit")}) {
      const CommandRun r = Trackride(step);
      ASSERT_EQ(r.code, 0) << step << "\n" << r.out;
    }
  }
  static void TearDownTestSuite() {
    if (std::getenv("TRACKRIDE_KEEP_TEST_DIRS") == nullptr) fs::remove_all(root_);
  }
  static std::string Dir(const std::string& name) { return (root_ / name).string(); }
  static fs::path root_;
};
fs::path SpeedsCommand::root_;

TEST_F(SpeedsCommand, ASurveyGivesARowPerClassAndCheckWithItsKinematicResult) {
  const CommandRun r = Trackride("speeds " + Dir("fit") + " --ingest " + Dir("ingest") + " --out " + Dir("speeds") +
                          " --class two_axle_car --class two_axle_locomotive");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("two_axle_car: "));
  const std::string csv = Slurp(root_ / "speeds" / "speeds.csv");
  // Header + two_axle_car (2 occupants, 2 wheels) + two_axle_locomotive (1 occupant, 1 wheel).
  EXPECT_EQ(Lines(csv), 1 + 4 + 2) << csv;
  EXPECT_THAT(csv, HasSubstr("Blidworth,Abdy seam,1982-08-03,two_axle_car,passengers at the front,front_of_vehicle,ride,z,1 h,"));
  const auto j = nlohmann::json::parse(Slurp(root_ / "speeds" / "speeds.json"));
  EXPECT_EQ(j["artefact"], "trackride.speeds");
  const auto& car = j["classes"][0];
  EXPECT_EQ(car["class"]["name"], "two_axle_car");
  ASSERT_FALSE(car["kinematic"].empty());
  EXPECT_EQ(car["kinematic"][0]["criterion"], "twist");
  // The locomotive's change-of-gradient check ran on the gradient record.
  bool gradient = false;
  for (const auto& k : j["classes"][1]["kinematic"]) gradient |= k["criterion"] == "gradient_change" && k["checked"] == true;
  EXPECT_TRUE(gradient);
  // Provenance names the fit, the ingest files, the classes, vehicles and criteria.
  std::string inputs = j["provenance"].dump();
  for (const char* f : {"fit/fits.json", "ingest/", "classes/two_axle_car.toml", "catalogue/two_axle_car.toml",
                        "criteria/iso2631_fdp.toml"}) {
    EXPECT_THAT(inputs, HasSubstr(f));
  }
  // Blidworth's lateral alignment was measured (a mid-chord record): nothing is estimated.
  EXPECT_THAT(csv, ::testing::Not(HasSubstr("ESTIMATED")));
  EXPECT_THAT(j["inputs"].dump(), HasSubstr("lateral_alignment [lateral]"));
  EXPECT_TRUE(fs::exists(root_ / "speeds" / "speeds.md"));
  EXPECT_TRUE(fs::exists(root_ / "speeds" / "amax.csv"));
}

TEST_F(SpeedsCommand, SameInputsGiveTheSameBytes) {
  const std::string args = "speeds " + Dir("fit") + " --class unit_train --out ";
  ASSERT_EQ(Trackride(args + Dir("r1")).code, 0);
  ASSERT_EQ(Trackride(args + Dir("r2")).code, 0);
  for (const char* f : {"speeds.json", "speeds.csv", "speeds.md", "amax.csv", "index.json"}) {
    EXPECT_EQ(Slurp(root_ / "r1" / f), Slurp(root_ / "r2" / f)) << f;
  }
}

TEST_F(SpeedsCommand, WithoutTheRecordTheKinematicLimitsAreSaidToBeUnchecked) {
  const CommandRun r = Trackride("speeds " + Dir("fit") + " --class two_axle_car --out " + Dir("nokin"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("kinematic limits (twist, change of gradient) not checked"));
}

TEST_F(SpeedsCommand, AnOutputFolderOverAnInputIsRefusedAndTheInputKept) {
  const std::string before = Slurp(root_ / "fit" / "fits.json") + Slurp(root_ / "fit" / "index.json");
  for (const std::string& out : {Dir("fit"), Dir("fit") + "/speeds", Dir("ingest") + "/speeds"}) {
    const CommandRun r = Trackride("speeds " + Dir("fit") + " --ingest " + Dir("ingest") + " --out " + out);
    EXPECT_EQ(r.code, 2) << out << "\n" << r.out;
    EXPECT_THAT(r.out, HasSubstr("--out: expected a folder apart from the inputs")) << out;
  }
  EXPECT_EQ(Slurp(root_ / "fit" / "fits.json") + Slurp(root_ / "fit" / "index.json"), before);
}

TEST(SpeedsDesign, AStudyWithoutASurveyPrintsItsTable) {
  const CommandRun r = Trackride("speeds --class two_axle_locomotive --input vertical_profile:5e-8:4");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("two_axle_locomotive: "));
  EXPECT_THAT(r.out, HasSubstr(" mph ("));
  const CommandRun j = Trackride("speeds --class two_axle_locomotive --input vertical_profile:5e-8:4 --json");
  ASSERT_EQ(j.code, 0) << j.out;
  EXPECT_TRUE(nlohmann::json::parse(j.out)["survey"].is_null());
}

TEST(SpeedsDesign, KilometresPerHourAreTheSameScan) {
  const CommandRun mph = Trackride("speeds --class two_axle_locomotive --input vertical_profile:5e-7:4 --max-speed-mph 25");
  const CommandRun kmh = Trackride("speeds --class two_axle_locomotive --input vertical_profile:5e-7:4 --max-speed-kmh 40.2336");
  ASSERT_EQ(mph.code, 0) << mph.out;
  EXPECT_EQ(mph.out, kmh.out);
  EXPECT_EQ(Trackride("speeds --input vertical_profile:5e-7:4 --max-speed-mph 25 --max-speed-kmh 40").code, 2);
}

TEST(SpeedsErrors, EachBadInputIsExitTwoWithOneLine) {
  const std::string samples = (fs::path(TRACKRIDE_SOURCE_DIR) / "samples").string();
  struct Case {
    std::string args, expect;
  };
  for (const Case& c : std::vector<Case>{
           {"--class two_axle_cra --input vertical_profile:5e-8:4", "did you mean \"two_axle_car\""},
           {"--class two_axle_car --input vertical_profile:-5e-8:4", "--input"},
           {"--input cross_lvl:5e-8:2", "--input"},
           {samples + " --out /tmp/x", "index.json"},
           {"--input vertical_profile:5e-8:4 --max-speed-mph 500", "--max-speed-mph"},
           {"--input vertical_profile:5e-8:4 --bands-hz 1,200", "--bands-hz"},
           {"--input vertical_profile:5e-8:4 --data-dir /nonexistent", "--data-dir"},
       }) {
    const CommandRun r = Trackride("speeds " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_EQ(Lines(r.out), 1) << c.args << "\n" << r.out;
    EXPECT_THAT(r.out, HasSubstr(c.expect)) << c.args;
  }
}

TEST(SpeedsErrors, ACriteriaFileWithAMissingKeyNamesFileAndField) {
  const fs::path data = fs::temp_directory_path() / ("trackride_speeds_data_" + std::to_string(::getpid()));
  fs::remove_all(data);
  fs::create_directories(data);
  fs::copy(fs::path(TRACKRIDE_SOURCE_DIR) / "data" / "criteria", data / "criteria");
  fs::copy(fs::path(TRACKRIDE_SOURCE_DIR) / "data" / "classes", data / "classes");
  std::string text = Slurp(data / "criteria" / "derailment.toml");
  text.replace(text.find("wheel_load_n = 11600"), 20, "");
  std::ofstream(data / "criteria" / "derailment.toml") << text;
  const CommandRun r = Trackride("speeds --class two_axle_locomotive --input vertical_profile:5e-8:4 --data-dir " + data.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("criteria/derailment.toml"));
  EXPECT_THAT(r.out, HasSubstr("wheel_climb.impulse.wheel_load_n"));
  fs::remove_all(data);
}

TEST(SpeedsErrors, UsageErrorsAreExitOne) {
  EXPECT_EQ(Trackride("speeds").code, 1);
  EXPECT_EQ(Trackride("speeds --frobnicate").code, 1);
}

}  // namespace

namespace {

// A survey whose cross-level jumps by 40 mm over 0.5 m at 220 m: over the two-axle car's
// wheelbase (1.38 m) a change of 0.04 / 0.762 rad, a rate of 0.0380 rad/m against its limit
// h/(4ab) = 0.025 / (4 * 0.381 * 0.69) = 0.0238 rad/m: 1.60 x.
TEST(SpeedsKinematic, ATwistOverTheLimitRemovesTheSpeedAndSaysWhere) {
  const fs::path root = fs::temp_directory_path() / ("trackride_speeds_twist_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root / "s");
  std::ofstream xl(root / "s" / "xl.csv"), vp(root / "s" / "vp.csv");
  xl << "x,c\n";
  vp << "x,z\n";
  std::uint64_t state = 12345;
  double a = 0, b = 0;
  for (int i = 0; i < 8000; ++i) {
    const double x = 0.05 * i;
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;  // a fixed pseudo-random walk
    const double u = static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5;
    a = 0.98 * a + 0.5 * u;
    b = 0.995 * b + 0.3 * u;
    const double ramp = x < 220 ? 0 : (x < 220.5 ? 80 * (x - 220) : 40);
    xl << x << "," << a + ramp << "\n";
    vp << x << "," << b << "\n";
  }
  xl.close();
  vp.close();
  std::ofstream(root / "s" / "survey.toml")
      << "[survey]\ncolliery = \"Test colliery\"\nroad = \"Twisted road\"\ndate = 2020-01-01\ngauge_m = 0.762\n"
         "vehicles = [\"two_axle_car\"]\n"
      << "[[channel]]\nname = \"cross-level\"\nfile = \"xl.csv\"\nquantity = \"cross_level\"\ninstrument = \"direct\"\n"
         "format = \"logged\"\nx = { column = \"x\", units = \"m\" }\ny = { column = \"c\", units = \"mm\" }\n"
      << "[[channel]]\nname = \"profile\"\nfile = \"vp.csv\"\nquantity = \"vertical_profile\"\ninstrument = \"direct\"\n"
         "format = \"logged\"\nx = { column = \"x\", units = \"m\" }\ny = { column = \"z\", units = \"mm\" }\n";
  const std::string d = root.string();
  for (const std::string& step : {"ingest " + d + "/s --out " + d + "/a", "psd " + d + "/a --out " + d + "/b",
                                  "invert " + d + "/b --out " + d + "/c", "fit " + d + "/c --out " + d + "/d"}) {
    const CommandRun r = Trackride(step);
    ASSERT_EQ(r.code, 0) << step << "\n" << r.out;
  }
  const CommandRun r = Trackride("speeds " + d + "/d --ingest " + d + "/a --out " + d + "/e");
  ASSERT_EQ(r.code, 0) << r.out;
  // The survey names its vehicles: only the two-axle car is assessed, and it gets no speed.
  EXPECT_THAT(r.out, HasSubstr("two_axle_car: none (no dynamic speed: twist over the limit on cross-level"));
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("gondola_car")));
  const auto j = nlohmann::json::parse(Slurp(root / "e" / "speeds.json"));
  const auto& car = j["classes"][0];
  EXPECT_TRUE(car["permissible"].is_null());
  EXPECT_EQ(car["flags"][0], "KINEMATIC");
  const auto& twist = car["kinematic"][0];
  ASSERT_EQ(twist["exceedances"].size(), 1u);
  const auto& e = twist["exceedances"][0];
  // The worst window holds the ramp: it starts within a wheelbase before its end.
  EXPECT_GE(e["peak_at_m"].get<double>(), 220.5 - 1.38 - 0.05);
  EXPECT_LE(e["peak_at_m"].get<double>(), 220.0 + 0.05);
  // The ramp's rate over the wheelbase, 1.60 x the limit, give or take the walk's own twist
  // (its steps are below 0.25 mm per sample: at most a few per cent here).
  EXPECT_NEAR(e["ratio_to_limit"].get<double>(), (0.04 / 0.762 / 1.38) / (0.025 / (4 * 0.381 * 0.69)), 0.1);
  const std::string csv = Slurp(root / "e" / "speeds.csv");
  EXPECT_THAT(csv, HasSubstr("KINEMATIC"));
  EXPECT_THAT(csv, HasSubstr("between 21"));
  if (std::getenv("TRACKRIDE_KEEP_TEST_DIRS") == nullptr) fs::remove_all(root);
}

}  // namespace
