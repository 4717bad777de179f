#include "core/track.h"

namespace trackride {

Dimension MeasuredDimension(Instrument i) {
  switch (i) {
    case Instrument::kTilt:
    case Instrument::kGradient: return Dimension::kAngle;
    case Instrument::kAxleAccelerometer: return Dimension::kAcceleration;
    case Instrument::kMidChord:
    case Instrument::kDirect: return Dimension::kLength;
  }
  return Dimension::kLength;
}

bool InstrumentMeasures(Instrument i, Quantity q) {
  switch (i) {
    case Instrument::kTilt: return q == Quantity::kCrossLevel;
    case Instrument::kGradient:
    case Instrument::kAxleAccelerometer: return q == Quantity::kVerticalProfile;
    case Instrument::kMidChord:
      return q == Quantity::kVerticalProfile || q == Quantity::kLateralAlignment;
    case Instrument::kDirect: return true;
  }
  return false;
}

std::string QuantitiesMeasuredBy(Instrument i) {
  std::string out;
  for (const auto& [q, name] : kQuantityNames) {
    if (!InstrumentMeasures(i, q)) continue;
    if (!out.empty()) out += " | ";
    out += name;
  }
  return out;
}

bool NeedsHalfBase(Instrument i) {
  return i == Instrument::kTilt || i == Instrument::kGradient || i == Instrument::kMidChord;
}

}  // namespace trackride

namespace trackride {
std::string MeasuredColumnName(Instrument i, Quantity q) {
  switch (i) {
    case Instrument::kTilt: return "roll_rad";
    case Instrument::kGradient: return "gradient_rad";
    case Instrument::kMidChord: return "versine_m";
    case Instrument::kAxleAccelerometer: return "accel_mps2";
    case Instrument::kDirect: return std::string(QuantityName(q)) + "_m";
  }
  return "value";
}
}  // namespace trackride
