#include "spectral/psd.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/fft.h"
#include "core/spectrum_io.h"
#include "core/units.h"

namespace trackride::spectral {

void PsdOptions::Validate() const {
  if (segment_m && segment_samples) {
    throw ValueError("segment_m", "give the segment either in m or in samples, not both");
  }
  if (method == Method::kPeriodogram && (segment_m || segment_samples)) {
    throw ValueError(segment_m ? "segment_m" : "segment_samples",
                     "expected no segment length with the periodogram (it spans the longest stretch)");
  }
  if (segment_m && !(std::isfinite(*segment_m) && *segment_m > 0)) {
    throw ValueError("segment_m", "expected a segment length > 0 m, got " + FormatDouble(*segment_m) + " m");
  }
  if (segment_samples && *segment_samples < kMinSegmentSamples) {
    throw ValueError("segment_samples", "expected at least " + std::to_string(kMinSegmentSamples) +
                                            " samples, got " + std::to_string(*segment_samples));
  }
  if (!(overlap >= 0 && overlap < 1)) {
    throw ValueError("overlap", "expected a fraction 0 <= overlap < 1, got " + FormatDouble(overlap));
  }
  if (!(confidence_level > 0 && confidence_level < 1)) {
    throw ValueError("confidence_level",
                     "expected a level strictly between 0 and 1, got " + FormatDouble(confidence_level));
  }
}

Json PsdOptions::ToJson() const {
  Json j{{"method", std::string(MethodName(method))}};
  j["segment_m"] = segment_m ? Json(*segment_m) : Json(nullptr);
  j["segment_samples"] = segment_samples ? Json(*segment_samples) : Json(nullptr);
  j["overlap"] = overlap;
  j["window"] = std::string(WindowName(window));
  j["detrend"] = std::string(DetrendName(detrend));
  j["frequency"] = std::string(FrequencyAxisName(frequency));
  j["confidence_level"] = confidence_level;
  // Absent for CSV, so that a CSV form's JSON is the bytes it was before HDF5 was the default.
  if (data_format != DataFormat::kCsv) j["data_format"] = std::string(DataFormatName(data_format));
  return j;
}

namespace {

// The frequency axis and the sample interval d.
struct SampleAxis {
  bool hertz = false;
  double speed = 0;  // m/s, on a Hz axis
  double d = 0;      // s on a Hz axis, m otherwise
};

SampleAxis ChooseSampleAxis(const Channel& channel, const PsdOptions& options,
                            const std::string& who) {
  SampleAxis a;
  a.hertz = options.frequency == FrequencyAxis::kHertz;
  if (options.frequency == FrequencyAxis::kAuto) {
    a.hertz = channel.source_axis == SourceAxis::kTime && channel.speed_mps.has_value();
  }
  if (a.hertz) {
    if (!channel.speed_mps || !(*channel.speed_mps > 0)) {
      throw InputError({.field = "channel.speed_mps"},
                       who + ": expected a speed > 0 m/s for a spectrum in Hz (f = V Omega)");
    }
    a.speed = *channel.speed_mps;
  }
  a.d = a.hertz ? channel.spacing_m / a.speed : channel.spacing_m;
  return a;
}

// The longest stretch between gaps (the first of the longest), which must hold a segment.
struct Stretch {
  std::size_t samples = 0, index = 0;
};

Stretch LongestStretch(const Channel& channel) {
  Stretch longest;
  for (std::size_t i = 0; i < channel.segments.size(); ++i) {
    if (channel.segments[i].values.size() > longest.samples) {
      longest.samples = channel.segments[i].values.size();
      longest.index = i;
    }
  }
  if (longest.samples < kMinSegmentSamples) {
    throw InputError({.field = "channel " + channel.name},
                     "expected a stretch of at least " + std::to_string(kMinSegmentSamples) +
                         " samples without a gap for a spectrum; the longest has " +
                         std::to_string(longest.samples));
  }
  return longest;
}

struct SegmentChoice {
  std::size_t samples = 0;
  bool single_segment = false;
  std::string note;  // why one segment, where it is
};

// A segment length given by --segment-m or --segment-samples, used as given.
std::size_t ExplicitSegmentSamples(const Channel& channel, const PsdOptions& options,
                                   std::size_t longest, const std::string& who) {
  const bool in_m = options.segment_m.has_value();
  const std::size_t n =
      in_m ? static_cast<std::size_t>(std::llround(*options.segment_m / channel.spacing_m))
           : *options.segment_samples;
  const std::string quantity = in_m ? "segment_m" : "segment_samples";
  if (n < kMinSegmentSamples) {
    throw ValueError(quantity, "expected a segment of at least " + std::to_string(kMinSegmentSamples) +
                               " samples (" + FormatDouble(kMinSegmentSamples * channel.spacing_m) +
                               " m at the " + FormatDouble(channel.spacing_m) + " m spacing of " +
                               who + ")");
  }
  if (n > longest) {
    throw ValueError(
        quantity, "expected a segment no longer than the longest stretch of " + who + ": " +
                 std::to_string(longest) +
                 " samples = " + FormatDouble(static_cast<double>(longest) * channel.spacing_m) +
                 " m; the segment asked for is " + std::to_string(n) +
                 " samples = " + FormatDouble(static_cast<double>(n) * channel.spacing_m) + " m");
  }
  return n;
}

// The default segment: kDefaultSegment_m, or the whole longest stretch of a shorter record.
SegmentChoice DefaultSegment(const Channel& channel, std::size_t longest) {
  SegmentChoice c;
  std::size_t n = static_cast<std::size_t>(std::llround(kDefaultSegment_m / channel.spacing_m));
  n = std::max(n, kMinSegmentSamples);
  // Up to a length of fast FFTs (a few per cent longer: bins a little finer than 0.01
  // cycles/m) unless that would no longer fit the record.
  if (const std::size_t fast = NextFastLength(n); fast <= longest) n = fast;
  if (n > longest) {
    n = longest;
    c.single_segment = true;
    c.note = "record shorter than the default segment (" + FormatDouble(kDefaultSegment_m) +
             " m): estimated as one tapered segment over its longest stretch (" +
             FormatDouble(static_cast<double>(n) * channel.spacing_m) + " m)";
  }
  c.samples = n;
  return c;
}

SegmentChoice ChooseSegment(const Channel& channel, const PsdOptions& options, std::size_t longest,
                            const std::string& who) {
  if (options.method == Method::kPeriodogram) {
    return {.samples = longest,
            .single_segment = true,
            .note = "single-sample periodogram of the longest stretch (thesis section 3.3.2)"};
  }
  if (options.segment_m || options.segment_samples) {
    return {.samples = ExplicitSegmentSamples(channel, options, longest, who)};
  }
  return DefaultSegment(channel, longest);
}

// Adds each stretch that holds a segment (the periodogram: the longest alone) to `acc`,
// counting what was used in `r`; returns the stretches skipped.
Json AddStretches(const Channel& channel, const PsdOptions& options, std::size_t longest_index,
                  WelchAccumulator& acc, PsdResult& r) {
  const std::size_t n = acc.segment_samples(), step = acc.step_samples();
  Json skipped = Json::array();
  for (std::size_t i = 0; i < channel.segments.size(); ++i) {
    const Segment& s = channel.segments[i];
    const bool use = options.method == Method::kPeriodogram ? i == longest_index : s.values.size() >= n;
    if (!use) {
      ++r.stretches_skipped;
      skipped.push_back({{"index", i}, {"start_m", s.start_m}, {"samples", s.values.size()}});
      continue;
    }
    const std::size_t added = acc.Add(s.values);
    ++r.stretches_used;
    r.samples_used += (added - 1) * step + n;
  }
  return skipped;
}

// The density of the channel with its frequencies, dof and chi-square limits per bin.
Spectrum DensityOf(const Channel& channel, const PsdOptions& options, const SampleAxis& axis,
                   const WelchAccumulator& acc, double dof) {
  const std::size_t n = acc.segment_samples();
  Spectrum sp;
  sp.name = channel.name;
  sp.quantity = channel.quantity;
  sp.instrument = channel.instrument;
  sp.domain = SpectrumDomain::kMeasured;
  sp.value_unit = std::string(SiUnitName(channel.value_dimension()));
  sp.frequency_unit = axis.hertz ? FrequencyUnit::kHertz : FrequencyUnit::kCyclesPerMetre;
  sp.bin_width = 1.0 / (static_cast<double>(n) * axis.d);
  sp.density = acc.Density(axis.d);
  sp.confidence_level = options.confidence_level;
  const std::size_t nb = sp.density.size();
  sp.frequency.resize(nb);
  sp.dof.resize(nb);
  sp.masked.assign(nb, 0);
  sp.lower.resize(nb);
  sp.upper.resize(nb);
  const ConfidenceFactors interior = ChiSquareLimits(dof, options.confidence_level);
  const ConfidenceFactors edge = ChiSquareLimits(dof / 2, options.confidence_level);
  for (std::size_t k = 0; k < nb; ++k) {
    sp.frequency[k] = static_cast<double>(k) * sp.bin_width;
    const bool is_edge = k == 0 || (n % 2 == 0 && k == n / 2);
    sp.dof[k] = is_edge ? dof / 2 : dof;
    const ConfidenceFactors& f = is_edge ? edge : interior;
    sp.lower[k] = f.lower * sp.density[k];
    sp.upper[k] = f.upper * sp.density[k];
  }
  sp.masked[0] = 1;  // Omega = 0: the mean (and trend) removed, no track information
  return sp;
}

// The settings, quality and conventions of the estimate, as the artefact records them.
Json EstimationRecord(const Channel& channel, const PsdOptions& options, const SampleAxis& axis,
                      const PsdResult& r, Json skipped) {
  const Spectrum& sp = r.spectrum;
  const std::size_t n = r.segment_samples;
  const std::string fu = FrequencyUnitName(sp.frequency_unit);
  Json e;
  e["method"] = std::string(MethodName(options.method));
  e["one_sided"] = true;
  e["scaling"] =
      "S_k = c_k d / sum(w^2) * mean over segments of |X_k|^2, X_k = sum_j w_j r_j exp(-2 pi i j k / n), "
      "c_k = 2 except 1 at k = 0 and k = n/2; sum_k S_k * bin_width = mean of sum_j (w_j r_j)^2 / sum_j w_j^2";
  e["frequency_unit"] = fu;
  e["sample_interval"] = axis.d;
  e["sample_interval_unit"] = axis.hertz ? "s" : "m";
  if (axis.hertz) e["speed_mps"] = axis.speed;
  e["window"] = std::string(WindowName(options.window));
  e["window_form"] = "periodic (DFT-even)";
  e["window_coherent_gain"] = r.window.coherent_gain;
  e["window_noise_gain"] = r.window.noise_gain;
  e["enbw_bins"] = r.window.enbw_bins;
  e["enbw"] = r.enbw;
  e["enbw_unit"] = fu;
  e["noise_bandwidth_correction"] = "density divided by sum(w^2) (= n * noise_gain)";
  e["detrend"] = std::string(DetrendName(options.detrend));
  e["segment_samples"] = n;
  e["segment_m"] = static_cast<double>(n) * channel.spacing_m;
  e["overlap"] = options.method == Method::kPeriodogram ? 0.0 : options.overlap;
  e["step_samples"] = r.step_samples;
  e["averages"] = r.averages;
  e["dof"] = r.dof;
  e["dof_rule"] = "Welch 1967 / Percival & Walden eq 292b with the window's overlap correlation; "
                  "bins 0 and n/2 have dof/2";
  e["confidence_level"] = options.confidence_level;
  e["confidence_rule"] = "chi-square: [S nu / chi2_nu(1 - a/2), S nu / chi2_nu(a/2)], a = 1 - level";
  e["bin_width"] = sp.bin_width;
  e["single_segment"] = r.single_segment;
  e["note"] = r.note;
  e["samples_used"] = r.samples_used;
  e["stretches_used"] = r.stretches_used;
  e["stretches_skipped"] = std::move(skipped);
  e["masked_rule"] = "bin 0 (Omega = 0) always masked: it holds only the detrend residue";
  return e;
}

}  // namespace

PsdResult EstimatePsd(const Channel& channel, const PsdOptions& options) {
  options.Validate();
  const std::string who = "channel \"" + channel.name + "\"";
  if (!(channel.spacing_m > 0)) {
    throw InputError({.field = "channel.spacing_m"}, who + ": expected a grid spacing > 0 m");
  }
  const SampleAxis axis = ChooseSampleAxis(channel, options, who);
  const Stretch longest = LongestStretch(channel);

  PsdResult r;
  const SegmentChoice segment = ChooseSegment(channel, options, longest.samples, who);
  const std::size_t n = segment.samples;
  r.single_segment = segment.single_segment;
  r.note = segment.note;
  const std::size_t overlap_samples =
      options.method == Method::kPeriodogram
          ? 0
          : static_cast<std::size_t>(std::floor(options.overlap * static_cast<double>(n)));
  const std::size_t step = n - overlap_samples;  // >= 1 since overlap < 1

  WelchAccumulator acc(n, step, options.window, options.detrend);
  Json skipped = AddStretches(channel, options, longest.index, acc, r);

  r.segment_samples = n;
  r.step_samples = step;
  r.averages = acc.segments();
  r.dof = acc.EquivalentDof();
  r.window = MeritOf(acc.window());
  r.spectrum = DensityOf(channel, options, axis, acc, r.dof);
  r.enbw = r.window.enbw_bins * r.spectrum.bin_width;
  r.estimation = EstimationRecord(channel, options, axis, r, std::move(skipped));
  return r;
}

}  // namespace trackride::spectral
