// Seeded synthesis of survey runs with a known track spectrum: the truth behind the samples
// and the tests. An irregularity with the one-sided spectrum S(Omega) = A / Omega^n is
// synthesised as a sum of cosines with exact amplitudes and random phases; it is then read
// through an instrument's geometry, evaluated from the definition of each instrument
// (shifted copies of the track, domain brief section 2), not from its transfer function.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/channel.h"
#include "core/track.h"

namespace trackride::synth {

// S(Omega) = a / Omega^n, Omega in cycles/m, S in m^2/(cycles/m), a in m^2 (cycles/m)^(n-1)
// (eq 3.32).
struct PowerLaw {
  double a = 0;
  double n = 2;
  double DensityAt(double omega_cpm) const;
};

struct IrregularityOptions {
  PowerLaw law;
  double period_m = 0;       // L: the realisation repeats after L; components at k/L
  double omega_min_cpm = 0;  // lowest component (>= 1/L)
  double omega_max_cpm = 0;  // highest component
  std::uint64_t seed = 1;
  // false: exact amplitudes a_k (the generator). true: each a_k is also scaled by an
  // independent Rayleigh variate sqrt(E), E ~ Exp(1), i.e. a stationary Gaussian process,
  // whose periodogram ordinates at Omega_k are S(Omega_k) * chi2_2 / 2 (for statistics tests).
  bool random_amplitudes = false;
};

// How an instrument sees the track (domain brief section 2; b = half_base_m).
struct InstrumentGeometry {
  Instrument instrument = Instrument::kDirect;
  double half_base_m = 0;  // tilt, gradient, mid_chord
  double gauge_m = 0;      // 2a: tilt reads the roll angle (z_l - z_r) / 2a
  double speed_mps = 0;    // axle accelerometer: x = V t, so z''(t) = V^2 u''(x)
};

// u(x) = sum_k a_k cos(2 pi Omega_k x + phi_k), Omega_k = k / L over the band,
// a_k = sqrt(2 S(Omega_k) / L) so that the one-sided density of the realisation is exactly
// S at each Omega_k (bin width 1/L), phi_k uniform on [0, 2 pi) from the seed.
class Irregularity {
 public:
  explicit Irregularity(const IrregularityOptions& options);

  const IrregularityOptions& options() const { return options_; }
  const std::vector<double>& frequencies_cpm() const { return omega_cpm_; }
  const std::vector<double>& amplitudes_m() const { return amplitude_m_; }
  const std::vector<double>& phases_rad() const { return phase_rad_; }
  // Exact variance of the realisation, sum a_k^2 / 2 [m^2].
  double Variance() const;

  // The track quantity itself at each x [m].
  std::vector<double> Value(std::span<const double> x_m) const;
  // The instrument's reading at each x, in SI (rad, m or m/s^2), by the instrument's
  // definition. Direct evaluation: cost (components x points).
  std::vector<double> Measure(const InstrumentGeometry& g, std::span<const double> x_m) const;
  // The same on the uniform grid x_i = i * dx_m, i < n, through one inverse FFT; requires
  // n * dx_m == period_m (to 1e-9 relative) and omega_max_cpm <= 1 / (2 dx_m).
  std::vector<double> MeasureOnGrid(const InstrumentGeometry& g, double dx_m, std::size_t n) const;

 private:
  IrregularityOptions options_;
  std::vector<double> omega_cpm_, amplitude_m_, phase_rad_;
};

// One channel of a synthetic survey run.
struct ChannelSpec {
  std::string name;
  Quantity quantity = Quantity::kCrossLevel;
  Instrument instrument = Instrument::kTilt;
  PowerLaw law;                  // of the track quantity
  std::string format = "chart";  // "chart" (digitised points) | "logged" (uniform samples)
  double length_m = 92.16;       // surveyed length
  double half_base_m = 0;
  double speed_mph = 0;          // > 0 for a record logged by time, and for the accelerometer
  // chart: mean spacing of the digitised points, their relative jitter (0..1), the grid
  // spacing written to the manifest; a few points are written twice and out of order.
  double point_spacing_m = 0.18;
  double jitter = 0.5;
  double grid_spacing_m = 0.36;
  // logged: sample step, in m (distance) or s (time, if speed_mph > 0 and by_time).
  bool by_time = false;
  double sample_step = 0.1;
  int missing_runs = 0;          // runs of missing values written as empty fields
  int missing_run_samples = 3;   // length of each run
  // units the file is written in (converted from SI), e.g. "deg", "mm", "g", "ft"
  std::string x_units = "m";
  std::string y_units;           // default: SI unit of the instrument's reading
  double reading_noise = 0;      // standard deviation of reading noise, in y_units
  double omega_max_cpm = 0;      // band top; default 1 / (2 * finest spacing)
};

struct SurveySpec {
  SurveyInfo survey;
  std::uint64_t seed = 1;
  std::vector<ChannelSpec> channels;
};

// Reads a synthesis spec (TOML, docs/formats.md "synth spec"). Throws InputError.
SurveySpec ReadSurveySpec(const std::filesystem::path& toml_path);

// Writes a survey run into `dir`: survey.toml, one CSV per channel as a digitiser or logger
// would write it, and truth.json (A, n, band, seed, geometry, realised variance of each
// channel). Same spec, same bytes.
void WriteSurvey(const SurveySpec& spec, const std::filesystem::path& dir);

}  // namespace trackride::synth
