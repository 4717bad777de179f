// trackride ingest: a survey run's channels onto uniform distance grids in SI units.
#include <iostream>

#include "app/cli.h"
#include "app/stage_options.h"
#include "core/output_folder.h"
#include "core/units.h"
#include "pipeline/stages.h"

namespace trackride::app {
namespace {

int RunIngest(const std::vector<std::string>& args) {
  return RunGuarded("ingest", [&] {
    CommandLine cl("ingest", "SURVEY_DIR --out DIR [options]",
                   "Reads a survey run (SURVEY_DIR: a folder with survey.toml, or the survey.toml itself) and\n"
                   "writes each channel on a uniform distance grid in SI units: DIR/<channel>.h5 (HDF5;\n"
                   "with --csv DIR/<channel>.csv) holding distance_m, value and segment,\n"
                   "DIR/<channel>.json (metadata, what was merged, interpolated or split, provenance)\n"
                   "and DIR/index.json. Formats: docs/formats.md.");
    cl.options.add_options()
        ("survey", po::value<std::string>()->required(), "SURVEY_DIR: the survey folder, or its survey.toml")
        ("out", po::value<std::string>()->required(), "output folder: created, or replaced as a whole if trackride wrote it "
         "(docs/output-folders.md)");
    AddIngestOptions(cl.options);
    AddDataFormatOption(cl.options);
    cl.AddPositional("survey", "SURVEY_DIR");
    if (!cl.Parse(args)) return 0;
    ingest::IngestOptions options = IngestOptionsFrom(cl.values);
    options.data_format = DataFormatFrom(cl.values);

    // The survey folder holds the manifest and every data file (they must resolve inside it).
    const std::filesystem::path survey = cl.values["survey"].as<std::string>();
    const std::filesystem::path out = cl.values["out"].as<std::string>();
    OutputFolder folder(out, {std::filesystem::is_regular_file(survey) ? std::filesystem::absolute(survey).parent_path()
                                                                        : survey});
    OptionNames names = IngestOptionNames();
    names.push_back({"out_dir", "--out"});
    const auto result = WithOptionNames(names, [&] { return pipeline::IngestStage(survey, options, folder); });
    folder.Commit();

    const SurveyInfo& s = result.survey.info;
    std::cout << s.colliery << " / " << s.road << " (" << s.date << "), gauge " << RoundForPeople(s.gauge_m) << " m\n";
    for (const auto& ch : result.channels) {
      const Channel& c = ch.channel;
      std::cout << "  " << c.name << ": " << QuantityName(c.quantity) << " by "
                << InstrumentName(c.instrument) << ", " << c.total_samples() << " samples at "
                << RoundForPeople(c.spacing_m) << " m in " << c.segments.size() << " segment(s)";
      if (ch.report.duplicates_merged > 0) std::cout << ", " << ch.report.duplicates_merged << " duplicates merged";
      if (ch.report.interpolated_samples > 0) std::cout << ", " << ch.report.interpolated_samples << " samples interpolated";
      if (!ch.report.short_segments.empty()) {
        std::cout << ", " << ch.report.short_segments.size() << " segment(s) below --min-points";
      }
      if (c.resampling && c.resampling->compensate) {
        std::cout << ", resampling mean-square gain "
                  << RoundForPeople(c.resampling->power_gain.back(), 3) << " at the Nyquist frequency "
                  << RoundForPeople(c.resampling->frequency_cpm.back())
                  << " cycles/m (invert divides it out)";
      }
      std::cout << '\n';
      if (c.resampling && !c.resampling->note.empty()) {
        std::cerr << "trackride ingest: warning: " << c.name << ": " << c.resampling->note << '\n';
      }
    }
    std::cout << "wrote " << result.channels.size() << " channel(s) to " << out.string() << "/\n";
    return 0;
  });
}

const bool kIngestRegistered = RegisterCommand(
    {"ingest", "read a survey run onto uniform distance grids in SI units", 10, RunIngest});

}  // namespace
}  // namespace trackride::app
