// trackride respond: rms acceleration of every output of a vehicle in one-third-octave bands at
// a speed, for a track input spectrum (eq 2.62-2.63, 3.37, 4.1), with the wheel-rail forces
// (eq 4.24-4.29).
#include <iostream>
#include <vector>

#include "app/cli.h"
#include "core/artefact.h"
#include "core/spectrum_io.h"
#include "core/units.h"
#include "vehicle_response/catalogue.h"
#include "vehicle_response/report.h"

namespace trackride::app {
namespace {

int RunRespond(const std::vector<std::string>& args) {
  return RunGuarded("respond", [&] {
    CommandLine cl("respond", "VEHICLE --speed-mph V (--input quantity:A:n | --spectrum FILE.psd.json | --transfer | --step-rail-mm H) [--json]",
                   "Band rms acceleration of every output of a vehicle at a speed, for a power-law or tabulated "
                   "track spectrum; lateral models with flange contact are solved by the describing function.");
    cl.options.add_options()
        ("vehicle", po::value<std::string>()->required(), "catalogue name or vehicle TOML file")
        ("speed-mph", po::value<double>()->required(), "speed [mph]")
        ("input", po::value<std::string>(), "power law quantity:A:n, S = A/Omega^n, Omega in cycles/m (e.g. vertical_profile:5e-8:4)")
        ("spectrum", po::value<std::string>(), "tabulated track spectrum: a .psd.json artefact of domain \"track\"")
        ("bands", po::value<std::string>()->default_value("1:20"), "nominal centres of the first and last third-octave band [Hz], lo:hi")
        ("points-per-band", po::value<int>()->default_value(64), "Simpson intervals per band (even)")
        ("linear", po::bool_switch(), "ignore flange contact (tread stiffness only)")
        ("transfer", po::bool_switch(), "print the transfer functions H(f) of every output instead of band rms")
        ("step-rail-mm", po::value<double>(), "time response to a step of this height in one rail [mm] (vertical profile h/2, eq 2.1), RK4 (§8.3-8.4)")
        ("duration-s", po::value<double>()->default_value(3.0), "with --step-rail-mm: simulated time [s]")
        ("dt-s", po::value<double>()->default_value(1e-4, "1e-4"), "with --step-rail-mm: RK4 step [s]")
        ("sample-s", po::value<double>()->default_value(0.005, "0.005"), "with --step-rail-mm: printing interval [s]")
        ("f-min-hz", po::value<double>()->default_value(0.1, "0.1"), "with --transfer: first frequency [Hz]")
        ("f-max-hz", po::value<double>()->default_value(20.0), "with --transfer: last frequency [Hz]")
        ("step-hz", po::value<double>()->default_value(0.1, "0.1"), "with --transfer: frequency step [Hz]")
        ("json", po::bool_switch(), "print JSON");
    cl.positional.add("vehicle", 1);
    if (!cl.Parse(args)) return 0;
    const auto v = vehicle_response::LoadVehicle(cl.values["vehicle"].as<std::string>());
    const auto s = vehicle_response::Assemble(v);
    const double mph = cl.values["speed-mph"].as<double>();
    if (!(mph > 0 && mph <= 224)) throw OptionError("--speed-mph", "must be in (0, 224] mph");
    // Every JSON output carries its provenance: the vehicle file (path as given, SHA-256) and the
    // options that shaped the result.
    const std::string vehicle_arg = cl.values["vehicle"].as<std::string>();
    const InputFile vehicle_file = vehicle_response::VehicleInputFile(vehicle_arg);
    if (cl.values.count("step-rail-mm")) {
      if (v.plane != vehicle_response::Plane::kVertical) throw OptionError("--step-rail-mm", "needs a vertical model");
      vehicle_response::StepOptions so;
      so.height_m = 0.5e-3 * cl.values["step-rail-mm"].as<double>();  // (z_l + z_r)/2 (eq 2.1)
      so.speed_mps = MphToMps(mph);
      so.duration_s = cl.values["duration-s"].as<double>();
      so.dt_s = cl.values["dt-s"].as<double>();
      const double sample = cl.values["sample-s"].as<double>();
      if (!(sample > 0)) throw OptionError("--sample-s", "must be > 0 s");
      const auto r = vehicle_response::ComputeStepResponse(s, so);
      Json j;
      j["vehicle"] = v.name;
      j["speed"] = {{"m_per_s", so.speed_mps}, {"mph", mph}, {"km_per_h", MpsToKmh(so.speed_mps)}};
      j["input"] = "step of " + FormatDouble(cl.values["step-rail-mm"].as<double>()) +
                   " mm in one rail = vertical-profile step of " + FormatDouble(so.height_m) + " m at every wheel in turn";
      j["method"] = "classical RK4 on (q, q' - M^-1 C u), dt = " + FormatDouble(so.dt_s) + " s, split at each wheel's step time";
      Json t = Json::array(), outs = Json::array();
      std::vector<long> picks;
      double next = 0;
      for (std::size_t k = 0; k < r.t_s.size(); ++k) {
        if (r.t_s[k] + 1e-12 >= next) {
          picks.push_back(static_cast<long>(k));
          next += sample;
        }
      }
      for (long k : picks) t.push_back(r.t_s[static_cast<std::size_t>(k)]);
      for (std::size_t o = 0; o < s.outputs.size(); ++o) {
        Json d = Json::array(), a = Json::array();
        for (long k : picks) {
          d.push_back(r.outputs(static_cast<long>(o), k));
          a.push_back(r.output_acceleration(static_cast<long>(o), k));
        }
        const bool rot = s.outputs[o].unit == "rad";
        outs.push_back({{"name", s.outputs[o].name}, {"unit", s.outputs[o].unit}, {"displacement", d},
                        {"acceleration_unit", rot ? "rad/s2" : "m/s2"}, {"acceleration", a}});
      }
      j["time_s"] = t;
      j["outputs"] = outs;
      j["quality"] = {{"rk4_steps", r.steps}};
      Provenance p;
      p.command = "respond";
      p.options = {{"vehicle", vehicle_arg}, {"speed_mph", mph}, {"step_rail_mm", cl.values["step-rail-mm"].as<double>()},
                   {"duration_s", so.duration_s}, {"dt_s", so.dt_s}, {"sample_s", sample}};
      p.inputs.push_back(vehicle_file);
      j["provenance"] = ToJson(p);
      if (cl.values["json"].as<bool>()) {
        std::cout << j.dump(2) << '\n';
      } else {
        std::cout << "vehicle " << v.name << ": " << j["input"].get<std::string>() << ", " << mph << " mph ("
                  << FormatDouble(MpsToKmh(so.speed_mps)) << " km/h); " << j["method"].get<std::string>() << "\ntime_s";
        for (const auto& o : s.outputs) std::cout << '\t' << o.name << '[' << o.unit << ']' << '\t' << o.name << "_accel[" << (o.unit == "rad" ? "rad/s2" : "m/s2") << ']';
        std::cout << '\n';
        for (std::size_t i = 0; i < picks.size(); ++i) {
          std::cout << FormatDouble(t[i].get<double>());
          for (std::size_t o = 0; o < s.outputs.size(); ++o) {
            std::cout << '\t' << FormatDouble(outs[o]["displacement"][i].get<double>()) << '\t'
                      << FormatDouble(outs[o]["acceleration"][i].get<double>());
          }
          std::cout << '\n';
        }
      }
      return 0;
    }
    if (cl.values["transfer"].as<bool>()) {
      vehicle_response::FrequencyGridOptions g;
      g.f_min_hz = cl.values["f-min-hz"].as<double>();
      g.f_max_hz = cl.values["f-max-hz"].as<double>();
      g.step_hz = cl.values["step-hz"].as<double>();
      std::optional<vehicle_response::InputSpectrum> law;
      if (cl.values.count("input") && !cl.values["linear"].as<bool>()) {
        law = vehicle_response::ParsePowerLawOption(cl.values["input"].as<std::string>(), "--input");
      }
      const auto t = vehicle_response::Transfer(s, g, MphToMps(mph), law ? &*law : nullptr);
      if (cl.values["json"].as<bool>()) {
        Json j = vehicle_response::ToJson(t);
        Provenance p;
        p.command = "respond";
        p.options = {{"vehicle", vehicle_arg}, {"speed_mph", mph}, {"transfer", true},
                     {"f_min_hz", g.f_min_hz}, {"f_max_hz", g.f_max_hz}, {"step_hz", g.step_hz},
                     {"linear", cl.values["linear"].as<bool>()}};
        if (cl.values.count("input")) p.options["input"] = cl.values["input"].as<std::string>();
        p.inputs.push_back(vehicle_file);
        j["provenance"] = ToJson(p);
        std::cout << j.dump(2) << '\n';
      } else {
        std::cout << vehicle_response::FormatText(t);
      }
      return 0;
    }
    if (cl.values.count("input") == cl.values.count("spectrum")) {
      throw UsageError("give exactly one of --input quantity:A:n or --spectrum FILE");
    }
    std::optional<vehicle_response::InputSpectrum> input;
    std::string spectrum_hash;
    if (cl.values.count("input")) {
      input = vehicle_response::ParsePowerLawOption(cl.values["input"].as<std::string>(), "--input");
    } else {
      const std::string path = cl.values["spectrum"].as<std::string>();
      const auto art = ReadSpectrumArtefact(path);
      input = vehicle_response::InputSpectrum::Table(art.spectrum, path);
      spectrum_hash = Sha256File(path);
    }
    vehicle_response::RespondOptions o;
    o.speed_mps = MphToMps(mph);
    const std::string bands = cl.values["bands"].as<std::string>();
    const auto colon = bands.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("bands");
      o.bands.lo_hz = std::stod(bands.substr(0, colon));
      o.bands.hi_hz = std::stod(bands.substr(colon + 1));
    } catch (const std::exception&) {
      throw OptionError("--bands", "expected lo:hi in Hz, e.g. 1:20");
    }
    o.bands.points_per_band = cl.values["points-per-band"].as<int>();
    o.linear_only = cl.values["linear"].as<bool>();
    const auto r = vehicle_response::Respond(v, s, *input, o);
    if (cl.values["json"].as<bool>()) {
      Json j = vehicle_response::ToJson(r);
      Provenance p;
      p.command = "respond";
      p.options = {{"vehicle", vehicle_arg}, {"speed_mph", mph}, {"bands", bands},
                   {"points_per_band", o.bands.points_per_band}, {"linear", o.linear_only}};
      if (cl.values.count("input")) p.options["input"] = cl.values["input"].as<std::string>();
      p.inputs.push_back(vehicle_file);
      if (!spectrum_hash.empty()) p.inputs.push_back({cl.values["spectrum"].as<std::string>(), spectrum_hash});
      j["provenance"] = ToJson(p);
      std::cout << j.dump(2) << '\n';
    } else {
      std::cout << vehicle_response::FormatText(r);
    }
    return 0;
  });
}

const bool kRegistered = RegisterCommand({"respond", "band rms response of a vehicle to a track spectrum", 60, RunRespond});

}  // namespace
}  // namespace trackride::app
