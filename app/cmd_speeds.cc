// trackride speeds: the permissible speed of each vehicle class on a road (or in a design
// study), what limits it, and how sure we are.
#include <iostream>
#include <optional>

#include "app/cli.h"
#include "app/stage_options.h"
#include "core/channel_io.h"
#include "core/data_dir.h"
#include "core/output_folder.h"
#include "core/units.h"
#include "pipeline/stages.h"
#include "vehicle_response/spectra.h"

namespace trackride::app {
namespace {

namespace fs = std::filesystem;

int RunSpeeds(const std::vector<std::string>& args) {
  return RunGuarded("speeds", [&] {
    CommandLine cl("speeds", "FIT_DIR --out DIR [--ingest DIR] [--class NAME ...] | --input quantity:A:n ... [--class NAME ...]",
                   "The permissible speed of each vehicle class on a road: the highest speed at which every\n"
                   "criterion (ISO 2631 ride limits for passengers and drivers, wheel climb Q/P, wheel lift\n"
                   "dP/P) holds at every speed from walking pace up, at the conservative end of the fitted\n"
                   "roughness's 95 % interval; twist and change of gradient checked on the survey record.\n"
                   "Reads a fit folder (trackride fit) and writes DIR/speeds.csv, speeds.json, speeds.md\n"
                   "and amax.csv (the largest permissible roughness against speed). Without a fit folder,\n"
                   "--input gives a design study. Method: docs/speeds.md; files: docs/formats.md.");
    cl.options.add_options()
        ("input-dir", po::value<std::string>(), "folder written by trackride fit")
        ("out", po::value<std::string>(), "output folder (created, or replaced as a whole if trackride wrote it); "
                                          "required with FIT_DIR")
        ("ingest", po::value<std::string>(),
         "folder written by trackride ingest for the same survey: the record the kinematic limits are checked on")
        ("input", po::value<std::vector<std::string>>()->composing(),
         "design study: roughness quantity:A:n, e.g. vertical_profile:5e-7:4 (A in m^2 (cycles/m)^(n-1)); repeatable")
        ("json", po::bool_switch(), "print speeds.json to stdout instead of the summary")
        ("data-dir", po::value<std::string>(),
         "folder holding criteria/, classes/, vehicles/ (default: the installed data, or $TRACKRIDE_DATA)");
    AddSpeedsOptions(cl.options);
    cl.positional.add("input-dir", 1);
    if (!cl.Parse(args)) return 0;
    const auto& v = cl.values;
    if (v.count("data-dir")) SetDataDir(v["data-dir"].as<std::string>());
    const pipeline::SpeedsStageOptions o = SpeedsOptionsFrom(v);

    if (v.count("input-dir") && v.count("input")) throw UsageError("give FIT_DIR or --input, not both");
    if (!v.count("input-dir") && !v.count("input")) throw UsageError("FIT_DIR or --input quantity:A:n is required");
    if (v.count("input-dir") && !v.count("out")) throw UsageError("--out DIR is required with FIT_DIR");
    if (v.count("input") && v.count("ingest")) throw UsageError("--ingest needs FIT_DIR (a design study has no survey record)");

    speeds::SpeedsArtefact a;
    if (v.count("input-dir")) {
      // The output folder first: it locks, and refuses an --out that overlaps an input, before
      // anything is computed.
      std::vector<fs::path> inputs;
      for (const char* key : {"input-dir", "ingest", "data-dir"}) {
        if (v.count(key)) inputs.emplace_back(v[key].as<std::string>());
      }
      for (const std::string& c : o.classes) {
        if (std::error_code ec; fs::exists(c, ec)) inputs.emplace_back(c);
      }
      OutputFolder out(v["out"].as<std::string>(), inputs);
      std::optional<fs::path> ingest;
      if (v.count("ingest")) ingest = v["ingest"].as<std::string>();
      a = pipeline::SpeedsFolderStage(v["input-dir"].as<std::string>(), ingest, o, out);
      out.Commit();
    } else {
      std::vector<speeds::TrackInput> design;
      for (const std::string& text : v["input"].as<std::vector<std::string>>()) {
        const vehicle_response::InputSpectrum s = vehicle_response::ParsePowerLawOption(text, "--input");
        design.push_back({.quantity = *ParseQuantity(s.quantity()), .a = s.a(), .n = s.n()});
      }
      Json options = o.ToJson();
      options["design_inputs"] = v["input"].as<std::vector<std::string>>();
      std::optional<OutputFolder> out;
      if (v.count("out")) out.emplace(v["out"].as<std::string>(), std::vector<fs::path>{});
      a = pipeline::SpeedsDesignStage(design, o, options, out ? &*out : nullptr);
      if (out) out->Commit();
    }
    const std::string json = speeds::SpeedsJson(a);
    if (v["json"].as<bool>()) {
      std::cout << json;
    } else {
      std::cout << speeds::SpeedsText(a);
      for (const std::string& w : a.warnings) std::cout << "warning: " << w << '\n';
      if (v.count("out")) std::cout << "wrote " << (fs::path(v["out"].as<std::string>()) / "speeds.md").string() << '\n';
    }
    return 0;
  });
}

const bool kRegistered = RegisterCommand(
    {"speeds", "permissible speed of each vehicle class on a road (ride, wheel climb, wheel lift, twist)", 70,
     RunSpeeds});

}  // namespace
}  // namespace trackride::app
