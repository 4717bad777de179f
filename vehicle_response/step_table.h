// The step response of a vertical vehicle model sampled for people and machines: what
// `trackride respond --step-rail-mm` prints (thesis §8.3-8.4; the integration is
// ComputeStepResponse in response.h).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/artefact.h"
#include "vehicle_response/vehicle.h"
#include "vehicle_response/response.h"

namespace trackride::vehicle_response {

struct StepTableOptions {
  double rail_step_mm = 12;   // step in one rail [mm]; the vertical-profile input is half of it (eq 2.1)
  double speed_mps = 5.8;
  double duration_s = 3.0;    // simulated time [s]
  double dt_s = 1e-4;         // RK4 step [s]
  double sample_s = 0.005;    // printing interval [s]
  void Validate() const;      // ValueError naming rail_step_mm, sample_s (and StepOptions')
};

struct StepTable {
  std::string vehicle;
  double speed_mps = 0;
  double rail_step_mm = 0;
  double height_m = 0;  // vertical-profile step at every wheel in turn [m]
  double dt_s = 0;
  std::vector<double> t_s;                           // sampled times [s]
  std::vector<std::string> names, units, accel_units;  // per output: "m" | "rad", "m/s2" | "rad/s2"
  Eigen::MatrixXd displacement, acceleration;        // outputs x samples
  int rk4_steps = 0;                                 // the integration's quality
  std::string Input() const;   // "step of 12 mm in one rail = vertical-profile step of 0.006 m ..."
  std::string Method() const;  // the integration scheme and its step
};

// Integrates the step (ComputeStepResponse) and keeps the first sample at or after each
// multiple of sample_s. ValueError (rail_step_mm) unless `v` is a vertical model.
StepTable StepResponseTable(const Vehicle& v, const LinearSystem& s, const StepTableOptions& o);

// Full precision: vehicle, speed (m/s, mph, km/h), input, method, time_s, outputs, quality.
Json ToJson(const StepTable& t);
// A tab-separated table for people: time and each output's displacement and acceleration,
// about 4 significant digits; a value below a millionth of its column's largest prints as 0.
std::string FormatText(const StepTable& t);

}  // namespace trackride::vehicle_response
