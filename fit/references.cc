#include "fit/references.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/units.h"

namespace trackride::fit {

std::vector<ReferenceComparison> CompareWithReferences(const RoughnessFit& fit,
                                                       std::span<const double> omega_cpm,
                                                       std::span<const double> weights,
                                                       const ReferenceSet& references, double max_spread) {
  std::vector<ReferenceComparison> out;
  for (const ReferenceSpectrum& r : references.spectra) {
    if (r.quantity != fit.quantity) continue;
    ReferenceComparison c;
    c.id = r.id;
    c.label = r.label;
    c.citation = r.citation;
    c.file = r.file;
    c.confirmed = r.confirmed;
    c.estimate = r.estimate;
    double num = 0, den = 0, lo = INFINITY, hi = 0;
    for (std::size_t k = 0; k < omega_cpm.size(); ++k) {
      const double ratio =
          r.DensityAt(omega_cpm[k]) / RoughnessShape(fit.law, fit.n, fit.break_cpm.value_or(0), omega_cpm[k]);
      num += weights[k] * ratio;
      den += weights[k];
      lo = std::min(lo, ratio);
      hi = std::max(hi, ratio);
    }
    c.shape_spread = hi / lo;
    if (omega_cpm.empty() || !(den > 0)) {
      c.reason = "no bins";
    } else if (!(c.shape_spread <= max_spread)) {
      c.reason = "the reference's shape departs from the fitted law by a factor " + FormatDouble(c.shape_spread) +
                 " over the bins (allowed " + FormatDouble(max_spread) + "): different n or band";
    } else {
      c.comparable = true;
      c.a_reference = num / den;
      c.ratio = fit.a / c.a_reference;
    }
    out.push_back(std::move(c));
  }
  return out;
}

namespace {

// A unit slip in the reading: readings in `large` declared as `small` make every amplitude k
// times too small (A k^2 too small); the other way round, k^2 too large.
struct UnitSlip {
  const char* small;
  const char* large;
  double k;
  std::vector<Instrument> instruments;
};

const std::vector<UnitSlip>& UnitSlips() {
  static const std::vector<UnitSlip> slips = {
      {"mrad", "deg", 1000 * kPi / 180, {Instrument::kTilt, Instrument::kGradient}},
      {"mrad", "rad", 1000, {Instrument::kTilt, Instrument::kGradient}},
      {"mm", "m", 1000, {Instrument::kMidChord, Instrument::kDirect}},
      {"ft", "m", 1 / 0.3048, {Instrument::kMidChord, Instrument::kDirect}},
      {"m/s2", "g", 9.80665, {Instrument::kAxleAccelerometer}},
  };
  return slips;
}

std::string People(double v) { return RoundForPeople(v); }

}  // namespace

void AssessPlausibility(RoughnessFit& fit, std::span<const double> omega_cpm, const ReferenceSet& references,
                        Instrument instrument) {
  fit.reference_band_ratios.clear();
  fit.plausible = true;
  fit.plausibility_note.clear();
  fit.plausibility_factor = 0;
  if (omega_cpm.empty()) return;
  const ReferenceSpectrum* smoothest = nullptr;
  const ReferenceSpectrum* roughest = nullptr;
  double lo = INFINITY, hi = 0;
  for (const ReferenceSpectrum& r : references.spectra) {
    if (r.quantity != fit.quantity) continue;
    double mean_log = 0;
    for (double om : omega_cpm) {
      mean_log += std::log(fit.a * RoughnessShape(fit.law, fit.n, fit.break_cpm.value_or(0), om) / r.DensityAt(om));
    }
    const double ratio = std::exp(mean_log / static_cast<double>(omega_cpm.size()));
    fit.reference_band_ratios.emplace_back(r.id, ratio);
    if (ratio < lo) lo = ratio, roughest = &r;
    if (ratio > hi) hi = ratio, smoothest = &r;
  }
  if (fit.reference_band_ratios.empty()) {
    fit.plausibility_note = "no reference spectrum of " + std::string(QuantityName(fit.quantity)) +
                            " is held: the magnitude is not checked";
    return;
  }
  fit.plausibility_factor = kPlausibilityFactor;
  // A correction c of A (c = k^2 or 1 / k^2) makes the fit plausible if some ratio then lies
  // within the factor or the ratios straddle 1.
  const auto plausible_after = [&](double c) { return !(lo * c > kPlausibilityFactor || hi * c < 1 / kPlausibilityFactor); };
  if (plausible_after(1)) return;
  fit.plausible = false;
  const bool too_smooth = hi < 1 / kPlausibilityFactor;
  const ReferenceSpectrum& nearest = too_smooth ? *smoothest : *roughest;
  const double ratio = too_smooth ? hi : lo;
  std::string note = "A = " + People(fit.a) + " " + fit.AUnit() + ": the fitted spectrum is " + People(ratio) + " x " +
                     nearest.label + " over the fit's bins, the nearest reference held, so " +
                     (too_smooth ? "smoother" : "rougher") + " than every reference spectrum by more than a factor " +
                     People(kPlausibilityFactor) + " (docs/fit.md, \"Plausibility\"). A unit slip by k in the readings is k^2 in A: ";
  std::vector<std::string> explains, others;
  for (const UnitSlip& u : UnitSlips()) {
    const double k2 = u.k * u.k;
    const std::string wrong = too_smooth ? std::string("readings in ") + u.large + " declared as " + u.small
                                         : std::string("readings in ") + u.small + " declared as " + u.large;
    const std::string text = u.small + std::string(" <-> ") + u.large + " " + People(u.k) + " (" + People(k2) + " in A)";
    const bool relevant = std::find(u.instruments.begin(), u.instruments.end(), instrument) != u.instruments.end();
    if (relevant && plausible_after(too_smooth ? k2 : 1 / k2)) {
      explains.push_back(wrong + " (A " + People(k2) + " x too " + (too_smooth ? "small" : "large") + ")");
    }
    others.push_back(text);
  }
  for (std::size_t i = 0; i < others.size(); ++i) note += (i ? ", " : "") + others[i];
  note += "; a slip by k in the distance unit changes A by k^(n-1).";
  if (!explains.empty()) {
    note += " For this " + std::string(InstrumentName(instrument)) + " record, ";
    for (std::size_t i = 0; i < explains.size(); ++i) note += (i ? " or " : "") + explains[i];
    note += " would explain it (the units of y in survey.toml).";
  } else {
    note += " No single slip of the " + std::string(InstrumentName(instrument)) +
            " record's units explains it: check the units in survey.toml, the gauge and the instrument geometry.";
  }
  fit.plausibility_note = note;
}

}  // namespace trackride::fit
