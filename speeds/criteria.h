// Acceptability criteria (thesis chapter 4) as data: the ISO 2631 fatigue-decreased proficiency
// boundary for ride (§4.2), wheel climb (Nadal's ratio and the impulse limit, §4.3.2-4.3.5),
// wheel lift (§4.3.6-4.3.7) and the kinematic limits of twist and change of gradient (§4.3.8).
// The files are data/criteria/*.toml (docs/speeds.md); every value there cites its source.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/enum_names.h"

namespace trackride::speeds {

// ISO 2631 axes: z (through buttocks and head, vertical in a seat) and the transverse xy plane.
enum class RideAxis { kZ, kXY };
inline constexpr auto kRideAxisNames =
    MakeEnumNames<RideAxis>({{RideAxis::kZ, "z"}, {RideAxis::kXY, "xy"}});

// A daily exposure time the boundary tabulates, e.g. "1 h", "25 min".
struct Exposure {
  std::string label;  // as written: "1 h"
  double minutes = 0;
};
// Parses "<number> h" or "<number> min". Throws ValueError naming `field`.
Exposure ParseExposure(const std::string& text, const std::string& field);

// One piece of a boundary's shape: between from_hz and to_hz the limit is
// a_ref * (f / reference_hz)^exponent (ISO 2631 fatigue-decreased proficiency, docs/speeds.md: z is sqrt(4/f) below 4 Hz, flat to 8 Hz,
// f/8 above; xy is flat to 2 Hz, f/2 above).
struct ShapePiece {
  double from_hz = 0, to_hz = 0;
  double reference_hz = 1;
  double exponent = 0;
};

struct RideBoundary {
  std::vector<ShapePiece> shape;      // contiguous, ascending, covering [shape.front().from, back().to]
  std::vector<double> reference_mps2;  // a_ref per tabulated exposure (RideCriteria::exposures)
};

struct RideCriteria {
  std::string file;     // as shown to users (e.g. "criteria/iso2631_fdp.toml")
  std::string name;     // "ISO 2631 fatigue-decreased proficiency boundary"
  std::string source;
  std::string caveat;   // the levels are not checked against a printed copy; replaceable
  std::vector<Exposure> exposures;
  RideBoundary z, xy;

  // The rms acceleration limit [m/s^2] in the one-third-octave band of nominal centre f [Hz]
  // for a tabulated exposure (the shape evaluated at the nominal centre). Throws InputError
  // (field `field`) for an exposure the file does not tabulate, or a band outside the shape.
  double Limit(RideAxis axis, const Exposure& exposure, double nominal_hz, const std::string& field = "exposure") const;
  // Index of a tabulated exposure; throws InputError naming `field` and the tabulated ones.
  std::size_t ExposureIndex(const Exposure& e, const std::string& field) const;
};

// Nadal's derailment ratio Q/P = (tan d - mu) / (1 + mu tan d) (eq 4.11), positive angle of
// attack, flange contact angle d [rad], friction coefficient mu.
double NadalRatio(double flange_angle_rad, double friction);

// Parameters of the impulse limit (eq 4.13-4.16 with erratum 9, values of eq 4.21).
struct ImpulseParameters {
  double gyration_over_gauge = 1;  // K_w / 2a
  double wheelset_weight_n = 0;    // P_w = m g / 2
  double wheel_load_n = 0;         // P
  double flange_depth_m = 0;       // h
};
// The coefficient k [s] of the impulse limit Q/P <= k / t1 (eq 4.16):
// k = Nadal * (pi/2) * (K_w/2a) * sqrt(P_w h / (P g)); 0.024 s for the values of eq 4.21 (eq 4.22).
double ImpulseCoefficient_s(double nadal_ratio, const ImpulseParameters& p);

// x rounded to `figures` significant figures (0: unchanged). The thesis rounds 1.07 to 1
// (eq 4.20) and 0.8 * 0.024 to 0.02 (eq 4.23).
double RoundSignificant(double x, int figures);

struct WheelClimbCriteria {
  double flange_angle_deg = 70, friction = 0.3, margin = 0.8;
  ImpulseParameters impulse;
  int round_significant = 1;
  // Derived when the file is read:
  double nadal_ratio = 0;        // eq 4.11 (1.34 for 70 deg, 0.3: eq 4.19)
  double steady_exact = 0;       // margin * nadal (1.07)
  double steady_limit = 0;       // rounded (1: eq 4.20)
  double impulse_exact_s = 0;    // margin * k (0.0193 s)
  double impulse_limit_s = 0;    // rounded (0.02 s: eq 4.23)
  // The limit on Q/P for an oscillation of frequency f [Hz]: an impulse of duration
  // t1 = 1/(2f) (eq 4.26) may reach impulse_limit_s / t1, and never less than the steady limit
  // (Fig 4.13: the impulse limit only extends Nadal's ratio to short impulses).
  double LimitAt(double freq_hz) const;
};

struct WheelLiftCriteria {
  double ratio_at_lift = 1;  // Delta P / P = 1: the wheel leaves the rail (eq 4.27)
  double margin = 0.8;
  double limit = 0.8;        // ratio_at_lift * margin (eq 4.28)
};

// Kinematic limits (eq 4.30-4.34): margins on the geometric wheel-lift conditions.
struct KinematicCriteria {
  double twist_margin = 1;            // eq 4.31 has none
  double gradient_change_margin = 0.5;  // eq 4.34 halves eq 4.33 ("an additional margin")
};

// Twist limit [rad/m] for a vehicle of flange depth h, track gauge 2a, wheelbase 2b:
// d phi / dx <= h / (4 a b) (eq 4.30-4.31), phi the cross-level angle. 1 deg in 1.33 m for
// h = 25 mm, 2a = 0.76 m, 2b = 2.5 m (eq 4.32).
double TwistLimit_rad_per_m(double flange_depth_m, double gauge_m, double wheelbase_m, double margin = 1);
// Change-of-gradient limit [rad/m] for an overhang c with clearance z_c under its end:
// d theta / dx <= margin * z_c / c^2, z_c / (2 c^2) with the thesis's margin (eq 4.33-4.34,
// erratum 26); 1 deg in 1.78 m for z_c = 0.1 m, c = 2.26 m.
double GradientChangeLimit_rad_per_m(double clearance_m, double overhang_m, double margin = 0.5);
// A rate [rad/m] as "1 deg in L m": L = (pi/180) / rate.
double MetresPerDegree(double rate_rad_per_m);

struct CriteriaSet {
  RideCriteria ride;
  WheelClimbCriteria wheel_climb;
  WheelLiftCriteria wheel_lift;
  KinematicCriteria kinematic;
  std::vector<InputFile> files;  // "criteria/<name>" and SHA-256, for provenance

  Json ToJson() const;  // every value used, with its source
};

// Reads iso2631_fdp.toml, derailment.toml and kinematic.toml from `dir`. Throws InputError
// naming the file, line and key for a missing key or an out-of-range value.
CriteriaSet LoadCriteria(const std::filesystem::path& dir);

}  // namespace trackride::speeds
