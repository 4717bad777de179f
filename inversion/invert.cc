#include "inversion/invert.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/spectrum_io.h"

namespace trackride::inversion {

void InversionOptions::Validate() const {
  if (!(water_level >= 0 && water_level < 1)) {
    throw ValueError("water_level",
                     "expected a relative floor on |H| with 0 <= level < 1, got " + FormatDouble(water_level));
  }
  if (guard_bins > 50) {
    throw ValueError("guard_bins", "expected 0 to 50 bins, got " + std::to_string(guard_bins));
  }
  if (axle_correction) axle_correction->Validate();
}

Json InversionOptions::ToJson() const {
  Json j{{"water_level", water_level},
         {"guard_bins", guard_bins},
         {"axle_correction", axle_correction.has_value()},
         {"compensate_resampling", compensate_resampling}};
  // Absent for CSV, so that a CSV form's JSON is the bytes it was before HDF5 was the default.
  if (data_format != DataFormat::kCsv) j["data_format"] = std::string(DataFormatName(data_format));
  if (axle_correction) j["axle_model"] = axle_correction->ToJson();
  return j;
}

namespace {

// To the Omega axis (eq 3.37): Omega = f / V, S(Omega) = V S(f), dOmega = df / V; 1 for a
// spectrum already in cycles/m.
double ToOmegaFactor(const Spectrum& measured, std::optional<double> speed_mps) {
  if (measured.frequency_unit != FrequencyUnit::kHertz) return 1.0;
  if (!speed_mps || !std::isfinite(*speed_mps) || !(*speed_mps > 0)) {
    throw InputError({.field = "channel.speed_mps"},
                     "spectrum \"" + measured.name +
                         "\" is in Hz: expected the speed V > 0 m/s to put it on "
                         "the cycles/m axis (Omega = f / V)");
  }
  return *speed_mps;
}

// How the measured spectrum is divided: its axis factor, whether a chart's resampling gain is
// divided out too, and whether it carries confidence limits to divide alongside.
struct Division {
  double to_omega = 1;
  bool compensate = false;
  bool limits = false;
};

// The result's per-bin vectors sized to the measured spectrum, and the track spectrum's
// description; densities follow.
InversionResult StartResult(const Spectrum& measured, const Division& div) {
  const std::size_t n = measured.frequency.size();
  InversionResult r;
  Spectrum& t = r.track;
  t.name = measured.name;
  t.quantity = measured.quantity;
  t.instrument = measured.instrument;
  t.domain = SpectrumDomain::kTrack;
  t.value_unit = "m";
  t.frequency_unit = FrequencyUnit::kCyclesPerMetre;
  t.bin_width = measured.bin_width / div.to_omega;
  t.confidence_level = measured.confidence_level;
  t.frequency.resize(n);
  t.density.resize(n);
  t.dof = measured.dof;
  t.masked.assign(n, 0);
  if (div.limits) {
    t.lower.resize(n);
    t.upper.resize(n);
  }
  r.measured.resize(n);
  r.response_sq.resize(n);
  r.reason.assign(n, 0);
  if (div.compensate) r.resampling_gain.resize(n);
  return r;
}

// Each bin on the Omega axis with |H|^2, masked where psd masked it (rule a), where the response
// is outside the water level (c), or the response with the resampling gain is (d).
void MarkBins(const Spectrum& measured, const Response& response, const InversionOptions& options,
              const std::optional<ResamplingResponse>& resampling, const Division& div,
              InversionResult& r) {
  Spectrum& t = r.track;
  for (std::size_t k = 0; k < t.frequency.size(); ++k) {
    t.frequency[k] = measured.frequency[k] / div.to_omega;
    r.measured[k] = measured.density[k] * div.to_omega;
    r.response_sq[k] = response.MagnitudeSquared(t.frequency[k]);
    if (k < measured.masked.size() && measured.masked[k]) r.reason[k] |= kMaskedInMeasured;
    // Rule (c), both ways: a response far above its nominal gain (the axle resonance of the
    // vehicle correction) is as model-dominated as one far below it.
    const double rel = response.RelativeMagnitude(t.frequency[k]);
    if (rel < options.water_level || (options.water_level > 0 && rel > 1 / options.water_level)) {
      r.reason[k] |= kBelowWaterLevel;
    }
    if (div.compensate) {
      // Rule (d) on what is divided, |H|^2 G: the water level bounds the amplification of the
      // measurement noise by both together.
      r.resampling_gain[k] = resampling->PowerGainAt(t.frequency[k]);
      if (rel * rel * r.resampling_gain[k] < options.water_level * options.water_level) {
        r.reason[k] |= kResamplingBelowWaterLevel;
      }
    }
  }
}

// Rule (b): the bin nearest each zero, and guard_bins either side. Bins are centred on
// Omega_k = k dOmega (k from frequency[0] / dOmega), so the nearest is round(z / dOmega).
void MarkNearZeros(const Response& response, const InversionOptions& options, InversionResult& r) {
  const Spectrum& t = r.track;
  const std::size_t n = t.frequency.size();
  if (n == 0) return;
  const double d = t.bin_width;
  const double first = std::round(t.frequency[0] / d);
  r.zeros_cpm = response.ZerosIn(t.frequency.front() - 0.5 * d, t.frequency.back() + 0.5 * d);
  const auto g = static_cast<long long>(options.guard_bins);
  for (double z : r.zeros_cpm) {
    const long long kz = std::llround(z / d - first);
    for (long long k = kz - g; k <= kz + g; ++k) {
      if (k >= 0 && k < static_cast<long long>(n))
        r.reason[static_cast<std::size_t>(k)] |= kNearZero;
    }
  }
}

// The track density (eq 3.7) and its limits at the unmasked bins, NaN at the masked ones.
void DivideOut(const Spectrum& measured, const Division& div, InversionResult& r) {
  Spectrum& t = r.track;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < t.frequency.size(); ++k) {
    if (r.reason[k] != 0 || !(r.response_sq[k] > 0)) {
      if (r.reason[k] == 0) r.reason[k] |= kNearZero;  // an exact zero the lattice missed
      t.masked[k] = 1;
      t.density[k] = nan;
      if (div.limits) t.lower[k] = t.upper[k] = nan;
      ++r.bins_masked;
      continue;
    }
    const double inv =
        1.0 / (r.response_sq[k] * (div.compensate ? r.resampling_gain[k] : 1.0));  // eq 3.7
    t.density[k] = r.measured[k] * inv;
    if (div.limits) {
      t.lower[k] = measured.lower[k] * div.to_omega * inv;
      t.upper[k] = measured.upper[k] * div.to_omega * inv;
    }
    ++r.bins_used;
    r.dof_surviving += t.dof[k];
  }
}

// The rule, response, counts and conventions of the inversion, as the artefact records them.
Json InversionReport(const Spectrum& measured, const Response& response,
                     const InversionOptions& options,
                     const std::optional<ResamplingResponse>& resampling, const Division& div,
                     const InversionResult& r) {
  Json j;
  j["method"] = "S_track(Omega) = S_measured(Omega) / |H(Omega)|^2 (eq 3.7) at unmasked bins only";
  j["instrument"] = std::string(response.Name());
  j["response"] = response.Formula();
  j["response_unit"] = response.SquaredUnit();
  j["response_parameters"] = response.Parameters();
  if (measured.frequency_unit == FrequencyUnit::kHertz) {
    j["from_hz"] = {{"speed_mps", div.to_omega},
                    {"rule", "Omega = f / V, S(Omega) = V S(f) (eq 3.37)"}};
  }
  j["mask_rule"] = {
      {"masked_in_measured", "bins masked by psd stay masked (bin 0)"},
      {"near_zero", "the bin nearest each zero of H and guard_bins bins either side"},
      {"water_level", "|H| / nominal gain < water_level, or > 1 / water_level, at the bin centre"},
      {"resampling", "(|H| / nominal gain)^2 G < water_level^2, G a chart's resampling gain (where divided out)"},
      {"water_level_value", options.water_level},
      {"guard_bins", options.guard_bins}};
  if (resampling) {
    j["resampling"] = {{"method", std::string(kResampleMethodNames.Name(resampling->method))},
                       {"compensated", div.compensate},
                       {"rule",
                        "S_track = S_measured / (|H|^2 G): G the chart's resampling power gain "
                        "(channel.resampling, column resampling_gain)"}};
    if (!resampling->note.empty()) j["resampling"]["note"] = resampling->note;
  }
  j["zeros_cpm"] = r.zeros_cpm;
  j["bins"] = measured.frequency.size();
  j["bins_used"] = r.bins_used;
  j["bins_masked"] = r.bins_masked;
  j["dof_surviving"] = r.dof_surviving;
  j["diagnostic_columns"] = "measured_density (the measured spectrum on the cycles/m axis), response_sq (|H|^2), "
                            "mask_reason (1 measured, 2 near a zero, 4 outside the water level, 8 resampling gain below the "
                            "water level), resampling_gain (where compensated)";
  return j;
}

}  // namespace

InversionResult Invert(const Spectrum& measured, const Response& response,
                       const InversionOptions& options, std::optional<double> speed_mps,
                       const std::optional<ResamplingResponse>& resampling) {
  options.Validate();
  if (measured.domain != SpectrumDomain::kMeasured) {
    throw InputError({.field = "spectrum.domain"},
                     "spectrum \"" + measured.name +
                         "\": expected a measured spectrum (from trackride psd), found \"" +
                         std::string(kSpectrumDomainNames.Name(measured.domain)) + "\"");
  }
  const std::size_t n = measured.frequency.size();
  Division div;
  div.to_omega = ToOmegaFactor(measured, speed_mps);
  div.limits = measured.lower.size() == n && measured.upper.size() == n;
  // A chart resampled on a distance grid: never a spectrum in Hz.
  div.compensate = options.compensate_resampling && resampling && resampling->compensate &&
                   measured.frequency_unit == FrequencyUnit::kCyclesPerMetre;
  InversionResult r = StartResult(measured, div);
  MarkBins(measured, response, options, resampling, div, r);
  MarkNearZeros(response, options, r);
  DivideOut(measured, div, r);
  r.report = InversionReport(measured, response, options, resampling, div, r);
  return r;
}

}  // namespace trackride::inversion
