#include <gtest/gtest.h>

#include "core/track.h"
#include "core/units.h"

namespace trackride {
namespace {

TEST(Units, ConvertsSurveyUnitsToSi) {
  EXPECT_DOUBLE_EQ(FindUnit("mm")->to_si, 1e-3);
  EXPECT_DOUBLE_EQ(FindUnit("ft")->to_si, 0.3048);          // international foot, exact
  EXPECT_DOUBLE_EQ(FindUnit("in")->to_si, 0.0254);
  EXPECT_DOUBLE_EQ(FindUnit("deg")->to_si * 180.0, kPi);
  EXPECT_DOUBLE_EQ(FindUnit("g")->to_si, 9.80665);          // standard gravity
  EXPECT_DOUBLE_EQ(FindUnit("mph")->to_si, 1609.344 / 3600);  // a mile is 1609.344 m
  EXPECT_EQ(FindUnit("deg")->dimension, Dimension::kAngle);
  EXPECT_FALSE(FindUnit("furlong").has_value());
  EXPECT_FALSE(FindUnit("MM").has_value());  // case matters: no guessing
}

TEST(Units, ListsTheUnitsOfADimension) {
  EXPECT_EQ(UnitNamesOf(Dimension::kAngle), "rad, mrad, deg");
}

TEST(Track, InstrumentsMeasureOnlyTheirQuantities) {
  EXPECT_TRUE(InstrumentMeasures(Instrument::kTilt, Quantity::kCrossLevel));
  EXPECT_FALSE(InstrumentMeasures(Instrument::kTilt, Quantity::kVerticalProfile));
  EXPECT_TRUE(InstrumentMeasures(Instrument::kMidChord, Quantity::kLateralAlignment));
  EXPECT_FALSE(InstrumentMeasures(Instrument::kGradient, Quantity::kGauge));
  EXPECT_TRUE(InstrumentMeasures(Instrument::kDirect, Quantity::kGauge));
  EXPECT_EQ(MeasuredDimension(Instrument::kAxleAccelerometer), Dimension::kAcceleration);
  EXPECT_EQ(*ParseQuantity("lateral_alignment"), Quantity::kLateralAlignment);
  EXPECT_FALSE(ParseInstrument("laser").has_value());
}

}  // namespace
}  // namespace trackride
