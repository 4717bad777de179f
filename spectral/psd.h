// One-sided power spectral density of a survey channel (thesis section 3.3.2; conventions in
// docs/spectral.md): the library behind `trackride psd`. docs/spectral.md gives the method,
// conventions and defaults.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "core/artefact.h"
#include "core/channel.h"
#include "core/enum_names.h"
#include "core/hdf5_table.h"
#include "core/spectrum.h"
#include "core/window.h"
#include "spectral/welch.h"

namespace trackride::spectral {

enum class Method {
  kWelch,        // averaged, overlapped, windowed segments (Welch 1967)
  kPeriodogram,  // the thesis's single sample (eq 3.25-3.30, factor 2 restored): one segment
                 // spanning the longest stretch of the record, with an optional window
};
inline constexpr auto kMethodNames =
    MakeEnumNames<Method>({{Method::kWelch, "welch"}, {Method::kPeriodogram, "periodogram"}});
inline std::string_view MethodName(Method m) { return kMethodNames.Name(m); }
inline std::optional<Method> ParseMethod(std::string_view s) { return kMethodNames.Parse(s); }

// Frequency axis of the output: cycles/m (a distance record), Hz (a record logged by time
// at a constant speed: f = V Omega, dt = dx / V), or auto (Hz when the channel's source axis
// is "time" and it carries speed_mps, cycles/m otherwise).
enum class FrequencyAxis { kAuto, kCyclesPerMetre, kHertz };
inline constexpr auto kFrequencyAxisNames =
    MakeEnumNames<FrequencyAxis>({{FrequencyAxis::kAuto, "auto"},
                                  {FrequencyAxis::kCyclesPerMetre, "cpm"},
                                  {FrequencyAxis::kHertz, "hz"}});
inline std::string_view FrequencyAxisName(FrequencyAxis a) { return kFrequencyAxisNames.Name(a); }
inline std::optional<FrequencyAxis> ParseFrequencyAxis(std::string_view s) {
  return kFrequencyAxisNames.Parse(s);
}

inline constexpr double kDefaultSegment_m = 100.0;  // 0.01 cycles/m bins, as the thesis's 92 m
inline constexpr std::size_t kMinSegmentSamples = 8;

struct PsdOptions {
  Method method = Method::kWelch;
  // Welch segment length, in m of track (rounded to whole samples) or in samples; at most
  // one is set. Unset: kDefaultSegment_m, rounded up to a fast FFT length (NextFastLength)
  // where the record has one that long, and a record shorter than kDefaultSegment_m is
  // estimated as one tapered segment over its longest stretch (the output says so). Set
  // explicitly: used as given, and a segment longer than every stretch is an error.
  std::optional<double> segment_m;
  std::optional<std::size_t> segment_samples;
  double overlap = 0.5;                  // fraction of a segment shared with the next, [0, 1)
  Window window = Window::kHann;         // a taper: leakage of a rectangular window falls as
                                         // Omega^-2, slower than an n = 4 profile
  Detrend detrend = Detrend::kLinear;    // per segment
  FrequencyAxis frequency = FrequencyAxis::kAuto;
  double confidence_level = 0.95;        // of the chi-square limits, (0, 1)
  // The per-row data file each artefact is written with: HDF5 (binary) or CSV (docs/formats.md).
  DataFormat data_format = DataFormat::kHdf5;

  // Throws ValueError naming the quantity ("segment_m", "overlap", ...), the range and the value.
  void Validate() const;
  Json ToJson() const;
};

struct PsdResult {
  Spectrum spectrum;  // domain "measured"; bin 0 is masked (it holds only the detrend residue)
  // Quality, also written into `estimation`:
  std::size_t segment_samples = 0;
  std::size_t step_samples = 0;
  std::size_t averages = 0;        // segments averaged
  double dof = 0;                  // nu of an interior bin (bins 0 and n/2: nu/2)
  WindowMerit window;              // ENBW, gains
  double enbw = 0;                 // equivalent noise bandwidth in the frequency unit
  bool single_segment = false;     // the default segment did not fit: one tapered segment
  std::size_t samples_used = 0;
  std::size_t stretches_used = 0;
  std::size_t stretches_skipped = 0;  // stretches shorter than a segment
  std::string note;                // human-readable remark (e.g. why one segment)
  Json estimation;                 // settings, quality and conventions for the artefact
};

// Estimates the one-sided density of the channel's stretches (Channel::segments; gaps that
// split the record are never bridged). Frequencies k / (n d) for k = 0 .. n/2, with d the
// spacing (m) or spacing / speed (s). Throws InputError naming the channel when it has
// fewer than kMinSegmentSamples samples in its longest stretch, ValueError for a segment
// longer than every stretch or shorter than kMinSegmentSamples, and InputError (field
// "channel.speed_mps") for a Hz axis without a positive speed.
PsdResult EstimatePsd(const Channel& channel, const PsdOptions& options);

}  // namespace trackride::spectral
