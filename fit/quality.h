// The fit's judgement of itself (docs/fit.md, "Goodness of fit", "Verdict", "Default band"):
// the goodness-of-fit statistics of the bins against the fitted model, the verdict with its
// reasons in plain words, and the scan for the top of the data's content.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/roughness.h"

namespace trackride::fit {

// The bins of a fit with their fitted model, and what the test of shape needs.
struct JudgedBins {
  std::vector<double> omega;   // [cycles/m]
  std::vector<double> s;       // S_k [m^2/(cycles/m)]
  std::vector<double> nu_raw;  // the spectrum's dof of each bin
  std::vector<double> nu;      // the likelihood's dof: nu_raw / inflation
  std::vector<double> model;   // fitted E S_k
  double inflation = 1;        // bin_variance_inflation
  // d ln model_k / d psi for every fitted parameter psi (ln A, and n, ln N or ln Omega_c where
  // fitted), and the direction the shape test looks in (d ln model_k / d n for a slope).
  std::vector<std::vector<double>> nuisance;
  std::vector<double> shape_direction;
  ShapeTest shape_test = ShapeTest::kSlope;
};

// Statistics of r_k = S_k / model_k (core/roughness.h, GoodnessOfFit):
// - z_k = Phi^-1(F_chi2(nu_k)(nu_k r_k)), the bins' normal scores, N(0, 1) under the law;
//   Z = sum z_k^2 is chi2_K for independent bins. Adjacent bins of a tapered estimate correlate:
//   corr(r_k, r_k+1) = rho^2 with 1 + 2 rho^2 = inflation in a one-lag model, so corr(z_k^2,
//   z_k+1^2) = rho^4 and Var Z = 2 K (1 + 2 rho^4) = 2 K c, c = 1 + (inflation - 1)^2 / 2 (Hann:
//   1.446, against 1.397 from both of its lags: the one-lag model errs on the wide side);
//   Z / c is taken as chi2_(K / c) (same mean and variance).
// - the Rao score test of shape_direction after projecting out the nuisance directions
//   (weights nu_k / 2): U = sum (nu_k / 2)(r_k - 1) x_k, Var U = sum (nu_k / 2) x_k^2 with the
//   likelihood's dof (which hold the bins' correlation), U / sqrt(Var U) ~ N(0, 1).
GoodnessOfFit Goodness(const JudgedBins& b, std::vector<double>* normal_scores = nullptr);

// What the estimate itself says about A's identification, for the verdict.
struct Identification {
  bool floor_dominates = false;  // the floor's theta at its upper bound: A not identified
  bool n_at_range_edge = false;  // free n at --n-range's edge
  bool break_at_band_edge = false;
};

// The verdict from f.goodness (and a content edge found inside an explicit band): quality and
// quality_reasons, each reason naming the statistic, its likely causes and where to look;
// notes for scatter below the dof's (not a reason to doubt A) and a lone KS departure.
void Judge(RoughnessFit& f, const Identification& id);

// The scan for where the spectrum falls below the law at the top of the band. For each cut
// with at least min_bins bins below it, A is estimated separately below and above for the
// fitted shape g_k (likelihood dof nu_k); the cut of the largest likelihood ratio with the bins
// above lower is taken, and tested one-sided by A_above / A_below ~ F(sum nu above, sum nu
// below) (exact for independent bins and a fixed shape), Bonferroni over the cuts scanned.
// The top then comes down past every bin that is itself below the law of the bins under it at
// 1 % (chi2 of its own dof nu_raw): the bins just above a record's content hold the window's
// leakage, a fraction of the law. nullopt if no cut has the bins above lower.
std::optional<ContentEdge> FindContentEdge(std::span<const double> omega, std::span<const double> s,
                                           std::span<const double> nu, std::span<const double> nu_raw,
                                           std::span<const double> g, int min_bins);

}  // namespace trackride::fit
