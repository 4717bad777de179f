// The comparison of a fit with the reference track spectra (core/reference_spectra.h) as a
// ratio of roughness coefficients (docs/fit.md "References"), and its magnitude check.
#pragma once

#include <span>
#include <vector>

#include "core/reference_spectra.h"
#include "core/roughness.h"

namespace trackride::fit {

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
