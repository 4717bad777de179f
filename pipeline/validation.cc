#include "pipeline/validation.h"

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <memory>
#include <ostream>
#include <sstream>

#include "core/artefact.h"
#include "core/data_dir.h"
#include "pipeline/vehicle_model.h"
#include "speeds/search.h"
#include "speeds/table.h"
#include "vehicle_response/catalogue.h"
#include "vehicle_response/report.h"

namespace trackride::pipeline {
namespace {

namespace sp = speeds;
namespace vr = vehicle_response;

std::string Sci(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2e", v);
  return buf;
}

struct Loaded {
  sp::VehicleClass c;
  std::unique_ptr<VehicleResponseModel> vertical, lateral;
};

Loaded Load(const std::string& name, const sp::CriteriaSet& criteria) {
  Loaded l;
  l.c = sp::LoadClass(name, DataPath(DataKind::kClasses), criteria.ride);
  if (!l.c.vertical_model.empty()) {
    l.vertical = std::make_unique<VehicleResponseModel>(vr::LoadVehicle(l.c.vertical_model), vr::BandOptions{});
  }
  if (!l.c.lateral_model.empty()) {
    l.lateral = std::make_unique<VehicleResponseModel>(vr::LoadVehicle(l.c.lateral_model), vr::BandOptions{});
  }
  return l;
}

// The class's vertical-plane ride checks alone, at one vertical-profile A (n = 4), exposures
// as the class file sets them unless `exposure` is given.
sp::ClassResult VerticalRide(const Loaded& l, double a, const sp::CriteriaSet& criteria, const std::string& exposure = "") {
  sp::VehicleClass c = l.c;
  c.lateral_model.clear();
  std::erase_if(c.occupants, [](const sp::Occupant& o) { return o.model != sp::ModelPlane::kVertical; });
  c.wheels.clear();
  if (!exposure.empty()) {
    for (sp::Occupant& o : c.occupants) o.exposure = sp::ParseExposure(exposure, "exposure");
  }
  return sp::SearchClass(c, {.vertical = l.vertical.get()},
                         {sp::RoughnessFromDesign({.quantity = Quantity::kVerticalProfile, .a = a, .n = 4})}, criteria,
                         {});
}

std::string Limit(const sp::SpeedLimit& s) {
  if (s.below_min) return "fails at 2 mph";
  return (s.at_max ? ">= " : "") + FormatFixed(s.speed_mph, 2) + " mph";
}

double AmaxAt(const sp::CheckResult& k, double mph) {
  for (const auto& r : k.amax) {
    if (r.speed_mph == mph) return r.a_max;
  }
  return 0;
}

void CriteriaFigures(const sp::CriteriaSet& criteria, std::ostream& out) {
  out << "### Criteria figures (§4.3.4, §4.3.8)\n\n"
      << "| quantity | thesis | computed |\n|---|---|---|\n"
      << "| Nadal's ratio, delta = 70 deg, mu = 0.3 (eq 4.19) | 1.34 | "
      << FormatFixed(criteria.wheel_climb.nadal_ratio, 4) << " |\n"
      << "| 80 % of it (eq 4.20) | 1.07, used as 1 | "
      << FormatFixed(criteria.wheel_climb.steady_exact, 4) << ", used as "
      << sp::HumanNumber(criteria.wheel_climb.steady_limit) << " |\n"
      << "| impulse limit, eq 4.21's values (eq 4.22) | 0.024 / t1 | "
      << FormatFixed(criteria.wheel_climb.impulse_exact_s / criteria.wheel_climb.margin, 4)
      << " / t1 |\n"
      << "| 80 % of it (eq 4.23) | 0.02 / t1 | "
      << FormatFixed(criteria.wheel_climb.impulse_exact_s, 4) << " / t1, used as "
      << sp::HumanNumber(criteria.wheel_climb.impulse_limit_s) << " / t1 |\n"
      << "| twist, h = 25 mm, 2a = 0.76 m, 2b = 2.5 m (eq 4.32) | 1 deg in 1.33 m | 1 deg in "
      << FormatFixed(sp::MetresPerDegree(sp::TwistLimit_rad_per_m(0.025, 0.76, 2.5)), 3) << " m |\n"
      << "| change of gradient, z_c = 0.1 m, c = 2.26 m (eq 4.34) | 1 deg in 1.78 m | 1 deg in "
      << FormatFixed(sp::MetresPerDegree(sp::GradientChangeLimit_rad_per_m(0.1, 2.26)), 3)
      << " m |\n";
}

void TwoAxleCarOnPoorTrack(const Loaded& car, const sp::CriteriaSet& criteria, std::ostream& out) {
  const sp::ClassResult r = VerticalRide(car, 5e-7, criteria);
  out << "\n### Two-axle car on poor track (§8.5.2)\n\n"
      << "Thesis: on A = 5e-7 \"a fairly low maximum permissible speed of 8 mph is recommended on "
         "the basis of\n"
      << "the acceptability limits\" (from Fig 8.9, front of the car-body).\n\n"
      << "| seat | permissible at A = 5e-7 | A_max at 8 mph |\n|---|---|---|\n";
  for (const sp::CheckResult& k : r.checks) {
    out << "| " << k.check.output << " (" << k.check.exposure.label << ") | " << Limit(k.at_fitted)
        << " | " << Sci(AmaxAt(k, 8)) << " |\n";
  }
  const sp::CheckResult& front = r.checks[0];
  const double a8 = AmaxAt(front, 8), v = front.at_fitted.speed_mph;
  const double slope = std::log(5e-7 / a8) / std::log(8 / v);
  out << "\nAt the front seats the limit is " << FormatFixed(v, 2)
      << " mph; at 8 mph the largest acceptable A there is "
      << FormatFixed(100 * (1 - a8 / 5e-7), 0) << " % below 5e-7.\n"
      << "A_max falls steeply with speed here (as V^-" << FormatFixed(slope, 1) << " between "
      << FormatFixed(v, 1) << " and 8 mph: the car-body's pitch at 6.3 Hz), so a small\n"
      << "speed step is a large step in A: the thesis's recommendation, read off the logarithmic "
         "plot of Fig 8.9\n"
      << "and rounded to a whole mph, lies " << FormatFixed(8 - v, 1)
      << " mph above the model's limit. trackride reports the lower\n"
      << "speed, and the rear seats (" << FormatFixed(r.checks[1].at_fitted.speed_mph, 2)
      << " mph), which the thesis did not assess, govern.\n";
}

void GondolaCarOnConcreteTrack(const Loaded& gondola, const sp::CriteriaSet& criteria,
                               std::ostream& out) {
  const sp::ClassResult r4 = VerticalRide(gondola, 5e-8, criteria);
  const sp::ClassResult r1 = VerticalRide(gondola, 5e-8, criteria, "1 h");
  out << "\n### Gondola car on concrete track (§6.4.2)\n\n"
      << "Thesis: on A = 5e-8 \"the ride of the gondola car is acceptable at speeds in excess of "
         "30 mph ... The\n"
      << "ride of the locomotive is also acceptable (see Fig 6.13)\".\n\n"
      << "| point | exposure | permissible at A = 5e-8 | faster windows that pass again "
         "|\n|---|---|---|---|\n";
  for (const sp::ClassResult* r : {&r4, &r1}) {
    for (const sp::CheckResult& k : r->checks) {
      if (r == &r1 && k.check.role != sp::Role::kDriver) continue;
      std::string w;
      for (const auto& x : k.at_fitted.passing_windows_mph)
        w +=
            (w.empty() ? "" : ", ") + FormatFixed(x[0], 2) + " to " + FormatFixed(x[1], 2) + " mph";
      out << "| " << k.check.output << " | " << k.check.exposure.label << " | "
          << Limit(k.at_fitted) << " | " << (w.empty() ? "-" : w) << " |\n";
    }
  }
  out << "\nThe passengers' ride is acceptable to the scan's end (40 mph), as the thesis says. "
         "The\n"
      << "locomotive's bogie, on its stiff primary suspension, bounces at 4 Hz, where the z "
         "boundary is\n"
      << "lowest: against the driver's 4 h limit (§4.2.3) it fails from 12.5 mph; against the 1 h "
         "limit it\n"
      << "passes to the speed shown. The thesis's \"also acceptable\" is not reproduced at 4 h: "
         "its Fig 6.13 is\n"
      << "missing from the scan, so which exposure it drew cannot be checked. The model holds only "
         "the\n"
      << "locomotive's trailing bogie with its share of the body (§6.2.1), and the driver's seat "
         "is taken on\n"
      << "it (data/classes/gondola_car.toml); trackride keeps the 4 h limit for drivers, the safe "
         "side.\n";
}

void UnitTrainOnReasonableTrack(const Loaded& unit, const sp::CriteriaSet& criteria,
                                std::ostream& out) {
  const sp::ClassResult r = VerticalRide(unit, 5e-8, criteria);
  out << "\n### Unit train on track of a reasonable standard (§7.4.2)\n\n"
      << "Thesis: \"The ride in the cab is poor ... The ride in the car-body is acceptable for the "
         "operating\n"
      << "speeds of the train\" (A = 5e-8).\n\n| point | exposure | permissible at A = 5e-8 "
         "|\n|---|---|---|\n";
  for (const sp::CheckResult& k : r.checks) {
    out << "| " << k.check.output << " | " << k.check.exposure.label << " | " << Limit(k.at_fitted)
        << " |\n";
  }
  out << "\nThe cab limits the train well below the car-body, as the thesis finds.\n";
}

void TwoAxleLocomotive(const Loaded& loco, const sp::CriteriaSet& criteria, std::ostream& out) {
  const sp::ClassResult r5 = VerticalRide(loco, 5e-8, criteria),
                        r2 = VerticalRide(loco, 2e-8, criteria);
  out << "\n### Two-axle locomotive (§8.6.3)\n\n"
      << "Thesis: \"the vehicle is not really suitable for travelling at high speeds, particularly "
         "when the\n"
      << "track is of an inferior standard\".\n\n| A | driver (4 h) |\n|---|---|\n"
      << "| 2e-8 (newly laid) | " << Limit(r2.checks[0].at_fitted) << " |\n"
      << "| 5e-8 (concrete) | " << Limit(r5.checks[0].at_fitted) << " |\n";
}

// A_max at each of a few speeds, for every occupant of each class.
void AmaxAgainstSpeed(std::initializer_list<const Loaded*> classes, const sp::CriteriaSet& criteria,
                      std::ostream& out) {
  out << "\n### Largest permissible roughness against speed (Fig 6.14, 7.9, 7.11, 8.9, 8.13, "
         "9.1)\n\n"
      << "A_max(V) [m^2 (cycles/m)^3, n = 4] at which each occupant's ride is only just "
         "acceptable; a road\n"
      << "rougher than A_max at a speed may not be run at it.\n\n| class | point | exposure |";
  const double speeds[] = {5, 10, 15, 20, 25, 30};
  for (double v : speeds) out << " " << FormatFixed(v, 0) << " mph |";
  out << "\n|---|---|---|";
  for (std::size_t i = 0; i < std::size(speeds); ++i) out << "---|";
  out << "\n";
  for (const Loaded* l : classes) {
    const sp::ClassResult r = VerticalRide(*l, 5e-8, criteria);
    for (const sp::CheckResult& k : r.checks) {
      out << "| " << l->c.name << " | " << k.check.output << " | " << k.check.exposure.label
          << " |";
      for (double v : speeds) out << " " << Sci(AmaxAt(k, v)) << " |";
      out << "\n";
    }
  }
}

}  // namespace

std::string ValidationMarkdown() {
  std::ostringstream out;
  out << vr::ValidationMarkdown();
  const sp::CriteriaSet criteria = sp::LoadCriteria(DataPath(DataKind::kCriteria));
  out << "\n## Permissible speeds against the thesis (chapters 4, 6-9)\n\n"
      << "The speed search of `trackride speeds` (docs/speeds.md) on the shipped classes "
         "(data/classes) and\n"
      << "criteria (data/criteria), with exact design inputs (no interval): vertical profile S = A "
         "/ Omega^4.\n"
      << "The thesis reads its speeds and roughness limits off figures (Fig 6.14, 7.9, 7.11, 8.9, "
         "8.13,\n"
      << "9.1) that the scan does not hold, so the comparison is with its statements in the "
         "text.\n\n";
  CriteriaFigures(criteria, out);
  const Loaded car = Load("two_axle_car", criteria);
  const Loaded gondola = Load("gondola_car", criteria);
  const Loaded unit = Load("unit_train", criteria);
  const Loaded loco = Load("two_axle_locomotive", criteria);
  TwoAxleCarOnPoorTrack(car, criteria, out);
  GondolaCarOnConcreteTrack(gondola, criteria, out);
  UnitTrainOnReasonableTrack(unit, criteria, out);
  TwoAxleLocomotive(loco, criteria, out);
  AmaxAgainstSpeed({&car, &gondola, &unit, &loco}, criteria, out);
  return out.str();
}

}  // namespace trackride::pipeline
