// Roughness fit: A (and n, or the break frequency) of a track spectrum by the Whittle
// likelihood (thesis eq 3.32-3.33 and §3.3.4-3.3.5; docs/fit.md).
//
// Each unmasked bin k of the band is taken as S_k = S(Omega_k) * chi2_nu_k / nu_k, independent
// across bins (a Gamma likelihood). For a fixed shape S = A g(Omega) the maximum-likelihood A is
//   A_hat = sum nu_k S_k / g_k / sum nu_k                        (for equal nu: mean of S_k Omega_k^n)
// which is unbiased for any nu (unlike a least-squares line through log S_k, which is low by
// exp(psi(nu/2) - ln(nu/2)), 44 % for nu = 2), and nu_tot A_hat / A ~ chi2 with nu_tot = sum nu_k
// degrees of freedom exactly, which gives the 95 % interval.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <vector>

#include "core/roughness.h"
#include "core/spectrum.h"
#include "core/window.h"

namespace trackride::fit {

// The reading-noise floor (docs/fit.md, "Reading noise on charts").
enum class NoiseFloorMode {
  kOff,            // the law alone
  kAlways,         // A is the fit with the floor (--noise-floor on)
  kIfSignificant,  // both fitted; A is the floor's fit only where its likelihood ratio is
                   // significant at 1 % (kNoiseFloorThreshold); charts with --noise-floor auto
};

// The verdict's levels (docs/fit.md, "Verdict"): a fit whose Bonferroni-combined p-value of
// its two tests (dispersion above, shape) is below kDoubtfulLevel is doubtful, below
// kRejectedLevel rejected. Under the law a fit is doubtful or worse with probability 1 % and
// rejected with probability 0.1 % (in the null's approximations).
inline constexpr double kDoubtfulLevel = 0.01;
inline constexpr double kRejectedLevel = 0.001;
// The floor's likelihood ratio at 1 %: (chi2_0 + chi2_1) / 2 exceeds it with probability 0.01
// (chi2_1 exceeds 5.412 with probability 0.02). At 5 % (2.706) a noise-free chart takes the
// floor by chance 1 time in 20, each time with A about a quarter low: the unsafe side
// (docs/fit.md, "Reading noise on charts").
inline constexpr double kNoiseFloorThreshold = 5.411894431054093;
// The default band's top stops at a fall below the law whose Bonferroni p is below
// kContentEdgeLevel and which leaves the bins above with less than kContentEdgeRatio of the
// law's power: where a record's content ends the spectrum drops by orders of magnitude, while
// a smaller departure is the shape test's to judge.
inline constexpr double kContentEdgeLevel = 0.01;
inline constexpr double kContentEdgeRatio = 0.5;

struct FitOptions {
  RoughnessLaw law = RoughnessLaw::kPower;
  // kPower: kFixed uses `n`; kFree estimates n in [n_min, n_max]; kSelected picks the most
  // likely of {2, 3, 4}. kBroken ignores these (n = 2 below the break, 4 above).
  ExponentMode exponent_mode = ExponentMode::kFixed;
  double n = 2;       // 2, 3 or 4 (the thesis's integers)
  double n_min = 0.5;  // search range of a free n
  double n_max = 6;
  // Broken law: Omega_c fixed at break_cpm (eq 3.33: 0.2 cycles/m) or fitted inside the band.
  double break_cpm = 0.2;
  bool fit_break = false;
  // Band [cycles/m]; nullopt: every bin above 0. It must lie within the spectrum's bins.
  std::optional<std::array<double, 2>> band_cpm;
  int min_bins = 10;  // fewer unmasked bins in the band is an error
  // Variance of a sum of adjacent bins relative to independent ones (docs/fit.md): 1 for a raw
  // or untapered periodogram; 1 + 2 sum_l rho_l^2 for a tapered one (Hann: 1 + 2(4/9 + 1/36)).
  // The likelihood's dof are divided by it, widening every interval.
  double bin_variance_inflation = 1;
  // A tapered estimate's bin k holds its neighbours' power too: E S_k = (1 - 2w) S(Omega_k) +
  // w [S(Omega_k-1) + S(Omega_k+1)] in the measured domain, w = |W_1|^2 / sum |W_l|^2 of the
  // window's DFT coefficients (Hann 1/6, Hamming 0.133, rectangular 0; WindowNeighbourWeight).
  // The fit's model is the law seen so (docs/fit.md, "The window's main lobe"): without it the
  // low bins of a steep spectrum are high by about n (n + 1) w / k^2.
  double window_neighbour_weight = 0;
  // A white reading-noise floor with the law: E S_k = A Omega_k^-n + N h_k, h_k the floor's
  // shape through the instrument and the resampling (FitRoughness's noise_shape). Power law
  // with a fixed or selected n only.
  NoiseFloorMode noise_floor = NoiseFloorMode::kOff;
  // With band_cpm unset, the band's top stops where the spectrum falls below the law (the data
  // hold no roughness above: a band-limited or filtered record; docs/fit.md, "Default band").
  bool stop_at_content_edge = true;

  // Throws ValueError naming the quantity ("n", "band_cpm", ...), the allowed range and the value.
  void Validate() const;
};

// Fits `spectrum` (a track-domain spectrum in cycles/m, m^2/(cycles/m)) and judges the fit: its
// goodness of fit, verdict (quality, quality_reasons), residuals, and where the default band
// stopped (content_edge). Throws ValueError ("band_cpm") if the band lies outside the
// spectrum or holds fewer than min_bins unmasked bins, and InputError for an unusable spectrum
// (wrong unit or domain, inconsistent sizes). The result's source is left empty (the command
// fills it), and so is the plausibility (the stage's, against the references). With a noise
// floor, noise_shape holds h_k = 1 / (|H(Omega_k)|^2 G(Omega_k)) for every bin of the spectrum:
// the track-domain density of a measured-domain white floor of unit density (the fitted N is
// then in the measured unit, value_unit^2/(cycles/m)). Without a floor noise_shape is optional;
// given, it carries a window_neighbour_weight's neighbours through the instrument.
RoughnessFit FitRoughness(const Spectrum& spectrum, const FitOptions& options,
                          std::span<const double> noise_shape = {});

// Indices of the bins inside the options' band (band, unmasked, Omega > 0, dof > 0); with the
// default band the fit may stop below the last of them (RoughnessFit::content_edge).
std::vector<std::size_t> SelectBins(const Spectrum& spectrum, const FitOptions& options);

// The lateral alignment estimated from a cross-level fit as in the thesis (section 3.4:
// lateral irregularities taken as ten times the cross-level ones, so A x 100 with the same
// n): A and its interval are multiplied by `factor`, estimated = true. The interval is
// conditional on the factor, which is a judgement, not a measurement (a note says so). The
// verdict is the cross-level fit's; residuals are not copied.
// Throws ValueError ("lateral_factor") unless factor > 0; std::logic_error unless the fit is a
// measured cross-level fit.
RoughnessFit EstimateLateralFromCrossLevel(const RoughnessFit& cross_level, double factor);

inline constexpr double kThesisLateralFactor = 100;  // section 3.4, amplitudes x 10

// bin_variance_inflation for a spectrum estimated with a periodic cosine-sum window
// (CosineSumOf, core/window.h): 1 + 2 sum_l rho_l^2, with rho_l = sum_j W_j W_{j+l} / sum_j W_j^2
// the correlation of bins l apart for a locally flat spectrum, W the window's DFT coefficients
// (Hann: -1/4, 1/2, -1/4 -> 1.944; Hamming: -0.23, 0.54, -0.23 -> 1.817; rectangular: 1).
double WindowBinVarianceInflation(Window window);

// window_neighbour_weight for a periodic cosine-sum window: |W_1|^2 / (W_0^2 + 2 |W_1|^2), W the
// window's DFT coefficients (Hann: 1/16 / (3/8) = 1/6).
double WindowNeighbourWeight(Window window);

}  // namespace trackride::fit
