// An artefact's speed, half base and gauge are read within the entries of core/physical_ranges.h.
#include <gtest/gtest.h>

#include <string>

#include "core/channel_block.h"
#include "core/channel_io.h"
#include "core/error.h"
#include "core/physical_ranges.h"
#include "core/units.h"
#include "files.h"

namespace trackride {
namespace {

// The problem ReadChannelGeometry finds in a tilt chart's block whose `key` is `v`; "" for none.
std::string GeometryProblem(const std::string& key, double v) {
  Channel c = testing::TwoSegmentChart(10, 1).channel;
  Json j = ChannelBlockToJson(c, ChannelBlockIn::kChannelArtefact);
  j[key] = v;
  try {
    ReadChannelGeometry(j, "a.json", "channel.", c);
  } catch (const InputError& e) {
    return e.problem();
  }
  return "";
}

TEST(ChannelRanges, ASpeedAndAHalfBaseAreReadWithinTheirEntries) {
  EXPECT_EQ(GeometryProblem("speed_mps", kChannelSpeed_mps.min), "");
  EXPECT_EQ(GeometryProblem("speed_mps", kChannelSpeed_mps.max), "");
  EXPECT_EQ(GeometryProblem("speed_mps", 50.001),
            "expected a speed in m/s in [0.001, 50], got 50.001");
  EXPECT_EQ(GeometryProblem("speed_mps", 9e-4),
            "expected a speed in m/s in [0.001, 50], got 9e-04");
  // Every speed survey.toml allows reads back from the channel ingest writes with it.
  EXPECT_EQ(GeometryProblem("speed_mps", MphToMps(kSurveySpeed_mph.min)), "");
  EXPECT_EQ(GeometryProblem("speed_mps", MphToMps(kSurveySpeed_mph.max)), "");
  EXPECT_EQ(GeometryProblem("half_base_m", kHalfBase_m.min), "");
  EXPECT_EQ(GeometryProblem("half_base_m", kHalfBase_m.max), "");
  EXPECT_EQ(GeometryProblem("half_base_m", 20.5),
            "expected a half base in m in [0.001, 20], got 20.5");
}

TEST(ChannelRanges, TheSurveysGaugeIsReadWithinTheTrackGauge) {
  SurveyInfo s;
  s.colliery = "Ellington";
  s.road = "Main arterial road";
  s.date = "1983-10-04";
  for (const double gauge_m : {kTrackGauge_m.min, kTrackGauge_m.max}) {
    s.gauge_m = gauge_m;
    EXPECT_EQ(SurveyInfoFromJson(ToJson(s), "a.json").gauge_m, gauge_m);
  }
  s.gauge_m = 2.01;
  try {
    SurveyInfoFromJson(ToJson(s), "a.json");
    FAIL() << "a gauge of 2.01 m was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "survey.gauge_m");
    EXPECT_EQ(e.problem(), "expected a track gauge in m in [0.3, 2], got 2.01");
  }
}

}  // namespace
}  // namespace trackride
