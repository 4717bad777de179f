// The roughness fit of a track spectrum (thesis eq 3.32-3.33) with its statistical quality:
// what fit (trackride fit) produces and the criteria and report stages read from
// "fits.json". Layout in docs/formats.md ("fits.json"); method in docs/fit.md.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel.h"
#include "core/enum_names.h"
#include "core/track.h"

namespace trackride {

// kPower:  S(Omega) = A / Omega^n                                        (eq 3.32)
// kBroken: S(Omega) = A / Omega^2 below Omega_c, A Omega_c^2 / Omega^4 above  (eq 3.33)
// Omega in cycles/m; S one-sided in m^2/(cycles/m); A in m^2 (cycles/m)^(n-1) (n = 2 for
// kBroken: A is the coefficient of the low-frequency branch).
enum class RoughnessLaw { kPower, kBroken };
inline constexpr auto kRoughnessLawNames = MakeEnumNames<RoughnessLaw>(
    {{RoughnessLaw::kPower, "power"}, {RoughnessLaw::kBroken, "broken"}});
inline std::string_view RoughnessLawName(RoughnessLaw law) { return kRoughnessLawNames.Name(law); }

// How the exponent n was obtained.
enum class ExponentMode {
  kFixed,     // given by the user (2, 3 or 4)
  kFree,      // continuous maximum-likelihood estimate
  kSelected,  // the most likely of {2, 3, 4}; A and its interval are then conditional on n
};
inline constexpr auto kExponentModeNames =
    MakeEnumNames<ExponentMode>({{ExponentMode::kFixed, "fixed"},
                                 {ExponentMode::kFree, "free"},
                                 {ExponentMode::kSelected, "selected"}});
inline std::string_view ExponentModeName(ExponentMode m) { return kExponentModeNames.Name(m); }

// The fitted spectrum, relative to A: S(Omega) / A  [(cycles/m)^-n].
double RoughnessShape(RoughnessLaw law, double n, double break_cpm, double omega_cpm);

// The Rao score test of a spectrum's shape against the fitted law (GoodnessOfFit::shape_test):
// for a change of exponent (fixed, selected n, the broken law) or for curvature (free n).
enum class ShapeTest { kSlope, kCurvature };
inline constexpr auto kShapeTestNames =
    MakeEnumNames<ShapeTest>({{ShapeTest::kSlope, "slope"}, {ShapeTest::kCurvature, "curvature"}});
// The test's name; empty for none (a fit read from a file written before the verdict existed).
inline std::string ShapeTestName(const std::optional<ShapeTest>& t) {
  return t ? std::string(kShapeTestNames.Name(*t)) : std::string();
}

// How well the fitted law describes the bins: under the model the ratios r_k = S_k / S(Omega_k)
// are chi2_nu_k / nu_k. docs/fit.md, "Goodness of fit" and "Verdict".
struct GoodnessOfFit {
  // Mean of nu_k (r_k - 1)^2 / 2 over the bins: 1 under the model (Var r_k = 2 / nu_k);
  // above 1 when the law misses structure or the bins scatter more than their dof say.
  double dispersion_index = 0;
  // Kolmogorov-Smirnov distance between u_k = F_chi2(nu_k)(nu_k r_k) and the uniform
  // distribution, and its asymptotic p-value (conservative: parameters were fitted).
  double ks_statistic = 0;
  double ks_p_value = 0;
  // Lag-1 autocorrelation of (r_k - 1) across adjacent bins: near 0 for independent bins;
  // clearly positive for a tapered (e.g. Hann) estimate, whose interval is then too narrow
  // unless bin_variance_inflation is set.
  double residual_lag1_correlation = 0;
  // Fraction of bins outside the central 90 % of chi2_nu / nu (0.10 expected).
  double fraction_outside_90 = 0;
  // The verdict's statistics. Normal scores z_k = Phi^-1(u_k) are N(0, 1) under the law;
  // Z = sum z_k^2 is c chi2_(K/c) with c = 1 + (inflation - 1)^2 / 2 for correlated bins.
  double normal_score_dispersion = 0;  // Z / K (1 under the law)
  double dispersion_correlation_factor = 1;  // c
  double dispersion_p_above = 1;  // P(Z >= observed): bins scatter more than the law allows
  double dispersion_p_below = 1;  // P(Z <= observed): bins scatter less than their dof say
  // Rao score test of the spectrum's shape against the law over the band: slope (a change of
  // exponent; fixed, selected n, the broken law) or curvature (free n); none in a fit read from
  // a file written before the verdict existed. shape_score is the standardised score (N(0, 1)
  // under the law): > 0 the spectrum rises above the law towards the top of the band
  // (curvature: bends up), < 0 it falls below it (bends down).
  std::optional<ShapeTest> shape_test;
  double shape_score = 0;
  double shape_p_value = 1;  // two-sided
  // The bin of largest |z_k|: its centre [cycles/m] and S_k / model there.
  double largest_departure_cpm = 0;
  double largest_departure_ratio = 1;
  // Bonferroni over the two tests: min(1, 2 min(dispersion_p_above, shape_p_value)).
  double verdict_p_value = 1;
};

// One bin of a fit: the spectrum, the fitted model and their ratio (residuals.csv).
struct FitBin {
  double omega_cpm = 0;
  double density = 0;     // S_k [m^2/(cycles/m)]
  double dof = 0;         // nu_k of the spectrum
  double model = 0;       // fitted E S_k: law + floor [m^2/(cycles/m)]
  double law = 0;         // the law's part A g(Omega_k)
  double floor = 0;       // the reading-noise floor's part N h_k (0 without one)
  double ratio = 0;       // S_k / model
  double normal_score = 0;  // z_k
};

// Which rule chose whether A is the fit with the reading-noise floor: always (the fit's
// --noise-floor on), or where the floor is significant.
enum class NoiseFloorTestRule { kOn, kAuto };
inline constexpr auto kNoiseFloorTestRuleNames = MakeEnumNames<NoiseFloorTestRule>(
    {{NoiseFloorTestRule::kOn, "on"}, {NoiseFloorTestRule::kAuto, "auto"}});

// The reading-noise floor (docs/fit.md, "Reading noise on charts"): the fit with the floor and
// the fit without it, and which of them A is.
struct NoiseFloorTest {
  bool used = false;      // A, its interval and the model are the fit with the floor
  NoiseFloorTestRule rule = NoiseFloorTestRule::kAuto;  // on: always used; auto: where significant
  double density = 0;     // N of the fit with the floor [unit], white in the measured domain
  std::string unit;       // e.g. "rad^2/(cycles/m)"
  double share_top = 0;   // N h / model at the highest bin, in the fit with the floor (0..1)
  // 2 (l(A, N) - l(A, 0)); null distribution (chi2_0 + chi2_1) / 2 (N = 0 on the boundary).
  double likelihood_ratio = 0;
  double threshold = 0;  // the ratio at which "auto" uses the floor (1 %: 5.412)
  double n_with = 2, a_with = 0;
  std::array<double, 2> a_ci95_with{0, 0};
  double n_without = 2, a_without = 0;
  std::array<double, 2> a_ci95_without{0, 0};
};

// Where the default band's top stopped (docs/fit.md, "Default band"): above `top_cpm` the
// spectrum falls below the law fitted under it by `tail_ratio`.
struct ContentEdge {
  bool applied = false;     // the default band was cut here (false: found, band as requested)
  double top_cpm = 0;       // last bin kept
  double next_cpm = 0;      // first bin above it
  double tail_ratio = 0;    // A of the bins above / A of the bins below (same shape)
  double p_value = 0;       // one-sided F test, Bonferroni over the cuts scanned
};

// A comparison of a fit with a reference track, as the ratio of roughness coefficients.
// The reference is reduced to the fit's law over the fit's bins: A_ref = weighted mean of
// S_ref(Omega_k) / shape(Omega_k) (the fit's own estimator applied to the reference curve);
// comparable only if S_ref / shape varies by at most a stated factor over the bins.
struct ReferenceComparison {
  std::string id;        // e.g. "thesis-cross-level-newly-laid"
  std::string label;     // human text
  std::string citation;  // where the value comes from
  std::string file;      // reference data file name (data/references/...)
  bool confirmed = true;  // false: value recalled, not read from a primary source
  bool estimate = false;  // the reference value is itself an estimate (e.g. thesis lateral)
  bool comparable = false;
  std::string reason;      // why not comparable (empty if comparable)
  double shape_spread = 0;  // max/min of S_ref / shape over the bins
  double a_reference = 0;   // [same unit as the fit's A]; 0 if not comparable
  double ratio = 0;         // A_fit / A_reference; 0 if not comparable
};

// The fit's verdict on itself, from its goodness-of-fit statistics (docs/fit.md, "Verdict"):
// kGood, the law describes the bins; kDoubtful, the statistics are unlikely under the law;
// kRejected, the law does not describe the bins and A must not be used as if it were fine.
enum class FitQuality { kGood, kDoubtful, kRejected };
inline constexpr auto kFitQualityNames =
    MakeEnumNames<FitQuality>({{FitQuality::kGood, "good"},
                               {FitQuality::kDoubtful, "doubtful"},
                               {FitQuality::kRejected, "rejected"}});
inline std::string_view FitQualityName(FitQuality q) { return kFitQualityNames.Name(q); }

struct RoughnessFit {
  Quantity quantity = Quantity::kCrossLevel;
  std::string channel;  // channel name of the spectrum fitted (or of the cross-level source)
  std::string source;   // spectrum artefact file it was fitted from, relative to the input
  // true when the entry was not fitted from a measurement of its own quantity (lateral
  // alignment estimated from cross-level, thesis section 3.4).
  bool estimated = false;
  std::string estimated_from;       // e.g. "cross_level" (empty unless estimated)
  double estimate_factor = 0;       // A multiplier applied (100 in the thesis); 0 unless estimated

  RoughnessLaw law = RoughnessLaw::kPower;
  std::string method;  // e.g. "whittle_ml"; docs/fit.md
  ExponentMode exponent_mode = ExponentMode::kFixed;
  double n = 2;                                 // exponent (2 for kBroken)
  std::optional<std::array<double, 2>> n_ci95;  // profile-likelihood interval (kFree only)
  double a = 0;                                 // [m^2 (cycles/m)^(n-1)]
  std::array<double, 2> a_ci95{0, 0};
  std::string a_ci_method;  // "exact_chi2_pooled_dof" | "profile_likelihood" | ...
  std::optional<double> break_cpm;              // Omega_c (kBroken)
  std::optional<std::array<double, 2>> break_ci95;  // if fitted
  bool break_fitted = false;

  std::array<double, 2> band_cpm{0, 0};  // requested band [cycles/m]
  std::array<double, 2> bins_cpm{0, 0};  // lowest and highest bin centre used [cycles/m]
  std::int64_t bins = 0;                 // unmasked bins used
  double dof = 0;                        // sum of the bins' degrees of freedom
  double bin_variance_inflation = 1;     // pooled dof = dof / this (docs/fit.md)
  double log_likelihood = 0;             // Whittle log-likelihood at the estimate (no constant)
  // A white reading-noise floor fitted with the law (docs/fit.md, "Reading noise on charts"):
  // the model is A g(Omega) + N h(Omega) with h = 1 / (|H|^2 G) the floor's shape through the
  // instrument and the resampling; N is the floor's density in the measured domain. Set where
  // it was tried (charts with --noise-floor auto, every spectrum with on): both fits, and
  // which of them A is.
  std::optional<NoiseFloorTest> noise_floor;
  // The default band's top, where it stopped short of the spectrum's last bin.
  std::optional<ContentEdge> content_edge;
  // Selection among {2, 3, 4}: log-likelihood of each (kSelected; empty otherwise).
  std::vector<std::pair<int, double>> candidate_log_likelihood;

  GoodnessOfFit goodness;
  // Set by the fit from `goodness` (docs/fit.md, "Verdict"); the default is the safe side for a
  // fit nobody judged.
  FitQuality quality = FitQuality::kDoubtful;
  std::vector<std::string> quality_reasons;  // plain words: which statistic, likely causes
  // false: A lies further from every reference spectrum the project holds than the documented
  // factor (docs/fit.md, "Plausibility"), e.g. a unit slip; plausibility_note says which.
  bool plausible = true;
  std::string plausibility_note;
  // The fitted spectrum against each reference of its quantity over the fit's bins (geometric
  // mean of S_fit / S_ref: A / A_ref for the same law), and the factor beyond the range of all
  // of them that makes a fit implausible (0: not assessed, e.g. no reference).
  std::vector<std::pair<std::string, double>> reference_band_ratios;
  double plausibility_factor = 0;
  std::vector<ReferenceComparison> comparisons;
  std::vector<std::string> notes;  // caveats that travel with the number
  // The bins fitted (not in fits.json: written to residuals.csv; empty for an estimate).
  std::vector<FitBin> residuals;

  // "m^2 (cycles/m)^1" style unit of A for this n.
  std::string AUnit() const;
  // A few lines for people (numbers to 4 significant digits, units attached): quantity, A
  // (95 % CI), n, verdict; band, bins, dof, goodness; the noise floor with the other fit; the
  // comparable references as "1.05x <label>".
  std::string BriefReport() const;
};

// The fit stage's artefact "fits.json".
struct FitsArtefact {
  SurveyInfo survey;
  std::vector<RoughnessFit> fits;
  std::vector<std::string> warnings;
  Json provenance;  // ToJson(Provenance)
  std::string write_id;  // the write of the folder it is in (OutputFolder::write_id)
};

inline constexpr char kFitsFileName[] = "fits.json";
inline constexpr char kResidualsFileName[] = "residuals.csv";

Json ToJson(const RoughnessFit& f);
RoughnessFit RoughnessFitFromJson(const Json& j, const std::string& file);
// Writes "<dir>/fits.json" and its "residuals.csv" (one row per fitted bin of each fit that has
// residuals) atomically (reproducible bytes); returns the JSON's file name.
std::string WriteFitsArtefact(const std::filesystem::path& dir, const FitsArtefact& a);
// Reads a fits.json and its residuals.csv (when it names one; ForeignFileError if the CSV's
// SHA-256 is not the one it carries); numbers read back bit-identical. Throws InputError
// naming the field.
FitsArtefact ReadFitsArtefact(const std::filesystem::path& json_path);

}  // namespace trackride
