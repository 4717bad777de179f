// Seeded synthesis of survey runs with a known track spectrum: the truth behind the samples
// and the tests. An irregularity with the one-sided spectrum S(Omega) = A / Omega^n is
// synthesised as a sum of cosines with exact amplitudes and random phases; it is then read
// through an instrument's geometry, evaluated from the definition of each instrument
// (shifted copies of the track, thesis section 3.2), not from its transfer function.
// docs/synth.md has the method, the spec format and the fields of truth.json.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel.h"
#include "core/survey_manifest.h"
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
  // false: exact amplitudes a_k (the deterministic-amplitude generator). true: each a_k is also scaled by an
  // independent Rayleigh variate sqrt(E), E ~ Exp(1), i.e. a stationary Gaussian process,
  // whose periodogram ordinates at Omega_k are S(Omega_k) * chi2_2 / 2 (for statistics tests).
  bool random_amplitudes = false;

  // Throws OptionError unless a > 0, n > 0, period_m > 0 and finite, and the band
  // [omega_min_cpm, omega_max_cpm] (omega_min_cpm > 0) holds at least one k / L.
  void Validate() const;
};

// How an instrument sees the track (thesis section 3.2, docs/spectral.md; b = half_base_m).
struct InstrumentGeometry {
  Instrument instrument = Instrument::kDirect;
  double half_base_m = 0;  // tilt, gradient, mid_chord
  double gauge_m = 0;      // 2a: tilt reads the roll angle (z_l - z_r) / 2a
  // Axle accelerometer: x = V t, so z''(t) = V^2 u''(x). The axle is taken to follow the rail
  // exactly (no wheel/track resilience, no suspension: |H_vp| = 1 of eq 3.21-3.23).
  double speed_mps = 0;

  // Throws OptionError if a value the instrument needs is missing (<= 0 or not finite).
  void Validate() const;
};

// u(x) = sum_k a_k cos(2 pi Omega_k x + phi_k), Omega_k = k / L over the band,
// a_k = sqrt(2 S(Omega_k) / L) so that the one-sided density of the realisation is exactly
// S at each Omega_k (bin width 1/L), phi_k uniform on [0, 2 pi) from the seed.
// Random numbers: std::mt19937_64 (its sequence is fixed by the C++ standard); uniforms are
// formed from the top 53 bits of each word, so a seed gives the same realisation everywhere.
// The phases come from mt19937_64(seed), one per component in ascending Omega; the Rayleigh
// factors from a second engine, so the phases do not depend on random_amplitudes.
class Irregularity {
 public:
  explicit Irregularity(const IrregularityOptions& options);  // Validate()s the options

  const IrregularityOptions& options() const { return options_; }
  const std::vector<double>& frequencies_cpm() const { return omega_cpm_; }
  const std::vector<double>& amplitudes_m() const { return amplitude_m_; }
  const std::vector<double>& phases_rad() const { return phase_rad_; }
  // Harmonic numbers k of the components: Omega_k = k / L.
  const std::vector<std::int64_t>& harmonics() const { return harmonic_; }
  // Exact variance of the realisation, sum a_k^2 / 2 [m^2].
  double Variance() const;
  // Exact variance over one period of the instrument's reading, sum |H(Omega_k)|^2 a_k^2 / 2,
  // with H the instrument's exact response to one component [SI unit of the reading, squared].
  double MeasuredVariance(const InstrumentGeometry& g) const;

  // The track quantity itself at each x [m].
  std::vector<double> Value(std::span<const double> x_m) const;
  // The instrument's reading at each x, in SI (rad, m or m/s^2), by the instrument's
  // definition. Direct evaluation: cost (components x points).
  //   tilt      phi_m = [u(x+b) + u(x-b)] / (2 * 2a)   (eq 3.10-3.11, u = z_l - z_r)
  //   gradient  theta_m = [u(x-b) - u(x+b)] / (2b)     (eq 3.15)
  //   mid_chord u(x) - [u(x+b) + u(x-b)] / 2           (eq 3.1-3.6)
  //   axle_accelerometer  V^2 u''(x)  (u'' of the cosine sum, term by term)
  //   direct    u(x)
  std::vector<double> Measure(const InstrumentGeometry& g, std::span<const double> x_m) const;
  // The same sum on the uniform grid x_i = i * dx_m, i < n, through one inverse FFT: each
  // component's shifted copies (or second derivative) become the exact factor
  // e^{+-j 2 pi Omega_k b} (or -(2 pi Omega_k)^2) on its complex amplitude, so this is the same
  // sum evaluated on a grid, to rounding. Requires n * dx_m == period_m (to 1e-9 relative) and
  // omega_max_cpm <= 1 / (2 dx_m). Throws OptionError otherwise.
  std::vector<double> MeasureOnGrid(const InstrumentGeometry& g, double dx_m, std::size_t n) const;

 private:
  IrregularityOptions options_;
  std::vector<double> omega_cpm_, amplitude_m_, phase_rad_;
  std::vector<std::int64_t> harmonic_;
};

// One channel of a synthetic survey run. Keys of the spec file: docs/synth.md. What survey.toml
// states of it is ManifestChannel's trackride::ChannelSpec.
struct ChannelSpec {
  std::string name;
  Quantity quantity = Quantity::kCrossLevel;
  Instrument instrument = Instrument::kTilt;
  PowerLaw law;                  // of the track quantity
  ChannelFormat format = ChannelFormat::kChart;  // digitised points | uniform samples
  double length_m = 92.16;       // surveyed length
  double half_base_m = 0;
  double speed_mph = 0;          // > 0 for a record logged by time, and for the accelerometer
  // chart: mean spacing of the digitised points, their relative jitter (0..1), the grid
  // spacing written to the manifest; a few points are written twice and out of order.
  double point_spacing_m = 0.18;
  double jitter = 0.5;
  double grid_spacing_m = 0.36;
  int duplicates = 3;            // chart: points written twice (same x, a second reading)
  int shuffled_runs = 2;         // chart: short runs of points written in reverse order
  int shuffled_run_points = 3;   // chart: points in each such run
  // logged: sample step in x_units: a distance (m, ft) or, if by_time, a time in s (then
  // speed_mph > 0 turns it into distance).
  bool by_time = false;
  double sample_step = 0.1;
  int missing_runs = 0;          // runs of missing values written as empty fields
  int missing_run_samples = 3;   // length of each run
  // units the file is written in (converted from SI), e.g. "deg", "mm", "g", "ft"
  std::string x_units = "m";
  std::string y_units;           // default: SI unit of the instrument's reading
  double reading_noise = 0;      // standard deviation of reading noise, in y_units
  double omega_max_cpm = 0;      // band top; default 1 / (2 * finest spacing)
  // Additions:
  double omega_min_cpm = 0;      // band bottom; default 1 / length_m
  double period_m = 0;           // L of the realisation; default 2 * length_m (not periodic)
  std::string file;              // CSV file name; default SafeFileStem(name) + ".csv"
  std::string x_column;          // default "distance" ("time" when by_time)
  std::string y_column;          // default from the instrument: roll, gradient, versine, accel
  double x_resolution = 0;       // x written rounded to this step, in x_units (0: exact)
  double y_resolution = 0;       // y written rounded to this step, in y_units (0: exact)
  bool random_amplitudes = false;  // Rayleigh amplitudes (a Gaussian process) instead of exact

  // Throws OptionError naming the key (e.g. "channel[2].half_base_m") and the allowed values:
  // the synthesis's own checks, then those of survey.toml (core/survey_manifest.h) of what the
  // channel states there.
  void Validate(const SurveyInfo& survey, std::size_t index) const;
};

// What survey.toml states of channel `c`, its defaults resolved: name, file, quantity,
// instrument, format, the x and y columns and units, half_base_m (tilt, gradient, mid_chord),
// spacing_m = grid_spacing_m (charts) and speed_mph (records by time and the axle
// accelerometer). A unit name that is not known leaves its column's unit empty.
trackride::ChannelSpec ManifestChannel(const ChannelSpec& c);

struct SurveySpec {
  SurveyInfo survey;
  std::uint64_t seed = 1;
  std::vector<ChannelSpec> channels;

  // The survey as survey.toml states it, each channel, unique names and files.
  void Validate() const;
};

// What the generator does for channel `index` of `spec`, with every default resolved: the
// irregularity (its seed derived from spec.seed and index), the geometry and the grid.
struct ChannelPlan {
  IrregularityOptions irregularity;
  InstrumentGeometry geometry;
  std::uint64_t record_seed = 0;  // drives jitter, duplicates, reading noise, missing runs
  std::string file, x_column, y_column, x_units, y_units;
  double step_m = 0;              // logged: distance between samples (chart: 0)
  std::size_t samples = 0;        // logged: number of samples written (chart: 0)
};
ChannelPlan PlanChannel(const SurveySpec& spec, std::size_t index);

// Reads a synthesis spec (TOML, docs/synth.md). Throws InputError naming the file, the line
// and the key for a malformed file, a missing or mistyped key, an unknown key or a bad value.
SurveySpec ReadSurveySpec(const std::filesystem::path& toml_path);

// Writes a survey run into `dir` (created if missing): survey.toml, one CSV per channel as a
// digitiser or logger would write it, and truth.json (A, n, band, seed, geometry, realised
// variance of each channel, noise, duplicated/shuffled points, missing runs). Same spec, same
// bytes. `provenance` (ToJson(Provenance)) is stored in truth.json; if null, a minimal one
// naming the command "synth" and the seed is made. Returns the file names written.
std::vector<std::string> WriteSurvey(const SurveySpec& spec, const std::filesystem::path& dir,
                                     const Json& provenance = Json());

}  // namespace trackride::synth
