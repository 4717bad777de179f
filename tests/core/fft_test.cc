#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/fft.h"
#include "core/units.h"

namespace trackride {
namespace {

// Direct O(n^2) DFT: the definition the wrapper documents.
std::vector<std::complex<double>> DirectDft(const std::vector<double>& x) {
  const std::size_t n = x.size();
  std::vector<std::complex<double>> out(n / 2 + 1);
  for (std::size_t k = 0; k < out.size(); ++k) {
    for (std::size_t j = 0; j < n; ++j) {
      out[k] += x[j] * std::polar(1.0, -2 * kPi * static_cast<double>(j * k % n) / static_cast<double>(n));
    }
  }
  return out;
}

TEST(RealFft, MatchesTheDirectDftForAnyLength) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  for (std::size_t n : {1u, 2u, 7u, 64u, 100u, 255u, 256u, 331u}) {
    std::vector<double> x(n);
    for (double& v : x) v = g(rng);
    RealFft fft(n);
    std::vector<std::complex<double>> X(fft.bins());
    fft.Forward(x, X);
    const auto ref = DirectDft(x);
    for (std::size_t k = 0; k < X.size(); ++k) {
      // Rounding of an n-term sum of O(1) terms: a few 1e-16 * n.
      EXPECT_NEAR(std::abs(X[k] - ref[k]), 0.0, 1e-12 * static_cast<double>(n)) << "n=" << n << " k=" << k;
    }
    std::vector<double> back(n);
    fft.Inverse(X, back);
    for (std::size_t j = 0; j < n; ++j) EXPECT_NEAR(back[j] / static_cast<double>(n), x[j], 1e-13);
  }
}

TEST(RealFft, IsReproducibleAcrossPlans) {
  std::vector<double> x(1000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::sin(0.37 * static_cast<double>(i * i % 97));
  std::vector<std::complex<double>> a(501), b(501);
  RealFft(1000).Forward(x, a);
  RealFft::ForLength(1000).Forward(x, b);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], b[k]);  // bitwise: FFTW_ESTIMATE
}

TEST(NextFastLength, IsTheSmallestLengthAtOrAboveWithFactorsTwoThreeAndFiveOnly) {
  // The values worked by hand: 2130 = 2*3*5*71 -> 2160 = 2^4*3^3*5; 2161 -> 3^7 = 2187;
  // 101 (prime) -> 108 = 2^2*3^3; 1, 8 and 2048 stay.
  EXPECT_EQ(NextFastLength(2130), 2160u);
  EXPECT_EQ(NextFastLength(2161), 2187u);
  EXPECT_EQ(NextFastLength(101), 108u);
  EXPECT_EQ(NextFastLength(1), 1u);
  EXPECT_EQ(NextFastLength(8), 8u);
  EXPECT_EQ(NextFastLength(2048), 2048u);
  // Against the definition, by trial division, for every n up to 5000.
  const auto smooth = [](std::size_t m) {  // every prime factor of m is at most 5
    for (std::size_t p = 2; m > 1; ++p) {
      for (; m % p == 0; m /= p) {
        if (p > 5) return false;
      }
    }
    return true;
  };
  std::size_t next = 1;
  for (std::size_t n = 5000; n >= 1; --n) {
    if (smooth(n)) next = n;
    ASSERT_EQ(NextFastLength(n), next) << "n=" << n;
  }
  EXPECT_THROW(NextFastLength(0), std::invalid_argument);
}

}  // namespace
}  // namespace trackride
