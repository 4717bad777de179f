// The table of physical ranges.
#include "core/physical_ranges.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/units.h"

namespace trackride {
namespace {

TEST(PhysicalRange, ContainsItsBoundsUnlessOpenAndNeverNaN) {
  EXPECT_TRUE(kTrackGauge_m.Contains(0.3));
  EXPECT_TRUE(kTrackGauge_m.Contains(2.0));
  EXPECT_FALSE(kTrackGauge_m.Contains(0.2999));
  EXPECT_FALSE(kTrackGauge_m.Contains(2.0001));
  EXPECT_FALSE(kTrackGauge_m.Contains(NAN));
  EXPECT_FALSE(kModelSpeed_mph.Contains(0));
  EXPECT_TRUE(kModelSpeed_mph.Contains(224));
  EXPECT_FALSE(kModelSpeed_mph.Contains(INFINITY));
  EXPECT_EQ(kTrackGauge_m.Text(), "[0.3, 2]");
  EXPECT_EQ(kModelSpeed_mph.Text(), "(0, 224]");
  EXPECT_EQ(kSurveySpeed_mph.Text(), "[0.01, 100]");
}

TEST(PhysicalRange, TheModelSpeedInMetresPerSecondIsTheMphBoundConverted) {
  // A command checks in mph, the library in m/s: the top speed in mph converts to the top in m/s.
  EXPECT_EQ(kMaxModelSpeed_mps, MphToMps(kModelSpeed_mph.max));
  EXPECT_LE(MphToMps(224), kMaxModelSpeed_mps);
  EXPECT_GT(kMaxModelSpeed_mps, 100);  // 224 mph: the old 100 m/s, rounded up to whole mph
  // A survey run and the speed scan stay within what the models take; the critical-speed scan
  // goes beyond it.
  EXPECT_LE(kSurveySpeed_mph.max, kModelSpeed_mph.max);
  EXPECT_GT(kCriticalSpeedScanTop_mph, kModelSpeed_mph.max);
}

TEST(PlausibilityLimit, ByInstrumentAsDocumented) {
  const double roll = 10 * kPi / 180;
  EXPECT_DOUBLE_EQ(PlausibilityLimitOf(Instrument::kTilt, Quantity::kCrossLevel, 0.762).max_abs_si,
                   roll);
  EXPECT_DOUBLE_EQ(
      PlausibilityLimitOf(Instrument::kGradient, Quantity::kVerticalProfile, 0).max_abs_si,
      std::atan(1.0 / 3));
  EXPECT_EQ(PlausibilityLimitOf(Instrument::kMidChord, Quantity::kLateralAlignment, 0).max_abs_si,
            0.1);
  EXPECT_DOUBLE_EQ(
      PlausibilityLimitOf(Instrument::kAxleAccelerometer, Quantity::kVerticalProfile, 0).max_abs_si,
      100 * kStandardGravity_mps2);
  EXPECT_DOUBLE_EQ(
      PlausibilityLimitOf(Instrument::kDirect, Quantity::kCrossLevel, 1.435).max_abs_si,
      1.435 * std::tan(roll));
  EXPECT_EQ(PlausibilityLimitOf(Instrument::kDirect, Quantity::kGauge, 0.762).max_abs_si, 0.1);
  EXPECT_EQ(PlausibilityLimitOf(Instrument::kDirect, Quantity::kVerticalProfile, 0.762).max_abs_si,
            0.5);
  EXPECT_STREQ(PlausibilityLimitOf(Instrument::kTilt, Quantity::kCrossLevel, 0.762).what,
               "a roll angle within 10 deg");
}

}  // namespace
}  // namespace trackride
