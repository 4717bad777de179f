// The report of a processed survey: one self-contained HTML page (docs/report.md) that a mine's
// track engineer reads, prints on A4 and signs. It shows the survey and where every number came
// from, the permissible speed of each vehicle class with its flags and what governs it, and the
// evidence behind it: spectra, fitted laws and references, ride at the permissible speed,
// A_max(V), the kinematic scans along the chainage, and every warning and estimate.
//
// The page inlines its script, style sheet and Chart.js (reports/assets.h): it loads nothing,
// and the same folders give the same bytes (no clock, no absolute path).
#pragma once

#include <filesystem>
#include <string>

namespace trackride::reports {

// The five stage folders of one survey.
struct ReportInput {
  std::filesystem::path ingest, psd, invert, fit, speeds;
};

// The layout `trackride process SURVEY --out DIR` writes: DIR/1-ingest, DIR/2-psd,
// DIR/3-invert, DIR/4-fit, DIR/5-speeds.
ReportInput ProcessLayout(const std::filesystem::path& dir);

// The whole page. Throws InputError naming the file and field for a missing or malformed
// folder or artefact, or for folders of different surveys.
std::string HtmlReport(const ReportInput& in);

}  // namespace trackride::reports
