// The whole speed search for one vehicle class (SearchClass: the grid scan, the refinement,
// the faster windows, A_max(V)) at a fitted roughness and the upper end of its interval, with
// the vehicle models' transfer functions factored once per frequency and reused across speeds
// (pipeline::VehicleResponseModel) or, with --direct, built and solved afresh at every frequency
// and speed (pipeline::DirectResponseModel). Timed from outside as a whole process (README.md); it
// prints the class's limits so that the two paths can be seen to agree. --vertical keeps the
// class's vertical-plane checks only.
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "core/data_dir.h"
#include "pipeline/vehicle_model.h"
#include "speeds/search.h"
#include "vehicle_response/catalogue.h"

namespace sp = trackride::speeds;
namespace pl = trackride::pipeline;
namespace vr = trackride::vehicle_response;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: speeds_bench CLASS [--direct] [--vertical]\n");
    return 1;
  }
  bool direct = false, vertical_only = false;
  for (int i = 2; i < argc; ++i) {
    direct |= std::strcmp(argv[i], "--direct") == 0;
    vertical_only |= std::strcmp(argv[i], "--vertical") == 0;
  }
  try {
    const sp::CriteriaSet criteria = sp::LoadCriteria(trackride::DataPath(trackride::DataKind::kCriteria));
    sp::VehicleClass c = sp::LoadClass(argv[1], trackride::DataPath(trackride::DataKind::kClasses), criteria.ride);
    if (vertical_only) {
      // The class's vertical-plane checks alone (no lateral model: a model with creep or flange
      // contact cannot reuse one factorisation across speeds).
      c.lateral_model.clear();
      std::erase_if(c.occupants, [](const sp::Occupant& o) { return o.model == sp::ModelPlane::kLateral; });
      std::erase_if(c.wheels, [](const sp::WheelCheck& w) { return w.model == sp::ModelPlane::kLateral; });
    }
    const auto make = [&](const std::string& name) -> std::unique_ptr<pl::VehicleResponseModel> {
      if (name.empty()) return nullptr;
      if (direct) return std::make_unique<pl::DirectResponseModel>(vr::LoadVehicle(name), vr::BandOptions{});
      return std::make_unique<pl::VehicleResponseModel>(vr::LoadVehicle(name), vr::BandOptions{});
    };
    const auto vertical = make(c.vertical_model), lateral = make(c.lateral_model);
    // A road like Ellington's concrete one (A = 5e-8, n = 4) with an interval of a factor 1.4,
    // lateral alignment estimated at 100 x a cross-level of 3e-8 (thesis §3.4).
    sp::Roughness v = sp::RoughnessFromDesign({.quantity = trackride::Quantity::kVerticalProfile, .a = 5e-8, .n = 4});
    v.upper = {{.quantity = trackride::Quantity::kVerticalProfile, .a = 7e-8, .n = 4}};
    sp::Roughness l = sp::RoughnessFromDesign({.quantity = trackride::Quantity::kLateralAlignment, .a = 3e-6, .n = 2});
    l.upper = {{.quantity = trackride::Quantity::kLateralAlignment, .a = 4.2e-6, .n = 2}};
    const sp::ClassResult r =
        sp::SearchClass(c, {.vertical = vertical.get(), .lateral = lateral.get()}, {v, l}, criteria, {});
    for (const sp::CheckResult& k : r.checks) {
      std::printf("%s\t%s\t%.2f\t%.2f\n", c.name.c_str(), k.check.name.c_str(), k.conservative.speed_mph,
                  k.at_fitted.speed_mph);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "speeds_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
