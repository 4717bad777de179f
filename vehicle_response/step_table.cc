#include "vehicle_response/step_table.h"

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/units.h"

namespace trackride::vehicle_response {

void StepTableOptions::Validate() const {
  if (!(rail_step_mm != 0 && std::abs(rail_step_mm) <= 1000)) {
    throw ValueError("rail_step_mm", "must be a step up (> 0) or down (< 0) of at most 1000 mm");
  }
  if (!(sample_s > 0)) throw ValueError("sample_s", "must be > 0 s");
}

std::string StepTable::Input() const {
  return "step of " + FormatDouble(rail_step_mm) + " mm in one rail = vertical-profile step of " +
         FormatDouble(height_m) + " m at every wheel in turn";
}

std::string StepTable::Method() const {
  return "classical RK4 on (q, q' - M^-1 C u), dt = " + FormatDouble(dt_s) + " s, split at each wheel's step time";
}

StepTable StepResponseTable(const Vehicle& v, const LinearSystem& s, const StepTableOptions& o) {
  o.Validate();
  if (v.plane != Plane::kVertical) throw ValueError("rail_step_mm", "needs a vertical model");
  StepOptions so;
  so.height_m = 0.5e-3 * o.rail_step_mm;  // (z_l + z_r)/2 (eq 2.1)
  so.speed_mps = o.speed_mps;
  so.duration_s = o.duration_s;
  so.dt_s = o.dt_s;
  const StepResponse r = ComputeStepResponse(s, so);
  StepTable t{.vehicle = v.name, .speed_mps = o.speed_mps, .rail_step_mm = o.rail_step_mm, .height_m = so.height_m,
              .dt_s = so.dt_s, .rk4_steps = r.steps};
  std::vector<long> picks;
  double next = 0;
  for (std::size_t k = 0; k < r.t_s.size(); ++k) {
    if (r.t_s[k] + 1e-12 >= next) {
      picks.push_back(static_cast<long>(k));
      t.t_s.push_back(r.t_s[k]);
      next += o.sample_s;
    }
  }
  const long n_out = static_cast<long>(s.outputs.size()), n = static_cast<long>(picks.size());
  t.displacement.resize(n_out, n);
  t.acceleration.resize(n_out, n);
  for (long i = 0; i < n_out; ++i) {
    const auto& out = s.outputs[static_cast<std::size_t>(i)];
    t.names.push_back(out.name);
    t.units.push_back(out.unit);
    t.accel_units.push_back(out.unit == "rad" ? "rad/s2" : "m/s2");
    for (long k = 0; k < n; ++k) {
      t.displacement(i, k) = r.outputs(i, picks[static_cast<std::size_t>(k)]);
      t.acceleration(i, k) = r.output_acceleration(i, picks[static_cast<std::size_t>(k)]);
    }
  }
  return t;
}

Json ToJson(const StepTable& t) {
  Json j;
  j["vehicle"] = t.vehicle;
  j["speed"] = {{"m_per_s", t.speed_mps}, {"mph", MpsToMph(t.speed_mps)}, {"km_per_h", MpsToKmh(t.speed_mps)}};
  j["input"] = t.Input();
  j["method"] = t.Method();
  j["time_s"] = t.t_s;
  Json outs = Json::array();
  for (std::size_t o = 0; o < t.names.size(); ++o) {
    Json d = Json::array(), a = Json::array();
    for (long k = 0; k < t.displacement.cols(); ++k) {
      d.push_back(t.displacement(static_cast<long>(o), k));
      a.push_back(t.acceleration(static_cast<long>(o), k));
    }
    outs.push_back({{"name", t.names[o]}, {"unit", t.units[o]}, {"displacement", d},
                    {"acceleration_unit", t.accel_units[o]}, {"acceleration", a}});
  }
  j["outputs"] = outs;
  j["quality"] = {{"rk4_steps", t.rk4_steps}};
  return j;
}

std::string FormatText(const StepTable& t) {
  std::ostringstream out;
  out << "vehicle " << t.vehicle << ": " << t.Input() << ", " << RoundForPeople(MpsToMph(t.speed_mps)) << " mph ("
      << RoundForPeople(MpsToKmh(t.speed_mps)) << " km/h); " << t.Method() << "\ntime_s";
  for (std::size_t o = 0; o < t.names.size(); ++o) {
    out << '\t' << t.names[o] << '[' << t.units[o] << "]\t" << t.names[o] << "_accel[" << t.accel_units[o] << ']';
  }
  out << '\n';
  const Eigen::VectorXd d_max = t.displacement.cwiseAbs().rowwise().maxCoeff();
  const Eigen::VectorXd a_max = t.acceleration.cwiseAbs().rowwise().maxCoeff();
  for (std::size_t k = 0; k < t.t_s.size(); ++k) {
    out << RoundForPeople(t.t_s[k]);
    for (long o = 0; o < t.displacement.rows(); ++o) {
      const long c = static_cast<long>(k);
      out << '\t' << RoundForPeople(t.displacement(o, c), 4, 1e-6 * d_max(o)) << '\t'
          << RoundForPeople(t.acceleration(o, c), 4, 1e-6 * a_max(o));
    }
    out << '\n';
  }
  return out.str();
}

}  // namespace trackride::vehicle_response
