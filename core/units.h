// Units that survey files may use, and their conversion to SI.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/enum_names.h"

namespace trackride {

enum class Dimension { kLength, kAngle, kAcceleration, kTime, kSpeed };
// Names of the dimensions, for messages.
inline constexpr auto kDimensionNames =
    MakeEnumNames<Dimension>({{Dimension::kLength, "length"},
                              {Dimension::kAngle, "angle"},
                              {Dimension::kAcceleration, "acceleration"},
                              {Dimension::kTime, "time"},
                              {Dimension::kSpeed, "speed"}});
inline std::string_view DimensionName(Dimension d) { return kDimensionNames.Name(d); }
// The SI unit trackride stores a dimension in ("m", "rad", "m/s2", "s", "m/s").
std::string_view SiUnitName(Dimension d);

struct Unit {
  std::string_view name;  // as written in a manifest, e.g. "mm"
  Dimension dimension;
  double to_si;  // multiply a value in this unit by to_si to get SI
};

// Looks up a unit by its manifest spelling (case-sensitive: "m", "mm", "ft", "in", "rad",
// "mrad", "deg", "m/s2", "g", "s", "m/s", "km/h", "mph"). Returns nullopt if unknown.
std::optional<Unit> FindUnit(std::string_view name);

// Comma-separated list of the units of a dimension, for "expected one of ..." messages.
std::string UnitNamesOf(Dimension d);
// Every unit name, of every dimension (for "did you mean").
std::vector<std::string> AllUnitNames();

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2 * kPi;
inline constexpr double kStandardGravity_mps2 = 9.80665;  // CGPM 1901; the thesis rounds to 9.8
inline constexpr double kMetresPerFoot = 0.3048;           // international foot (exact)
inline constexpr double kMetresPerSecondPerMph = 0.44704;  // exact
inline constexpr double MphToMps(double mph) { return mph * kMetresPerSecondPerMph; }
inline constexpr double MpsToMph(double mps) { return mps / kMetresPerSecondPerMph; }
inline constexpr double MpsToKmh(double mps) { return mps * 3.6; }

}  // namespace trackride
