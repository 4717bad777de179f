// trackride process: one survey run end to end, ingest to the permissible-speed table.
#include <cstdio>
#include <iostream>

#include "app/cli.h"
#include "app/stage_options.h"
#include "core/data_dir.h"
#include "core/output_folder.h"
#include "pipeline/process.h"

namespace trackride::app {
namespace {

namespace fs = std::filesystem;

int RunProcess(const std::vector<std::string>& args) {
  return RunGuarded("process", [&] {
    CommandLine cl("process", "SURVEY_DIR_OR_TOML --out DIR [--STAGE.OPTION VALUE ...]",
                   "Runs one survey run through every stage in one process: ingest, psd, invert, fit and\n"
                   "speeds (with the kinematic limits on the ingested record). Writes DIR/1-ingest ...\n"
                   "DIR/5-speeds (the same files as the single commands), the speed table at the top\n"
                   "(DIR/speeds.csv, speeds.json, speeds.md), the report DIR/report.html and\n"
                   "DIR/process.json; all or nothing: a\n"
                   "failure leaves DIR as it was. Every stage's options are available with the stage's\n"
                   "name before them: --psd.segment-m 50, --fit.n free, --speeds.class two_axle_car\n"
                   "(the single commands' --help describe them). Progress on stderr.");
    cl.options.add_options()
        ("survey", po::value<std::string>()->required(), "survey folder or its survey.toml")
        ("out", po::value<std::string>()->required(),
         "output folder: created, or replaced as a whole if trackride wrote it (docs/output-folders.md)")
        ("data-dir", po::value<std::string>(),
         "folder holding criteria/, classes/, vehicles/, references/ (default: the installed data, or $TRACKRIDE_DATA)")
        ("quiet", po::bool_switch(), "no progress lines on stderr");
    AddProcessOptions(cl.options);
    cl.positional.add("survey", 1);
    if (!cl.Parse(args)) return 0;
    const auto& v = cl.values;
    if (v.count("data-dir")) SetDataDir(v["data-dir"].as<std::string>());
    const pipeline::ProcessOptions o = ProcessOptionsFrom(v);

    const fs::path survey = v["survey"].as<std::string>();
    const fs::path out_dir = v["out"].as<std::string>();
    std::vector<fs::path> inputs{fs::is_regular_file(survey) ? fs::absolute(survey).parent_path() : survey,
                                 o.references};
    if (v.count("data-dir")) inputs.emplace_back(v["data-dir"].as<std::string>());
    for (const std::string& c : o.speeds.classes) {
      if (std::error_code ec; fs::exists(c, ec)) inputs.emplace_back(c);
    }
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

const bool kRegistered = RegisterCommand(
    {"process", "one survey run end to end: ingest, psd, invert, fit, speeds, in one process", 90, RunProcess});

}  // namespace
}  // namespace trackride::app
