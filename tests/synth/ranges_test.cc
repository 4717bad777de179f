// synth writes only what ingest reads: its spec takes the ranges of survey.toml
// (core/physical_ranges.h), and no reading beyond the plausibility limits.
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "core/physical_ranges.h"
#include "synth/synth.h"

namespace trackride::synth {
namespace {

// An axle accelerometer logged by distance and a tilt chart, each key within its range.
SurveySpec RangesSpec() {
  SurveySpec s;
  s.survey = {
      .colliery = "Shireoaks", .road = "Drift road", .date = "1984-05-14", .gauge_m = 0.914};
  s.channels = {
      {.name = "axle",
       .quantity = Quantity::kVerticalProfile,
       .instrument = Instrument::kAxleAccelerometer,
       .law = {.a = 5e-8, .n = 4},
       .format = ChannelFormat::kLogged,
       .length_m = 100,
       .speed_mph = 21,
       .sample_step = 0.05,
       .y_units = "g"},
      {.name = "roll", .law = {.a = 3e-8, .n = 2}, .half_base_m = 1.25, .y_units = "deg"},
  };
  return s;
}

// The field SurveySpec::Validate refuses, or "" if it passes.
std::string RefusedField(const SurveySpec& s) {
  try {
    s.Validate();
  } catch (const InputError& e) {
    return e.where().field;
  }
  return "";
}

TEST(SynthRanges, TheSpecTakesTheRangesOfSurveyToml) {
  EXPECT_EQ(RefusedField(RangesSpec()), "");
  for (const double speed_mph : {kSurveySpeed_mph.min, kSurveySpeed_mph.max}) {
    SurveySpec s = RangesSpec();
    s.channels[0].speed_mph = speed_mph;
    s.channels[0].sample_step = 0.5;
    s.channels[0].length_m = 1000;
    EXPECT_EQ(RefusedField(s), "") << speed_mph;
  }
  // Speeds ingest refuses (0 is "not given", which an axle accelerometer needs).
  for (const double speed_mph : {0.005, 100.5, 0.0}) {
    SurveySpec s = RangesSpec();
    s.channels[0].speed_mph = speed_mph;
    EXPECT_EQ(RefusedField(s), "channel[1].speed_mph") << speed_mph;
  }
  for (const double half_base_m : {kHalfBase_m.min, kHalfBase_m.max}) {
    SurveySpec s = RangesSpec();
    s.channels[1].half_base_m = half_base_m;
    EXPECT_EQ(RefusedField(s), "") << half_base_m;
  }
  for (const double half_base_m : {5e-4, 20.5}) {
    SurveySpec s = RangesSpec();
    s.channels[1].half_base_m = half_base_m;
    EXPECT_EQ(RefusedField(s), "channel[2].half_base_m") << half_base_m;
  }
  for (const double gauge_m : {0.29, 2.01}) {
    SurveySpec s = RangesSpec();
    s.survey.gauge_m = gauge_m;
    EXPECT_EQ(RefusedField(s), "survey.gauge_m") << gauge_m;
  }
}

}  // namespace
}  // namespace trackride::synth
