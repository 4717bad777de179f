#include "core/track.h"

#include <array>
#include <utility>

namespace trackride {
namespace {

constexpr std::array<std::pair<Quantity, std::string_view>, 4> kQuantities{{
    {Quantity::kCrossLevel, "cross_level"},
    {Quantity::kVerticalProfile, "vertical_profile"},
    {Quantity::kLateralAlignment, "lateral_alignment"},
    {Quantity::kGauge, "gauge"},
}};

constexpr std::array<std::pair<Instrument, std::string_view>, 5> kInstruments{{
    {Instrument::kTilt, "tilt"},
    {Instrument::kGradient, "gradient"},
    {Instrument::kMidChord, "mid_chord"},
    {Instrument::kAxleAccelerometer, "axle_accelerometer"},
    {Instrument::kDirect, "direct"},
}};

template <typename Table>
std::string JoinNames(const Table& table) {
  std::string out;
  for (const auto& [value, name] : table) {
    if (!out.empty()) out += " | ";
    out += name;
  }
  return out;
}

}  // namespace

std::string_view QuantityName(Quantity q) {
  for (const auto& [value, name] : kQuantities) {
    if (value == q) return name;
  }
  return "?";
}

std::string_view InstrumentName(Instrument i) {
  for (const auto& [value, name] : kInstruments) {
    if (value == i) return name;
  }
  return "?";
}

std::optional<Quantity> ParseQuantity(std::string_view s) {
  for (const auto& [value, name] : kQuantities) {
    if (name == s) return value;
  }
  return std::nullopt;
}

std::optional<Instrument> ParseInstrument(std::string_view s) {
  for (const auto& [value, name] : kInstruments) {
    if (name == s) return value;
  }
  return std::nullopt;
}

std::string AllQuantityNames() { return JoinNames(kQuantities); }
std::string AllInstrumentNames() { return JoinNames(kInstruments); }
std::vector<std::string> QuantityNames() {
  std::vector<std::string> out;
  for (const auto& [value, name] : kQuantities) out.emplace_back(name);
  return out;
}
std::vector<std::string> InstrumentNames() {
  std::vector<std::string> out;
  for (const auto& [value, name] : kInstruments) out.emplace_back(name);
  return out;
}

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
  for (const auto& [q, name] : kQuantities) {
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
