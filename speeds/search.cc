#include "speeds/search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "core/physical_ranges.h"
#include "core/units.h"

namespace trackride::speeds {
namespace {

// Speeds on the grid are integers of refine_mph, so grid points are exact (8.00 mph, not
// 7.999999).
struct SpeedGrid {
  long min_ticks = 0, max_ticks = 0, step_ticks = 0;
  long ticks_per_mph = 100;
  double Mph(long ticks) const { return static_cast<double>(ticks) / static_cast<double>(ticks_per_mph); }
};

SpeedGrid MakeGrid(const SearchOptions& o) {
  SpeedGrid g;
  g.ticks_per_mph = std::lround(1 / o.refine_mph);
  g.min_ticks = std::lround(o.min_speed_mph / o.refine_mph);
  g.max_ticks = std::lround(o.max_speed_mph / o.refine_mph);
  g.step_ticks = std::lround(o.step_mph / o.refine_mph);
  return g;
}

const ResponseModel& ModelOf(const ClassModels& m, ModelPlane p) {
  return p == ModelPlane::kVertical ? *m.vertical : *m.lateral;
}

// Evaluates one model at one input, remembering each speed's rms (the refinement and the
// windows revisit speeds of the grid). For a linear model an input that differs from another
// only in A is that one's rms times sqrt(A / A_other): computed once, scaled.
class Evaluator {
 public:
  Evaluator(const ResponseModel& model, const TrackInput& input, Evaluator* base = nullptr)
      : model_(model), input_(input) {
    const bool same_shape = base != nullptr && base->input_.law == input.law && base->input_.n == input.n &&
                            base->input_.break_cpm == input.break_cpm && base->input_.quantity == input.quantity;
    if (same_shape && (model.linear() || base->input_.a == input.a)) {
      base_ = base;
      scale_ = std::sqrt(input.a / base->input_.a);
    }
  }
  const ModelResponse& At(long ticks, const SpeedGrid& g) {
    auto it = memo_.find(ticks);
    if (it != memo_.end()) return it->second;
    ModelResponse r;
    if (base_ != nullptr) {
      r = base_->At(ticks, g);
      for (OutputRms& o : r.outputs) {
        for (double& b : o.band_rms) b *= scale_;
        o.total_rms *= scale_;
      }
    } else {
      r = model_.Evaluate(MphToMps(g.Mph(ticks)), input_);
    }
    return memo_.emplace(ticks, std::move(r)).first->second;
  }

 private:
  const ResponseModel& model_;
  TrackInput input_;
  Evaluator* base_ = nullptr;
  double scale_ = 1;
  std::map<long, ModelResponse> memo_;
};

SpeedLimit Search(Evaluator& ev, const ResponseModel& model, const Check& check, const CriteriaSet& criteria,
                  const SearchOptions& o) {
  const SpeedGrid g = MakeGrid(o);
  const auto margin_at = [&](long t) { return CheckMargin(check, ev.At(t, g), model.bands(), criteria); };
  SpeedLimit r;
  const auto keep_rms = [&](long t) {
    const ModelResponse& m = ev.At(t, g);
    if (m.unstable_hz) return;  // no response to keep
    const OutputRms& out = m.outputs.at(check.output_index);
    r.band_rms_at_limit = out.band_rms;
    r.total_rms_at_limit = out.total_rms;
  };
  long first_fail = -1;
  for (long t = g.min_ticks; t <= g.max_ticks; t += g.step_ticks) {
    if (margin_at(t).margin < 1) {
      first_fail = t;
      break;
    }
  }
  if (first_fail < 0) {
    // Passes at every speed of the scan: the limit is the scan's end, and says so.
    long last = g.min_ticks;
    while (last + g.step_ticks <= g.max_ticks) last += g.step_ticks;
    r.at_max = true;
    r.speed_mph = g.Mph(last);
    r.at_limit = margin_at(last);
    keep_rms(last);
    return r;
  }
  if (first_fail == g.min_ticks) {
    r.below_min = true;
    r.speed_mph = 0;
    r.at_failure = margin_at(first_fail);
    r.at_limit = *r.at_failure;
    keep_rms(first_fail);
  } else {
    // Refine between the last passing grid speed and the first failing one, tick by tick: the
    // first failing tick is found exactly, not by a bisection that assumes one crossing.
    long pass = first_fail - g.step_ticks;
    for (long t = pass + 1; t <= first_fail; ++t) {
      if (margin_at(t).margin < 1) {
        first_fail = t;
        break;
      }
      pass = t;
    }
    r.speed_mph = g.Mph(pass);
    r.at_limit = margin_at(pass);
    r.at_failure = margin_at(first_fail);
    keep_rms(pass);
  }
  // Faster windows that pass again (information only).
  std::optional<long> open;
  long t = first_fail - (first_fail - g.min_ticks) % g.step_ticks;
  long last_grid = t;
  for (t += g.step_ticks; t <= g.max_ticks; t += g.step_ticks) {
    const bool pass = margin_at(t).margin >= 1;
    if (pass && !open) open = t;
    if (!pass && open) {
      r.passing_windows_mph.push_back({g.Mph(*open), g.Mph(last_grid)});
      open.reset();
    }
    last_grid = t;
  }
  if (open) r.passing_windows_mph.push_back({g.Mph(*open), g.Mph(last_grid)});
  return r;
}

std::string Num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// The lower of two limits (the conservative one); below_min is lowest of all.
const SpeedLimit& Lower(const SpeedLimit& a, const SpeedLimit& b) {
  if (a.below_min) return a;
  if (b.below_min) return b;
  return b.speed_mph < a.speed_mph ? b : a;
}

// The evaluators of one model at one roughness: at the fitted input and at each conservative
// one, shared by every check of that model so that each speed is computed once.
struct RoughnessEvaluators {
  const Roughness* rough = nullptr;
  Evaluator fitted;
  std::vector<Evaluator> upper;
  RoughnessEvaluators(const ResponseModel& model, const Roughness& r) : rough(&r), fitted(model, r.fitted) {
    upper.reserve(r.upper.size());
    for (const TrackInput& t : r.upper) upper.emplace_back(model, t, &fitted);
  }
  RoughnessEvaluators(const RoughnessEvaluators&) = delete;
};

// One check at one roughness: its limit at the fitted input and at the conservative ones, its
// flags, and for a ride check A_max(V).
CheckResult SearchCheck(const ResponseModel& model, const Check& k, RoughnessEvaluators& ev,
                        const CriteriaSet& criteria, const SearchOptions& o, const SpeedGrid& g) {
  const Roughness& rough = *ev.rough;
  CheckResult cr;
  cr.check = k;
  cr.input = rough.fitted.Describe();
  cr.bands = model.bands();
  cr.at_fitted = Search(ev.fitted, model, k, criteria, o);
  for (std::size_t i = 0; i < ev.upper.size(); ++i) {
    const SpeedLimit s = Search(ev.upper[i], model, k, criteria, o);
    cr.conservative = i == 0 ? s : Lower(cr.conservative, s);
  }
  if (rough.estimated) cr.flags.push_back("ESTIMATED");
  if (rough.quality == FitQuality::kRejected) cr.flags.push_back("POOR FIT");
  if (rough.quality == FitQuality::kDoubtful) cr.flags.push_back("DOUBTFUL FIT");
  if (!rough.plausible) cr.flags.push_back("IMPLAUSIBLE");
  if (k.kind != CriterionKind::kRide) return cr;
  // A_max(V) at the fitted n: rms is proportional to sqrt(A) in a linear model, so the largest
  // acceptable A is A margin^2 (§6.4.3); a model with flange contact is solved for it by
  // bisection in log A.
  cr.amax_n = rough.fitted.n;
  cr.amax_unit = "m^2 (cycles/m)^" + FormatDouble(rough.fitted.n - 1);
  const long step = std::lround(o.amax_step_mph / o.refine_mph);
  for (long t = g.min_ticks; t <= g.max_ticks; t += step) {
    const double v = MphToMps(g.Mph(t));
    Margin mg = CheckMargin(k, ev.fitted.At(t, g), model.bands(), criteria);
    double a_max = rough.fitted.a * mg.margin * mg.margin;  // 0 where the model is unstable
    if (!model.linear() && !mg.unstable) {
      double lo = std::log(a_max) - 5, hi = std::log(a_max) + 5;  // e^5: far beyond the sublinearity
      for (int it = 0; it < 60 && hi - lo > 1e-6; ++it) {
        TrackInput ti = rough.fitted;
        ti.a = std::exp(0.5 * (lo + hi));
        const Margin x = CheckMargin(k, model.Evaluate(v, ti), model.bands(), criteria);
        (x.margin >= 1 ? lo : hi) = 0.5 * (lo + hi);
        mg.band_hz = x.band_hz;
      }
      a_max = std::exp(lo);
    }
    cr.amax.push_back({.speed_mph = g.Mph(t), .a_max = a_max, .band_hz = mg.band_hz.value_or(0)});
  }
  return cr;
}

}  // namespace

std::string TrackInput::Describe() const {
  std::string s = std::string(QuantityName(quantity)) + " A = " + Num(a) + " m^2 (cycles/m)^" + Num(n - 1);
  if (law == RoughnessLaw::kBroken) return s + ", broken law at " + Num(break_cpm.value_or(0)) + " cycles/m";
  return s + ", n = " + Num(n);
}

Roughness RoughnessFromFit(const RoughnessFit& f, const std::string& file) {
  Roughness r;
  r.fitted = {.quantity = f.quantity, .law = f.law, .a = f.a, .n = f.n, .break_cpm = f.break_cpm};
  TrackInput up = r.fitted;
  up.a = f.a_ci95[1];
  if (!(up.a >= f.a) || !std::isfinite(up.a)) {
    throw InputError({.file = file, .field = "fits[].A_ci95"}, "expected an upper end >= A for " +
                                                                    std::string(QuantityName(f.quantity)));
  }
  r.upper.push_back(up);
  if (f.n_ci95) {
    for (double n : *f.n_ci95) {
      TrackInput t = up;
      t.n = n;
      r.upper.push_back(t);
    }
  }
  r.source = file + ": " + std::string(QuantityName(f.quantity)) + (f.channel.empty() ? "" : " [" + f.channel + "]");
  r.estimated = f.estimated;
  r.estimated_from = f.estimated_from;
  r.quality = f.quality;
  r.plausible = f.plausible;
  r.quality_reasons = f.quality_reasons;
  return r;
}

Roughness RoughnessFromDesign(const TrackInput& t, const std::string& source) {
  Roughness r;
  r.fitted = t;
  r.upper = {t};
  r.source = source;
  return r;
}

void SearchOptions::Validate() const {
  if (!(min_speed_mph >= 0.5 && min_speed_mph < max_speed_mph)) {
    throw ValueError("min_speed_mph", "must be at least 0.5 mph and below the maximum speed");
  }
  if (!(max_speed_mph <= kMaxMineVehicleSpeed_mph)) {
    throw ValueError("max_speed_mph",
                     "must be at most " + FormatDouble(kMaxMineVehicleSpeed_mph) + " mph (" +
                         FormatFixed(MpsToKmh(MphToMps(kMaxMineVehicleSpeed_mph)), 0) + " km/h)");
  }
  if (!(refine_mph >= 0.001 && refine_mph <= step_mph) ||
      std::abs(1 / refine_mph - std::round(1 / refine_mph)) > 1e-6) {
    throw ValueError("refine_mph",
                     "must divide 1 mph into a whole number of steps (0.01, 0.005, ...) and be at "
                     "most the step");
  }
  if (!(step_mph > 0 && step_mph <= 1)) throw ValueError("step_mph", "must be in (0, 1] mph");
  const double ratio = step_mph / refine_mph;
  if (std::abs(ratio - std::round(ratio)) > 1e-6) {
    throw ValueError("step_mph", "must be a whole multiple of the refinement " +
                                     FormatDouble(refine_mph) + " mph");
  }
  const double mins = min_speed_mph / refine_mph;
  if (std::abs(mins - std::round(mins)) > 1e-6) {
    throw ValueError("min_speed_mph", "must be a whole multiple of the refinement " +
                                          FormatDouble(refine_mph) + " mph");
  }
  if (!(amax_step_mph >= step_mph && amax_step_mph <= 10)) {
    throw ValueError("amax_step_mph", "must be in [step, 10] mph");
  }
}

Json SearchOptions::ToJson() const {
  return {{"min_speed_mph", min_speed_mph}, {"max_speed_mph", max_speed_mph}, {"step_mph", step_mph},
          {"refine_mph", refine_mph}, {"amax_step_mph", amax_step_mph}};
}

std::vector<Check> BuildChecks(const VehicleClass& c, const ClassModels& m, const CriteriaSet& criteria) {
  const auto find = [&](ModelPlane plane, const std::string& output, int line, const std::string& key) {
    const ResponseModel* model = plane == ModelPlane::kVertical ? m.vertical : m.lateral;
    const InputLocation at{.file = c.file, .line = line, .field = key};
    if (model == nullptr)
      throw InputError(at,
                       "the class has no " + std::string(kModelPlaneNames.Name(plane)) + " model");
    const auto& names = model->output_names();
    const auto it = std::find(names.begin(), names.end(), output);
    if (it == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw InputError(at, "vehicle \"" + model->vehicle() + "\" has no output \"" + output + "\" (outputs: " + list + ")");
    }
    return static_cast<std::size_t>(it - names.begin());
  };
  std::vector<Check> checks;
  for (std::size_t i = 0; i < c.occupants.size(); ++i) {
    const Occupant& o = c.occupants[i];
    const std::string key = "occupant[" + std::to_string(i) + "].output";
    Check k;
    k.kind = CriterionKind::kRide;
    k.name = o.name;
    k.model = o.model;
    k.output = o.output;
    k.output_index = find(o.model, o.output, o.line, key);
    const ResponseModel& model = ModelOf(m, o.model);
    if (!model.output_is_translation(k.output_index)) {
      throw InputError({.file = c.file, .line = o.line, .field = key},
                       "output \"" + o.output + "\" is a rotation; a ride is judged on a point's acceleration in m/s^2");
    }
    k.role = o.role;
    k.axis = o.axis;
    k.exposure = o.exposure;
    for (const BandInfo& b : model.bands()) {
      k.band_limit_mps2.push_back(criteria.ride.Limit(o.axis, o.exposure, b.nominal_hz, key));
    }
    checks.push_back(std::move(k));
  }
  for (std::size_t i = 0; i < c.wheels.size(); ++i) {
    const WheelCheck& w = c.wheels[i];
    const std::string key = "wheel[" + std::to_string(i) + "].output";
    Check k;
    k.kind = w.criterion == WheelCriterion::kWheelClimb ? CriterionKind::kWheelClimb : CriterionKind::kWheelLift;
    k.name = w.name;
    k.model = w.model;
    k.output = w.output;
    k.output_index = find(w.model, w.output, w.line, key);
    if (!ModelOf(m, w.model).output_is_translation(k.output_index)) {
      throw InputError({.file = c.file, .line = w.line, .field = key},
                       "output \"" + w.output + "\" is a rotation; a wheel force needs an acceleration in m/s^2");
    }
    k.force_mass_kg = w.force_mass_kg;
    k.wheel_load_n = w.wheel_load_n;
    checks.push_back(std::move(k));
  }
  return checks;
}

Margin CheckMargin(const Check& check, const ModelResponse& response, const std::vector<BandInfo>& bands,
                   const CriteriaSet& criteria) {
  Margin m;
  if (response.unstable_hz) {
    // No steady response exists: every criterion on the model fails at this speed.
    m.unstable = true;
    m.freq_hz = *response.unstable_hz;
    return m;
  }
  const OutputRms& r = response.outputs.at(check.output_index);
  if (check.kind == CriterionKind::kRide) {
    m.margin = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < bands.size(); ++b) {
      const double x = r.band_rms[b];
      if (!std::isfinite(x)) throw std::logic_error("band rms not finite");  // the model throws first
      const double mb = x > 0 ? check.band_limit_mps2[b] / x : std::numeric_limits<double>::infinity();
      if (!m.band_hz || mb < m.margin) {
        m.margin = mb;
        m.band_hz = bands[b].nominal_hz;
        m.value = x;
        m.limit = check.band_limit_mps2[b];
      }
    }
    return m;
  }
  // The oscillation's frequency for the impulse limit (eq 4.26): the band of largest rms.
  std::size_t dominant = 0;
  for (std::size_t b = 1; b < bands.size(); ++b) {
    if (r.band_rms[b] > r.band_rms[dominant]) dominant = b;
  }
  m.freq_hz = bands[dominant].centre_hz;
  m.value = std::sqrt(2.0) * check.force_mass_kg * r.total_rms / check.wheel_load_n;  // eq 4.24-4.25, 4.29
  m.limit = check.kind == CriterionKind::kWheelClimb ? criteria.wheel_climb.LimitAt(m.freq_hz) : criteria.wheel_lift.limit;
  m.margin = m.value > 0 ? m.limit / m.value : std::numeric_limits<double>::infinity();
  return m;
}

SpeedLimit SearchLimit(const ResponseModel& model, const Check& check, const TrackInput& input,
                       const CriteriaSet& criteria, const SearchOptions& o) {
  Evaluator ev(model, input);
  return Search(ev, model, check, criteria, o);
}

ClassResult SearchClass(const VehicleClass& c, const ClassModels& m, const std::vector<Roughness>& inputs,
                        const CriteriaSet& criteria, const SearchOptions& o) {
  o.Validate();
  ClassResult r;
  r.vehicle_class = c;
  const std::vector<Check> checks = BuildChecks(c, m, criteria);
  const SpeedGrid g = MakeGrid(o);
  const auto rank = [](const SpeedLimit& s) { return s.below_min ? -1.0 : s.speed_mph; };
  for (const ResponseModel* model : {m.vertical, m.lateral}) {
    if (model == nullptr) continue;
    std::vector<const Roughness*> candidates;
    for (const Roughness& x : inputs) {
      if (x.fitted.quantity == model->input_quantity()) candidates.push_back(&x);
    }
    // A missing input leaves the class without a speed (a speed that ignores a model is
    // unsafe); the checks of its other model are still reported.
    if (candidates.empty()) {
      r.gap += (r.gap.empty() ? "" : "; ") + std::string("no ") + std::string(QuantityName(model->input_quantity())) +
               " roughness for the " + model->vehicle() + " model";
      if (std::find(r.flags.begin(), r.flags.end(), "MISSING INPUT") == r.flags.end()) r.flags.push_back("MISSING INPUT");
      continue;
    }
    std::vector<std::unique_ptr<RoughnessEvaluators>> evaluators;  // stable addresses: `upper` points at `fitted`
    for (const Roughness* rough : candidates) evaluators.push_back(std::make_unique<RoughnessEvaluators>(*model, *rough));
    for (const Check& k : checks) {
      if (&ModelOf(m, k.model) != model) continue;
      std::optional<CheckResult> best;
      for (const auto& ev : evaluators) {
        CheckResult cr = SearchCheck(*model, k, *ev, criteria, o, g);
        if (!best || rank(cr.conservative) < rank(best->conservative)) best = std::move(cr);
      }
      r.checks.push_back(std::move(*best));
    }
  }
  // The class's speed: the lowest conservative limit over its checks (failing at walking pace
  // is lowest of all).
  for (std::size_t i = 0; i < r.checks.size(); ++i) {
    const CheckResult& k = r.checks[i];
    if (i == 0 || rank(k.conservative) < rank(r.checks[r.governing_check].conservative)) r.governing_check = i;
    const double fitted = std::max(0.0, rank(k.at_fitted));
    r.at_fitted_mph = i == 0 ? fitted : std::min(*r.at_fitted_mph, fitted);
    for (const std::string& f : k.flags) {
      if (std::find(r.flags.begin(), r.flags.end(), f) == r.flags.end()) r.flags.push_back(f);
    }
  }
  if (!r.checks.empty()) {
    const SpeedLimit& lim = r.checks[r.governing_check].conservative;
    r.permissible_mph = lim.speed_mph;
    r.below_min = lim.below_min;
    r.at_max = lim.at_max;
  }
  if (!r.gap.empty() || r.checks.empty()) {
    if (r.gap.empty()) r.gap = "the class has no check";
    r.permissible_mph.reset();
  } else if (r.below_min) {
    r.gap = "fails " + std::string(kCriterionNames.Name(r.checks[r.governing_check].check.kind)) +
            " at " + FormatDouble(o.min_speed_mph) + " mph (walking pace)";
    r.permissible_mph.reset();
    r.flags.push_back("NOT PERMITTED");
  }
  return r;
}

void ApplyKinematic(ClassResult& r, std::vector<KinematicResult> kinematic) {
  r.kinematic = std::move(kinematic);
  std::string where;
  for (const KinematicResult& k : r.kinematic) {
    if (k.exceeded()) where += (where.empty() ? "" : "; ") + k.Summary();
  }
  if (where.empty()) return;
  r.permissible_mph.reset();
  r.gap = "no dynamic speed: " + where;
  r.flags.insert(r.flags.begin(), "KINEMATIC");
}

}  // namespace trackride::speeds
