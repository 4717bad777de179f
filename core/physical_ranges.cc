#include "core/physical_ranges.h"

#include <cmath>

#include "core/artefact.h"

namespace trackride {

std::string PhysicalRange::Text() const {
  return (min_open ? "(" : "[") + FormatDouble(min) + ", " + FormatDouble(max) + "]";
}

PlausibilityLimit PlausibilityLimitOf(Instrument i, Quantity q, double gauge_m) {
  // No track is canted that far: cant stays within about 6 deg (150 mm on standard gauge).
  constexpr double kMaxRoll_rad = 10.0 * kPi / 180.0;
  switch (i) {
    case Instrument::kTilt:
      return {kMaxRoll_rad, "a roll angle within 10 deg"};
    // Steeper than any rope-hauled incline.
    case Instrument::kGradient:
      return {std::atan(1.0 / 3.0), "a gradient no steeper than 1 in 3"};
    // On a 2.5 m chord a versine of 0.1 m is a curve of 8 m radius, tighter than any track's.
    case Instrument::kMidChord:
      return {0.1, "a versine within 0.1 m"};
    // Above the impacts of rail joints and wheel flats (tens of g).
    case Instrument::kAxleAccelerometer:
      return {100 * kStandardGravity_mps2, "an axle acceleration within 100 g"};
    case Instrument::kDirect:
      switch (q) {
        case Quantity::kCrossLevel:
          return {gauge_m * std::tan(kMaxRoll_rad), "a cross-level within gauge x tan(10 deg)"};
        // 0.1 m over nominal a wheelset drops between the rails; 0.1 m under it cannot enter.
        case Quantity::kGauge:
          return {0.1, "a gauge deviation within 0.1 m"};
        // A rail 0.5 m off its design line is no longer a track.
        case Quantity::kVerticalProfile:
        case Quantity::kLateralAlignment:
          return {0.5, "an irregularity within 0.5 m"};
      }
  }
  return {INFINITY, ""};
}

}  // namespace trackride
