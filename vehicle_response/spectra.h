// Track input spectra seen by a moving vehicle, and base-10 one-third-octave bands.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/spectrum.h"

namespace trackride::vehicle_response {

// A track input spectrum in the spatial domain, one-sided, Omega in cycles/m:
// a power law S(Omega) = A / Omega^n (eq 3.32; A in m^2 (cyc/m)^(n-1)) or a tabulated
// trackride::Spectrum of domain "track" (log-log interpolation between unmasked bins).
class InputSpectrum {
 public:
  static InputSpectrum PowerLaw(std::string quantity, double a, double n);
  // The broken law of eq 3.33: A / Omega^2 up to Omega_c, A Omega_c^2 / Omega^4 above
  // (A in m^2 cycles/m, Omega_c in cycles/m).
  static InputSpectrum Broken(std::string quantity, double a, double break_cpm);
  // Throws InputError if the spectrum is not a track-domain density in cycles/m with at least
  // two unmasked bins of positive density.
  static InputSpectrum Table(const Spectrum& s, const std::string& display_path);

  // S(Omega) [m^2/(cyc/m)]; nullopt outside the tabulated range (never extrapolated).
  std::optional<double> Spatial(double omega_cpm) const;
  // S_u(f) = S(Omega = f/V) / V [m^2/Hz] (eq 3.37, 3.38).
  std::optional<double> Temporal(double freq_hz, double speed_mps) const;
  // Integral of S from Omega to infinity [m^2]; power law with n > 1 only (eq 5.22), else
  // ValueError ("input").
  double TailVariance(double omega_cpm) const;

  // An analytic law (power or broken), not a table.
  bool is_power_law() const { return table_omega_.empty(); }
  bool is_broken() const { return break_cpm_ > 0; }
  double a() const { return a_; }
  double n() const { return n_; }
  const std::string& quantity() const { return quantity_; }
  std::string Describe() const;  // "vertical_profile: S = 5e-08 / Omega^4 m^2 (cyc/m)^3" or the table

 private:
  std::string quantity_;
  double a_ = 0, n_ = 0;
  double break_cpm_ = 0;  // > 0: the broken law (n_ = 2 below the break)
  std::vector<double> table_omega_, table_log_s_;
  std::string table_name_;
};

// Parses "quantity:A:n" (e.g. "vertical_profile:5e-8:4"). Throws OptionError naming `option`.
InputSpectrum ParsePowerLawOption(const std::string& text, const std::string& option);

struct Band {
  int index = 0;          // k: exact centre 10^(k/10) Hz
  double nominal_hz = 0;  // label (IEC 61260-1 preferred number)
  double centre_hz = 0;
  double lower_hz = 0, upper_hz = 0;  // centre * 10^(-/+ 1/20)
};

// The base-10 third-octave bands whose nominal centres lie in [lo, hi] Hz (base-10 bands;
// nominal centres as ISO 2631 tabulates its limits, docs/speeds.md).
std::vector<Band> ThirdOctaveBands(double lo_hz, double hi_hz);

}  // namespace trackride::vehicle_response
