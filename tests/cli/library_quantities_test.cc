// The response and speed libraries name a bad value by its quantity ("rail_step_mm",
// "refine_mph"); the user reads the option they typed, with process's and run's prefix.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/common/trackride_run.h"

namespace trackride::testing {
namespace {

namespace fs = std::filesystem;

TEST(LibraryQuantities, ReachTheUserAsTheOptionsTyped) {
  const fs::path scratch = fs::path(::testing::TempDir()) / "library_quantities";
  fs::remove_all(scratch);
  const std::string samples = std::string(TRACKRIDE_SOURCE_DIR) + "/samples";
  const std::string out = " --out " + (scratch / "out").string();
  // A tabulated lateral alignment: its describing function needs a power law.
  const std::string ingest = (scratch / "ingest").string(), psd = (scratch / "psd").string(),
                    invert = (scratch / "invert").string();
  for (const std::string& step :
       {"ingest " + samples + "/shireoaks-drift-road --out " + ingest,
        "psd " + ingest + " --out " + psd, "invert " + psd + " --out " + invert}) {
    ASSERT_EQ(Trackride(step).code, 0) << step;
  }
  const std::string lateral = invert + "/lateral.psd.json";
  const std::string car = "respond two_axle_car --speed-mph 10 ";
  const std::string design = "speeds --input vertical_profile:5e-8:4 ";
  const std::string process = "process " + samples + "/blidworth-abdy-seam" + out + " ";
  const std::string dfn =
      "the describing-function amplitude (eq 5.22) needs a power law with n > 1";
  const std::string pace = "must be at least 0.5 mph and below the maximum speed";
  const std::string refine =
      "must divide 1 mph into a whole number of steps (0.01, 0.005, ...) and be at most the step";
  struct Case {
    std::string args, line;
  };
  for (const Case& c : std::vector<Case>{
           {car + "--step-rail-mm 0",
            "respond: error: --step-rail-mm: must be a step up (> 0) or down (< 0) of at most "
            "1000 mm"},
           {car + "--step-rail-mm 12 --sample-s 0", "respond: error: --sample-s: must be > 0 s"},
           {"respond wheelset --speed-kmh 10 --step-rail-mm 12",
            "respond: error: --step-rail-mm: needs a vertical model"},
           {"respond pair_of_wheels --speed-mph 10 --input lateral_alignment:5e-6:1",
            "respond: error: --input: " + dfn},
           {"respond pair_of_wheels --speed-mph 10 --transfer --input lateral_alignment:5e-6:0.5",
            "respond: error: --input: " + dfn},
           {"respond pair_of_wheels --speed-mph 10 --spectrum " + lateral,
            "respond: error: --spectrum: " + dfn},
           {"speeds --class gondola_car --input lateral_alignment:5e-6:1 --input "
            "vertical_profile:5e-8:4",
            "speeds: error: --input: " + dfn},
           {design + "--min-speed-mph 0.2", "speeds: error: --min-speed-mph: " + pace},
           {design + "--min-speed-kmh 0.5", "speeds: error: --min-speed-mph: " + pace},
           {design + "--max-speed-kmh 2", "speeds: error: --min-speed-mph: " + pace},
           {design + "--min-speed-mph 2.005",
            "speeds: error: --min-speed-mph: must be a whole multiple of the refinement 0.01 mph"},
           {design + "--refine-mph 0.003", "speeds: error: --refine-mph: " + refine},
           {design + "--step-mph 2", "speeds: error: --step-mph: must be in (0, 1] mph"},
           {design + "--step-mph 0.255",
            "speeds: error: --step-mph: must be a whole multiple of the refinement 0.01 mph"},
           {design + "--amax-step-mph 11",
            "speeds: error: --amax-step-mph: must be in [step, 10] mph"},
           {process + "--speeds.min-speed-kmh 0.5",
            "process: error: --speeds.min-speed-mph: " + pace},
           {process + "--speeds.refine-mph 0.5 --speeds.step-mph 0.25",
            "process: error: --speeds.refine-mph: " + refine},
           {process + "--speeds.amax-step-mph 0.1",
            "process: error: --speeds.amax-step-mph: must be in [step, 10] mph"},
           {"run " + samples + out + " --speeds.step-mph 0.255",
            "run: error: --speeds.step-mph: must be a whole multiple of the refinement 0.01 mph"},
       }) {
    SCOPED_TRACE(c.args);
    const CommandRun r = Trackride(c.args);
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.out, "trackride " + c.line + "\n");
  }
  EXPECT_FALSE(fs::exists(scratch / "out")) << "refused before any work";
}

}  // namespace
}  // namespace trackride::testing
