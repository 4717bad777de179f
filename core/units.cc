#include "core/units.h"

#include <array>

namespace trackride {
namespace {

constexpr std::array<Unit, 13> kUnits{{
    {"m", Dimension::kLength, 1.0},
    {"mm", Dimension::kLength, 1e-3},
    {"ft", Dimension::kLength, kMetresPerFoot},
    {"in", Dimension::kLength, kMetresPerFoot / 12.0},
    {"rad", Dimension::kAngle, 1.0},
    {"mrad", Dimension::kAngle, 1e-3},
    {"deg", Dimension::kAngle, kPi / 180.0},
    {"m/s2", Dimension::kAcceleration, 1.0},
    {"g", Dimension::kAcceleration, kStandardGravity_mps2},
    {"s", Dimension::kTime, 1.0},
    {"m/s", Dimension::kSpeed, 1.0},
    {"km/h", Dimension::kSpeed, 1.0 / 3.6},
    {"mph", Dimension::kSpeed, kMetresPerSecondPerMph},
}};

}  // namespace

std::string_view SiUnitName(Dimension d) {
  switch (d) {
    case Dimension::kLength: return "m";
    case Dimension::kAngle: return "rad";
    case Dimension::kAcceleration: return "m/s2";
    case Dimension::kTime: return "s";
    case Dimension::kSpeed: return "m/s";
  }
  return "?";
}

std::optional<Unit> FindUnit(std::string_view name) {
  for (const Unit& u : kUnits) {
    if (u.name == name) return u;
  }
  return std::nullopt;
}

std::string UnitNamesOf(Dimension d) {
  std::string out;
  for (const Unit& u : kUnits) {
    if (u.dimension != d) continue;
    if (!out.empty()) out += ", ";
    out += u.name;
  }
  return out;
}

std::vector<std::string> AllUnitNames() {
  std::vector<std::string> out;
  for (const Unit& u : kUnits) out.emplace_back(u.name);
  return out;
}

}  // namespace trackride
