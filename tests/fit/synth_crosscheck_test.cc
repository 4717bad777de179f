// Cross-check with the synthesis stage's generator: periodograms of synth::Irregularity with
// random_amplitudes (a stationary Gaussian process, ordinates S chi2_2 / 2) give the same
// statistics as the test-side generator.
#include <gtest/gtest.h>

#include "fit/fit.h"
#include "synth/synth.h"
#include "tests/fit/synthetic.h"

namespace trackride::fit {
namespace {

TEST(WhittleFit, CoversTheTruthOnSynthStageRecordsWithRandomAmplitudes) {
  // Chart sampling (eq 3.34): N = 256, dx = 0.36 m, period L = 92.16 m; components k/L for
  // k = 1 .. 127; A = 2e-7 m^2 (cycles/m)^1 (inferior cross-level, section 3.3.4), n = 2.
  constexpr std::size_t kN = 256;
  constexpr double kDx = 0.36, kL = kN * kDx, kA = 2e-7;
  FitOptions o;
  o.band_cpm = std::array<double, 2>{1 / kL, 127 / kL};
  int covered = 0;
  double sum_ratio = 0;
  for (int seed = 1; seed <= 200; ++seed) {
    synth::IrregularityOptions io;
    io.law = {.a = kA, .n = 2};
    io.period_m = kL;
    io.omega_min_cpm = 1 / kL;
    io.omega_max_cpm = 127 / kL;
    io.seed = static_cast<std::uint64_t>(seed);
    io.random_amplitudes = true;
    const synth::Irregularity irr(io);
    const auto x = irr.MeasureOnGrid({.instrument = Instrument::kDirect}, kDx, kN);
    const RoughnessFit f = FitRoughness(testing::Periodogram(x, kDx, Quantity::kCrossLevel), o);
    sum_ratio += f.a / kA;
    covered += f.a_ci95[0] <= kA && kA <= f.a_ci95[1];
  }
  // As in FixedNIsUnbiasedAndItsIntervalCoversOver200SinglePeriodograms: mean ratio sd 0.0063,
  // coverage Binomial(200, 0.95) = 190 +- 3.1, window 182 .. 198.
  EXPECT_NEAR(sum_ratio / 200, 1.0, 0.05);
  EXPECT_GE(covered, 182);
  EXPECT_LE(covered, 198);
}

}  // namespace
}  // namespace trackride::fit
