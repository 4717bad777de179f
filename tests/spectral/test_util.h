// Helpers shared by the spectral tests: seeded Gaussian noise and a direct DFT.
#pragma once

#include <cmath>
#include <complex>
#include <cstdint>
#include <random>
#include <vector>

#include "core/units.h"

namespace trackride::spectral::testing {

// Standard normal variates by Box-Muller from a seeded mt19937_64 (the same sequence on every
// platform, unlike std::normal_distribution).
inline std::vector<double> GaussianNoise(std::size_t n, std::uint64_t seed, double sigma = 1.0) {
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; i += 2) {
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    const double a = kTwoPi * uniform();
    out[i] = sigma * r * std::cos(a);
    if (i + 1 < n) out[i + 1] = sigma * r * std::sin(a);
  }
  return out;
}

// X_k = sum_j x_j exp(-2 pi i j k / n), k = 0 .. n/2, by the O(n^2) definition.
inline std::vector<std::complex<double>> DirectDft(const std::vector<double>& x) {
  const std::size_t n = x.size();
  std::vector<std::complex<double>> out(n / 2 + 1);
  for (std::size_t k = 0; k <= n / 2; ++k) {
    std::complex<double> s = 0;
    for (std::size_t j = 0; j < n; ++j) {
      // (j k) mod n keeps the angle small, so the twiddles are accurate for any n.
      const double ang = -kTwoPi * static_cast<double>((j * k) % n) / static_cast<double>(n);
      s += x[j] * std::complex<double>(std::cos(ang), std::sin(ang));
    }
    out[k] = s;
  }
  return out;
}

}  // namespace trackride::spectral::testing
