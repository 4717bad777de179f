// The physical ranges trackride accepts, in one table. Every reader, writer, library and
// command that checks one of these quantities checks it against the entry here, so that a
// command accepts what its library computes and ingest reads what synth writes.
#pragma once

#include <string>

#include "core/track.h"
#include "core/units.h"

namespace trackride {

// An interval of a quantity in the unit its name ends with: [min, max], or (min, max] when the
// lower bound is not itself a value of the quantity (a speed of 0).
struct PhysicalRange {
  double min = 0;
  double max = 0;
  bool min_open = false;
  // False for NaN.
  constexpr bool Contains(double v) const { return (min_open ? v > min : v >= min) && v <= max; }
  // "[0.3, 2]", "(0, 224]": the bounds as FormatDouble writes them.
  std::string Text() const;
};

// ---- track geometry ----

// Track gauge 2a [m] (survey.toml gauge_m; synth specs; an artefact's survey.gauge_m). Wider
// than the span of the gauges in use, from 15 in (0.381 m) minimum-gauge lines to 1.676 m broad
// gauge: a value outside is a unit mistake (mm, ft).
inline constexpr PhysicalRange kTrackGauge_m{.min = 0.3, .max = 2.0};

// Half base b of a measuring vehicle [m] (survey.toml half_base_m; synth specs; a channel
// artefact's half_base_m): half the distance between the wheels a tilt, gradient or mid-chord
// reading spans. Under 1 mm a chord reads nothing at a track's wavelengths, over 20 m it is
// longer than any measuring vehicle.
inline constexpr PhysicalRange kHalfBase_m{.min = 1e-3, .max = 20.0};

// ---- speeds ----

// The fastest a mine vehicle runs, with a wide margin [mph]: manriding trains run at up to
// about 25 mph. It bounds a survey run's speed and the permissible-speed scan.
inline constexpr double kMaxMineVehicleSpeed_mph = 100;

// A survey run's steady speed [mph] (survey.toml speed_mph of a record against time or of an
// axle accelerometer; synth specs, where 0 means not given). Slower than 0.01 mph (16 m an
// hour) is no run but a unit mistake.
inline constexpr PhysicalRange kSurveySpeed_mph{.min = 0.01, .max = kMaxMineVehicleSpeed_mph};

// The survey speed a channel artefact states [m/s] (speed_mps of a record against time or of an
// axle accelerometer: survey.toml's speed_mph converted). Its reader allows a little more than
// kSurveySpeed_mph, so that every channel ingest writes reads back: 1 mm/s to 50 m/s (112 mph).
inline constexpr PhysicalRange kChannelSpeed_mps{.min = 1e-3, .max = 50.0};
static_assert(kChannelSpeed_mps.Contains(MphToMps(kSurveySpeed_mph.min)) &&
              kChannelSpeed_mps.Contains(MphToMps(kSurveySpeed_mph.max)));

// The speed a vehicle response model is evaluated at [mph] (respond, modes --speed; the
// library's band rms, transfer functions and step responses). The linear models are meant for
// mine vehicles, far slower; the bound keeps absurd numbers out of the arithmetic: 100 m/s,
// rounded up to a whole 224 mph so that the limit a command states in mph (or km/h) is the
// library's exactly. The library compares in m/s with kMaxModelSpeed_mps, the same bound.
inline constexpr PhysicalRange kModelSpeed_mph{.min = 0, .max = 224, .min_open = true};
inline constexpr double kMaxModelSpeed_mps = MphToMps(kModelSpeed_mph.max);  // 100.137 m/s

// Where the critical-speed scan ends unless told otherwise [mph] (modes --critical-speed;
// CriticalSpeedOptions): above the model speed range, so that "stable up to" covers every speed
// a response can be asked for.
inline constexpr double kCriticalSpeedScanTop_mph = 300;
static_assert(kCriticalSpeedScanTop_mph > kModelSpeed_mph.max);

// ---- readings ----

// The largest magnitude a reading can have on any track, by instrument and quantity
// (docs/formats.md, "Plausibility limits"): beyond it a value is a unit or digitising mistake.
// Ingest refuses such a reading (unless --no-magnitude-check) and synth refuses to write one.
struct PlausibilityLimit {
  double max_abs_si = 0;  // in the instrument's SI unit (rad, m, m/s2)
  const char* what = "";  // for messages: "a roll angle within 10 deg"
};
// `gauge_m` scales the limit of a cross-level measured directly.
PlausibilityLimit PlausibilityLimitOf(Instrument i, Quantity q, double gauge_m);

}  // namespace trackride
