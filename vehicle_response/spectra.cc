#include "vehicle_response/spectra.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/artefact.h"
#include "core/error.h"
#include "core/toml_reader.h"

namespace trackride::vehicle_response {

InputSpectrum InputSpectrum::PowerLaw(std::string quantity, double a, double n) {
  InputSpectrum s;
  s.quantity_ = std::move(quantity);
  s.a_ = a;
  s.n_ = n;
  return s;
}

InputSpectrum InputSpectrum::Broken(std::string quantity, double a, double break_cpm) {
  InputSpectrum s = PowerLaw(std::move(quantity), a, 2);
  s.break_cpm_ = break_cpm;
  return s;
}

InputSpectrum InputSpectrum::Table(const Spectrum& sp, const std::string& path) {
  const InputLocation where{.file = path};
  if (sp.domain != SpectrumDomain::kTrack) {
    throw InputError(
        where, "expected a spectrum of domain \"track\" (trackride invert or fit output), got \"" +
                   std::string(kSpectrumDomainNames.Name(sp.domain)) + "\"");
  }
  if (sp.frequency_unit != FrequencyUnit::kCyclesPerMetre) throw InputError(where, "expected frequencies in cycles/m");
  InputSpectrum s;
  s.quantity_ = std::string(QuantityName(sp.quantity));
  s.table_name_ = sp.name;
  for (std::size_t i = 0; i < sp.frequency.size() && i < sp.density.size(); ++i) {
    const bool masked = i < sp.masked.size() && sp.masked[i] != 0;
    if (masked || !(sp.frequency[i] > 0) || !(sp.density[i] > 0)) continue;
    if (!s.table_omega_.empty() && sp.frequency[i] <= s.table_omega_.back()) {
      throw InputError(where, "frequencies must be ascending");
    }
    s.table_omega_.push_back(sp.frequency[i]);
    s.table_log_s_.push_back(std::log(sp.density[i]));
  }
  if (s.table_omega_.size() < 2) throw InputError(where, "expected at least two unmasked bins with positive density");
  return s;
}

std::optional<double> InputSpectrum::Spatial(double omega) const {
  if (!(omega > 0)) return std::nullopt;
  if (is_broken()) {
    return omega <= break_cpm_ ? a_ / (omega * omega) : a_ * break_cpm_ * break_cpm_ / std::pow(omega, 4);
  }
  if (is_power_law()) return a_ / std::pow(omega, n_);
  if (omega < table_omega_.front() || omega > table_omega_.back()) return std::nullopt;
  const auto it = std::upper_bound(table_omega_.begin(), table_omega_.end(), omega);
  const std::size_t j = std::min<std::size_t>(static_cast<std::size_t>(it - table_omega_.begin()),
                                              table_omega_.size() - 1);
  const std::size_t i = j - 1;
  const double t = std::log(omega / table_omega_[i]) / std::log(table_omega_[j] / table_omega_[i]);
  return std::exp(table_log_s_[i] + t * (table_log_s_[j] - table_log_s_[i]));
}

std::optional<double> InputSpectrum::Temporal(double f, double v) const {
  const auto s = Spatial(f / v);
  if (!s) return std::nullopt;
  return *s / v;
}

double InputSpectrum::TailVariance(double omega) const {
  if (!is_power_law() || !(n_ > 1)) {
    throw ValueError("input",
                     "the describing-function amplitude (eq 5.22) needs a power law with n > 1");
  }
  if (is_broken()) {
    // Integral of eq 3.33 from omega: A (1/omega - 1/Omega_c) below the break, and the -4 branch
    // A Omega_c^2 / (3 x^3) from max(omega, Omega_c).
    const double c = break_cpm_, x = std::max(omega, c);
    return (omega < c ? a_ * (1 / omega - 1 / c) : 0.0) + a_ * c * c / (3 * x * x * x);
  }
  return a_ * std::pow(omega, 1 - n_) / (n_ - 1);
}

std::string InputSpectrum::Describe() const {
  if (!is_power_law()) {
    return quantity_ + ": tabulated spectrum \"" + table_name_ + "\", " +
           FormatDouble(table_omega_.front()) + " to " + FormatDouble(table_omega_.back()) + " cycles/m";
  }
  if (is_broken()) {
    return quantity_ + ": S(Omega) = " + FormatDouble(a_) + " / Omega^2 below Omega_c = " + FormatDouble(break_cpm_) +
           " cycles/m, A Omega_c^2 / Omega^4 above (eq 3.33; A in m^2 cycles/m)";
  }
  return quantity_ + ": S(Omega) = " + FormatDouble(a_) + " / Omega^" + FormatDouble(n_) +
         " m^2/(cycles/m), Omega in cycles/m (A in m^2 (cycles/m)^" + FormatDouble(n_ - 1) + ")";
}

InputSpectrum ParsePowerLawOption(const std::string& text, const std::string& option) {
  const auto c1 = text.find(':');
  const auto c2 = c1 == std::string::npos ? std::string::npos : text.find(':', c1 + 1);
  if (c2 == std::string::npos) {
    throw OptionError(option, "got \"" + text + "\"; expected quantity:A:n, e.g. vertical_profile:5e-8:4");
  }
  const std::string q = text.substr(0, c1);
  if (!ParseQuantity(q)) {
    throw OptionError(option, "unknown quantity \"" + q + "\"" + DidYouMean(q, QuantityNames()) + "; expected " +
                                  AllQuantityNames());
  }
  double a = 0, n = 0;
  try {
    std::size_t used = 0;
    const std::string as = text.substr(c1 + 1, c2 - c1 - 1), ns = text.substr(c2 + 1);
    a = std::stod(as, &used);
    if (used != as.size()) throw std::invalid_argument("a");
    n = std::stod(ns, &used);
    if (used != ns.size()) throw std::invalid_argument("n");
  } catch (const std::exception&) {
    throw OptionError(option, "got \"" + text + "\"; A and n must be numbers");
  }
  // A in m^2 (cycles/m)^(n-1): every road of the thesis and the FRA classes lies within 1e-12 to
  // 1e-4; a value far outside is a slip of exponent or unit, and 1e308 overflows every response.
  constexpr double kMinA = 1e-15, kMaxA = 1e-2;
  if (!(a >= kMinA && a <= kMaxA)) {
    throw OptionError(option, "got A = " + FormatDouble(a) + "; expected A in [" + FormatDouble(kMinA) + ", " +
                                  FormatDouble(kMaxA) + "] m^2 (cycles/m)^(n-1) (the thesis's roads lie near 1e-8)");
  }
  if (!(n >= 0 && n <= 8)) throw OptionError(option, "got n = " + FormatDouble(n) + "; expected n in [0, 8]");
  return InputSpectrum::PowerLaw(q, a, n);
}

std::vector<Band> ThirdOctaveBands(double lo, double hi) {
  // IEC 61260-1 nominal centres for k mod 10 (1, 1.25, 1.6, ... 8 times a power of 10).
  static const double kNominal[10] = {1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0};
  std::vector<Band> bands;
  for (int k = -20; k <= 30; ++k) {
    const int decade = (k >= 0 ? k / 10 : -((-k + 9) / 10));
    const int r = k - 10 * decade;
    Band b;
    b.index = k;
    b.nominal_hz = kNominal[r] * std::pow(10.0, decade);
    b.centre_hz = std::pow(10.0, k / 10.0);
    b.lower_hz = b.centre_hz * std::pow(10.0, -1.0 / 20.0);
    b.upper_hz = b.centre_hz * std::pow(10.0, 1.0 / 20.0);
    if (b.nominal_hz >= lo * (1 - 1e-9) && b.nominal_hz <= hi * (1 + 1e-9)) bands.push_back(b);
  }
  return bands;
}

}  // namespace trackride::vehicle_response
