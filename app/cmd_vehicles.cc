// trackride vehicles: lists the vehicle catalogue (vehicle_response/catalogue) or describes one
// vehicle file. Output to stdout; --json for machines.
#include <iostream>

#include "app/cli.h"
#include "core/artefact.h"
#include "vehicle_response/catalogue.h"
#include "vehicle_response/report.h"

namespace trackride::app {
namespace {

int RunVehicles(const std::vector<std::string>& args) {
  return RunGuarded("vehicles", [&] {
    CommandLine cl("vehicles", "[VEHICLE] [--json]",
                   "Lists the catalogue of the thesis's vehicles, or describes one vehicle (a catalogue "
                   "name or a TOML file, format in docs/vehicles.md).");
    cl.options.add_options()
        ("vehicle", po::value<std::string>(), "catalogue name or vehicle TOML file (default: the whole catalogue)")
        ("json", po::bool_switch(), "print JSON instead of a table");
    cl.AddPositional("vehicle", "VEHICLE");
    if (!cl.Parse(args)) return 0;
    std::vector<std::string> names;
    if (cl.values.count("vehicle")) {
      names.push_back(cl.values["vehicle"].as<std::string>());
    } else {
      names = vehicle_response::CatalogueNames();
    }
    Json all = Json::array();
    for (const auto& n : names) {
      const auto v = vehicle_response::LoadVehicle(n);
      const auto s = vehicle_response::Assemble(v);
      all.push_back(vehicle_response::VehicleSummaryJson(v, s));
    }
    if (cl.values["json"].as<bool>()) {
      std::cout << Json{{"vehicles", all}}.dump(2) << '\n';
      return 0;
    }
    for (const auto& j : all) {
      std::cout << j["name"].get<std::string>() << "\t" << j["plane"].get<std::string>() << ", "
                << j["dofs"].get<int>() << " DOF, " << j["inputs"].get<int>() << " inputs ("
                << j["input_quantity"].get<std::string>() << ")"
                << (j["flange_contact"].get<bool>() ? ", flange contact" : "") << "\n    "
                << j["description"].get<std::string>() << "\n    source: " << j["source"].get<std::string>()
                << "\n    outputs:";
      for (const auto& o : j["outputs"]) std::cout << ' ' << o.get<std::string>();
      std::cout << '\n';
    }
    return 0;
  });
}

const bool kVehiclesRegistered = RegisterCommand(
    {"vehicles", "list the vehicle catalogue or describe a vehicle file", 50, RunVehicles});

}  // namespace
}  // namespace trackride::app
