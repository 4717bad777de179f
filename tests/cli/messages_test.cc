// What a user reads on the command line: a missing positional named as the usage line names it,
// "did you mean" for an unknown option or vehicle, speeds in mph or km/h (exactly one), and text
// output rounded for people (no "-0.000", no long runs of digits) while JSON keeps full precision.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "tests/common/trackride_run.h"

namespace trackride::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kSamples = std::string(TRACKRIDE_SOURCE_DIR) + "/samples/";

fs::path Scratch(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("cli_" + name);
  fs::remove_all(p);
  return p;
}

TEST(Messages, AMissingPositionalIsNamedAsInTheUsageLine) {
  const fs::path out = Scratch("missing");
  const std::pair<const char*, const char*> cases[] = {
      {"ingest", "SURVEY_DIR"}, {"psd", "INGEST_DIR"}, {"invert", "PSD_DIR"},   {"fit", "INVERT_DIR"},
      {"speeds", "FIT_DIR"},    {"process", "SURVEY_DIR"}, {"synth", "SPEC.toml"}};
  for (const auto& [command, positional] : cases) {
    const CommandRun r = Trackride(std::string(command) + " --out " + out.string());
    EXPECT_EQ(r.code, 1) << command << ": " << r.out;
    EXPECT_THAT(r.out, HasSubstr(std::string(positional) + " is missing")) << command;
    EXPECT_THAT(r.out, Not(HasSubstr("is required"))) << command;
    EXPECT_FALSE(fs::exists(out)) << command;
  }
  for (const char* command : {"report", "respond --speed-mph 10", "modes"}) {
    const CommandRun r = Trackride(command);
    EXPECT_EQ(r.code, 1) << command << ": " << r.out;
    EXPECT_THAT(r.out, ::testing::ContainsRegex("(DIR|VEHICLE) is missing")) << command;
  }
}

TEST(Messages, AnUnknownOptionGetsTheClosestKnownOne) {
  const CommandRun a = Trackride("respond two_axle_car --sped-mph 20 --input vertical_profile:5e-8:4");
  EXPECT_EQ(a.code, 1);
  EXPECT_THAT(a.out, HasSubstr("unknown option --sped-mph; did you mean --speed-mph?"));
  const CommandRun b = Trackride("psd x --out y --segmnt-m 50");
  EXPECT_THAT(b.out, HasSubstr("did you mean --segment-m?"));
  const CommandRun c = Trackride("process x --out y --psd.segmnt-m 50");
  EXPECT_THAT(c.out, HasSubstr("did you mean --psd.segment-m?"));
  const CommandRun d = Trackride("fit x --out y --zzzzzzzz 1");
  EXPECT_EQ(d.code, 1);
  EXPECT_THAT(d.out, HasSubstr("unknown option --zzzzzzzz"));
  EXPECT_THAT(d.out, Not(HasSubstr("did you mean")));  // nothing is close
}

TEST(Messages, AnUnknownVehicleGetsTheClosestCatalogueName) {
  for (const char* command : {"respond two_axel_car --speed-mph 20 --input vertical_profile:5e-8:4",
                              "modes two_axel_car", "vehicles two_axel_car"}) {
    const CommandRun r = Trackride(command);
    EXPECT_EQ(r.code, 2) << command;
    EXPECT_THAT(r.out, HasSubstr("did you mean \"two_axle_car\"?")) << command;
  }
}

// Every number of `a` equals the one at the same place in `b` to `rel` (provenance options aside:
// they state the speed as given).
void ExpectSameNumbers(const nlohmann::json& a, const nlohmann::json& b, double rel, const std::string& at = "") {
  ASSERT_EQ(a.type(), b.type()) << at;
  if (a.is_number()) {
    EXPECT_NEAR(a.get<double>(), b.get<double>(), rel * std::max(std::abs(a.get<double>()), 1e-300)) << at;
  } else if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (it.key() == "provenance") continue;
      ASSERT_TRUE(b.contains(it.key())) << at << "/" << it.key();
      ExpectSameNumbers(it.value(), b[it.key()], rel, at + "/" + it.key());
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << at;
    for (std::size_t i = 0; i < a.size(); ++i) ExpectSameNumbers(a[i], b[i], rel, at + "/" + std::to_string(i));
  } else {
    EXPECT_EQ(a, b) << at;
  }
}

TEST(Speeds, KmhGivesTheSameNumbersAsMphTimes1609344) {
  // 20 mph = 32.18688 km/h and 7 mph = 11.265408 km/h exactly (the international mile, 1609.344 m).
  const std::pair<std::string, std::string> cases[] = {
      {"respond two_axle_car --input vertical_profile:5e-8:4 --speed-mph 20",
       "respond two_axle_car --input vertical_profile:5e-8:4 --speed-kmh 32.18688"},
      {"respond two_axle_car --transfer --speed-mph 20", "respond two_axle_car --transfer --speed-kmh 32.18688"},
      {"respond two_axle_car --step-rail-mm 12 --duration-s 0.5 --speed-mph 20",
       "respond two_axle_car --step-rail-mm 12 --duration-s 0.5 --speed-kmh 32.18688"},
      {"modes wheelset --speed-mph 7", "modes wheelset --speed-kmh 11.265408"},
      {"modes wheelset --critical-speed --speed-mph 7 --v-max-mph 200",
       "modes wheelset --critical-speed --speed-mph 7 --v-max-kmh 321.8688"}};
  for (const auto& [mph, kmh] : cases) {
    const CommandRun a = Trackride(mph + " --json"), b = Trackride(kmh + " --json");
    ASSERT_EQ(a.code, 0) << mph << a.out;
    ASSERT_EQ(b.code, 0) << kmh << b.out;
    // One rounding of the conversion (km/h / 1.609344) moves a result by a few ulps at most.
    ExpectSameNumbers(nlohmann::json::parse(a.out), nlohmann::json::parse(b.out), 1e-9, mph);
    EXPECT_EQ(Trackride(mph).out, Trackride(kmh).out) << "the text for people is the same";
  }
}

TEST(Speeds, BothUnitsAtOnceAreRefusedAndTheHelpStatesTheUnits) {
  for (const char* command : {"respond two_axle_car --input vertical_profile:5e-8:4 --speed-mph 20 --speed-kmh 30",
                              "modes wheelset --speed-mph 7 --speed-kmh 11",
                              "speeds --input vertical_profile:5e-8:4 --max-speed-mph 20 --max-speed-kmh 30"}) {
    const CommandRun r = Trackride(command);
    EXPECT_EQ(r.code, 2) << command << r.out;
    EXPECT_THAT(r.out, ::testing::ContainsRegex("the speed is given twice, as --[a-z-]+-mph and --[a-z-]+-kmh: give "
                                                "one of them"))
        << command;
  }
  const CommandRun none = Trackride("respond two_axle_car --input vertical_profile:5e-8:4");
  EXPECT_EQ(none.code, 1);
  EXPECT_THAT(none.out, HasSubstr("give --speed-mph or --speed-kmh"));
  const CommandRun range = Trackride("respond two_axle_car --input vertical_profile:5e-8:4 --speed-kmh 400");
  EXPECT_EQ(range.code, 2);
  EXPECT_THAT(range.out, HasSubstr("--speed-kmh: expected a speed in (0, 360.5] km/h, got 400"));
  for (const char* command : {"respond", "modes", "speeds", "process"}) {
    const std::string help = Trackride(std::string(command) + " --help").out;
    EXPECT_THAT(help, HasSubstr("[mph]")) << command;
    EXPECT_THAT(help, HasSubstr("[km/h]")) << command;
  }
}

// A number for people: no negative zero, and at most 6 significant digits.
void ExpectReadable(const std::string& what, const std::string& text) {
  EXPECT_THAT(text, Not(::testing::ContainsRegex("-0\\.0*([^0-9]|$)"))) << what << ":\n" << text;
  EXPECT_THAT(text, Not(HasSubstr("-0\t"))) << what;
  const std::regex number("(^|[^0-9A-Za-z_.])([0-9]+\\.[0-9]+)(e-?[0-9]+)?");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), number); it != std::sregex_iterator(); ++it) {
    std::string digits = (*it)[2].str();
    digits.erase(std::remove(digits.begin(), digits.end(), '.'), digits.end());
    digits.erase(0, digits.find_first_not_of('0'));
    EXPECT_LE(digits.size(), 6u) << what << ": " << (*it)[2].str();
  }
}

TEST(TextOutput, EveryCommandPrintsNumbersForPeople) {
  const fs::path dir = Scratch("text");
  const std::string d = dir.string();
  const std::string commands[] = {
      "vehicles",
      "modes two_axle_car",
      "modes gondola_car",
      "modes suspensionless_locomotive",  // damping ratios of 0 (round-off either side)
      "modes wheelset --speed-mph 7 --critical-speed",
      "respond two_axle_car --speed-mph 13 --input vertical_profile:5e-8:4",
      "respond wheelset --speed-kmh 20 --input lateral_alignment:5e-6:2",
      "respond two_axle_car --speed-mph 13 --transfer",
      "respond two_axle_car --speed-mph 13 --step-rail-mm 12 --duration-s 0.5",
      "ingest " + kSamples + "ellington-ballasted-road --out " + d + "/a",
      "psd " + d + "/a --out " + d + "/b",
      "invert " + d + "/b --out " + d + "/c",
      "fit " + d + "/c --out " + d + "/d",
      "speeds " + d + "/d --ingest " + d + "/a --out " + d + "/e",
      "speeds --input vertical_profile:5e-8:4",
      "process " + kSamples + "blidworth-abdy-seam --out " + d + "/p --quiet",
  };
  for (const std::string& c : commands) {
    const CommandRun r = Trackride(c);
    ASSERT_EQ(r.code, 0) << c << "\n" << r.out;
    ExpectReadable(c, r.out);
  }
  // JSON keeps full precision: the modes' frequencies are the doubles themselves.
  const std::string json = Trackride("modes two_axle_car --json").out;
  EXPECT_THAT(json, ::testing::ContainsRegex("\"undamped_hz\": [0-9]+\\.[0-9]{8,}"));
}

}  // namespace
}  // namespace trackride::testing
