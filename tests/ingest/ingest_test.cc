#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/channel_io.h"
#include "core/units.h"
#include "ingest/ingest.h"
#include "survey_fixture.h"

namespace trackride::ingest {
namespace {

using testing::MakeSurvey;

const char* kTiltChartInFeet = R"([[channel]]
name = "cross-level"
file = "data/cl.csv"
quantity = "cross_level"
instrument = "tilt"
format = "chart"
x = { column = "distance", units = "ft" }
y = { column = "roll", units = "deg" }
half_base_m = 1.25
spacing_m = 0.36
)";

// A digitised chart of a straight line, unsorted, with a duplicate, in ft and deg: the
// grid values are the line's, converted to m and rad, exactly up to rounding.
TEST(IngestChart, ConvertsSortsMergesAndResamplesOntoTheGrid) {
  std::string csv = "# digitised 1983\ndistance,roll\n";
  std::vector<double> xs;
  for (int i = 0; i < 400; ++i) xs.push_back(0.5 + 0.61 * i + 0.2 * ((i * 13) % 7) / 6.0);
  std::swap(xs[10], xs[20]);
  std::swap(xs[100], xs[101]);
  auto roll_deg = [](double x_ft) { return 0.5 - 0.002 * x_ft; };
  for (double x : xs) csv += FormatDouble(x) + "," + FormatDouble(roll_deg(x)) + "\n";
  csv += FormatDouble(xs[50]) + "," + FormatDouble(roll_deg(xs[50])) + "\n";  // a duplicate x
  const auto dir = MakeSurvey("chart", kTiltChartInFeet, {{"data/cl.csv", csv}});

  const IngestResult r = IngestSurvey(dir, IngestOptions{});
  ASSERT_EQ(r.channels.size(), 1u);
  const IngestedChannel& ch = r.channels[0];
  EXPECT_EQ(ch.report.rows_read, 401);
  EXPECT_EQ(ch.report.duplicates_merged, 1);
  EXPECT_FALSE(ch.report.was_sorted);
  EXPECT_EQ(ch.input.path, "data/cl.csv");
  const Channel& c = ch.channel;
  EXPECT_EQ(c.spacing_m, 0.36);
  ASSERT_EQ(c.segments.size(), 1u);
  const Segment& s = c.segments[0];
  const double lo = *std::min_element(xs.begin(), xs.end());
  const double hi = *std::max_element(xs.begin(), xs.end());
  EXPECT_DOUBLE_EQ(s.start_m, lo * 0.3048);
  EXPECT_EQ(s.values.size(), static_cast<std::size_t>(std::floor((hi - lo) * 0.3048 / 0.36)) + 1);
  for (std::size_t k = 0; k < s.values.size(); ++k) {
    const double x_ft = (s.start_m + static_cast<double>(k) * 0.36) / 0.3048;
    EXPECT_NEAR(s.values[k], roll_deg(x_ft) * kPi / 180, 1e-15);
  }
  EXPECT_EQ(*c.half_base_m, 1.25);
}

TEST(IngestChart, SplitsAtAHoleLongerThanTheGapLimit) {
  std::string csv = "distance,roll\n";
  for (int i = 0; i < 100; ++i) csv += FormatDouble(0.2 * i) + ",0.1\n";          // 0 .. 19.8 m
  for (int i = 0; i < 100; ++i) csv += FormatDouble(30 + 0.2 * i) + ",0.2\n";     // 30 .. 49.8 m
  std::string manifest = kTiltChartInFeet;
  manifest.replace(manifest.find("\"ft\""), 4, "\"m\"");
  const auto dir = MakeSurvey("chart_hole", manifest, {{"data/cl.csv", csv}});
  IngestOptions o;
  o.min_points = 32;
  const Channel c = IngestSurvey(dir, o).channels[0].channel;
  ASSERT_EQ(c.segments.size(), 2u);
  EXPECT_EQ(c.segments[0].start_m, 0.0);
  EXPECT_EQ(c.segments[1].start_m, 30.0);
  ASSERT_EQ(c.gaps.size(), 1u);
  EXPECT_FALSE(c.gaps[0].interpolated);
  EXPECT_EQ(c.gaps[0].start_m, 19.8);
  EXPECT_EQ(c.gaps[0].end_m, 30.0);
}

TEST(IngestChart, RecordsTheResamplingGainAndSaysWhenItOvershoots) {
  // Points 0.18 m apart on a 0.36 m grid that starts on the first point: every sample lands on
  // a point (t = 0), so the gain is 1 at every frequency, and the points are dense: no note.
  std::string csv = "distance,roll\n";
  for (int i = 0; i < 300; ++i) csv += FormatDouble(0.09 + 0.18 * i) + ",0.1\n";
  std::string manifest = kTiltChartInFeet;
  manifest.replace(manifest.find("\"ft\""), 4, "\"m\"");
  const Channel c = IngestSurvey(MakeSurvey("chart_gain", manifest, {{"data/cl.csv", csv}}), IngestOptions{}).channels[0].channel;
  ASSERT_TRUE(c.resampling.has_value());
  EXPECT_EQ(c.resampling->method, ResampleMethod::kLinear);
  EXPECT_TRUE(c.resampling->compensate);
  EXPECT_TRUE(c.resampling->note.empty());
  ASSERT_EQ(c.resampling->frequency_cpm.size(), 257u);
  EXPECT_NEAR(c.resampling->frequency_cpm.back(), 0.5 / 0.36, 1e-12);
  EXPECT_NEAR(c.resampling->median_point_spacing_m, 0.18, 1e-12);
  for (double g : c.resampling->power_gain) EXPECT_NEAR(g, 1.0, 1e-12);
  // Sparse points (0.36 m apart, at the grid's own spacing, shifted by a third of a step):
  // compensated, with the note saying how much that overshoots.
  std::string sparse = "distance,roll\n";
  for (int i = 0; i < 200; ++i) sparse += FormatDouble(0.12 * (i % 2) + 0.36 * i) + ",0.1\n";
  const Channel d = IngestSurvey(MakeSurvey("chart_sparse", manifest, {{"data/cl.csv", sparse}}), IngestOptions{}).channels[0].channel;
  ASSERT_TRUE(d.resampling.has_value());
  EXPECT_TRUE(d.resampling->compensate);
  EXPECT_NE(d.resampling->note.find("overshoots"), std::string::npos) << d.resampling->note;
  // pchip: no closed form, not compensated, and it says so.
  IngestOptions o;
  o.resample = ResampleMethod::kPchip;
  const Channel e = IngestSurvey(MakeSurvey("chart_pchip", manifest, {{"data/cl.csv", csv}}), o).channels[0].channel;
  ASSERT_TRUE(e.resampling.has_value());
  EXPECT_FALSE(e.resampling->compensate);
  EXPECT_TRUE(e.resampling->power_gain.empty());
  EXPECT_NE(e.resampling->note.find("pchip"), std::string::npos);
}

const char* kAccelByTime = R"([[channel]]
name = "axle"
file = "axle.csv"
quantity = "vertical_profile"
instrument = "axle_accelerometer"
format = "logged"
x = { column = "t", units = "s" }
y = { column = "a", units = "g" }
speed_mph = 20
)";

// A record logged by time at 200 Hz and 20 mph: distance = V t. Two missing values and one
// missing row are interpolated (exact on a line); a run of 10 missing values splits it.
TEST(IngestLogged, TurnsTimeIntoDistanceAndHandlesGaps) {
  std::string csv = "t,a\n";
  const double dt = 0.005;
  for (int i = 0; i < 600; ++i) {
    if (i == 77) continue;  // a row the logger dropped
    const bool missing = i == 40 || i == 41 || (i >= 300 && i < 310);
    csv += FormatDouble(1.0 + i * dt) + "," + (missing ? "" : FormatDouble(0.01 * i)) + "\n";
  }
  const auto dir = MakeSurvey("logged", kAccelByTime, {{"axle.csv", csv}});
  const IngestedChannel ch = IngestSurvey(dir, IngestOptions{}).channels[0];
  const Channel& c = ch.channel;
  const double v = 20 * 0.44704;
  EXPECT_DOUBLE_EQ(*c.speed_mps, v);
  EXPECT_NEAR(c.spacing_m, v * dt, 1e-15);
  EXPECT_EQ(c.source_axis, SourceAxis::kTime);
  ASSERT_EQ(c.segments.size(), 2u);
  EXPECT_NEAR(c.segments[0].start_m, v * 1.0, 1e-12);
  EXPECT_EQ(c.segments[0].values.size(), 300u);
  EXPECT_NEAR(c.segments[1].start_m, v * (1.0 + 310 * dt), 1e-12);
  EXPECT_EQ(c.segments[1].values.size(), 290u);
  for (std::size_t i = 0; i < 300; ++i) {
    EXPECT_NEAR(c.segments[0].values[i], 0.01 * static_cast<double>(i) * 9.80665, 1e-12) << i;
  }
  EXPECT_EQ(ch.report.missing_values, 12);
  EXPECT_EQ(ch.report.interpolated_samples, 3);
  ASSERT_EQ(c.gaps.size(), 3u);
  EXPECT_TRUE(c.gaps[0].interpolated);
  EXPECT_EQ(c.gaps[0].samples, 2);
  EXPECT_TRUE(c.gaps[1].interpolated);  // the dropped row
  EXPECT_EQ(c.gaps[1].samples, 1);
  EXPECT_FALSE(c.gaps[2].interpolated);
  EXPECT_EQ(c.gaps[2].samples, 10);
}

TEST(IngestOutput, WritesChannelsAndAnIndexThatReadBack) {
  std::string csv = "d,v\n";
  for (int i = 0; i < 100; ++i) csv += FormatDouble(i * 0.5) + "," + FormatDouble(0.001 * std::sin(i)) + "\n";
  const char* manifest = R"([[channel]]
name = "lateral alignment"
file = "lat.csv"
quantity = "lateral_alignment"
instrument = "mid_chord"
format = "logged"
x = { column = "d", units = "m" }
y = { column = "v", units = "m" }
half_base_m = 2.0
)";
  const auto dir = MakeSurvey("output", manifest, {{"lat.csv", csv}});
  const auto out = testing::FreshDir("output_out");
  const IngestOptions o;
  const IngestResult r = IngestSurvey(dir, o);
  const auto items = WriteIngestOutput(r, o, out);
  EXPECT_EQ(items, std::vector<std::string>{"lateral_alignment.json"});
  const StageIndex index = ReadStageIndex(out, "ingest");
  EXPECT_EQ(index.items, items);
  EXPECT_EQ(index.survey.colliery, "Ellington");
  const ChannelArtefact a = ReadChannelArtefact(out / items[0]);
  EXPECT_EQ(a.channel.segments[0].values, r.channels[0].channel.segments[0].values);
  EXPECT_EQ(a.provenance["command"], "ingest");
  EXPECT_EQ(a.provenance["inputs"][1]["path"], "lat.csv");
  EXPECT_EQ(a.provenance["inputs"][1]["sha256"], r.channels[0].input.sha256);
  EXPECT_EQ(a.provenance["options"]["manifest_channel"]["half_base_m"], 2.0);
}

}  // namespace
}  // namespace trackride::ingest
