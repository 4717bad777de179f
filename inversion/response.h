// Instrument responses H(Omega): how each survey instrument sees the track (thesis section
// 3.2; the table in docs/spectral.md, "Instrument responses"). S_measured(Omega) = |H(Omega)|^2 S_track(Omega) (eq 3.7),
// Omega in cycles/m, both densities one-sided per cycles/m.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/artefact.h"
#include "core/channel.h"

namespace trackride::inversion {

// The measuring vehicle's axle on a resilient track (eq 3.21): half body m_b on the
// suspension k over the axle m, the axle on the track stiffness k_t. Defaults: the thesis's
// two-axle manriding car (section 3.2.3).
struct AxleModel {
  double wheel_mass_kg = 150;        // m, pair of wheels
  double half_body_mass_kg = 1000;   // m_b, half the car body
  double suspension_npm = 2e6;       // k, primary suspension
  double track_npm = 5e6;            // k_t, track stiffness

  void Validate() const;  // all > 0; throws ValueError naming the quantity ("axle.track_npm")
  Json ToJson() const;
  // |H_vp| = |z_axle / z_track| at freq_hz (eq 3.22-3.23, s = j omega):
  //   1 / |1 - (omega/omega_t)^2 + (omega_m/omega_t)^2 omega^2 / (omega^2 - omega_b^2)|,
  // omega_b^2 = k/m_b, omega_m^2 = k/m, omega_t^2 = k_t/m. Zero at omega = omega_b.
  double Ratio(double freq_hz) const;
  double BodyFrequencyHz() const;  // omega_b / 2 pi, the zero of H_vp
};

// One instrument's response. All magnitudes are of H from the track quantity [m] to the
// recorded signal in SI (rad, m or m/s^2), as functions of Omega [cycles/m].
class Response {
 public:
  virtual ~Response() = default;
  virtual std::string_view Name() const = 0;     // instrument name, e.g. "mid_chord"
  virtual std::string Formula() const = 0;       // |H|^2 as text, with the equation number
  virtual std::string SquaredUnit() const = 0;   // unit of |H|^2, e.g. "rad^2/m^2"
  virtual Json Parameters() const = 0;           // with units in the names
  virtual double MagnitudeSquared(double omega_cpm) const = 0;
  // |H| relative to the instrument's nominal gain (in [0, 1] for the chord instruments):
  // the quantity the masking rule's water level is compared with.
  virtual double RelativeMagnitude(double omega_cpm) const = 0;
  // Zeros of H in [lo, hi] cycles/m, ascending.
  virtual std::vector<double> ZerosIn(double lo_cpm, double hi_cpm) const = 0;
};

// Mid-chord (versine) of vertical profile or lateral alignment, eq 3.3-3.6 and 3.18:
// z_m = z(x) - [z(x+b) + z(x-b)]/2, H = 1 - cos(2 pi Omega b) = 2 sin^2(pi Omega b),
// |H|^2 [1], nominal gain 2, zeros Omega = k/b (eq 3.8).
class MidChordResponse final : public Response {
 public:
  explicit MidChordResponse(double half_base_m);
  std::string_view Name() const override { return "mid_chord"; }
  std::string Formula() const override;
  std::string SquaredUnit() const override { return "1"; }
  Json Parameters() const override;
  double MagnitudeSquared(double omega_cpm) const override;
  double RelativeMagnitude(double omega_cpm) const override;
  std::vector<double> ZerosIn(double lo_cpm, double hi_cpm) const override;

 private:
  double b_;
};

// Tilt transducer reading cross-level, eq 3.9-3.13: phi_m = [phi(x+b) + phi(x-b)]/2 with
// phi = (z_l - z_r)/2a, so from the cross-level (m) to phi_m (rad)
// |H| = |cos(2 pi Omega b)| / (2a)  (erratum 5: the scan prints sqrt(cos^2/2a)),
// |H|^2 [rad^2/m^2], nominal gain 1/(2a), zeros Omega = (2k+1)/(4b).
class TiltCrossLevelResponse final : public Response {
 public:
  TiltCrossLevelResponse(double half_base_m, double gauge_m);
  std::string_view Name() const override { return "tilt"; }
  std::string Formula() const override;
  std::string SquaredUnit() const override { return "rad^2/m^2"; }
  Json Parameters() const override;
  double MagnitudeSquared(double omega_cpm) const override;
  double RelativeMagnitude(double omega_cpm) const override;
  std::vector<double> ZerosIn(double lo_cpm, double hi_cpm) const override;

 private:
  double b_, gauge_;
};

// Tilt transducer turned to read gradient, eq 3.14-3.17: theta_m = [z(x-b) - z(x+b)]/(2b),
// H = -j sin(2 pi Omega b)/b, |H|^2 = sin^2(2 pi Omega b)/b^2 [rad^2/m^2], nominal gain 1/b,
// zeros Omega = k/(2b) including 0.
class TiltGradientResponse final : public Response {
 public:
  explicit TiltGradientResponse(double half_base_m);
  std::string_view Name() const override { return "gradient"; }
  std::string Formula() const override;
  std::string SquaredUnit() const override { return "rad^2/m^2"; }
  Json Parameters() const override;
  double MagnitudeSquared(double omega_cpm) const override;
  double RelativeMagnitude(double omega_cpm) const override;
  std::vector<double> ZerosIn(double lo_cpm, double hi_cpm) const override;

 private:
  double b_;
};

// Axle accelerometer on a vehicle at speed V (section 3.2.3). The axle's acceleration as a
// function of distance, a(x) = V^2 z''(x), has the spatial density
//   S_a(Omega) = (2 pi V Omega)^4 |H_vp(f = V Omega)|^2 S_z(Omega)   [(m/s^2)^2 per cycles/m],
// the spatial form of eq 3.19-3.20 (S_z(Omega) = V S_a(f) / (2 pi f)^4 with S_a(f) = S_a(Omega)/V).
// |H|^2 [1/s^4]. Without the vehicle correction H_vp = 1 (the axle follows the rail, as the
// thesis assumes when it applies eq 3.20); with it, H_vp of eq 3.23 (AxleModel).
// Zeros: Omega = 0, and with the correction Omega = f_b / V. Relative magnitude: |H_vp|.
class AxleAccelerometerResponse final : public Response {
 public:
  AxleAccelerometerResponse(double speed_mps, std::optional<AxleModel> correction);
  std::string_view Name() const override { return "axle_accelerometer"; }
  std::string Formula() const override;
  std::string SquaredUnit() const override { return "1/s^4"; }
  Json Parameters() const override;
  double MagnitudeSquared(double omega_cpm) const override;
  double RelativeMagnitude(double omega_cpm) const override;
  std::vector<double> ZerosIn(double lo_cpm, double hi_cpm) const override;
  double speed_mps() const { return v_; }

 private:
  double v_;
  std::optional<AxleModel> correction_;
};

// The track quantity recorded directly: H = 1.
class DirectResponse final : public Response {
 public:
  std::string_view Name() const override { return "direct"; }
  std::string Formula() const override { return "|H|^2 = 1"; }
  std::string SquaredUnit() const override { return "1"; }
  Json Parameters() const override { return Json::object(); }
  double MagnitudeSquared(double) const override { return 1.0; }
  double RelativeMagnitude(double) const override { return 1.0; }
  std::vector<double> ZerosIn(double, double) const override { return {}; }
};

// The response of a channel's instrument, with its parameters from the channel (half_base_m,
// speed_mps) and the survey (gauge_m). Throws InputError naming the field ("channel.instrument"
// when the instrument cannot measure the channel's quantity, "channel.half_base_m",
// "channel.speed_mps", "survey.gauge_m" when missing, not finite or <= 0); `file` is used in
// the messages.
std::unique_ptr<Response> MakeResponse(const Channel& channel, const SurveyInfo& survey,
                                       const std::optional<AxleModel>& correction,
                                       const std::string& file = "");

}  // namespace trackride::inversion
