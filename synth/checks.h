// The tests the synthesis applies to the numbers its spec and laws give.
#pragma once

#include <cmath>

namespace trackride::synth {

inline bool PositiveFinite(double v) { return std::isfinite(v) && v > 0; }
inline bool NonNegativeFinite(double v) { return std::isfinite(v) && v >= 0; }

}  // namespace trackride::synth
