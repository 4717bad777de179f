// The irregularity and its instrument readings against hand-evaluated sums and closed-form
// spectra. The transfer functions below are written here from the thesis (section 3.2)
// as independent truth; the library evaluates the instruments' definitions instead.
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include <boost/math/distributions/chi_squared.hpp>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/fft.h"
#include "core/units.h"
#include "synth/synth.h"

namespace trackride::synth {
namespace {


InstrumentGeometry Geometry(Instrument i) {
  InstrumentGeometry g;
  g.instrument = i;
  g.half_base_m = 1.25;
  g.gauge_m = 0.762;
  g.speed_mps = 9.3878;
  return g;
}

const Instrument kAll[] = {Instrument::kTilt, Instrument::kGradient, Instrument::kMidChord,
                           Instrument::kAxleAccelerometer, Instrument::kDirect};

// |H(Omega)|^2 from the closed forms of thesis section 3.2 (docs/spectral.md).
double ClosedFormGain2(const InstrumentGeometry& g, double omega) {
  const double b = g.half_base_m;
  switch (g.instrument) {
    case Instrument::kTilt: {
      const double h = std::cos(kTwoPi * omega * b) / g.gauge_m;
      return h * h;
    }
    case Instrument::kGradient: {
      const double h = std::sin(kTwoPi * omega * b) / b;
      return h * h;
    }
    case Instrument::kMidChord: {
      const double s = std::sin(0.5 * kTwoPi * omega * b);
      return 4 * s * s * s * s;
    }
    case Instrument::kAxleAccelerometer: {
      const double h = kTwoPi * omega * kTwoPi * omega * g.speed_mps * g.speed_mps;
      return h * h;
    }
    case Instrument::kDirect: return 1;
  }
  return 0;
}

// One-sided periodogram of a record of exactly one period L (n points): bin m at Omega = m/L,
// S_m = 2 |X_m|^2 / (n^2 dOmega), dOmega = 1/L, for 0 < m < n/2. A cosine of amplitude a at
// bin m has X_m = n a e^{j phi} / 2, so S_m = a^2 L / 2 and sum S_m dOmega = a^2 / 2 (Parseval).
std::vector<double> Periodogram(const std::vector<double>& x, double period_m) {
  const std::size_t n = x.size();
  RealFft fft(n);
  std::vector<std::complex<double>> spectrum(fft.bins());
  fft.Forward(x, spectrum);
  std::vector<double> s(fft.bins(), 0.0);
  const double nn = static_cast<double>(n) * static_cast<double>(n);
  for (std::size_t m = 1; 2 * m < n; ++m) s[m] = 2 * std::norm(spectrum[m]) * period_m / nn;
  return s;
}

TEST(Irregularity, AmplitudesAreExactAndValueIsTheCosineSum) {
  IrregularityOptions o;
  o.law = {.a = 2e-7, .n = 2};
  o.period_m = 10;
  o.omega_min_cpm = 0.1;
  o.omega_max_cpm = 0.2;
  o.seed = 7;
  const Irregularity u(o);
  ASSERT_EQ(u.frequencies_cpm().size(), 2u);
  EXPECT_DOUBLE_EQ(u.frequencies_cpm()[0], 0.1);
  EXPECT_DOUBLE_EQ(u.frequencies_cpm()[1], 0.2);
  // a_k = sqrt(2 S(Omega_k) / L): S(0.1) = 2e-7 / 0.01 = 2e-5, S(0.2) = 5e-6 m^2/(cycles/m).
  const double a1 = std::sqrt(2 * 2e-5 / 10), a2 = std::sqrt(2 * 5e-6 / 10);
  EXPECT_NEAR(u.amplitudes_m()[0], a1, 1e-15 * a1);
  EXPECT_NEAR(u.amplitudes_m()[1], a2, 1e-15 * a2);
  EXPECT_NEAR(u.Variance(), (a1 * a1 + a2 * a2) / 2, 1e-15 * a1 * a1);
  const double p1 = u.phases_rad()[0], p2 = u.phases_rad()[1];
  EXPECT_GE(p1, 0);
  EXPECT_LT(p1, kTwoPi);
  EXPECT_NE(p1, p2);
  auto hand = [&](double x) { return a1 * std::cos(kTwoPi * 0.1 * x + p1) + a2 * std::cos(kTwoPi * 0.2 * x + p2); };
  auto hand2 = [&](double x) {  // u''(x)
    return -a1 * std::pow(kTwoPi * 0.1, 2) * std::cos(kTwoPi * 0.1 * x + p1) -
           a2 * std::pow(kTwoPi * 0.2, 2) * std::cos(kTwoPi * 0.2 * x + p2);
  };
  const std::vector<double> xs = {0.0, 0.37, 3.3, 9.99, 25.5};
  const std::vector<double> value = u.Value(xs);
  const double tol = 1e-13 * (a1 + a2);
  for (std::size_t i = 0; i < xs.size(); ++i) EXPECT_NEAR(value[i], hand(xs[i]), tol) << xs[i];

  const double b = 0.7, gauge = 0.762, v = 5;
  InstrumentGeometry g{.instrument = Instrument::kDirect, .half_base_m = b, .gauge_m = gauge, .speed_mps = v};
  for (Instrument ins : kAll) {
    g.instrument = ins;
    const std::vector<double> m = u.Measure(g, xs);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const double x = xs[i];
      double expect = 0, scale = tol;
      switch (ins) {
        case Instrument::kTilt: expect = 0.5 * (hand(x + b) + hand(x - b)) / gauge; scale = tol / gauge; break;
        case Instrument::kGradient: expect = (hand(x - b) - hand(x + b)) / (2 * b); scale = tol / b; break;
        case Instrument::kMidChord: expect = hand(x) - 0.5 * (hand(x + b) + hand(x - b)); scale = 2 * tol; break;
        case Instrument::kAxleAccelerometer:
          expect = v * v * hand2(x);
          scale = tol * v * v * std::pow(kTwoPi * 0.2, 2);
          break;
        case Instrument::kDirect: expect = hand(x); break;
      }
      EXPECT_NEAR(m[i], expect, scale) << InstrumentName(ins) << " at x = " << x;
    }
  }
}

TEST(Irregularity, SameSeedSamePhasesAndRandomAmplitudesKeepThePhases) {
  IrregularityOptions o{.law = {.a = 3e-8, .n = 2}, .period_m = 92.16, .omega_min_cpm = 0.01,
                        .omega_max_cpm = 1.3, .seed = 42};
  const Irregularity a(o), b(o);
  EXPECT_EQ(a.phases_rad(), b.phases_rad());
  o.random_amplitudes = true;
  const Irregularity c(o);
  EXPECT_EQ(a.phases_rad(), c.phases_rad());
  EXPECT_NE(a.amplitudes_m(), c.amplitudes_m());
  o.seed = 43;
  EXPECT_NE(Irregularity(o).phases_rad(), a.phases_rad());
}

TEST(Irregularity, RejectsAnEmptyBandAndABadGrid) {
  IrregularityOptions o{.law = {.a = 3e-8, .n = 2}, .period_m = 10, .omega_min_cpm = 0.11,
                        .omega_max_cpm = 0.19, .seed = 1};
  EXPECT_THROW(Irregularity{o}, InputError);  // no k/10 in [0.11, 0.19]
  o.omega_max_cpm = 2;
  const Irregularity u(o);
  EXPECT_THROW(u.MeasureOnGrid(Geometry(Instrument::kDirect), 0.5, 20), InputError);  // 2 > 1/(2*0.5)
  EXPECT_THROW(u.MeasureOnGrid(Geometry(Instrument::kDirect), 0.2, 49), InputError);  // 49*0.2 != 10
  InstrumentGeometry no_base = Geometry(Instrument::kTilt);
  no_base.half_base_m = 0;
  EXPECT_THROW(u.Measure(no_base, std::vector<double>{0.0}), InputError);
}

TEST(Irregularity, MeasureOnGridAgreesWithDirectEvaluation) {
  // Thesis chart sampling (eq 3.34): 256 points at 0.36 m; the band reaches the Nyquist bin.
  const std::size_t n = 256;
  const double dx = 0.36, period = 256 * 0.36;
  IrregularityOptions o{.law = {.a = 5e-8, .n = 4}, .period_m = period, .omega_min_cpm = 1 / period,
                        .omega_max_cpm = 0.5 / dx, .seed = 3};
  const Irregularity u(o);
  ASSERT_EQ(u.harmonics().back(), 128);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<double>(i) * dx;
  for (Instrument ins : kAll) {
    const InstrumentGeometry g = Geometry(ins);
    const std::vector<double> grid = u.MeasureOnGrid(g, dx, n);
    const std::vector<double> direct = u.Measure(g, x);
    double peak = 0, worst = 0;
    for (std::size_t i = 0; i < n; ++i) {
      peak = std::max(peak, std::abs(direct[i]));
      worst = std::max(worst, std::abs(grid[i] - direct[i]));
    }
    ASSERT_GT(peak, 0);
    // Both are the same finite sum; they differ by rounding only (~1e-16 per term times the
    // number of terms and the FFT's log2 n growth), far below 1e-12 of the record's peak.
    EXPECT_LE(worst, 1e-12 * peak) << InstrumentName(ins);
  }
}

TEST(Irregularity, PeriodogramOfOnePeriodEqualsTheRequestedSpectrumAtEveryBin) {
  const std::size_t n = 256;
  const double dx = 0.36, period = n * dx;
  for (const double exponent : {2.0, 3.0, 4.0}) {
    // Band from bin 3 to bin 100: bins outside it must carry nothing.
    IrregularityOptions o{.law = {.a = 3e-8, .n = exponent}, .period_m = period,
                          .omega_min_cpm = 3 / period, .omega_max_cpm = 100 / period, .seed = 11};
    const Irregularity u(o);
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<double>(i) * dx;
    for (const auto& record : {u.Value(x), u.MeasureOnGrid(Geometry(Instrument::kDirect), dx, n)}) {
      const std::vector<double> s = Periodogram(record, period);
      const double peak = o.law.DensityAt(3 / period);
      double integral = 0;
      for (std::size_t m = 1; 2 * m < n; ++m) {
        integral += s[m] / period;
        const double omega = static_cast<double>(m) / period;
        if (m >= 3 && m <= 100) {
          const double expect = 3e-8 / std::pow(omega, exponent);
          EXPECT_NEAR(s[m], expect, 1e-9 * expect) << "n = " << exponent << ", bin " << m;
        } else {
          EXPECT_LE(s[m], 1e-20 * peak) << "bin " << m << " outside the band";
        }
      }
      EXPECT_NEAR(integral, u.Variance(), 1e-9 * u.Variance());  // Parseval
    }
  }
}

TEST(Irregularity, RandomAmplitudesGiveChiSquaredOrdinatesWithMeanTheSpectrum) {
  // With random_amplitudes each ordinate is S(Omega_k) E, E ~ Exp(1) = chi2_2 / 2, independent
  // across bins and seeds. The mean of M such ratios is Gamma(M, 1) / M = chi2_{2M} / (2M).
  // Per bin, a two-sided interval at alpha = 1e-3 shared over the K bins (Bonferroni: alpha/K
  // each) from the chi2_{2M} quantiles; pooled over all K M ordinates, the mean has standard
  // deviation 1/sqrt(K M) and must be within 5 of them of 1 (normal tail 6e-7).
  const std::size_t n = 256;
  const double dx = 0.36, period = n * dx;
  const int seeds = 200;
  const std::size_t bins = 127;  // 1..127: the band excludes the Nyquist bin
  std::vector<double> mean(bins + 1, 0.0);
  for (int seed = 1; seed <= seeds; ++seed) {
    IrregularityOptions o{.law = {.a = 2e-7, .n = 2}, .period_m = period, .omega_min_cpm = 1 / period,
                          .omega_max_cpm = 127 / period, .seed = static_cast<std::uint64_t>(seed),
                          .random_amplitudes = true};
    const Irregularity u(o);
    const std::vector<double> s = Periodogram(u.MeasureOnGrid(Geometry(Instrument::kDirect), dx, n), period);
    for (std::size_t m = 1; m <= bins; ++m) {
      mean[m] += s[m] / o.law.DensityAt(static_cast<double>(m) / period) / seeds;
    }
  }
  const boost::math::chi_squared chi2(2.0 * seeds);
  const double alpha = 1e-3 / static_cast<double>(bins);
  const double lo = boost::math::quantile(chi2, alpha / 2) / (2.0 * seeds);
  const double hi = boost::math::quantile(chi2, 1 - alpha / 2) / (2.0 * seeds);
  double pooled = 0;
  for (std::size_t m = 1; m <= bins; ++m) {
    EXPECT_GE(mean[m], lo) << "bin " << m;
    EXPECT_LE(mean[m], hi) << "bin " << m;
    pooled += mean[m] / static_cast<double>(bins);
  }
  EXPECT_NEAR(pooled, 1.0, 5.0 / std::sqrt(static_cast<double>(bins) * seeds));
}

TEST(Irregularity, EachInstrumentsRecordHasSpectrumGainSquaredTimesTrackSpectrum) {
  // The reading's periodogram over one period must equal |H(Omega)|^2 S(Omega) with H from
  // the closed forms (thesis section 3.2), to rounding: relative 1e-9, plus 1e-12 of the
  // largest ordinate for bins near the instrument's zeros, where the expected value vanishes.
  const std::size_t n = 512;
  const double dx = 0.18, period = n * dx;
  for (Instrument ins : kAll) {
    const double exponent = (ins == Instrument::kTilt || ins == Instrument::kMidChord) ? 2 : 4;
    IrregularityOptions o{.law = {.a = 5e-8, .n = exponent}, .period_m = period,
                          .omega_min_cpm = 1 / period, .omega_max_cpm = 255 / period, .seed = 5};
    const Irregularity u(o);
    const InstrumentGeometry g = Geometry(ins);
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<double>(i) * dx;
    for (const auto& record : {u.Measure(g, x), u.MeasureOnGrid(g, dx, n)}) {
      const std::vector<double> s = Periodogram(record, period);
      std::vector<double> expect(s.size(), 0.0);
      double peak = 0;
      for (std::size_t m = 1; m <= 255; ++m) {
        const double omega = static_cast<double>(m) / period;
        expect[m] = ClosedFormGain2(g, omega) * o.law.DensityAt(omega);
        peak = std::max(peak, expect[m]);
      }
      double integral = 0;
      for (std::size_t m = 1; m <= 255; ++m) {
        EXPECT_NEAR(s[m], expect[m], 1e-9 * expect[m] + 1e-12 * peak) << InstrumentName(ins) << " bin " << m;
        integral += s[m] / period;
      }
      const double variance = u.MeasuredVariance(g);
      EXPECT_NEAR(integral, variance, 1e-9 * variance) << InstrumentName(ins);
    }
  }
}

}  // namespace
}  // namespace trackride::synth
