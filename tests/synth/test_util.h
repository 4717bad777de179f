// Shared by the synth tests.
#pragma once

#include "core/units.h"

namespace trackride::synth::testing {

inline constexpr double kTwoPi = 2 * kPi;

}  // namespace trackride::synth::testing
