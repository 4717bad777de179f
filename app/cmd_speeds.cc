// trackride speeds: the permissible speed of each vehicle class on a road (or in a design
// study), what limits it, and how sure we are.
#include <iostream>
#include <optional>

#include "app/batch.h"
#include "app/cli.h"
#include "core/channel_io.h"
#include "core/data_dir.h"
#include "core/output_folder.h"
#include "core/units.h"
#include "pipeline/speeds_stage.h"
#include "vehicle_response/spectra.h"

namespace trackride::app {
namespace {

namespace fs = std::filesystem;

// A speed option given in mph or km/h (at most one of the two); returns mph.
std::optional<double> SpeedOption(const po::variables_map& v, const std::string& name) {
  const std::string mph = name + "-mph", kmh = name + "-kmh";
  if (v.count(mph) && v.count(kmh)) throw OptionError("--" + mph, "give the speed in mph or in km/h, not both");
  if (v.count(mph)) return v[mph].as<double>();
  if (v.count(kmh)) return MpsToMph(v[kmh].as<double>() / 3.6);
  return std::nullopt;
}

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
    const pipeline::SpeedsStageOptions d;
    cl.options.add_options()
        ("input-dir", po::value<std::string>(), "folder written by trackride fit")
        ("out", po::value<std::string>(), "output folder (created if missing); required with FIT_DIR")
        ("ingest", po::value<std::string>(),
         "folder written by trackride ingest for the same survey: the record the kinematic limits are checked on")
        ("class", po::value<std::vector<std::string>>()->composing(),
         "vehicle class (a name from the data's classes/ or a class file); repeatable. Default: the survey's "
         "`vehicles`, else every manriding class")
        ("input", po::value<std::vector<std::string>>()->composing(),
         "design study: roughness quantity:A:n, e.g. vertical_profile:5e-7:4 (A in m^2 (cycles/m)^(n-1)); repeatable")
        ("json", po::bool_switch(), "print speeds.json to stdout instead of the summary")
        ("max-speed-mph", po::value<double>(), ("end of the speed scan [mph] (default " +
                                                FormatDouble(d.search.max_speed_mph) + ")").c_str())
        ("max-speed-kmh", po::value<double>(), "end of the speed scan [km/h] (instead of --max-speed-mph)")
        ("min-speed-mph", po::value<double>(), ("walking pace, where the scan starts [mph] (default " +
                                                FormatDouble(d.search.min_speed_mph) + ")").c_str())
        ("min-speed-kmh", po::value<double>(), "where the scan starts [km/h] (instead of --min-speed-mph)")
        ("step-mph", po::value<double>()->default_value(d.search.step_mph), "grid of the scan [mph]")
        ("refine-mph", po::value<double>()->default_value(d.search.refine_mph),
         "resolution of the first failure [mph]")
        ("amax-step-mph", po::value<double>()->default_value(d.search.amax_step_mph),
         "speed step of the A_max(V) table [mph]")
        ("bands-hz", po::value<std::string>(),
         ("one-third-octave bands LOW,HIGH [Hz, nominal centres] (default " + FormatDouble(d.band_lo_hz) + "," +
          FormatDouble(d.band_hi_hz) + ", the thesis's range)").c_str())
        ("data-dir", po::value<std::string>(),
         "folder holding criteria/, classes/, vehicles/ (default: the installed data, or $TRACKRIDE_DATA)");
    cl.positional.add("input-dir", 1);
    if (!cl.Parse(args)) return 0;
    const auto& v = cl.values;

    pipeline::SpeedsStageOptions o;
    if (const auto s = SpeedOption(v, "max-speed")) o.search.max_speed_mph = *s;
    if (const auto s = SpeedOption(v, "min-speed")) o.search.min_speed_mph = *s;
    o.search.step_mph = v["step-mph"].as<double>();
    o.search.refine_mph = v["refine-mph"].as<double>();
    o.search.amax_step_mph = v["amax-step-mph"].as<double>();
    if (v.count("bands-hz")) {
      const auto pair = ParseNumberPair("--bands-hz", v["bands-hz"].as<std::string>());
      o.band_lo_hz = pair[0];
      o.band_hi_hz = pair[1];
    }
    if (v.count("class")) o.classes = v["class"].as<std::vector<std::string>>();
    if (v.count("data-dir")) SetDataDir(v["data-dir"].as<std::string>());
    o.Validate();

    if (v.count("input-dir") && v.count("input")) throw UsageError("give FIT_DIR or --input, not both");
    if (v.count("input-dir") && !v.count("out")) throw UsageError("--out DIR is required with FIT_DIR");
    // The output folder first: it locks, and refuses an --out that overlaps an input, before
    // anything is computed.
    std::vector<fs::path> inputs;
    for (const char* key : {"input-dir", "ingest", "data-dir"}) {
      if (v.count(key)) inputs.emplace_back(v[key].as<std::string>());
    }
    if (v.count("class")) {
      for (const std::string& c : v["class"].as<std::vector<std::string>>()) {
        if (std::error_code ec; fs::exists(c, ec)) inputs.emplace_back(c);
      }
    }
    std::optional<OutputFolder> out;
    if (v.count("out")) out.emplace(v["out"].as<std::string>(), inputs);

    pipeline::SpeedsStageInput in;
    Provenance prov;
    prov.command = "speeds";
    if (v.count("input-dir")) {
      const fs::path fit_dir = v["input-dir"].as<std::string>();
      const StageIndex index = ReadStageIndex(fit_dir, "fit");
      if (index.items.size() != 1) {
        throw InputError({.file = (fit_dir / "index.json").string(), .field = "items"}, "expected one fits.json");
      }
      const fs::path fits = FileInFolder(fit_dir, index.items.front(), (fit_dir / "index.json").string(), "items");
      in.fits = ReadFitsArtefact(fits);
      CheckSameWrite(index, in.fits->write_id, fits.string());
      in.fits_file = fits.string();
      prov.inputs.push_back({"fit/" + index.items.front(), Sha256File(fits)});
      if (v.count("ingest")) {
        const fs::path ingest_dir = v["ingest"].as<std::string>();
        const StageIndex ii = ReadStageIndex(ingest_dir, "ingest");
        const SurveyInfo& s = in.fits->survey;
        if (ii.survey.colliery != s.colliery || ii.survey.road != s.road || ii.survey.date != s.date) {
          throw InputError({.file = (ingest_dir / "index.json").string(), .field = "survey"},
                           "is the survey of " + ii.survey.colliery + ", " + ii.survey.road + " on " + ii.survey.date +
                               ", not that of the fits (" + s.colliery + ", " + s.road + " on " + s.date + ")");
        }
        for (const std::string& item : ii.items) {
          in.channels.push_back(ReadChannelItem(ingest_dir, ii, item));
          for (InputFile& f : ArtefactFiles(ingest_dir, ii, item)) {
            f.path = "ingest/" + f.path;
            prov.inputs.push_back(std::move(f));
          }
        }
        in.channels_given = true;
      }
    } else if (v.count("input")) {
      if (v.count("ingest")) throw UsageError("--ingest needs FIT_DIR (a design study has no survey record)");
      for (const std::string& text : v["input"].as<std::vector<std::string>>()) {
        const vehicle_response::InputSpectrum s = vehicle_response::ParsePowerLawOption(text, "--input");
        in.design.push_back({.quantity = *ParseQuantity(s.quantity()), .a = s.a(), .n = s.n()});
      }
    } else {
      throw UsageError("FIT_DIR or --input quantity:A:n is required");
    }
    Json options = o.ToJson();
    options["design_inputs"] = v.count("input") ? Json(v["input"].as<std::vector<std::string>>()) : Json(nullptr);
    prov.options = options;

    pipeline::SpeedsStageResult r = pipeline::SpeedsStage(in, o);
    for (const InputFile& f : r.data_files) prov.inputs.push_back(f);
    r.artefact.provenance = ToJson(prov);
    if (out) {
      out->SetWriteBasis(prov);
      r.artefact.write_id = out->write_id();
    }
    const speeds::SpeedsArtefact& a = r.artefact;
    const std::string json = speeds::SpeedsJson(a);

    if (out) {
      const fs::path& dir = out->staging();
      WriteFile(dir / speeds::kSpeedsJsonName, json);
      WriteFile(dir / speeds::kSpeedsCsvName, speeds::SpeedsCsv(a));
      WriteFile(dir / speeds::kSpeedsMarkdownName, speeds::SpeedsMarkdown(a));
      WriteFile(dir / speeds::kAmaxCsvName, speeds::AmaxCsv(a));
      WriteStageIndex(dir, {.stage = "speeds",
                            .survey = a.survey.value_or(SurveyInfo{}),
                            .items = {speeds::kSpeedsJsonName},
                            .provenance = a.provenance,
                            .write_id = a.write_id});
      out->Commit();
    }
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
