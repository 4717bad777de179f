// The library's errors name the quantity and its value, never a command-line option; its speed
// limit is the one the commands state.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "core/physical_ranges.h"
#include "core/units.h"
#include "vehicle_response/catalogue.h"
#include "vehicle_response/report.h"
#include "vehicle_response/response.h"

namespace trackride::vehicle_response {
namespace {

using ::testing::HasSubstr;

// The error `f` throws.
InputError ErrorFrom(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError({}, "");
}

// `f` fails naming `quantity` (no file, no option) and the value given.
void ExpectQuantityError(const std::function<void()>& f, const std::string& quantity,
                         const std::string& got) {
  const InputError e = ErrorFrom(f);
  EXPECT_EQ(e.where().field, quantity) << e.what();
  EXPECT_TRUE(e.where().file.empty()) << e.what();
  EXPECT_THAT(e.problem(), HasSubstr("got " + got)) << e.what();
  EXPECT_THAT(e.what(), ::testing::Not(HasSubstr("--"))) << e.what();
}

TEST(QuantityErrors, OptionsStructsNameTheirFields) {
  ExpectQuantityError([] { FrequencyGridOptions{.f_min_hz = 0}.Validate(); }, "f_min_hz", "0");
  ExpectQuantityError([] { FrequencyGridOptions{.f_max_hz = 2000}.Validate(); }, "f_max_hz",
                      "2000");
  ExpectQuantityError([] { FrequencyGridOptions{.step_hz = -1}.Validate(); }, "step_hz", "-1");
  ExpectQuantityError([] { FrequencyGridOptions{.step_hz = 1e-9}.Validate(); }, "step_hz",
                      "a step of 1e-09 Hz");
  ExpectQuantityError([] { BandOptions{.lo_hz = 0}.Validate(); }, "lo_hz", "0");
  ExpectQuantityError([] { BandOptions{.lo_hz = 5, .hi_hz = 2}.Validate(); }, "hi_hz", "2");
  ExpectQuantityError([] { BandOptions{.points_per_band = 7}.Validate(); }, "points_per_band", "7");
  ExpectQuantityError([] { MakeBandGrid({.lo_hz = 1.1, .hi_hz = 1.2}); }, "hi_hz", "1.1 to 1.2 Hz");
  ExpectQuantityError([] { FlangeSolveOptions{.max_iterations = 5}.Validate(); }, "max_iterations",
                      "5");
  ExpectQuantityError([] { FlangeSolveOptions{.tolerance = 0.1}.Validate(); }, "tolerance", "0.1");
  ExpectQuantityError([] { CriticalSpeedOptions{.v_min_mps = 0}.Validate(); }, "v_min_mps", "0");
  ExpectQuantityError([] { CriticalSpeedOptions{.v_max_mps = 0.3}.Validate(); }, "v_max_mps",
                      "0.3 m/s");
  ExpectQuantityError([] { CriticalSpeedOptions{.scan_points = 3}.Validate(); }, "scan_points",
                      "3");
  ExpectQuantityError([] { CriticalSpeedOptions{.tolerance_mps = 0}.Validate(); }, "tolerance_mps",
                      "0");
  ExpectQuantityError([] { StepOptions{.height_m = 0}.Validate(); }, "height_m", "0 m");
  ExpectQuantityError([] { StepOptions{.speed_mps = 101}.Validate(); }, "speed_mps", "101 m/s");
  ExpectQuantityError([] { StepOptions{.duration_s = 0}.Validate(); }, "duration_s", "0");
  ExpectQuantityError([] { StepOptions{.dt_s = 0}.Validate(); }, "dt_s", "0");
  ExpectQuantityError([] { RespondOptions{.speed_mps = 0}.Validate(); }, "speed_mps", "0 m/s");
}

TEST(QuantityErrors, TheModelSpeedLimitIsTheCommandsTo224Mph) {
  // 224 mph, which respond and modes accept, is a speed the library computes at (it refused
  // 100.14 m/s before).
  const double top = MphToMps(kModelSpeed_mph.max);
  EXPECT_NO_THROW(RespondOptions{.speed_mps = top}.Validate());
  EXPECT_NO_THROW((StepOptions{.speed_mps = top}.Validate()));
  const LinearSystem s = Assemble(LoadVehicle("two_axle_car"));
  EXPECT_NO_THROW(Transfer(s, {}, top, nullptr));
  ExpectQuantityError([&] { Transfer(s, {}, std::nextafter(top, 1e3), nullptr); }, "speed_mps",
                      "100.1369");
  ExpectQuantityError([&] { Transfer(s, {}, 0, nullptr); }, "speed_mps", "0 m/s");
  EXPECT_THAT(ErrorFrom([&] { Transfer(s, {}, 120, nullptr); }).problem(),
              HasSubstr("(0, 224] mph"));
}

TEST(QuantityErrors, TheTrackInputIsNamedInput) {
  const Vehicle v = LoadVehicle("two_axle_car");
  const InputError e = ErrorFrom([&] {
    Respond(v, Assemble(v), InputSpectrum::PowerLaw("lateral_alignment", 5e-6, 2),
            {.speed_mps = 5});
  });
  EXPECT_EQ(e.where().field, "input");
  EXPECT_THAT(e.problem(), HasSubstr("is driven by vertical_profile, not lateral_alignment"));
}

TEST(QuantityErrors, TheCriticalSpeedScanEndsWhereModesEndsIt) {
  EXPECT_EQ(CriticalSpeedOptions{}.v_max_mps, MphToMps(kCriticalSpeedScanTop_mph));
}

}  // namespace
}  // namespace trackride::vehicle_response
