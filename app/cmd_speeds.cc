// trackride speeds: the permissible speed of each vehicle class on a road (or in a design
// study), what limits it, and how sure we are.
#include <iostream>
#include <optional>

#include "app/cli.h"
#include "app/stage_options.h"
#include "core/output_folder.h"
#include "pipeline/stages.h"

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
        ("json", po::bool_switch(), "print speeds.json to stdout (full precision) instead of the summary");
    AddDataDirOption(cl.options, "criteria/, classes/, vehicles/");
    AddSpeedsOptions(cl.options);
    cl.AddPositional("input-dir", "FIT_DIR");
    if (!cl.Parse(args)) return 0;
    const auto& v = cl.values;
    UseDataDirFrom(v);
    const pipeline::SpeedsStageOptions o = SpeedsOptionsFrom(v);
    if (v.count("input-dir") && v.count("input")) throw UsageError("give FIT_DIR or --input, not both");
    if (!v.count("input-dir") && !v.count("input")) throw UsageError("FIT_DIR is missing (or --input quantity:A:n)");
    if (v.count("input-dir") && !v.count("out")) throw UsageError("--out DIR is missing: it is required with FIT_DIR");
    if (v.count("input") && v.count("ingest")) throw UsageError("--ingest needs FIT_DIR (a design study has no survey record)");

    // The output folder before the work: it locks, and refuses an --out overlapping an input.
    std::vector<fs::path> inputs = DataInputsFrom(v, o.classes);
    for (const char* key : {"input-dir", "ingest"}) {
      if (v.count(key)) inputs.emplace_back(v[key].as<std::string>());
    }
    const std::vector<speeds::TrackInput> design = v.count("input") ? DesignInputsFrom(v) : std::vector<speeds::TrackInput>{};
    std::optional<OutputFolder> out;
    if (v.count("out")) out.emplace(v["out"].as<std::string>(), v.count("input-dir") ? inputs : std::vector<fs::path>{});
    speeds::SpeedsArtefact a;
    if (v.count("input-dir")) {
      std::optional<fs::path> ingest;
      if (v.count("ingest")) ingest = v["ingest"].as<std::string>();
      a = WithOptionNames(SpeedsOptionNames(v), [&] {
        return pipeline::SpeedsFolderStage(v["input-dir"].as<std::string>(), ingest, o, *out);
      });
    } else {
      Json options = o.ToJson();
      options["design_inputs"] = v["input"].as<std::vector<std::string>>();
      // A design study's only roughness is --input: the libraries name it "input" and "design".
      OptionNames names = SpeedsOptionNames(v);
      names.insert(names.end(), {{"input", "--input"}, {"design", "--input"}});
      a = WithOptionNames(names, [&] {
        return pipeline::SpeedsDesignStage(design, "--input", o, options, out ? &*out : nullptr);
      });
    }
    if (out) out->Commit();
    if (v["json"].as<bool>()) {
      std::cout << speeds::SpeedsJson(a);
      return 0;
    }
    std::cout << speeds::SpeedsText(a);
    for (const std::string& w : a.warnings) std::cout << "warning: " << w << '\n';
    if (v.count("out")) std::cout << "wrote " << (fs::path(v["out"].as<std::string>()) / "speeds.md").string() << '\n';
    return 0;
  });
}

const bool kSpeedsRegistered = RegisterCommand(
    {"speeds",
     "permissible speed of each vehicle class on a road (ride, wheel climb, wheel lift, twist)", 70,
     RunSpeeds});

}  // namespace
}  // namespace trackride::app
