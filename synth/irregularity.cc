// The irregularity as a sum of cosines and its readings through each instrument.
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "core/fft.h"
#include "core/units.h"
#include "synth/checks.h"
#include "synth/random.h"
#include "synth/synth.h"

namespace trackride::synth {
namespace {

// The exact complex factor an instrument applies to one component e^{j 2 pi Omega x}, written
// as its definition (shift operators e^{+-j beta}, beta = 2 pi Omega b, or d^2/dx^2).
std::complex<double> ComponentFactor(const InstrumentGeometry& g, double omega_cpm) {
  const std::complex<double> j(0, 1);
  const double beta = 2 * kPi * omega_cpm * g.half_base_m;
  const std::complex<double> ahead = std::exp(j * beta);   // u(x + b)
  const std::complex<double> behind = std::exp(-j * beta); // u(x - b)
  switch (g.instrument) {
    case Instrument::kTilt: return 0.5 * (ahead + behind) / g.gauge_m;
    case Instrument::kGradient: return (behind - ahead) / (2 * g.half_base_m);
    case Instrument::kMidChord: return 1.0 - 0.5 * (ahead + behind);
    case Instrument::kAxleAccelerometer: {
      const double k = 2 * kPi * omega_cpm;
      return -k * k * g.speed_mps * g.speed_mps;
    }
    case Instrument::kDirect: return 1.0;
  }
  throw std::logic_error("ComponentFactor: unknown instrument");
}

}  // namespace

double PowerLaw::DensityAt(double omega_cpm) const { return a / std::pow(omega_cpm, n); }

void IrregularityOptions::Validate() const {
  if (!PositiveFinite(law.a)) throw OptionError("a", "expected a roughness A > 0 [m^2 (cycles/m)^(n-1)]");
  if (!PositiveFinite(law.n)) throw OptionError("n", "expected an exponent n > 0");
  if (!PositiveFinite(period_m)) throw OptionError("period_m", "expected a period L > 0 [m]");
  if (!PositiveFinite(omega_min_cpm)) {
    throw OptionError("omega_min_cpm", "expected a band bottom > 0 [cycles/m]");
  }
  if (!std::isfinite(omega_max_cpm) || omega_max_cpm < omega_min_cpm) {
    throw OptionError("omega_max_cpm", "expected a band top >= omega_min_cpm [cycles/m]");
  }
  const double k_lo = std::ceil(omega_min_cpm * period_m - 1e-9);
  const double k_hi = std::floor(omega_max_cpm * period_m + 1e-9);
  if (k_hi < std::max(k_lo, 1.0)) {
    throw OptionError("omega_max_cpm", "expected the band [omega_min_cpm, omega_max_cpm] to hold "
                                       "at least one harmonic k/L of the period L = " +
                                           FormatDouble(period_m) + " m");
  }
  if (k_hi - k_lo > 5e7) throw OptionError("omega_max_cpm", "expected at most 5e7 components in the band");
}

void InstrumentGeometry::Validate() const {
  if (NeedsHalfBase(instrument) && !PositiveFinite(half_base_m)) {
    throw OptionError("half_base_m", "expected the measuring vehicle's half base b > 0 [m] for " +
                                         std::string(InstrumentName(instrument)));
  }
  if (instrument == Instrument::kTilt && !PositiveFinite(gauge_m)) {
    throw OptionError("gauge_m", "expected the track gauge 2a > 0 [m] for tilt");
  }
  if (instrument == Instrument::kAxleAccelerometer && !PositiveFinite(speed_mps)) {
    throw OptionError("speed_mps", "expected a speed V > 0 [m/s] for axle_accelerometer");
  }
}

Irregularity::Irregularity(const IrregularityOptions& options) : options_(options) {
  options_.Validate();
  const double L = options_.period_m;
  const auto k_lo = static_cast<std::int64_t>(
      std::max(1.0, std::ceil(options_.omega_min_cpm * L - 1e-9)));
  const auto k_hi = static_cast<std::int64_t>(std::floor(options_.omega_max_cpm * L + 1e-9));
  // Phases and Rayleigh factors come from two engines, so a seed's phases are the same with
  // and without random_amplitudes.
  std::mt19937_64 phases(options_.seed);
  std::mt19937_64 factors(MixSeed(options_.seed, 0x5241594cULL));
  for (std::int64_t k = k_lo; k <= k_hi; ++k) {
    const double omega = static_cast<double>(k) / L;
    double amplitude = std::sqrt(2 * options_.law.DensityAt(omega) / L);
    const double phase = 2 * kPi * UniformHalfOpen(phases);
    if (options_.random_amplitudes) amplitude *= std::sqrt(StandardExponential(factors));
    harmonic_.push_back(k);
    omega_cpm_.push_back(omega);
    amplitude_m_.push_back(amplitude);
    phase_rad_.push_back(phase);
  }
}

double Irregularity::Variance() const {
  double sum = 0;
  for (double a : amplitude_m_) sum += a * a / 2;
  return sum;
}

double Irregularity::MeasuredVariance(const InstrumentGeometry& g) const {
  g.Validate();
  double sum = 0;
  for (std::size_t k = 0; k < amplitude_m_.size(); ++k) {
    sum += std::norm(ComponentFactor(g, omega_cpm_[k])) * amplitude_m_[k] * amplitude_m_[k] / 2;
  }
  return sum;
}

std::vector<double> Irregularity::Value(std::span<const double> x_m) const {
  std::vector<double> out(x_m.size(), 0.0);
  const double L = options_.period_m;
  for (std::size_t i = 0; i < x_m.size(); ++i) {
    double sum = 0;
    for (std::size_t k = 0; k < harmonic_.size(); ++k) {
      // Reduce the argument to one cycle first (k x / L mod 1), so that a long record loses no
      // precision to a large argument of cos.
      double cycles = static_cast<double>(harmonic_[k]) * x_m[i] / L;
      cycles -= std::floor(cycles);
      sum += amplitude_m_[k] * std::cos(2 * kPi * cycles + phase_rad_[k]);
    }
    out[i] = sum;
  }
  return out;
}

std::vector<double> Irregularity::Measure(const InstrumentGeometry& g,
                                          std::span<const double> x_m) const {
  g.Validate();
  const double b = g.half_base_m;
  auto shifted = [&](double by_m) {
    std::vector<double> x(x_m.begin(), x_m.end());
    for (double& v : x) v += by_m;
    return Value(x);
  };
  switch (g.instrument) {
    case Instrument::kDirect: return Value(x_m);
    case Instrument::kTilt: {
      std::vector<double> out = shifted(b);
      const std::vector<double> rear = shifted(-b);
      for (std::size_t i = 0; i < out.size(); ++i) out[i] = 0.5 * (out[i] + rear[i]) / g.gauge_m;
      return out;
    }
    case Instrument::kGradient: {
      std::vector<double> out = shifted(-b);
      const std::vector<double> front = shifted(b);
      for (std::size_t i = 0; i < out.size(); ++i) out[i] = (out[i] - front[i]) / (2 * b);
      return out;
    }
    case Instrument::kMidChord: {
      std::vector<double> out = Value(x_m);
      const std::vector<double> front = shifted(b);
      const std::vector<double> rear = shifted(-b);
      for (std::size_t i = 0; i < out.size(); ++i) out[i] -= 0.5 * (front[i] + rear[i]);
      return out;
    }
    case Instrument::kAxleAccelerometer: {
      // z(t) = u(V t): d2z/dt2 = V^2 u''(x), u'' = -sum a_k (2 pi Omega_k)^2 cos(...).
      const double L = options_.period_m;
      const double v2 = g.speed_mps * g.speed_mps;
      std::vector<double> out(x_m.size(), 0.0);
      for (std::size_t i = 0; i < x_m.size(); ++i) {
        double sum = 0;
        for (std::size_t k = 0; k < harmonic_.size(); ++k) {
          double cycles = static_cast<double>(harmonic_[k]) * x_m[i] / L;
          cycles -= std::floor(cycles);
          const double w = 2 * kPi * omega_cpm_[k];
          sum -= amplitude_m_[k] * w * w * std::cos(2 * kPi * cycles + phase_rad_[k]);
        }
        out[i] = v2 * sum;
      }
      return out;
    }
  }
  throw std::logic_error("Irregularity::Measure: unknown instrument");
}

std::vector<double> Irregularity::MeasureOnGrid(const InstrumentGeometry& g, double dx_m,
                                                std::size_t n) const {
  g.Validate();
  if (!PositiveFinite(dx_m) || n < 2) {
    throw OptionError("dx_m", "expected a grid step > 0 [m] and at least 2 points");
  }
  const double L = options_.period_m;
  if (std::abs(static_cast<double>(n) * dx_m - L) > 1e-9 * L) {
    throw OptionError("dx_m", "expected n * dx_m = " + FormatDouble(static_cast<double>(n) * dx_m) +
                                  " m to equal the period L = " + FormatDouble(L) + " m");
  }
  if (options_.omega_max_cpm > 0.5 / dx_m * (1 + 1e-12) ||
      2 * harmonic_.back() > static_cast<std::int64_t>(n)) {
    throw OptionError("dx_m", "expected omega_max_cpm <= 1/(2 dx_m) = " + FormatDouble(0.5 / dx_m) +
                                  " cycles/m");
  }
  RealFft& fft = RealFft::ForLength(n);
  std::complex<double>* spectrum = fft.complex_buffer();
  for (std::size_t m = 0; m < fft.bins(); ++m) spectrum[m] = 0;
  // x_i = sum_m X_m e^{j 2 pi m i / n} over the Hermitian spectrum (RealFft::Inverse is
  // unnormalised): a component Re(c e^{j 2 pi m i / n}) has X_m = c / 2 for 0 < m < n/2 and,
  // at the Nyquist bin m = n/2, where e^{j pi i} = (-1)^i is real, X_m = Re(c).
  for (std::size_t k = 0; k < harmonic_.size(); ++k) {
    const auto m = static_cast<std::size_t>(harmonic_[k]);
    const std::complex<double> c =
        amplitude_m_[k] * std::polar(1.0, phase_rad_[k]) * ComponentFactor(g, omega_cpm_[k]);
    spectrum[m] = (2 * m == n) ? std::complex<double>(c.real(), 0) : 0.5 * c;
  }
  fft.ExecuteInverse();
  return std::vector<double>(fft.real_buffer(), fft.real_buffer() + n);
}

}  // namespace trackride::synth
