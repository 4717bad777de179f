// trackride report: the self-contained HTML report of a processed survey.
#include <algorithm>
#include <iostream>

#include "app/cli.h"
#include "core/artefact.h"
#include "core/data_dir.h"
#include "reports/html_report.h"

namespace trackride::app {
namespace {

namespace fs = std::filesystem;

int RunReport(const std::vector<std::string>& args) {
  return RunGuarded("report", [&] {
    CommandLine cl(
        "report", "DIR [--out FILE]",
        "Writes one self-contained HTML page of a processed survey, DIR/1-ingest ... DIR/5-speeds\n"
        "(the folders trackride ingest, psd, invert, fit and speeds write): the survey and its\n"
        "provenance, the permissible speed of each vehicle class with its flags and what governs\n"
        "it, the spectra with the fitted law and reference tracks, ride at the permissible speed,\n"
        "A_max(V), twist and change of gradient along the chainage, every warning, and a sign-off\n"
        "block. It loads nothing from the network or beside it, prints on A4, and the same "
        "folders\n"
        "give the same bytes. Contents: docs/report.md.");
    cl.options.add_options()("dir", po::value<std::string>()->required(),
                             "folder holding 1-ingest, 2-psd, 3-invert, 4-fit and 5-speeds")(
        "out", po::value<std::string>(), "the page to write (default DIR/report.html)")(
        "data-dir", po::value<std::string>(),
        "folder holding references/, the reference spectra drawn (default: the installed data, or "
        "$TRACKRIDE_DATA)");
    cl.AddPositional("dir", "DIR");
    if (!cl.Parse(args)) return 0;
    const auto& v = cl.values;
    if (v.count("data-dir")) SetDataDir(v["data-dir"].as<std::string>());
    const fs::path dir = v["dir"].as<std::string>();
    const fs::path out =
        v.count("out") ? fs::path(v["out"].as<std::string>()) : dir / "report.html";
    const reports::ReportInput in = reports::ProcessLayout(dir);
    // A file of ours inside a stage folder would be a stranger there: the stage's next run
    // refuses to replace a folder holding files it did not write.
    const fs::path where = fs::weakly_canonical(fs::absolute(out).parent_path());
    for (const fs::path& stage : {in.ingest, in.psd, in.invert, in.fit, in.speeds}) {
      const fs::path s = fs::weakly_canonical(fs::absolute(stage));
      const auto [a, b] = std::mismatch(s.begin(), s.end(), where.begin(), where.end());
      if (a == s.end()) {
        throw OptionError("--out", "expected a file outside the stage folders; " + out.string() +
                                       " is inside " + stage.filename().string());
      }
    }
    const std::string page = reports::HtmlReport(in);
    if (out.has_parent_path()) EnsureOutputDir(out.parent_path());
    WriteFileAtomically(out, page);
    std::cout << "wrote " << out.string() << '\n';
    return 0;
  });
}

const bool kReportRegistered = RegisterCommand(
    {"report", "one self-contained HTML page of a processed survey, to read, print on A4 and sign",
     80, RunReport});

}  // namespace
}  // namespace trackride::app
