// A library's error about a value reaches the user naming the option they typed (its unit, its
// prefix in process and run), never one the command lacks; and a speed a command accepts is
// one its library computes at.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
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

// The stages' checks (psd, invert, the sections, run's own) and those made while a stage runs
// (a segment longer than the record, a class not known) name the option too.
TEST(OptionNames, AStageErrorNamesTheOptionAsTyped) {
  const fs::path dir = fs::path(::testing::TempDir()) / "option_names_stages";
  fs::remove_all(dir);
  const std::string road = kSampleRoads + "/ellington-ballasted-road";
  const std::string ingest = (dir / "ingest").string(), psd = (dir / "psd").string();
  ASSERT_EQ(Trackride("ingest " + road + " --out " + ingest).code, 0);
  ASSERT_EQ(Trackride("psd " + ingest + " --out " + psd).code, 0);
  const std::string invert = (dir / "invert").string();
  ASSERT_EQ(Trackride("invert " + psd + " --out " + invert).code, 0);
  const fs::path out = dir / "out";
  const std::string o = " --out " + out.string();
  struct Case {
    std::string args, expect;
  };
  for (const Case& c : std::vector<Case>{
           {"ingest " + road + o + " --min-points 100000000",
            "--min-points: expected at least 100000000 samples in a segment"},
           {"process " + road + o + " --ingest.min-points 100000000",
            "--ingest.min-points: expected at least 100000000 samples in a segment"},
           {"psd " + ingest + o + " --overlap 1", "--overlap: expected a fraction 0 <= overlap < 1, got 1"},
           {"psd " + ingest + o + " --method periodogram --segment-samples 64",
            "--segment-samples: expected no segment length with the periodogram"},
           {"psd " + ingest + o + " --segment-m 100000",
            "--segment-m: expected a segment no longer than the longest stretch"},
           {"invert " + psd + o + " --water-level 1", "--water-level: expected a relative floor on |H|"},
           {"invert " + psd + o + " --axle-correction --axle-track-npm 0",
            "--axle-track-npm: expected a value > 0 N/m, got 0"},
           {"fit " + invert + o + " --band-cpm 5,6", "--band-cpm: band 5 .. 6 cycles/m lies outside the bins"},
           {"fit " + invert + o + " --lateral-factor 0", "--lateral-factor: expected a factor > 0"},
           {"process " + road + o + " --fit.band-cpm 0.1,0.11 --fit.min-bins 8",
            "--fit.band-cpm: band 0.1 .. 0.11 cycles/m holds 1 unmasked bins of axle-accel; expected at least 8"},
           {"process " + road + o + " --fit.law broken --fit.break-cpm 3",
            "--fit.break-cpm: expected the break 3 cycles/m inside the bins used"},
           {"process " + road + o + " --psd.confidence 1",
            "--psd.confidence: expected a level strictly between 0 and 1, got 1"},
           {"process " + road + o + " --invert.axle-correction --invert.axle-half-body-mass-kg -1",
            "--invert.axle-half-body-mass-kg: expected a value > 0 kg, got -1"},
           {"process " + road + o + " --section-m 30 --section-overlap-m 40",
            "--section-overlap-m: expected 0 <= overlap < the section length 30 m"},
           {"process " + road + o + " --psd.segment-m 100000",
            "trackride process: error: 1-ingest/axle-accel.json: --psd.segment-m: expected a segment no longer"},
           {"process " + road + o + " --speeds.class two_axle_cra",
            "--speeds.class: \"two_axle_cra\" is neither a class file nor a vehicle class"},
           {"speeds --input vertical_profile:5e-8:4 --class two_axle_cra", "--class: \"two_axle_cra\" is neither"},
           {"speeds --input vertical_profile:5e-8:4 --bands-hz 0.5,4", "--bands-hz: expected 1 <= LOW < HIGH <= 80 Hz"},
           {"run " + kSampleRoads + o + " --jobs 2000", "--jobs: expected 0 (the cores) to 1024, got 2000"},
           {"run " + kSampleRoads + o + " --trend.limits-mph 5,3",
            "--trend.limits-mph: expected rising speeds above 0 and below 200 mph, got 3 mph"},
       }) {
    SCOPED_TRACE(c.args);
    const CommandRun r = Trackride(c.args);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_THAT(r.out, HasSubstr(c.expect));
    // No library's own name for the quantity reaches the user.
    EXPECT_THAT(r.out, ::testing::Not(::testing::ContainsRegex("[a-z]_[a-z]+: ")));
    EXPECT_FALSE(fs::exists(out)) << "nothing written";
  }
}

// A run that fails in a stage is reported naming the stage's file within the run and the option
// as run spells it, never the staging folder it was written in: the summary is the same bytes on
// every run.
TEST(OptionNames, ARunsFailureNamesItsFileWithinTheRun) {
  const fs::path dir = fs::path(::testing::TempDir()) / "option_names_run";
  fs::remove_all(dir);
  std::string summaries[2];
  for (std::string& summary : summaries) {
    const CommandRun r =
        Trackride("run " + kSampleRoads + " --out " + (dir / "out").string() + " --quiet --force --psd.segment-m 100000");
    EXPECT_EQ(r.code, 2) << r.out;
    std::ifstream in(dir / "out" / "summary.json");
    summary.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  EXPECT_THAT(summaries[0], HasSubstr("\"file\": \"1-ingest/cross-level.json\""));
  EXPECT_THAT(summaries[0], HasSubstr("\"field\": \"--psd.segment-m\""));
  EXPECT_THAT(summaries[0], ::testing::Not(HasSubstr("trackride-new")));
  EXPECT_EQ(summaries[0], summaries[1]);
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
