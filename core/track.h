// Track quantities and survey instruments (thesis eq 2.1-2.4 and chapter 3).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/enum_names.h"
#include "core/units.h"

namespace trackride {

// Track irregularities (eq 2.1-2.4), each a length in m:
//   vertical profile  (z_l + z_r)/2      lateral alignment  (y_l + y_r)/2
//   cross-level        z_l - z_r          gauge              y_l - y_r (deviation from nominal)
enum class Quantity { kCrossLevel, kVerticalProfile, kLateralAlignment, kGauge };

// How a channel was measured (thesis section 3.2; docs/spectral.md, "Instrument responses").
// b is half the measuring vehicle's base.
enum class Instrument {
  kTilt,               // roll angle phi_m = [phi(x+b) + phi(x-b)]/2, phi = cross-level/(2a)
  kGradient,           // tilt transducer turned: theta_m = [z(x-b) - z(x+b)]/(2b), an angle
  kMidChord,           // versine z(x) - [z(x+b) + z(x-b)]/2, a length
  kAxleAccelerometer,  // vertical acceleration of an axle moving at speed V (section 3.2.3)
  kDirect,             // the quantity itself, a length
};

inline constexpr auto kQuantityNames =
    MakeEnumNames<Quantity>({{Quantity::kCrossLevel, "cross_level"},
                             {Quantity::kVerticalProfile, "vertical_profile"},
                             {Quantity::kLateralAlignment, "lateral_alignment"},
                             {Quantity::kGauge, "gauge"}});
inline constexpr auto kInstrumentNames =
    MakeEnumNames<Instrument>({{Instrument::kTilt, "tilt"},
                               {Instrument::kGradient, "gradient"},
                               {Instrument::kMidChord, "mid_chord"},
                               {Instrument::kAxleAccelerometer, "axle_accelerometer"},
                               {Instrument::kDirect, "direct"}});

inline std::string_view QuantityName(Quantity q) { return kQuantityNames.Name(q); }
inline std::string_view InstrumentName(Instrument i) { return kInstrumentNames.Name(i); }
inline std::optional<Quantity> ParseQuantity(std::string_view s) { return kQuantityNames.Parse(s); }
inline std::optional<Instrument> ParseInstrument(std::string_view s) {
  return kInstrumentNames.Parse(s);
}
// "cross_level | vertical_profile | ...", and the names for "did you mean".
inline std::string AllQuantityNames() { return kQuantityNames.Alternatives(); }
inline std::string AllInstrumentNames() { return kInstrumentNames.Alternatives(); }
inline std::vector<std::string> QuantityNames() { return kQuantityNames.Names(); }
inline std::vector<std::string> InstrumentNames() { return kInstrumentNames.Names(); }

// The dimension of what an instrument records: angle (tilt, gradient), acceleration
// (axle accelerometer) or length (mid-chord, direct).
Dimension MeasuredDimension(Instrument i);

// Whether an instrument can measure a quantity: tilt -> cross_level; gradient and
// axle_accelerometer -> vertical_profile; mid_chord -> vertical_profile or lateral_alignment;
// direct -> any.
bool InstrumentMeasures(Instrument i, Quantity q);
// "cross_level" style list of the quantities an instrument measures, for messages.
std::string QuantitiesMeasuredBy(Instrument i);

// Whether the instrument's geometry depends on the half-base b of the measuring vehicle.
bool NeedsHalfBase(Instrument i);

}  // namespace trackride

namespace trackride {
// Header of the value column in trackride's channel CSV files, naming the recorded signal
// and its SI unit: "roll_rad" (tilt), "gradient_rad", "versine_m" (mid-chord),
// "accel_mps2" (axle accelerometer), "<quantity>_m" (direct).
std::string MeasuredColumnName(Instrument i, Quantity q);
}  // namespace trackride
