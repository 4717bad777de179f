// trackride process: one survey run end to end, ingest to the permissible-speed table.
#include <cstdio>
#include <iostream>

#include "app/cli.h"
#include "app/stage_options.h"
#include "core/output_folder.h"
#include "pipeline/process.h"

namespace trackride::app {
namespace {

namespace fs = std::filesystem;

int RunProcess(const std::vector<std::string>& args) {
  return RunGuarded("process", [&] {
    CommandLine cl("process", "SURVEY_DIR --out DIR [--STAGE.OPTION VALUE ...]",
                   "Runs one survey run through every stage in one process: ingest, psd, invert, fit and\n"
                   "speeds (with the kinematic limits on the ingested record). Writes DIR/1-ingest ...\n"
                   "DIR/5-speeds (the same files as the single commands), the speed table at the top\n"
                   "(DIR/speeds.csv, speeds.json, speeds.md), the report DIR/report.html and\n"
                   "DIR/process.json; all or nothing: a failure leaves DIR as it was. Every stage's\n"
                   "options are available with the stage's name before them: --psd.segment-m 50,\n"
                   "--fit.n free, --speeds.class two_axle_car, --speeds.max-speed-kmh 60 (the single\n"
                   "commands' --help describe them). Progress on stderr.");
    cl.options.add_options()
        ("survey", po::value<std::string>()->required(), "SURVEY_DIR: the survey folder, or its survey.toml")
        ("out", po::value<std::string>()->required(),
         "output folder: created, or replaced as a whole if trackride wrote it (docs/output-folders.md)")
        ("quiet", po::bool_switch(), "no progress lines on stderr");
    AddDataDirOption(cl.options, "criteria/, classes/, vehicles/, references/");
    AddProcessOptions(cl.options);
    cl.AddPositional("survey", "SURVEY_DIR");
    if (!cl.Parse(args)) return 0;
    const auto& v = cl.values;
    UseDataDirFrom(v);
    const pipeline::ProcessOptions o = ProcessOptionsFrom(v);
    const fs::path survey = v["survey"].as<std::string>();
    const fs::path out_dir = v["out"].as<std::string>();
    std::vector<fs::path> inputs = DataInputsFrom(v, o.speeds.classes);
    inputs.push_back(fs::is_regular_file(survey) ? fs::absolute(survey).parent_path() : survey);
    inputs.push_back(o.references);
    OutputFolder out(out_dir, inputs);
    const bool quiet = v["quiet"].as<bool>();
    const pipeline::StageProgress progress = [&](const std::string& stage, double seconds) {
      if (quiet || seconds < 0) return;
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.2f", seconds);
      std::cerr << "trackride process: " << stage << " done in " << buf << " s\n";
    };
    std::vector<InputError> others;
    pipeline::ProcessResult r;
    try {
      r = pipeline::ProcessSurvey(survey, o, out, progress, &others);
    } catch (const InputError&) {
      for (const InputError& e : others) std::cerr << "trackride process: error: " << e.what() << '\n';
      throw;
    }
    out.Commit();

    for (const RoughnessFit& f : r.fits.fits) std::cout << f.BriefReport() << '\n';
    std::cout << speeds::SpeedsText(r.speeds);
    for (const std::string& w : r.warnings) std::cout << "warning: " << w << '\n';
    std::cout << "wrote " << (out_dir / "speeds.md").string() << " (the speed table), " << (out_dir / "report.html").string()
              << " (the report) and the stages' folders in " << out_dir.string() << "/\n";
    return 0;
  });
}

const bool kProcessRegistered = RegisterCommand(
    {"process", "one survey run end to end: ingest, psd, invert, fit, speeds, in one process", 90,
     RunProcess});

}  // namespace
}  // namespace trackride::app
