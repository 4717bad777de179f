#include "spectral/welch.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "core/fft.h"

namespace trackride::spectral {

WelchAccumulator::WelchAccumulator(std::size_t n, std::size_t step, Window window, Detrend detrend)
    : n_(n), step_(step), detrend_(detrend), window_(MakeWindow(window, n)), t_(n),
      power_(n / 2 + 1, 0.0), fft_(nullptr) {
  if (n < 2 || step < 1) throw std::invalid_argument("WelchAccumulator: n >= 2 and step >= 1");
  const double centre = 0.5 * static_cast<double>(n - 1);
  for (std::size_t j = 0; j < n; ++j) {
    t_[j] = static_cast<double>(j) - centre;
    sum_t2_ += t_[j] * t_[j];
    sum_w2_ += window_[j] * window_[j];
  }
  for (std::size_t shift = step; shift < n; shift += step) {
    const double c = OverlapCorrelation(window_, shift);
    overlap_c2_.push_back(c * c);
  }
  fft_ = &RealFft::ForLength(n);
}

WelchAccumulator::~WelchAccumulator() = default;

std::size_t WelchAccumulator::Add(std::span<const double> record) {
  if (record.size() < n_) return 0;
  const std::size_t count = (record.size() - n_) / step_ + 1;
  double* buf = fft_->real_buffer();
  const std::complex<double>* spec = fft_->complex_buffer();
  const double* w = window_.data();
  const double* t = t_.data();
  const double inv_n = 1.0 / static_cast<double>(n_);
  const std::size_t nb = bins();
  double* power = power_.data();
  for (std::size_t s = 0; s < count; ++s) {
    const double* x = record.data() + s * step_;
    double a = 0, slope = 0;
    if (detrend_ != Detrend::kNone) {
      double sx = 0, stx = 0;
      for (std::size_t j = 0; j < n_; ++j) {
        sx += x[j];
        stx += t[j] * x[j];
      }
      a = sx * inv_n;
      if (detrend_ == Detrend::kLinear) slope = stx / sum_t2_;
    }
    // Detrend and window in the pass that fills the FFT buffer.
    for (std::size_t j = 0; j < n_; ++j) buf[j] = w[j] * (x[j] - a - slope * t[j]);
    fft_->ExecuteForward();
    for (std::size_t k = 0; k < nb; ++k) power[k] += std::norm(spec[k]);
  }
  segments_ += count;
  // This record's bracket of the dof formula: K_r + 2 sum_m (K_r - m) c_m^2.
  double bracket = static_cast<double>(count);
  for (std::size_t m = 1; m < count && m - 1 < overlap_c2_.size(); ++m) {
    bracket += 2.0 * static_cast<double>(count - m) * overlap_c2_[m - 1];
  }
  dof_denominator_ += bracket;
  return count;
}

std::vector<double> WelchAccumulator::Density(double d) const {
  if (segments_ == 0) throw std::logic_error("WelchAccumulator::Density: no segments added");
  const double scale = d / (sum_w2_ * static_cast<double>(segments_));
  std::vector<double> out(bins());
  for (std::size_t k = 0; k < out.size(); ++k) {
    const bool edge = k == 0 || (n_ % 2 == 0 && k == n_ / 2);
    out[k] = (edge ? 1.0 : 2.0) * scale * power_[k];
  }
  return out;
}

double WelchAccumulator::EquivalentDof() const {
  const double k = static_cast<double>(segments_);
  return dof_denominator_ > 0 ? 2.0 * k * k / dof_denominator_ : 0.0;
}

ConfidenceFactors ChiSquareLimits(double nu, double level) {
  if (!(nu > 0) || !(level > 0 && level < 1)) {
    throw std::invalid_argument("ChiSquareLimits: nu > 0 and 0 < level < 1");
  }
  const boost::math::chi_squared dist(nu);
  const double alpha = 1.0 - level;
  return {nu / boost::math::quantile(dist, 1.0 - alpha / 2.0),
          nu / boost::math::quantile(dist, alpha / 2.0)};
}

}  // namespace trackride::spectral
