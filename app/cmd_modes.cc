// trackride modes: resonances of a vehicle (eq 5.44-5.46), the critical speed of a wheelset
// model (eq 5.38-5.48), or the generated docs/validation.md (--validation).
#include <iostream>

#include "app/cli.h"
#include "core/artefact.h"
#include "core/physical_ranges.h"
#include "core/units.h"
#include "pipeline/validation.h"
#include "vehicle_response/catalogue.h"
#include "vehicle_response/report.h"

namespace trackride::app {
namespace {

int RunModes(const std::vector<std::string>& args) {
  return RunGuarded("modes", [&] {
    CommandLine cl("modes", "VEHICLE [--speed-mph V | --speed-kmh V] [--critical-speed] [--json] | --validation [--out FILE]",
                   "Modes of a vehicle: undamped and damped frequency [Hz], damping ratio and dominant DOF of each\n"
                   "(eigenvalues of the first-order system, eq 5.44-5.46). Models with creep need a speed.");
    cl.options.add_options()("vehicle", po::value<std::string>(), "catalogue name or vehicle TOML file");
    AddSpeedOption(cl.options, "speed", "speed for models with creep (lateral wheelsets)");
    cl.options.add_options()("critical-speed", po::bool_switch(), "also find the critical (hunting) speed of a creep model");
    AddSpeedOption(cl.options, "v-max", "upper end of the critical-speed scan",
                   kCriticalSpeedScanTop_mph);
    cl.options.add_options()
        ("json", po::bool_switch(), "print JSON (full precision)")
        ("validation", po::bool_switch(), "write docs/validation.md (the thesis's tables beside the models)")
        ("out", po::value<std::string>(), "with --validation: file to write (default stdout)");
    cl.AddPositional("vehicle", "VEHICLE");
    if (!cl.Parse(args)) return 0;
    if (cl.values["validation"].as<bool>()) {
      const std::string md = pipeline::ValidationMarkdown();
      if (cl.values.count("out")) {
        WriteFileAtomically(cl.values["out"].as<std::string>(), md);
      } else {
        std::cout << md;
      }
      return 0;
    }
    if (!cl.values.count("vehicle")) throw UsageError("VEHICLE is missing (or --validation)");
    const auto v = vehicle_response::LoadVehicle(cl.values["vehicle"].as<std::string>());
    const auto s = vehicle_response::Assemble(v);
    const std::optional<double> mph = SpeedMphFrom(cl.values, "speed", kModelSpeed_mph.max);
    const std::optional<double> speed = mph ? std::optional(MphToMps(*mph)) : std::nullopt;
    const double v_max_mph = SpeedMphFrom(cl.values, "v-max").value_or(kCriticalSpeedScanTop_mph);
    if (s.SpeedDependent() && !speed) throw OptionError("--speed-mph", "vehicle \"" + v.name + "\" has creep terms (1/V): give a speed, --speed-mph or --speed-kmh");
    const auto modes = vehicle_response::ComputeModes(s, speed);
    std::optional<vehicle_response::CriticalSpeedResult> crit;
    if (cl.values["critical-speed"].as<bool>()) {
      if (!s.SpeedDependent()) throw OptionError("--critical-speed", "vehicle \"" + v.name + "\" has no creep terms: its modes do not depend on speed");
      vehicle_response::CriticalSpeedOptions co;
      co.v_max_mps = MphToMps(v_max_mph);
      crit = WithOptionNames({{"v_max_mps", SpeedOptionFrom(cl.values, "v-max")}},
                             [&] { return vehicle_response::CriticalSpeed(s, co); });
    }
    if (cl.values["json"].as<bool>()) {
      Json j = vehicle_response::ToJson(s, modes, crit);
      Provenance p;
      p.command = "modes";
      p.options = {{"vehicle", cl.values["vehicle"].as<std::string>()}};
      if (mph) p.options["speed_mph"] = *mph;
      p.options["critical_speed"] = crit.has_value();
      if (crit) p.options["v_max_mph"] = v_max_mph;
      p.inputs.push_back(vehicle_response::VehicleInputFile(cl.values["vehicle"].as<std::string>()));
      j["provenance"] = ToJson(p);
      std::cout << j.dump(2) << '\n';
    } else {
      std::cout << vehicle_response::FormatText(s, modes, crit);
    }
    return 0;
  });
}

const bool kModesRegistered =
    RegisterCommand({"modes", "resonances, damping and critical speed of a vehicle", 55, RunModes});

}  // namespace
}  // namespace trackride::app
