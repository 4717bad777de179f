// The scan's options and the exposures are checked by the library, which names the field
// ("refine_mph") and never a command-line option; the scan ends at the fastest mine vehicle.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/physical_ranges.h"
#include "speeds/criteria.h"
#include "speeds/search.h"

namespace trackride::speeds {
namespace {

// `o.Validate()` fails naming `field` alone (no file) with `problem`.
void ExpectScanError(const SearchOptions& o, const std::string& field, const std::string& problem) {
  EXPECT_THAT(
      [&] { o.Validate(); },
      ::testing::Throws<InputError>(::testing::AllOf(
          ::testing::Property(&InputError::where, ::testing::Field(&InputLocation::field, field)),
          ::testing::Property(&InputError::problem, problem))))
      << field;
}

TEST(SearchOptionErrors, EachNamesItsField) {
  const std::string pace = "must be at least 0.5 mph and below the maximum speed";
  ExpectScanError({.min_speed_mph = 0.2}, "min_speed_mph", pace);
  ExpectScanError({.min_speed_mph = 40}, "min_speed_mph", pace);
  ExpectScanError({.max_speed_mph = 101}, "max_speed_mph", "must be at most 100 mph (161 km/h)");
  ExpectScanError({.refine_mph = 0.003}, "refine_mph",
                  "must divide 1 mph into a whole number of steps (0.01, 0.005, ...) and be at "
                  "most the step");
  ExpectScanError({.step_mph = 2}, "step_mph", "must be in (0, 1] mph");
  ExpectScanError({.step_mph = 0.255}, "step_mph",
                  "must be a whole multiple of the refinement 0.01 mph");
  ExpectScanError({.min_speed_mph = 2.005}, "min_speed_mph",
                  "must be a whole multiple of the refinement 0.01 mph");
  ExpectScanError({.amax_step_mph = 0.1}, "amax_step_mph", "must be in [step, 10] mph");
  ExpectScanError({.amax_step_mph = 11}, "amax_step_mph", "must be in [step, 10] mph");
}

TEST(SearchOptionErrors, TheScanEndsAtTheFastestMineVehicle) {
  EXPECT_NO_THROW(SearchOptions{.max_speed_mph = kMaxMineVehicleSpeed_mph}.Validate());
  ExpectScanError({.max_speed_mph = std::nextafter(kMaxMineVehicleSpeed_mph, 1e3)}, "max_speed_mph",
                  "must be at most 100 mph (161 km/h)");
}

TEST(ExposureErrors, NameTheFieldTheyAreGiven) {
  try {
    ParseExposure("one hour", "occupant[0].exposure");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "occupant[0].exposure");
    EXPECT_TRUE(e.where().file.empty());
  }
}

}  // namespace
}  // namespace trackride::speeds
