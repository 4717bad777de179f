// The step table's and the describing function's errors name the library's quantities
// (rail_step_mm, sample_s, input) with the problem, never a command-line option.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "vehicle_response/catalogue.h"
#include "vehicle_response/report.h"
#include "vehicle_response/spectra.h"
#include "vehicle_response/step_table.h"

namespace trackride::vehicle_response {
namespace {

using ::testing::AllOf;
using ::testing::Field;
using ::testing::IsEmpty;
using ::testing::Property;

// An InputError about `quantity` alone (no file) whose problem is `problem`.
auto ThrowsAboutQuantity(const std::string& quantity, const std::string& problem) {
  return ::testing::Throws<InputError>(
      AllOf(Property(&InputError::where, AllOf(Field(&InputLocation::field, quantity),
                                               Field(&InputLocation::file, IsEmpty()))),
            Property(&InputError::problem, problem)));
}

TEST(StepTableErrors, NameTheStepAndTheSampling) {
  const std::string step = "must be a step up (> 0) or down (< 0) of at most 1000 mm";
  EXPECT_THAT([] { StepTableOptions{.rail_step_mm = 0}.Validate(); },
              ThrowsAboutQuantity("rail_step_mm", step));
  EXPECT_THAT([] { StepTableOptions{.rail_step_mm = -1001}.Validate(); },
              ThrowsAboutQuantity("rail_step_mm", step));
  EXPECT_THAT([] { StepTableOptions{.sample_s = 0}.Validate(); },
              ThrowsAboutQuantity("sample_s", "must be > 0 s"));
  EXPECT_NO_THROW(StepTableOptions{.rail_step_mm = -1000}.Validate());
}

TEST(StepTableErrors, ALateralModelHasNoStepResponse) {
  const Vehicle v = LoadVehicle("wheelset");
  EXPECT_THAT([&] { StepResponseTable(v, Assemble(v), {}); },
              ThrowsAboutQuantity("rail_step_mm", "needs a vertical model"));
}

TEST(DescribingFunctionErrors, NameTheInput) {
  const std::string problem =
      "the describing-function amplitude (eq 5.22) needs a power law with n > 1";
  const InputSpectrum flat = InputSpectrum::PowerLaw("lateral_alignment", 5e-6, 1);
  EXPECT_THAT([&] { flat.TailVariance(0.1); }, ThrowsAboutQuantity("input", problem));
  const Vehicle v = LoadVehicle("pair_of_wheels");
  EXPECT_THAT([&] { Respond(v, Assemble(v), flat, {.speed_mps = 5}); },
              ThrowsAboutQuantity("input", problem));
}

}  // namespace
}  // namespace trackride::vehicle_response
