// Kinematic scans on records with a known answer: a twist ramp, a gradient step and a profile
// of constant curvature, located by chainage.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <cmath>

#include "speeds/criteria.h"
#include "speeds/kinematic.h"

namespace trackride::speeds {
namespace {

// A uniform record of `n` samples at `spacing`, values f(x).
Channel Record(Quantity q, Instrument i, double spacing, int n, const std::function<double(double)>& f) {
  Channel c;
  c.name = "record";
  c.quantity = q;
  c.instrument = i;
  c.spacing_m = spacing;
  c.half_base_m = 1.25;
  Segment s;
  s.start_m = 100;
  for (int k = 0; k < n; ++k) s.values.push_back(f(s.start_m + spacing * k));
  c.segments.push_back(s);
  return c;
}

TEST(Twist, ARampIsFoundWhereItIsWithItsRate) {
  // Cross-level angle rising by 0.02 rad over 0.5 m at 200 m: over a wheelbase 2b = 1.38 m
  // longer than the ramp the largest change is the whole 0.02 rad, a rate of 0.02/1.38.
  const double limit = TwistLimit_rad_per_m(0.025, 0.762, 1.38);  // 0.02378 rad/m
  const Channel c = Record(Quantity::kCrossLevel, Instrument::kTilt, 0.01, 20000, [](double x) {
    return x < 200 ? 0.0 : (x < 200.5 ? 0.04 * (x - 200) : 0.02);
  });
  const KinematicResult r = ScanTwist(c, 0.762, 1.38, limit);
  ASSERT_TRUE(r.checked);
  EXPECT_NEAR(r.max_rad_per_m, 0.02 / 1.38, 1e-9);
  EXPECT_TRUE(r.exceedances.empty());  // 0.0145 < 0.0238
  // Three times steeper: over the limit, on the stretch that holds the ramp.
  const Channel steep = Record(Quantity::kCrossLevel, Instrument::kTilt, 0.01, 20000, [](double x) {
    return x < 200 ? 0.0 : (x < 200.5 ? 0.12 * (x - 200) : 0.06);
  });
  const KinematicResult s = ScanTwist(steep, 0.762, 1.38, limit);
  ASSERT_EQ(s.exceedances.size(), 1u);
  const Exceedance& e = s.exceedances[0];
  EXPECT_NEAR(e.peak_rad_per_m, 0.06 / 1.38, 1e-9);
  EXPECT_NEAR(e.ratio, (0.06 / 1.38) / limit, 1e-9);
  EXPECT_GE(e.peak_at_m, 200.5 - 1.38 - 0.01);
  EXPECT_LE(e.peak_at_m, 200.0 + 0.01);
  EXPECT_LT(e.from_m, 200.5);
  EXPECT_GT(e.to_m, 200.0);
  EXPECT_THAT(s.Summary(), ::testing::HasSubstr("over the limit"));
}

TEST(Twist, ADirectCrossLevelIsAHeightOverTheGauge) {
  // 10 mm of cross-level change over 1 m of a 0.762 m gauge: 0.0131 rad over 1 m.
  const Channel c = Record(Quantity::kCrossLevel, Instrument::kDirect, 0.05, 2000,
                           [](double x) { return x < 150 ? 0.0 : (x < 151 ? 0.01 * (x - 150) : 0.01); });
  const KinematicResult r = ScanTwist(c, 0.762, 2.0, 1);
  EXPECT_NEAR(r.max_rad_per_m, 0.01 / 0.762 / 2.0, 1e-9);
}

TEST(GradientChange, AStepInGradientOverTheOverhang) {
  // A gradient record stepping by 0.03 rad: over c = 2.26 m the rate is 0.03/2.26 = 0.01327,
  // above z_c/(2c^2) = 0.00979.
  const double limit = GradientChangeLimit_rad_per_m(0.1, 2.26);
  const Channel c = Record(Quantity::kVerticalProfile, Instrument::kGradient, 0.36, 500,
                           [](double x) { return x < 170 ? 0.0 : 0.03; });
  const KinematicResult r = ScanGradientChange(c, 2.26, limit);
  ASSERT_EQ(r.exceedances.size(), 1u);
  EXPECT_NEAR(r.exceedances[0].peak_rad_per_m, 0.03 / 2.26, 1e-12);
  EXPECT_NEAR(r.exceedances[0].ratio, 0.03 / 2.26 / limit, 1e-9);
}

TEST(GradientChange, ADirectProfileOfConstantCurvature) {
  // z = k x^2 / 2: the second difference over +-c is exactly k c^2, a rate of k. The points
  // x + c and x + 2c fall between samples (c = 2.26 m, spacing h = 0.1 m), where linear
  // interpolation of the parabola errs by at most k h^2 / 8 each: the rate by at most
  // 2 (k h^2 / 8) / c^2 = 1.96e-6.
  const double k = 0.004, h = 0.1, c_m = 2.26;
  const Channel c = Record(Quantity::kVerticalProfile, Instrument::kDirect, h, 1000,
                           [&](double x) { return k * (x - 100) * (x - 100) / 2; });
  const KinematicResult r = ScanGradientChange(c, c_m, 1);
  EXPECT_NEAR(r.max_rad_per_m, k, 2 * (k * h * h / 8) / (c_m * c_m));
  EXPECT_TRUE(r.exceedances.empty());
}

TEST(GradientChange, AnAxleAccelerometerRecordIsNotChecked) {
  const Channel c = Record(Quantity::kVerticalProfile, Instrument::kAxleAccelerometer, 0.1, 100,
                           [](double) { return 0.0; });
  const KinematicResult r = ScanGradientChange(c, 2.26, 1);
  EXPECT_FALSE(r.checked);
  EXPECT_THAT(r.Summary(), ::testing::HasSubstr("not checked"));
}

TEST(Twist, ASegmentShorterThanTheWheelbaseIsNotChecked) {
  const Channel c = Record(Quantity::kCrossLevel, Instrument::kTilt, 0.36, 3, [](double) { return 0.0; });
  EXPECT_FALSE(ScanTwist(c, 0.762, 1.38, 1).checked);
}

}  // namespace
}  // namespace trackride::speeds
