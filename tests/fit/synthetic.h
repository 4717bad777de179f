// Test-side synthesis of stationary Gaussian track records with a known one-sided spectrum,
// and their periodograms, computed here independently of the spectral library.
#pragma once

#include <cmath>
#include <complex>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "core/fft.h"
#include "core/spectrum.h"
#include "core/units.h"

namespace trackride::fit::testing {

using Density = std::function<double(double omega_cpm)>;

// A periodic stationary Gaussian record of n samples at dx_m: x = inverse DFT of Y with
// Y_k = sqrt(S(Omega_k) / (4 n dx)) (g1 + i g2), Omega_k = k / (n dx), 0 < k < n/2 (Y_0 =
// Y_{n/2} = 0). Then X_k = n Y_k (RealFft's unnormalised transforms) and the periodogram
// 2 |X_k|^2 dx / n = S(Omega_k) chi2_2 / 2 exactly, independent across k.
inline std::vector<double> GaussianRecord(const Density& s, std::size_t n, double dx_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<std::complex<double>> y(n / 2 + 1);
  for (std::size_t k = 1; k < (n + 1) / 2; ++k) {
    const double sd = std::sqrt(s(k / (n * dx_m)) / (4.0 * n * dx_m));
    const double re = normal(rng), im = normal(rng);
    y[k] = {sd * re, sd * im};
  }
  std::vector<double> x(n);
  RealFft& fft = RealFft::ForLength(n);
  fft.Inverse(y, x);
  return x;
}

inline Spectrum EmptySpectrum(Quantity q) {
  Spectrum sp;
  sp.name = "synthetic";
  sp.quantity = q;
  sp.instrument = Instrument::kDirect;
  sp.domain = SpectrumDomain::kTrack;
  sp.value_unit = "m";
  return sp;
}

// One-sided periodogram, rectangular window: S_k = 2 |X_k|^2 dx / n (the Nyquist and zero bins
// without the 2, and with 1 degree of freedom), Omega_k = k / (n dx).
inline Spectrum Periodogram(const std::vector<double>& x, double dx_m, Quantity q) {
  const std::size_t n = x.size();
  std::vector<std::complex<double>> X(n / 2 + 1);
  RealFft::ForLength(n).Forward(x, X);
  Spectrum sp = EmptySpectrum(q);
  sp.bin_width = 1.0 / (n * dx_m);
  for (std::size_t k = 0; k <= n / 2; ++k) {
    const bool edge = k == 0 || 2 * k == n;
    sp.frequency.push_back(k * sp.bin_width);
    sp.density.push_back((edge ? 1.0 : 2.0) * std::norm(X[k]) * dx_m / n);
    sp.dof.push_back(edge ? 1.0 : 2.0);
    sp.masked.push_back(0);
  }
  return sp;
}

// The periodic Hann window w_i = (1 - cos(2 pi i / m)) / 2, whose DFT is (-1/4, 1/2, -1/4).
inline std::vector<double> Hann(std::size_t m) {
  std::vector<double> w(m);
  for (std::size_t i = 0; i < m; ++i) w[i] = 0.5 * (1 - std::cos(2 * kPi * i / m));
  return w;
}

// Welch estimate: Hann segments of m samples overlapping by m/2, each periodogram
// 2 |sum w x e^..|^2 dx / sum w^2, averaged. dof per bin (the usual equivalent-dof formula for
// overlapped segments, e.g. Percival & Walden 1993):
// nu = 2 M / (1 + 2 sum_{j=1}^{M-1} (1 - j/M) rho_j^2), rho_j = sum_i w_i w_{i+j m/2} / sum w^2.
inline Spectrum Welch(const std::vector<double>& x, double dx_m, std::size_t m, Quantity q) {
  const std::vector<double> w = Hann(m);
  double u = 0;
  for (double v : w) u += v * v;
  const std::size_t hop = m / 2;
  const std::size_t segments = (x.size() - m) / hop + 1;
  std::vector<double> acc(m / 2 + 1, 0.0), seg(m);
  std::vector<std::complex<double>> X(m / 2 + 1);
  RealFft& fft = RealFft::ForLength(m);
  for (std::size_t s = 0; s < segments; ++s) {
    for (std::size_t i = 0; i < m; ++i) seg[i] = w[i] * x[s * hop + i];
    fft.Forward(seg, X);
    for (std::size_t k = 0; k <= m / 2; ++k) acc[k] += std::norm(X[k]);
  }
  double rho1 = 0;
  for (std::size_t i = 0; i + hop < m; ++i) rho1 += w[i] * w[i + hop];
  rho1 /= u;
  const double M = static_cast<double>(segments);
  const double nu = 2 * M / (1 + 2 * (1 - 1 / M) * rho1 * rho1);
  Spectrum sp = EmptySpectrum(q);
  sp.bin_width = 1.0 / (m * dx_m);
  for (std::size_t k = 0; k <= m / 2; ++k) {
    const bool edge = k == 0 || 2 * k == m;
    sp.frequency.push_back(k * sp.bin_width);
    sp.density.push_back((edge ? 1.0 : 2.0) * acc[k] * dx_m / (u * M));
    sp.dof.push_back(edge ? nu / 2 : nu);
    sp.masked.push_back(0);
  }
  return sp;
}

// Variance of a sum of adjacent Hann-windowed bins relative to independent bins, for a locally
// flat spectrum: the bins' complex correlation is rho_l = sum_j W_j W_{j+l} / sum W_j^2 with
// W = (-1/4, 1/2, -1/4): rho_1 = -2/3, rho_2 = 1/6; power correlations rho_l^2; so
// 1 + 2 (4/9 + 1/36) = 1.9444.
inline constexpr double kHannBinVarianceInflation = 1 + 2 * (4.0 / 9 + 1.0 / 36);

}  // namespace trackride::fit::testing
