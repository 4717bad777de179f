// Welch and periodogram estimates against analytic truth: Parseval, a direct DFT, a
// sinusoid, white noise, the dof and chi-square formulas, and a steep (n = 4) spectrum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"
#include "core/fft.h"
#include "spectral/psd.h"
#include "spectral/welch.h"
#include "test_util.h"

namespace trackride::spectral {
namespace {

using testing::DirectDft;
using testing::GaussianNoise;

Channel MakeChannel(std::vector<std::vector<double>> stretches, double spacing_m) {
  Channel c;
  c.name = "test";
  c.quantity = Quantity::kVerticalProfile;
  c.instrument = Instrument::kDirect;
  c.format = ChannelFormat::kLogged;
  c.source_axis = SourceAxis::kDistance;
  c.spacing_m = spacing_m;
  double start = 0;
  for (auto& s : stretches) {
    const double len = static_cast<double>(s.size()) * spacing_m;
    c.segments.push_back({start, std::move(s)});
    start += len + 10.0;
  }
  return c;
}

double SumDensity(const Spectrum& s) {
  double sum = 0;
  for (double v : s.density) sum += v * s.bin_width;
  return sum;
}

// Residual after removing the least-squares line (independent of the library: normal equations).
std::vector<double> RemoveLine(const std::vector<double>& x) {
  const double n = static_cast<double>(x.size());
  double sj = 0, sjj = 0, sx = 0, sjx = 0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double t = static_cast<double>(j);
    sj += t;
    sjj += t * t;
    sx += x[j];
    sjx += t * x[j];
  }
  const double slope = (n * sjx - sj * sx) / (n * sjj - sj * sj);
  const double icpt = (sx - slope * sj) / n;
  std::vector<double> r(x.size());
  for (std::size_t j = 0; j < x.size(); ++j) r[j] = x[j] - icpt - slope * static_cast<double>(j);
  return r;
}

TEST(Periodogram, ParsevalHoldsToTheDetrendedVariance) {
  // Rectangular window: sum_k S_k dOmega = (1/N) sum r_j^2, r = detrended record (eq 2.60 with
  // the one-sided factor 2; erratum 4). Rounding only: relative error ~ N eps, << 1e-9.
  for (std::size_t n : {256u, 257u, 1000u}) {
    std::vector<double> x = GaussianNoise(n, 11 + n, 0.003);
    for (std::size_t j = 0; j < n; ++j) x[j] += 0.01 + 1e-4 * static_cast<double>(j);  // offset, drift
    for (Detrend d : {Detrend::kMean, Detrend::kLinear}) {
      PsdOptions o;
      o.method = Method::kPeriodogram;
      o.window = Window::kRectangular;
      o.detrend = d;
      const PsdResult r = EstimatePsd(MakeChannel({x}, 0.36), o);
      std::vector<double> res = x;
      if (d == Detrend::kMean) {
        const double m = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n);
        for (double& v : res) v -= m;
      } else {
        res = RemoveLine(x);
      }
      double var = 0;
      for (double v : res) var += v * v;
      var /= static_cast<double>(n);
      EXPECT_NEAR(SumDensity(r.spectrum) / var, 1.0, 1e-9) << "n=" << n << " " << DetrendName(d);
    }
  }
}

TEST(Periodogram, ThesisScalingWithoutFactorTwoWouldHalveTheVariance) {
  // Erratum 4 pinned: eq 3.30 as printed, S_k = U_k conj(U_k) / dOmega with U_k = X_k / N
  // (eq 3.25), summed over the one-sided bins, gives about half the variance; ours gives it all.
  const std::size_t n = 256;
  const std::vector<double> x = GaussianNoise(n, 5);
  PsdOptions o;
  o.method = Method::kPeriodogram;
  o.window = Window::kRectangular;
  o.detrend = Detrend::kMean;
  const PsdResult r = EstimatePsd(MakeChannel({x}, 0.36), o);
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  std::vector<double> res(x);
  for (double& v : res) v -= mean;
  double var = 0;
  for (double v : res) var += v * v / n;
  const auto big_x = DirectDft(res);
  const double d_omega = 1.0 / (n * 0.36);
  double thesis = 0;
  for (const auto& xk : big_x) thesis += std::norm(xk / static_cast<double>(n)) / d_omega * d_omega;
  EXPECT_NEAR(SumDensity(r.spectrum) / var, 1.0, 1e-12);
  // Exactly half, less the k = n/2 term that is not doubled: (var + |U_{n/2}|^2) / 2.
  const double half = 0.5 * (var + std::norm(big_x[n / 2] / static_cast<double>(n)));
  EXPECT_NEAR(thesis / half, 1.0, 1e-12);
}

TEST(WelchPsd, WindowedParsevalHolds) {
  // With a window the identity is sum_k S_k dOmega = sum_j (w_j r_j)^2 / sum_j w_j^2.
  const std::size_t n = 300;
  const std::vector<double> x = GaussianNoise(n, 3);
  PsdOptions o;
  o.method = Method::kPeriodogram;
  o.window = Window::kHann;
  o.detrend = Detrend::kLinear;
  const PsdResult r = EstimatePsd(MakeChannel({x}, 0.2), o);
  const std::vector<double> w = MakeWindow(Window::kHann, n);
  const std::vector<double> res = RemoveLine(x);
  double num = 0, den = 0;
  for (std::size_t j = 0; j < n; ++j) {
    num += w[j] * w[j] * res[j] * res[j];
    den += w[j] * w[j];
  }
  EXPECT_NEAR(SumDensity(r.spectrum) / (num / den), 1.0, 1e-9);
}

TEST(WelchPsd, AgreesWithADirectDftOfAShortRecord) {
  // Each bin against S_k = c_k dx |sum_j w_j r_j e^{-2 pi i jk/n}|^2 / sum w^2 by the O(n^2)
  // DFT, averaged over the same segments; hann, hamming and rectangular; odd and even n.
  const double dx = 0.36;
  const std::vector<double> x = GaussianNoise(700, 21);
  for (Window win : {Window::kRectangular, Window::kHann, Window::kHamming}) {
    for (std::size_t n : {64u, 75u}) {
      PsdOptions o;
      o.segment_samples = n;
      o.overlap = 0.5;
      o.window = win;
      o.detrend = Detrend::kLinear;
      const PsdResult r = EstimatePsd(MakeChannel({x}, dx), o);
      const std::size_t step = n - n / 2;
      const std::vector<double> w = MakeWindow(win, n);
      double s2 = 0;
      for (double v : w) s2 += v * v;
      std::vector<double> expect(n / 2 + 1, 0.0);
      std::size_t count = 0;
      for (std::size_t start = 0; start + n <= x.size(); start += step, ++count) {
        std::vector<double> seg(x.begin() + start, x.begin() + start + n);
        seg = RemoveLine(seg);
        for (std::size_t j = 0; j < n; ++j) seg[j] *= w[j];
        const auto big_x = DirectDft(seg);
        for (std::size_t k = 0; k < expect.size(); ++k) {
          const double c = (k == 0 || (n % 2 == 0 && k == n / 2)) ? 1.0 : 2.0;
          expect[k] += c * dx * std::norm(big_x[k]) / s2;
        }
      }
      ASSERT_EQ(r.averages, count);
      ASSERT_EQ(r.spectrum.density.size(), expect.size());
      double peak = *std::max_element(expect.begin(), expect.end()) / count;
      for (std::size_t k = 0; k < expect.size(); ++k) {
        // 1e-12 of the largest bin: FFT vs direct summation rounding, far below 1e-9.
        EXPECT_NEAR(r.spectrum.density[k], expect[k] / count, 1e-12 * peak)
            << WindowName(win) << " n=" << n << " k=" << k;
        EXPECT_NEAR(r.spectrum.frequency[k], k / (n * dx), 1e-15);
      }
    }
  }
}

TEST(WelchPsd, SinusoidPeaksAtItsFrequencyWithItsPower) {
  // u = a cos(2 pi Omega0 x) with Omega0 on bin 25 of a 400-sample segment: the rectangular
  // periodogram puts a^2/2 in that bin alone; hann spreads it over bins 24..26 exactly
  // (its periodic form has only three nonzero DFT coefficients), total a^2/2.
  const double dx = 0.25, a = 0.004;
  const std::size_t n = 400, kk = 25;
  const double omega0 = kk / (n * dx);
  std::vector<double> x(4 * n);
  for (std::size_t j = 0; j < x.size(); ++j) x[j] = a * std::cos(kTwoPi * omega0 * j * dx + 0.3);
  for (Window win : {Window::kRectangular, Window::kHann}) {
    PsdOptions o;
    o.segment_samples = n;
    o.window = win;
    o.detrend = Detrend::kNone;
    const PsdResult r = EstimatePsd(MakeChannel({x}, dx), o);
    const auto& s = r.spectrum.density;
    const std::size_t peak = std::max_element(s.begin(), s.end()) - s.begin();
    EXPECT_EQ(peak, kk);
    EXPECT_NEAR(r.spectrum.frequency[peak], omega0, 1e-12);
    const double lobe = (s[kk - 1] + s[kk] + s[kk + 1]) * r.spectrum.bin_width;
    EXPECT_NEAR(lobe / (a * a / 2), 1.0, 1e-9) << WindowName(win);
    if (win == Window::kRectangular) {
      EXPECT_NEAR(s[kk] * r.spectrum.bin_width / (a * a / 2), 1.0, 1e-9);
    }
  }
}

TEST(WelchPsd, WhiteNoiseHasItsOneSidedLevel) {
  // sigma^2 white noise at spacing dx has S = 2 sigma^2 dx over 0 < Omega < 1/(2 dx).
  // Rectangular, no overlap: every interior bin ~ S chi2_{2K}/(2K), independent across bins
  // and segments, so the mean of M bins has relative sd 1/sqrt(K M); tolerance 4 sd.
  const double dx = 0.1, sigma = 0.002;
  const std::size_t n = 256, k_seg = 256;
  const std::vector<double> x = GaussianNoise(n * k_seg, 99, sigma);
  PsdOptions o;
  o.segment_samples = n;
  o.overlap = 0;
  o.window = Window::kRectangular;
  o.detrend = Detrend::kNone;
  const PsdResult r = EstimatePsd(MakeChannel({x}, dx), o);
  ASSERT_EQ(r.averages, k_seg);
  double mean = 0;
  const std::size_t m = n / 2 - 1;
  for (std::size_t k = 1; k <= m; ++k) mean += r.spectrum.density[k] / m;
  const double level = 2 * sigma * sigma * dx;
  EXPECT_NEAR(mean / level, 1.0, 4.0 / std::sqrt(double(k_seg * m)));
  EXPECT_DOUBLE_EQ(r.dof, 2.0 * k_seg);
}

TEST(WelchPsd, DegreesOfFreedomFollowWelchsFormula) {
  // Hann at 50 % overlap: overlap correlation 1/6, nu = 36 K^2 / (19 K - 1) for K segments of
  // one record (Percival & Walden p. 294). Rectangular without overlap: nu = 2K exactly.
  EXPECT_NEAR(OverlapCorrelation(MakeWindow(Window::kHann, 512), 256), 1.0 / 6.0, 1e-14);
  const std::vector<double> x = GaussianNoise(512 * 10, 1);
  {
    WelchAccumulator acc(512, 256, Window::kHann, Detrend::kMean);
    acc.Add(x);
    const double k = 19;  // (5120 - 512) / 256 + 1
    ASSERT_EQ(acc.segments(), 19u);
    EXPECT_NEAR(acc.EquivalentDof(), 36 * k * k / (19 * k - 1), 1e-9);
  }
  {
    WelchAccumulator acc(512, 512, Window::kRectangular, Detrend::kMean);
    acc.Add(x);
    EXPECT_DOUBLE_EQ(acc.EquivalentDof(), 20.0);
  }
  {
    // Two records of 5 and 3 hann segments: nu = 2 * 8^2 / (bracket(5) + bracket(3)),
    // bracket(K) = K + 2 (K - 1) / 36 (only the adjacent segments overlap).
    WelchAccumulator acc(512, 256, Window::kHann, Detrend::kMean);
    acc.Add(std::span<const double>(x.data(), 256 * 6));
    acc.Add(std::span<const double>(x.data() + 2000, 256 * 4));
    ASSERT_EQ(acc.segments(), 8u);
    EXPECT_NEAR(acc.EquivalentDof(), 128.0 / ((5 + 8.0 / 36) + (3 + 4.0 / 36)), 1e-9);
  }
}

TEST(WelchPsd, ConfidenceLimitsMatchTheChiSquareQuantiles) {
  // nu = 2: chi2_2 quantile q(p) = -2 ln(1 - p), so the 95 % limits are S / ln 40 and
  // S / (-ln 0.975).
  const ConfidenceFactors f = ChiSquareLimits(2.0, 0.95);
  EXPECT_NEAR(f.lower, 1.0 / std::log(40.0), 1e-12);
  EXPECT_NEAR(f.upper, -1.0 / std::log(0.975), 1e-9);
  // Large nu against the Wilson-Hilferty cube-root form chi2_nu(p) ~ nu (1 - 2/(9 nu) +
  // z_p sqrt(2/(9 nu)))^3, whose relative error at nu = 2e4 is ~2e-8 (it is O(nu^-3/2)).
  const double nu = 20000.0, z = 1.959963984540054;  // z_0.975
  auto wh = [&](double zp) { return nu * std::pow(1 - 2 / (9 * nu) + zp * std::sqrt(2 / (9 * nu)), 3); };
  const ConfidenceFactors g = ChiSquareLimits(nu, 0.95);
  EXPECT_NEAR(g.lower / (nu / wh(z)), 1.0, 1e-7);
  EXPECT_NEAR(g.upper / (nu / wh(-z)), 1.0, 1e-7);
}

TEST(WelchPsd, ConfidenceLimitsCoverTheTrueLevel95PercentOfTheTime) {
  // Gaussian white noise, rectangular window, no overlap: each interior bin is exactly
  // S chi2_nu / nu with nu = 2K, so P(S in [lower, upper]) = 0.95. Over M = 40 x 127
  // independent bins the observed fraction has sd sqrt(0.95 0.05 / M) = 0.31 %; 4 sd.
  const double dx = 0.1, sigma = 1.0;
  const double level = 2 * sigma * sigma * dx;
  std::size_t inside = 0, total = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    PsdOptions o;
    o.segment_samples = 256;
    o.overlap = 0;
    o.window = Window::kRectangular;
    o.detrend = Detrend::kNone;
    const PsdResult r = EstimatePsd(MakeChannel({GaussianNoise(256 * 4, 1000 + seed, sigma)}, dx), o);
    for (std::size_t k = 1; k < 128; ++k) {
      inside += (r.spectrum.lower[k] <= level && level <= r.spectrum.upper[k]) ? 1 : 0;
      ++total;
    }
  }
  const double frac = static_cast<double>(inside) / total;
  EXPECT_NEAR(frac, 0.95, 4 * std::sqrt(0.95 * 0.05 / total));
}

// A Gaussian profile with S(Omega) = a / Omega^4 for 0.05 <= Omega <= 4 cycles/m (zero
// elsewhere) on m samples at dx, by an inverse FFT: Y_k = sqrt(S dOmega / 4) (g1 + i g2), so
// u_j = sum_k 2 |Y_k| cos(...) has E[amplitude^2] / 2 = S dOmega at Omega_k = k / (m dx).
std::vector<double> SteepProfile(std::size_t m, double dx, double a, std::uint64_t seed) {
  RealFft fft(m);
  const std::vector<double> g = GaussianNoise(2 * (m / 2 + 1), seed);
  const double d_omega = 1.0 / (m * dx);
  std::complex<double>* y = fft.complex_buffer();
  for (std::size_t k = 0; k <= m / 2; ++k) {
    const double om = k * d_omega;
    const double s = (om >= 0.05 && om <= 4.0) ? a / std::pow(om, 4) : 0.0;
    y[k] = std::sqrt(s * d_omega / 4) * std::complex<double>(g[2 * k], g[2 * k + 1]);
  }
  fft.ExecuteInverse();
  return std::vector<double>(fft.real_buffer(), fft.real_buffer() + m);
}

TEST(WelchPsd, DefaultsEstimateASteepProfileWithinTheirLimits) {
  // n = 4, A = 2e-8 m^2 (cycles/m)^3 (newly laid vertical profile). With the defaults (100 m
  // hann segments, 50 %, linear detrend) the truth lies inside the 95 % limits on >= 90 % of
  // the bins of 0.1..3.5 cycles/m (expected 95 %; the allowance covers the hann smoothing
  // bias, about 5 / k^2 at bin k). A rectangular window's leakage (falling as 1/Omega^2)
  // swamps the top of the band: there the estimate is many times the truth.
  const double dx = 0.1, a = 2e-8;
  const std::vector<double> u = SteepProfile(1u << 17, dx, a, 7);
  auto coverage = [&](Window win, double* top_ratio) {
    PsdOptions o;
    o.window = win;
    const PsdResult r = EstimatePsd(MakeChannel({u}, dx), o);
    const Spectrum& s = r.spectrum;
    std::size_t in = 0, all = 0;
    double ratio = 0;
    std::size_t ntop = 0;
    for (std::size_t k = 0; k < s.frequency.size(); ++k) {
      const double om = s.frequency[k];
      if (om < 0.1 || om > 3.5) continue;
      const double truth = a / std::pow(om, 4);
      in += (s.lower[k] <= truth && truth <= s.upper[k]) ? 1 : 0;
      ++all;
      if (om > 3.0) {
        ratio += s.density[k] / truth;
        ++ntop;
      }
    }
    *top_ratio = ratio / ntop;
    return static_cast<double>(in) / all;
  };
  double hann_top = 0, rect_top = 0;
  EXPECT_GE(coverage(Window::kHann, &hann_top), 0.90);
  EXPECT_NEAR(hann_top, 1.0, 0.1);  // mean of ~50 bins with nu ~ 500: sd ~ 1 %
  coverage(Window::kRectangular, &rect_top);
  EXPECT_GT(rect_top, 10.0);
}

TEST(WelchPsd, TheDefaultSegmentIsRoundedUpToAFastLengthWhereTheRecordAllows) {
  // 100 m at 0.0469392 m (a 200 Hz logger at 21 mph) is 2130 samples = 2*3*5*71; the default
  // takes 2160 = 2^4*3^3*5. A record of 2150 samples cannot hold 2160: 2130 it is. A segment
  // asked for is used as given.
  const double dx = 0.0469392;
  EXPECT_EQ(EstimatePsd(MakeChannel({GaussianNoise(20000, 5)}, dx), PsdOptions{}).segment_samples,
            2160u);
  EXPECT_EQ(EstimatePsd(MakeChannel({GaussianNoise(2150, 5)}, dx), PsdOptions{}).segment_samples,
            2130u);
  PsdOptions asked;
  asked.segment_m = 100.0;
  EXPECT_EQ(EstimatePsd(MakeChannel({GaussianNoise(20000, 5)}, dx), asked).segment_samples, 2130u);
}

TEST(WelchPsd, AThesisSizedChartIsOneTaperedSegmentAndSaysSo) {
  // 256 points at 0.36 m (eq 3.34) = 92.16 m < the 100 m default segment.
  const PsdResult r = EstimatePsd(MakeChannel({GaussianNoise(256, 4)}, 0.36), PsdOptions{});
  EXPECT_TRUE(r.single_segment);
  EXPECT_FALSE(r.note.empty());
  EXPECT_EQ(r.averages, 1u);
  EXPECT_EQ(r.segment_samples, 256u);
  EXPECT_DOUBLE_EQ(r.dof, 2.0);
  EXPECT_NEAR(r.spectrum.bin_width, 1.0 / 92.16, 1e-15);
  EXPECT_EQ(r.spectrum.frequency.size(), 129u);
  EXPECT_NEAR(r.spectrum.frequency.back(), 1 / (2 * 0.36), 1e-12);
  EXPECT_EQ(r.estimation["single_segment"], true);
  EXPECT_NEAR(r.window.enbw_bins, 1.5, 1e-12);  // hann
  EXPECT_EQ(r.spectrum.masked[0], 1);
}

TEST(WelchPsd, StretchesSplitByGapsAreAveragedNotBridged) {
  // Two stretches of 1000 and 600 samples, 200-sample segments at 50 %: 9 + 5 segments; a
  // stretch shorter than a segment is skipped and reported.
  Channel c = MakeChannel({GaussianNoise(1000, 1), GaussianNoise(600, 2), GaussianNoise(150, 3)}, 0.5);
  PsdOptions o;
  o.segment_samples = 200;
  const PsdResult r = EstimatePsd(c, o);
  EXPECT_EQ(r.averages, 14u);
  EXPECT_EQ(r.stretches_used, 2u);
  EXPECT_EQ(r.stretches_skipped, 1u);
  // Equal to the average of the two stretches' sums of |X|^2 (the accumulator fed separately).
  WelchAccumulator acc(200, 100, Window::kHann, Detrend::kLinear);
  acc.Add(c.segments[0].values);
  acc.Add(c.segments[1].values);
  const std::vector<double> d = acc.Density(0.5);
  for (std::size_t k = 0; k < d.size(); ++k) EXPECT_DOUBLE_EQ(r.spectrum.density[k], d[k]);
  EXPECT_DOUBLE_EQ(r.dof, acc.EquivalentDof());
}

TEST(WelchPsd, ATimeRecordGivesADensityInHertz) {
  // A record logged by time at V: f = V Omega and S(f) = S(Omega) / V (eq 3.37).
  Channel c = MakeChannel({GaussianNoise(4000, 8)}, 0.05);
  c.source_axis = SourceAxis::kTime;
  c.speed_mps = 4.0;
  c.instrument = Instrument::kAxleAccelerometer;
  PsdOptions o;
  const PsdResult hz = EstimatePsd(c, o);
  o.frequency = FrequencyAxis::kCyclesPerMetre;
  const PsdResult cpm = EstimatePsd(c, o);
  ASSERT_EQ(hz.spectrum.frequency_unit, FrequencyUnit::kHertz);
  ASSERT_EQ(cpm.spectrum.frequency_unit, FrequencyUnit::kCyclesPerMetre);
  EXPECT_EQ(hz.spectrum.value_unit, "m/s2");
  for (std::size_t k = 1; k < hz.spectrum.frequency.size(); ++k) {
    EXPECT_NEAR(hz.spectrum.frequency[k] / (4.0 * cpm.spectrum.frequency[k]), 1.0, 1e-14);
    EXPECT_NEAR(hz.spectrum.density[k] * 4.0 / cpm.spectrum.density[k], 1.0, 1e-13);
  }
}

TEST(PsdOptions, RejectsBadValuesNamingTheQuantity) {
  auto message_of = [](const PsdOptions& o, const Channel& c) -> std::string {
    try {
      EstimatePsd(c, o);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const Channel c = MakeChannel({GaussianNoise(500, 1)}, 0.2);
  PsdOptions o;
  o.overlap = 1.0;
  EXPECT_NE(message_of(o, c).find("overlap: "), std::string::npos);
  o.overlap = -0.1;
  EXPECT_NE(message_of(o, c).find("overlap: "), std::string::npos);
  o = {};
  o.segment_m = 200.0;  // record is 100 m
  EXPECT_NE(message_of(o, c).find("segment_m: "), std::string::npos);
  EXPECT_NE(message_of(o, c).find("longest stretch"), std::string::npos);
  o.segment_m = -1;
  EXPECT_NE(message_of(o, c).find("segment_m: "), std::string::npos);
  o = {};
  o.segment_samples = 4;
  EXPECT_NE(message_of(o, c).find("segment_samples: "), std::string::npos);
  o = {};
  o.method = Method::kPeriodogram;
  o.segment_m = 50.0;
  EXPECT_NE(message_of(o, c).find("segment_m: "), std::string::npos);
  o = {};
  const Channel tiny = MakeChannel({GaussianNoise(5, 1)}, 0.2);
  EXPECT_NE(message_of(o, tiny).find("channel test"), std::string::npos);
  Channel timed = c;
  o.frequency = FrequencyAxis::kHertz;
  EXPECT_NE(message_of(o, timed).find("channel.speed_mps"), std::string::npos);
}

}  // namespace
}  // namespace trackride::spectral
