// Reference track spectra (data/references/*.toml, each value cited) and the comparison of
// a fit with them as a ratio of roughness coefficients (docs/fit.md "References").
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/enum_names.h"
#include "core/roughness.h"

namespace trackride::fit {

enum class ReferenceForm {
  kPower,       // S(Omega) = a / Omega^n, Omega in cycles/m, a in m^2 (cycles/m)^(n-1)
  // US FRA (Hamid et al. 1983) profile/alignment form, given in the source's units
  // (Omega in rad/m, S in cm^2/(rad/m)): S_rad(w) = k A w_c^2 / [w^2 (w^2 + w_c^2)], A in
  // cm^2 rad/m, w_c in rad/m. Converted to trackride's convention by
  //   S(Omega) = 2 pi * 1e-4 * S_rad(2 pi Omega)  [m^2/(cycles/m)], one-sided.
  kFraProfile,
};
inline constexpr auto kReferenceFormNames = MakeEnumNames<ReferenceForm>(
    {{ReferenceForm::kPower, "power"}, {ReferenceForm::kFraProfile, "fra_profile"}});

struct ReferenceSpectrum {
  std::string id;        // unique, e.g. "thesis-cross-level-newly-laid"
  std::string label;
  Quantity quantity = Quantity::kCrossLevel;
  ReferenceForm form = ReferenceForm::kPower;
  double n = 0, a = 0;                        // kPower
  double fra_k = 0, fra_a = 0, fra_wc = 0;    // kFraProfile, source units
  std::string citation;
  bool confirmed = true;  // false: recalled, not read from a primary source
  bool estimate = false;  // the value is itself an estimate in its source
  std::string file;       // data file name it was read from

  // One-sided density at Omega [m^2/(cycles/m)], Omega in cycles/m (> 0).
  double DensityAt(double omega_cpm) const;
};

struct ReferenceSet {
  std::vector<ReferenceSpectrum> spectra;
  std::vector<InputFile> files;  // name (relative to the folder) and SHA-256, for provenance
};

// Reads every "*.toml" of `dir` in name order (core/toml_reader.h). Throws InputError with file,
// line and key for a malformed file, a key the format does not have, an unknown quantity or
// form, a missing citation, a unit string of A that does not match n, or a repeated id.
ReferenceSet LoadReferences(const std::filesystem::path& dir);

// The data's references/ (core/data_dir.h).
std::filesystem::path DefaultReferenceDir();

// Compares `fit` with every reference of the same quantity: the reference reduced to the
// fit's law over the fit's bins (omega_cpm, weights nu_k) by the fit's own estimator,
//   A_ref = sum nu_k S_ref(Omega_k) / shape(Omega_k) / sum nu_k,   ratio = A_fit / A_ref,
// comparable only if max/min of S_ref / shape over the bins is at most `max_spread` (the
// reference is then that law, within a factor sqrt(max_spread) either way, over the band).
std::vector<ReferenceComparison> CompareWithReferences(const RoughnessFit& fit,
                                                       std::span<const double> omega_cpm,
                                                       std::span<const double> weights,
                                                       const ReferenceSet& references,
                                                       double max_spread = 2);

// The magnitude check (docs/fit.md, "Plausibility"). For each reference of the fit's quantity,
// R = exp(mean over the bins of ln(S_fit(Omega_k) / S_ref(Omega_k))), S_fit the fitted law
// (A / A_ref when the reference is of the fit's law). The fit is implausible when every R lies
// beyond kPlausibilityFactor on the same side (A more than 10 times rougher than the roughest
// reference, or smoother than the smoothest by that much): then plausible = false and the
// note names the usual unit slips for the instrument with their factors in A (a slip by k in
// amplitude is k^2 in A), those that would explain the fit first. Sets reference_band_ratios
// and plausibility_factor (0 where no reference is of the fit's quantity: not assessed).
inline constexpr double kPlausibilityFactor = 10;
void AssessPlausibility(RoughnessFit& fit, std::span<const double> omega_cpm, const ReferenceSet& references,
                        Instrument instrument);

}  // namespace trackride::fit
