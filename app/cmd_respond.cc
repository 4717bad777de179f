// trackride respond: rms acceleration of every output of a vehicle in one-third-octave bands at
// a speed, for a track input spectrum (eq 2.62-2.63, 3.37, 4.1), with the wheel-rail forces
// (eq 4.24-4.29); its transfer functions; or its response to a step in one rail (§8.3-8.4).
#include <iostream>

#include "app/cli.h"
#include "app/stage_options.h"
#include "core/units.h"
#include "vehicle_response/catalogue.h"

namespace trackride::app {
namespace {

namespace vr = vehicle_response;

int RunRespond(const std::vector<std::string>& args) {
  return RunGuarded("respond", [&] {
    CommandLine cl("respond", "VEHICLE (--speed-mph V | --speed-kmh V) (--input quantity:A:n | --spectrum FILE.psd.json | "
                   "--transfer | --step-rail-mm H) [--json]",
                   "Band rms acceleration of every output of a vehicle at a speed, for a power-law or tabulated\n"
                   "track spectrum; lateral models with flange contact are solved by the describing function.\n"
                   "--transfer prints its transfer functions, --step-rail-mm its response to a step in one rail.\n"
                   "Text is rounded for people (about 4 significant digits); --json keeps full precision.");
    AddRespondOptions(cl.options);
    cl.AddPositional("vehicle", "VEHICLE");
    if (!cl.Parse(args)) return 0;
    const std::string vehicle = cl.values["vehicle"].as<std::string>();
    const vr::Vehicle v = vr::LoadVehicle(vehicle);
    const vr::LinearSystem s = vr::Assemble(v);
    const RespondRequest r = RespondRequestFrom(cl.values);
    // Every JSON output carries its provenance: the vehicle file (path as given, SHA-256) and the
    // options that shaped the result.
    Provenance p{.command = "respond", .options = r.provenance_options, .inputs = {vr::VehicleInputFile(vehicle)}};
    p.inputs.insert(p.inputs.end(), r.inputs.begin(), r.inputs.end());
    const auto print = [&](Json j, const std::string& text) {
      j["provenance"] = ToJson(p);
      std::cout << (cl.values["json"].as<bool>() ? j.dump(2) + "\n" : text);
      return 0;
    };
    return WithOptionNames(r.option_names, [&] {
      switch (r.kind) {
        case RespondRequest::Kind::kStep: {
          const vr::StepTable t = vr::StepResponseTable(v, s, r.step);
          return print(ToJson(t), FormatText(t));
        }
        case RespondRequest::Kind::kTransfer: {
          const vr::TransferTable t =
              vr::Transfer(s, r.grid, MphToMps(r.speed_mph), r.input ? &*r.input : nullptr);
          return print(ToJson(t), FormatText(t));
        }
        case RespondRequest::Kind::kBands:
          break;
      }
      const vr::RespondResult result = vr::Respond(v, s, *r.input, r.bands);
      return print(ToJson(result), FormatText(result));
    });
  });
}

const bool kRespondRegistered = RegisterCommand(
    {"respond", "band rms response of a vehicle to a track spectrum", 60, RunRespond});

}  // namespace
}  // namespace trackride::app
