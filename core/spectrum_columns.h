// The diagnostic columns trackride invert writes beside a track spectrum (docs/formats.md, "PSD
// and invert output folders"), and the bits of its mask reason: written by the pipeline's invert
// stage, read by fit (the noise floor's shape 1 / (|H|^2 G)) and by the report.
#pragma once

#include <cstdint>

namespace trackride {

inline constexpr char kMeasuredDensityColumn[] = "measured_density";  // the measured density on the cycles/m axis
inline constexpr char kResponseSqColumn[] = "response_sq";            // |H(Omega)|^2
inline constexpr char kMaskReasonColumn[] = "mask_reason";            // MaskReason bits per bin (0: used)
inline constexpr char kResamplingGainColumn[] = "resampling_gain";    // a chart's resampling power gain G

// Why a bin is masked (bit flags; the masking rule of inversion/invert.h, docs/spectral.md).
enum MaskReason : std::uint8_t {
  kMaskedInMeasured = 1,           // rule (a)
  kNearZero = 2,                   // rule (b)
  kBelowWaterLevel = 4,            // rule (c), either side of the water level
  kResamplingBelowWaterLevel = 8,  // rule (d)
};
inline constexpr MaskReason kMaskReasons[] = {kMaskedInMeasured, kNearZero, kBelowWaterLevel,
                                              kResamplingBelowWaterLevel};
// The unit the mask reason column is written with: its bits.
inline constexpr char kMaskReasonUnit[] = "bits: 1 measured, 2 near a zero, 4 water level, 8 resampling gain";

}  // namespace trackride
