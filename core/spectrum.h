// A one-sided power spectral density with its conventions and statistical quality: what
// spectral (trackride psd) produces, inversion (trackride invert) corrects and fit reads.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/channel.h"
#include "core/enum_names.h"
#include "core/track.h"

namespace trackride {

enum class FrequencyUnit { kCyclesPerMetre, kHertz };
inline constexpr auto kFrequencyUnitNames = MakeEnumNames<FrequencyUnit>(
    {{FrequencyUnit::kCyclesPerMetre, "cycles/m"}, {FrequencyUnit::kHertz, "Hz"}});

// What a density is of: the instrument's signal as measured, or the track quantity after
// inversion.
enum class SpectrumDomain { kMeasured, kTrack };
inline constexpr auto kSpectrumDomainNames = MakeEnumNames<SpectrumDomain>(
    {{SpectrumDomain::kMeasured, "measured"}, {SpectrumDomain::kTrack, "track"}});

struct Spectrum {
  std::string name;  // channel name
  Quantity quantity = Quantity::kCrossLevel;
  Instrument instrument = Instrument::kDirect;
  // What the density is of: the instrument's signal as measured (in value_unit), or the track
  // quantity after inversion (in m).
  SpectrumDomain domain = SpectrumDomain::kMeasured;
  std::string value_unit;  // SI unit of the signal: "rad", "m", "m/s2"
  FrequencyUnit frequency_unit = FrequencyUnit::kCyclesPerMetre;

  std::vector<double> frequency;  // bin centres, ascending [cycles/m or Hz]
  std::vector<double> density;    // one-sided PSD [value_unit^2 per frequency unit]
  std::vector<double> dof;        // equivalent degrees of freedom nu of each bin
  std::vector<std::uint8_t> masked;  // 1 where the bin must not be used (e.g. an instrument zero)
  double bin_width = 0;           // frequency resolution [frequency unit]

  // Added by spectral: chi-square confidence limits of each bin's density (same unit as
  // density; empty if not computed), density * nu / chi2_nu(1 -+ (1 - level)/2).
  double confidence_level = 0.95;
  std::vector<double> lower;  // lower limit of the true density at confidence_level
  std::vector<double> upper;  // upper limit
};

}  // namespace trackride
