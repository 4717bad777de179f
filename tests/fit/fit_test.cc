// Statistical behaviour of the roughness fit on synthetic Gaussian records with a known
// spectrum (tests/fit/synthetic.h). Every tolerance is derived in a comment from the
// sampling distribution of the estimate; none is tuned.
#include "fit/fit.h"

#include <gtest/gtest.h>

#include <boost/math/special_functions/digamma.hpp>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "tests/fit/synthetic.h"

namespace trackride::fit {
namespace {

using testing::GaussianRecord;
using testing::kHannBinVarianceInflation;
using testing::Periodogram;
using testing::Welch;

// The thesis's chart sampling (eq 3.34): N = 256, dx = 0.36 m, 92.16 m sample.
constexpr std::size_t kChartN = 256;
constexpr double kChartDx = 0.36;
constexpr double kChartDOmega = 1.0 / (kChartN * kChartDx);
// Newly laid mine track cross-level (section 3.3.4): A = 3e-8 m^2 (cycles/m)^1, n = 2.
constexpr double kA2 = 3e-8;

FitOptions ChartBand() {
  FitOptions o;
  // Bins 1 .. 127: the interior bins, each exactly S chi2_2 / 2 (the Nyquist bin is left out:
  // the generator puts no power there).
  o.band_cpm = std::array<double, 2>{1 * kChartDOmega, 127 * kChartDOmega};
  return o;
}

TEST(WhittleFit, FixedNIsUnbiasedAndItsIntervalCoversOver200SinglePeriodograms) {
  const auto s = [](double om) { return kA2 / (om * om); };
  const FitOptions o = ChartBand();
  double sum_ratio = 0;
  int covered = 0;
  const int seeds = 200;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Spectrum sp = Periodogram(GaussianRecord(s, kChartN, kChartDx, seed), kChartDx,
                                    Quantity::kCrossLevel);
    const RoughnessFit f = FitRoughness(sp, o);
    ASSERT_EQ(f.bins, 127);
    ASSERT_DOUBLE_EQ(f.dof, 254);
    sum_ratio += f.a / kA2;
    if (f.a_ci95[0] <= kA2 && kA2 <= f.a_ci95[1]) ++covered;
  }
  // A_hat / A = chi2_254 / 254 exactly: mean 1, sd sqrt(2/254) = 0.0887 per seed, so the mean of
  // 200 seeds has sd 0.0887 / sqrt(200) = 0.0063; the 5 % window is 8 sd wide each way.
  EXPECT_NEAR(sum_ratio / seeds, 1.0, 0.05);
  // The interval is exact, so covered ~ Binomial(200, 0.95): mean 190, sd 3.08. The accepted
  // 91-99 % window is 182 .. 198 seeds, -2.6 / +2.6 sd: P(outside) = P(<= 181) + P(>= 199)
  // ~ 0.003 + 0.0004 for a correct interval.
  EXPECT_GE(covered, 182);
  EXPECT_LE(covered, 198);
}

TEST(WhittleFit, LogLeastSquaresOfRawOrdinatesIsLowByEulersConstant) {
  // Checks the synthetic data (and the bias argument of docs/fit.md) independently of the fit: for
  // nu = 2, E ln(S_k / S) = psi(1) - ln 1 = -0.5772, so a log fit gives A 44 % low.
  const auto s = [](double om) { return kA2 / (om * om); };
  double sum_log = 0;
  const int seeds = 200;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Spectrum sp = Periodogram(GaussianRecord(s, kChartN, kChartDx, seed), kChartDx,
                                    Quantity::kCrossLevel);
    double mean_log = 0;
    for (std::size_t k = 1; k <= 127; ++k) mean_log += std::log(sp.density[k] / s(sp.frequency[k]));
    sum_log += mean_log / 127;
  }
  // ln(chi2_2 / 2) has sd pi / sqrt(6) = 1.283; mean of 127 bins x 200 seeds: sd 1.283 /
  // sqrt(25400) = 0.0080. Tolerance 0.04 = 5 sd.
  EXPECT_NEAR(sum_log / seeds, boost::math::digamma(1.0), 0.04);
  EXPECT_NEAR(std::exp(boost::math::digamma(1.0)), 0.5615, 1e-4);  // "44 % low"
}

// A long survey run: 2^17 samples at 0.36 m (47 km), Hann segments of 1024 overlapping by half.
constexpr std::size_t kLongN = std::size_t{1} << 17;
constexpr std::size_t kSegment = 1024;
// The process has no power below 0.005 cycles/m, so that leakage of the very long waves into
// the Hann segments (sidelobes falling as the 6th power of the offset) is negligible in the
// band; the band starts at 0.03 cycles/m (bin 11 of a segment), where the Hann main lobe's
// curvature bias on a 1/Omega^2 spectrum is about n(n+1)/2 * (1/3) / k^2 < 1 %.
constexpr double kLowCut = 0.005;

FitOptions WelchBand() {
  FitOptions o;
  o.band_cpm = std::array<double, 2>{0.03, 1.0};
  o.bin_variance_inflation = kHannBinVarianceInflation;
  return o;
}

TEST(WhittleFit, FreeNRecoversExponentAndAFromALongWelchRecord) {
  const auto s = [](double om) { return om < kLowCut ? 0.0 : kA2 / (om * om); };
  const Spectrum sp = Welch(GaussianRecord(s, kLongN, kChartDx, 7), kChartDx, kSegment,
                            Quantity::kCrossLevel);
  FitOptions o = WelchBand();
  o.exponent_mode = ExponentMode::kFree;
  const RoughnessFit f = FitRoughness(sp, o);
  // 357 bins of nu = 2 * 255 / (1 + 2 (254/255) / 36) = 483 (255 segments, Hann overlap
  // correlation 1/6), divided by the Hann inflation 1.944: nu_eff = 249. Var(n_hat) =
  // 2 / sum nu_eff (ln Omega_k - mean)^2 = 2 / (249 * 357 * 0.600): sd(n) = 0.0061; the +-0.05
  // window is 8 sd, which also absorbs the < 0.01 window bias of the band.
  EXPECT_NEAR(f.n, 2.0, 0.05);
  ASSERT_TRUE(f.n_ci95.has_value());
  EXPECT_LE((*f.n_ci95)[0], 2.0);
  EXPECT_GE((*f.n_ci95)[1], 2.0);
  EXPECT_LE(f.a_ci95[0], kA2);
  EXPECT_GE(f.a_ci95[1], kA2);
  EXPECT_EQ(f.method, "whittle_ml_free_n");

  o.exponent_mode = ExponentMode::kFixed;
  o.n = 2;
  const RoughnessFit g = FitRoughness(sp, o);
  EXPECT_LE(g.a_ci95[0], kA2);
  EXPECT_GE(g.a_ci95[1], kA2);
  // The goodness of fit reads the model as adequate: the dispersion index is a mean of 357
  // terms nu (r - 1)^2 / 2 of mean 1 and sd ~ sqrt(2) (nu large: r - 1 near normal), inflated
  // ~1.4x in sd by the bin correlation: sd of the mean ~ 0.1; 0.5 .. 1.5 is 5 sd.
  EXPECT_GT(g.goodness.dispersion_index, 0.5);
  EXPECT_LT(g.goodness.dispersion_index, 1.5);
}

TEST(BrokenLaw, RecoversTheBreakFrequencyOfASyntheticBrokenSpectrum) {
  const double a = 2e-7, wc = 0.2;  // eq 3.33, thesis's Omega_c
  const auto s = [&](double om) {
    if (om < kLowCut) return 0.0;
    return om <= wc ? a / (om * om) : a * wc * wc / std::pow(om, 4);
  };
  const Spectrum sp = Welch(GaussianRecord(s, kLongN, kChartDx, 11), kChartDx, kSegment,
                            Quantity::kVerticalProfile);
  FitOptions o = WelchBand();
  o.law = RoughnessLaw::kBroken;
  o.fit_break = true;
  const RoughnessFit f = FitRoughness(sp, o);
  ASSERT_TRUE(f.break_cpm && f.break_ci95);
  // Fisher information for ln Omega_c (d ln S / d ln Omega_c = 2 above the break, 0 below) with A
  // free: Var = (2 / nu_eff) K / (4 K_below K_above); K_below = 62, K_above = 295, nu_eff = 249:
  // sd(ln Omega_c) = 0.0063. The 5 % window is 8 sd.
  EXPECT_NEAR(*f.break_cpm / wc, 1.0, 0.05);
  EXPECT_LE((*f.break_ci95)[0], wc);
  EXPECT_GE((*f.break_ci95)[1], wc);
  EXPECT_LE(f.a_ci95[0], a);
  EXPECT_GE(f.a_ci95[1], a);

  // With the break fixed at the truth, A's exact interval covers it too.
  o.fit_break = false;
  o.break_cpm = wc;
  const RoughnessFit g = FitRoughness(sp, o);
  EXPECT_LE(g.a_ci95[0], a);
  EXPECT_GE(g.a_ci95[1], a);
}

TEST(ExponentSelection, PicksFourForAVerticalProfileSpectrum) {
  // Newly laid vertical profile, section 3.3.5: A = 2e-8 m^2 (cycles/m)^3, n = 4.
  const auto s = [](double om) { return 2e-8 / std::pow(om, 4); };
  const Spectrum sp = Periodogram(GaussianRecord(s, kChartN, kChartDx, 3), kChartDx,
                                  Quantity::kVerticalProfile);
  FitOptions o = ChartBand();
  o.exponent_mode = ExponentMode::kSelected;
  const RoughnessFit f = FitRoughness(sp, o);
  EXPECT_EQ(f.n, 4);
  ASSERT_EQ(f.candidate_log_likelihood.size(), 3u);
  // The likelihood ratio against n = 3 is decisive: for the wrong exponent the ratios S_k/S
  // trend by a factor 127 across the band; the deficit is many tens of log units.
  EXPECT_GT(f.candidate_log_likelihood[2].second - f.candidate_log_likelihood[1].second, 20);
  EXPECT_EQ(f.AUnit(), "m^2 (cycles/m)^3");
}

TEST(WhittleFit, IgnoresMaskedBins) {
  const auto s = [](double om) { return kA2 / (om * om); };
  Spectrum sp = Periodogram(GaussianRecord(s, kChartN, kChartDx, 5), kChartDx, Quantity::kCrossLevel);
  const RoughnessFit clean = FitRoughness(sp, ChartBand());
  // Masking the bins at k = 10, 20, ... and putting nonsense in them: the fit must equal the
  // fit of the remaining bins alone, which we compute by hand (mean of S_k Omega_k^2).
  double sum = 0;
  int used = 0;
  for (std::size_t k = 1; k <= 127; ++k) {
    if (k % 10 == 0) {
      sp.masked[k] = 1;
      sp.density[k] = 1e6;
    } else {
      sum += sp.density[k] * sp.frequency[k] * sp.frequency[k];
      ++used;
    }
  }
  const RoughnessFit f = FitRoughness(sp, ChartBand());
  EXPECT_EQ(f.bins, used);
  EXPECT_NEAR(f.a / (sum / used), 1.0, 1e-12);
  EXPECT_NE(f.a, clean.a);
}

TEST(FitOptions, RejectsAnExponentOtherThanTwoThreeOrFour) {
  FitOptions o;
  o.n = 5;
  try {
    o.Validate();
    FAIL() << "expected OptionError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "n");
    EXPECT_NE(std::string(e.what()).find("2, 3 or 4"), std::string::npos);
  }
}

TEST(FitOptions, RejectsABandOutsideTheSpectrum) {
  const auto s = [](double om) { return kA2 / (om * om); };
  const Spectrum sp = Periodogram(GaussianRecord(s, kChartN, kChartDx, 1), kChartDx, Quantity::kCrossLevel);
  FitOptions o;
  o.band_cpm = std::array<double, 2>{0.05, 5.0};  // Nyquist is 1.389 cycles/m
  try {
    FitRoughness(sp, o);
    FAIL() << "expected OptionError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "band_cpm");
    EXPECT_NE(std::string(e.what()).find("outside"), std::string::npos);
  }
}

TEST(FitOptions, RejectsABandWithTooFewUnmaskedBins) {
  const auto s = [](double om) { return kA2 / (om * om); };
  const Spectrum sp = Periodogram(GaussianRecord(s, kChartN, kChartDx, 1), kChartDx, Quantity::kCrossLevel);
  FitOptions o;
  o.band_cpm = std::array<double, 2>{0.1, 0.15};  // 5 bins of 0.0109 cycles/m
  o.min_bins = 10;
  try {
    FitRoughness(sp, o);
    FAIL() << "expected OptionError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "band_cpm");
    EXPECT_NE(std::string(e.what()).find("at least 10"), std::string::npos);
  }
}

TEST(LateralEstimate, DoesNotCarryTheCrossLevelChartsNoiseFloor) {
  RoughnessFit cl;
  cl.quantity = Quantity::kCrossLevel;
  cl.a = 3e-8;
  cl.a_ci95 = {2e-8, 4e-8};
  cl.noise_floor = NoiseFloorTest{.used = true, .density = 1e-9, .unit = "rad^2/(cycles/m)", .share_top = 0.5};
  const RoughnessFit lat = EstimateLateralFromCrossLevel(cl, 100);
  EXPECT_FALSE(lat.noise_floor.has_value());
  EXPECT_DOUBLE_EQ(lat.a, 3e-6);
}

TEST(LateralEstimate, IsAHundredTimesCrossLevelAndMarkedEstimated) {
  const auto s = [](double om) { return kA2 / (om * om); };
  const Spectrum sp = Periodogram(GaussianRecord(s, kChartN, kChartDx, 2), kChartDx, Quantity::kCrossLevel);
  const RoughnessFit cl = FitRoughness(sp, ChartBand());
  const RoughnessFit lat = EstimateLateralFromCrossLevel(cl, kThesisLateralFactor);
  EXPECT_EQ(lat.quantity, Quantity::kLateralAlignment);
  EXPECT_TRUE(lat.estimated);
  EXPECT_EQ(lat.estimated_from, "cross_level");
  EXPECT_DOUBLE_EQ(lat.a, 100 * cl.a);
  EXPECT_DOUBLE_EQ(lat.a_ci95[1], 100 * cl.a_ci95[1]);
  EXPECT_EQ(lat.n, cl.n);
  EXPECT_NE(lat.BriefReport().find("ESTIMATED"), std::string::npos);
  EXPECT_THROW(EstimateLateralFromCrossLevel(cl, 0), InputError);
}

}  // namespace
}  // namespace trackride::fit

namespace trackride::fit {
namespace {

TEST(BinVarianceInflation, FollowsFromTheWindowsDftCoefficients) {
  // Independent closed forms (tests/fit/synthetic.h for Hann): Hamming W = (-0.23, 0.54, -0.23),
  // sum W^2 = 0.3974, rho_1 = -0.2484 / 0.3974, rho_2 = 0.0529 / 0.3974.
  EXPECT_NEAR(WindowBinVarianceInflation(Window::kHann), testing::kHannBinVarianceInflation, 1e-15);
  const double r1 = 0.2484 / 0.3974, r2 = 0.0529 / 0.3974;
  EXPECT_NEAR(WindowBinVarianceInflation(Window::kHamming), 1 + 2 * (r1 * r1 + r2 * r2), 1e-12);
  EXPECT_EQ(WindowBinVarianceInflation(Window::kRectangular), 1.0);
}

}  // namespace
}  // namespace trackride::fit

namespace trackride::fit {
namespace {

TEST(WhittleFit, HannWelchIntervalWithTheWindowsInflationCoversOver200Records) {
  // 200 records of 2^14 samples at 0.36 m (5.9 km): 31 Hann segments of 1024, nu = 58.9 per bin,
  // band 0.03 .. 1.0 cycles/m (357 bins). With the Hann inflation the interval should be a 95 %
  // interval (approximately: Welch bins are only approximately chi2 and the inflation assumes a
  // locally flat spectrum); without it, the pooled dof are overstated 1.94 times and the interval
  // is too narrow by sqrt(1.94), covering ~83 %. The accepted 91 .. 99 % window separates them.
  const auto s = [](double om) { return om < kLowCut ? 0.0 : kA2 / (om * om); };
  FitOptions with = WelchBand();
  FitOptions without = WelchBand();
  without.bin_variance_inflation = 1;
  int covered_with = 0, covered_without = 0;
  for (int seed = 1; seed <= 200; ++seed) {
    const Spectrum sp = Welch(GaussianRecord(s, std::size_t{1} << 14, kChartDx, 1000 + seed), kChartDx,
                              kSegment, Quantity::kCrossLevel);
    const RoughnessFit a = FitRoughness(sp, with), b = FitRoughness(sp, without);
    covered_with += a.a_ci95[0] <= kA2 && kA2 <= a.a_ci95[1];
    covered_without += b.a_ci95[0] <= kA2 && kA2 <= b.a_ci95[1];
  }
  // Binomial(200, 0.95): 190 +- 3.1, window 182 .. 198 as in the single-periodogram test.
  EXPECT_GE(covered_with, 182);
  EXPECT_LE(covered_with, 198);
  // Binomial(200, ~0.83): 166 +- 5.3, so 182 or more has probability ~0.002: the inflation matters.
  EXPECT_LT(covered_without, 182);
}

// A chart's reading noise reaches the track spectrum as a white measured floor N divided by
// |H|^2 G; here a rising shape h(Omega) = 1 + (Omega / 0.7)^2 stands for it, with N chosen so
// that the floor is about 60 % of the total at the top bin.
struct NoiseCase {
  double n_floor;
  int seeds;
};
void CheckNoiseFloorFit(const NoiseCase& c) {
  const auto h = [](double om) { return 1 + (om / 0.7) * (om / 0.7); };
  const auto s = [&](double om) { return kA2 / (om * om) + c.n_floor * h(om); };
  FitOptions o = ChartBand();
  o.noise_floor = NoiseFloorMode::kAlways;
  std::vector<double> ratio, floor_ratio;
  int covered = 0;
  for (int seed = 1; seed <= c.seeds; ++seed) {
    const Spectrum sp = Periodogram(GaussianRecord(s, kChartN, kChartDx, seed), kChartDx, Quantity::kCrossLevel);
    std::vector<double> shape(sp.frequency.size());
    for (std::size_t k = 0; k < shape.size(); ++k) shape[k] = h(sp.frequency[k]);
    const RoughnessFit f = FitRoughness(sp, o, shape);
    ASSERT_TRUE(f.noise_floor.has_value() && f.noise_floor->used);
    ratio.push_back(f.a / kA2);
    floor_ratio.push_back(f.noise_floor->density * h(127 * kChartDOmega) / (kA2 / std::pow(127 * kChartDOmega, 2)));
    if (f.a_ci95[0] <= kA2 && kA2 <= f.a_ci95[1]) ++covered;
  }
  const auto mean_se = [](const std::vector<double>& x) {
    double m = 0, ss = 0;
    for (double v : x) m += v / static_cast<double>(x.size());
    for (double v : x) ss += (v - m) * (v - m);
    return std::pair{m, std::sqrt(ss / static_cast<double>(x.size() - 1) / static_cast<double>(x.size()))};
  };
  const auto [m, se] = mean_se(ratio);
  if (c.n_floor > 0) {
    // With a floor inside the parameter space the ML estimate is unbiased to O(1/nu) =
    // O(1/254), far inside 4 standard errors of the seeds' mean (estimated from the seeds).
    EXPECT_NEAR(m, 1.0, 4 * se) << "N = " << c.n_floor;
  } else {
    // With none, N = 0 is on the boundary: N_hat >= 0 takes a share by chance and A comes out
    // low by a fraction of one record's own spread (sd se sqrt(seeds), about 0.1; measured
    // -2.9 %). The cost of fitting a floor that is not there: at most half that spread.
    EXPECT_LT(m, 1.0);
    EXPECT_GT(m, 1.0 - 0.5 * se * std::sqrt(static_cast<double>(c.seeds)));
  }
  std::printf("N = %g: mean A/A_true %.4f +- %.4f, coverage %d of %d\n", c.n_floor, m, se, covered, c.seeds);
  // The floor itself where there is one (with none, N >= 0 sits on its bound and its mean is
  // not 0: only A is checked then).
  if (c.n_floor > 0) {
    const auto [fm, fse] = mean_se(floor_ratio);
    const double truth = c.n_floor * h(127 * kChartDOmega) / (kA2 / std::pow(127 * kChartDOmega, 2));
    EXPECT_NEAR(fm, truth, 4 * fse) << "floor / law at the top bin";
  }
  // A profile-likelihood interval: 95 % asymptotically, so covered ~ Binomial(seeds, 0.95)
  // within 2.6 sd (as the exact interval above).
  const double sd = std::sqrt(c.seeds * 0.95 * 0.05);
  EXPECT_GE(covered, 0.95 * c.seeds - 2.6 * sd);
  EXPECT_LE(covered, 0.95 * c.seeds + 2.6 * sd);
}

TEST(NoiseFloor, RecoversAAndTheFloorOver200SinglePeriodograms) { CheckNoiseFloorFit({5e-9, 200}); }

TEST(NoiseFloor, WhereThereIsNoNoiseCostsAFractionOfARecordsSpread) { CheckNoiseFloorFit({0, 200}); }

// --noise-floor auto (NoiseFloorMode::kIfSignificant) on the same two kinds of records: A is
// the floor's fit only where the floor's likelihood ratio is significant at 1 %.
struct AutoRun {
  int used = 0, covered = 0, low = 0, high = 0;  // interval entirely below / above the truth
  double mean = 0, se = 0;
};
AutoRun RunAuto(double n_floor, int seeds) {
  const auto h = [](double om) { return 1 + (om / 0.7) * (om / 0.7); };
  const auto s = [&](double om) { return kA2 / (om * om) + n_floor * h(om); };
  FitOptions o = ChartBand();
  o.noise_floor = NoiseFloorMode::kIfSignificant;
  AutoRun r;
  std::vector<double> ratio;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Spectrum sp = Periodogram(GaussianRecord(s, kChartN, kChartDx, seed), kChartDx, Quantity::kCrossLevel);
    std::vector<double> shape(sp.frequency.size());
    for (std::size_t k = 0; k < shape.size(); ++k) shape[k] = h(sp.frequency[k]);
    const RoughnessFit f = FitRoughness(sp, o, shape);
    r.used += f.noise_floor->used;
    ratio.push_back(f.a / kA2);
    r.low += f.a_ci95[1] < kA2;
    r.high += f.a_ci95[0] > kA2;
  }
  for (double v : ratio) r.mean += v / seeds;
  double ss = 0;
  for (double v : ratio) ss += (v - r.mean) * (v - r.mean);
  r.se = std::sqrt(ss / (seeds - 1) / seeds);
  r.covered = seeds - r.low - r.high;
  std::printf("auto, N = %g: floor used in %d of %d, mean A/A_true %.4f +- %.4f, coverage %d (low %d, high %d)\n",
              n_floor, r.used, seeds, r.mean, r.se, r.covered, r.low, r.high);
  return r;
}

TEST(NoiseFloor, AutoUsesItOnlyWhereSignificantAndMissesOnlyOnTheSafeSide) {
  // No floor: used by chance in about 1 % of records (Binomial(200, 0.01): 2 +- 1.4; at most 8,
  // P(> 8) = 2e-4), so A is within 4 standard errors of the truth where the floor always fitted
  // is 2.9 % low (NoiseFloor.WhereThereIsNoNoise..., 4.6 of these standard errors). The low
  // (unsafe) misses keep their nominal 2.5 %: Binomial(200, 0.025), 5 +- 2.2, at most 12
  // (P(> 12) = 0.003).
  const AutoRun none = RunAuto(0, 200);
  EXPECT_LE(none.used, 8);
  EXPECT_NEAR(none.mean, 1.0, 4 * none.se);
  EXPECT_LE(none.low, 12);
  // A floor of 60 % at the top bin, which the plain fit counts as +36 % of A: found in most
  // records; where it is not, A is the plain fit's, high, so the interval misses on the high
  // (safe) side only. The low side keeps its nominal 2.5 %, at most 12 as above.
  const AutoRun floor = RunAuto(5e-9, 200);
  EXPECT_GT(floor.used, 100);
  EXPECT_LE(floor.low, 12);
  EXPECT_GT(floor.mean, 1.0);
}

TEST(NoiseFloor, WithoutItTheNoiseBiasesAHigh) {
  // The same records fitted without the floor: A comes out high (the floor is counted as
  // roughness), by far more than the 4 standard errors of the mean.
  const auto h = [](double om) { return 1 + (om / 0.7) * (om / 0.7); };
  const auto s = [&](double om) { return kA2 / (om * om) + 5e-9 * h(om); };
  double sum = 0;
  for (int seed = 1; seed <= 50; ++seed) {
    const Spectrum sp = Periodogram(GaussianRecord(s, kChartN, kChartDx, seed), kChartDx, Quantity::kCrossLevel);
    sum += FitRoughness(sp, ChartBand()).a / kA2;
  }
  // E[A_hat] / A = 1 + mean over the bins of N h Omega^2 / A (the estimator is the mean of
  // S_k Omega_k^2): computed here in closed form.
  double expect = 0;
  for (int k = 1; k <= 127; ++k) {
    const double om = k * kChartDOmega;
    expect += (1 + 5e-9 * h(om) * om * om / kA2) / 127;
  }
  EXPECT_NEAR(sum / 50, expect, 4 * 0.0887 * expect / std::sqrt(50.0));
  EXPECT_GT(expect, 1.3);  // the case is one where the floor matters (1.36 here)
}

TEST(NoiseFloor, IsRefusedWithAFreeExponent) {
  FitOptions o;
  o.exponent_mode = ExponentMode::kFree;
  o.noise_floor = NoiseFloorMode::kAlways;
  try {
    o.Validate();
    FAIL() << "expected OptionError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().field, "noise_floor");
  }
}

}  // namespace
}  // namespace trackride::fit
