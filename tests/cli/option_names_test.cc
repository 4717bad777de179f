// A library's error about a value reaches the user naming the option they typed (its unit, its
// prefix in process and run), never one the command lacks; and a speed a command accepts is
// one its library computes at.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <set>
#include <string>

#include "tests/common/trackride_run.h"

namespace trackride::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kSampleRoads = std::string(TRACKRIDE_SOURCE_DIR) + "/samples";

// The long options `trackride COMMAND --help` lists.
std::set<std::string> OptionsOf(const std::string& command) {
  const std::string help = Trackride(command + " --help").out;
  std::set<std::string> options;
  const std::regex option("--[a-z][a-z0-9.-]*");
  for (auto it = std::sregex_iterator(help.begin(), help.end(), option);
       it != std::sregex_iterator(); ++it) {
    options.insert(it->str());
  }
  return options;
}

TEST(OptionNames, ALibraryErrorNamesTheOptionAsTyped) {
  const fs::path out = fs::path(::testing::TempDir()) / "option_names_out";
  fs::remove_all(out);
  const std::string o = " --out " + out.string();
  struct Case {
    std::string args, expect;
  };
  const std::string car = "respond two_axle_car --speed-mph 10 ";
  for (const Case& c : std::vector<Case>{
           {car + "--transfer --f-min-hz 0", "--f-min-hz: expected a frequency > 0 Hz, got 0"},
           {car + "--transfer --f-max-hz 5000",
            "--f-max-hz: expected a frequency above the first (0.1 Hz)"},
           {car + "--transfer --step-hz 1e-9", "--step-hz: expected at most 1e6 frequencies"},
           {car + "--input vertical_profile:5e-8:4 --bands 1.1:1.2",
            "--bands: expected a range holding"},
           {car + "--input vertical_profile:5e-8:4 --points-per-band 7",
            "--points-per-band: expected an even"},
           {car + "--step-rail-mm 12 --duration-s 0",
            "--duration-s: expected a duration in (0, 600] s, got 0"},
           {car + "--step-rail-mm 12 --dt-s 0", "--dt-s: expected a step > 0 s"},
           {"respond two_axle_car --speed-kmh 20 --input lateral_alignment:5e-6:2",
            "--input: vehicle \"two_axle_car\" is driven by vertical_profile, not "
            "lateral_alignment"},
           {"respond wheelset --speed-kmh 200 --input lateral_alignment:5e-6:2",
            "--speed-kmh: vehicle \"wheelset\" is unstable at 55.5"},
           {"modes wheelset --speed-mph 7 --critical-speed --v-max-kmh 1",
            "--v-max-kmh: expected a speed above the start of the scan (0.5 m/s), got 0.27"},
           {"modes wheelset --speed-mph 7 --critical-speed --v-max-mph 1",
            "--v-max-mph: expected a speed above"},
           {"speeds --input vertical_profile:5e-8:4 --bands-hz 1.1,1.2",
            "--bands-hz: expected a range holding"},
           {"speeds --input vertical_profile:5e-8:4 --max-speed-kmh 200",
            "--max-speed-kmh: expected a speed in (0, 160.9] km/h, got 200"},
           {"process " + kSampleRoads + "/blidworth-abdy-seam" + o + " --speeds.bands-hz 1.1,1.2",
            "--speeds.bands-hz: expected a range holding"},
           {"run " + kSampleRoads + o + " --speeds.bands-hz 1.1,1.2",
            "--speeds.bands-hz: expected a range holding"},
       }) {
    SCOPED_TRACE(c.args);
    const CommandRun r = Trackride(c.args);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_THAT(r.out, HasSubstr(c.expect));
    // Every option the message names is one of the command's.
    const std::string command = c.args.substr(0, c.args.find(' '));
    const std::set<std::string> known = OptionsOf(command);
    const std::regex option("--[a-z][a-z0-9.-]*[a-z0-9]");
    for (auto it = std::sregex_iterator(r.out.begin(), r.out.end(), option);
         it != std::sregex_iterator(); ++it) {
      EXPECT_TRUE(known.contains(it->str())) << it->str() << " is not an option of " << command;
    }
  }
  EXPECT_FALSE(fs::exists(out)) << "refused before any work";
}

TEST(OptionNames, TheTopSpeedACommandAcceptsIsComputed) {
  for (const char* args :
       {"respond two_axle_car --speed-mph 224 --transfer",
        "respond two_axle_car --speed-kmh 360.49 --transfer",
        "respond two_axle_car --speed-mph 224 --step-rail-mm 12 --duration-s 0.1",
        "respond two_axle_car --speed-mph 224 --input vertical_profile:5e-8:4"}) {
    const CommandRun r = Trackride(args);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.out;
  }
  const CommandRun above = Trackride("respond two_axle_car --speed-mph 224.01 --transfer");
  EXPECT_EQ(above.code, 2);
  EXPECT_THAT(above.out, HasSubstr("--speed-mph: expected a speed in (0, 224] mph, got 224.01"));
}

}  // namespace
}  // namespace trackride::testing
