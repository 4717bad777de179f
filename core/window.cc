#include "core/window.h"

#include <cmath>

#include "core/units.h"

namespace trackride {

std::vector<double> MakeWindow(Window w, std::size_t n) {
  std::vector<double> out(n, 1.0);
  const auto [a0, a1] = CosineSumOf(w);
  for (std::size_t j = 0; j < n; ++j) {
    out[j] = a0 - a1 * std::cos(2.0 * kPi * static_cast<double>(j) / static_cast<double>(n));
  }
  return out;
}

WindowMerit MeritOf(const std::vector<double>& w) {
  WindowMerit m;
  for (double v : w) {
    m.sum += v;
    m.sum_sq += v * v;
  }
  const double n = static_cast<double>(w.size());
  m.coherent_gain = m.sum / n;
  m.noise_gain = m.sum_sq / n;
  m.enbw_bins = n * m.sum_sq / (m.sum * m.sum);
  return m;
}

double OverlapCorrelation(const std::vector<double>& w, std::size_t shift) {
  double num = 0, den = 0;
  for (std::size_t j = 0; j < w.size(); ++j) {
    den += w[j] * w[j];
    if (j + shift < w.size()) num += w[j] * w[j + shift];
  }
  return num / den;
}

}  // namespace trackride
