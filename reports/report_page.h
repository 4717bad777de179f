// Building report.html (internal to reports/): the page being written, its plots' specs, and
// the sections. html_report.cc writes the survey, provenance, speed table, warnings, sign-off
// and appendices; report_plots.cc the evidence sections with their plots.
#pragma once

#include <string>
#include <vector>

#include "core/artefact.h"
#include "reports/survey_folders.h"

namespace trackride::reports {

// The page as it is written: its HTML and the specs of its plots (read by report.js).
class Page {
 public:
  // A figure: caption (HTML, already escaped) above a canvas drawn from `spec` (report.js:
  // x, y, series, stripes, lines). `label` names the plot in messages (plain text).
  void Figure(const std::string& caption_html, const std::string& label, Json spec,
              const std::string& size = "");
  std::string html;
  Json charts = Json::object();

 private:
  int next_id_ = 1;
};

// A warning, estimate or caveat for section 8, with the stage it comes from.
struct Notice {
  Finding::Level level = Finding::Level::kNote;
  std::string stage;
  std::string subject;  // the vehicle class (or class and check) it is about, or ""
  std::string text;     // plain text
};

// A speeds.json flag as a badge, coloured by what it means (words too, for black and white).
std::string FlagBadge(const std::string& flag);
std::string FlagBadges(const Json& flags);  // an array of strings
// What a flag means (docs/speeds.md), or "" for one the report does not know.
std::string FlagMeaning(const std::string& flag);
// A speed {mph, km_per_h} (or null) as "11.82 mph (19.02 km/h)"; `at_max` prefixes "≥ ".
std::string SpeedHtml(const Json& speed, bool at_max = false);
// "cross_level" -> "cross-level"
std::string QuantityText(const std::string& quantity);
// A JSON value as text: a string as it is, anything else as JSON.
std::string Text(const Json& v);
// A JSON number as a double; NaN for anything else.
double AsNumber(const Json& v);
// j[key] as a double; NaN if it is absent or not a number (json's value() with a NAN default
// would read a float).
double Number(const Json& j, const char* key);
// For a margin of speeds.json where the model is unstable (a growing mode: hunting), what that
// means, with the mode's frequency; "" for a stable one.
std::string UnstableText(const Json& margin);
// A margin (limit / value) with the decimals that show how near 1 it is: "1.001", "42.2".
std::string MarginText(double margin);
// A value rounded to 6 significant digits, for plot data (the page stays small; a plot
// cannot show more).
double PlotValue(double v);
// [x, y] with y null where not finite.
Json PlotPoint(double x, double y);

// The evidence sections (report_plots.cc).
void TrackSpectraSection(const ProcessedSurvey& p, Page& page);
void RideSection(const ProcessedSurvey& p, Page& page);
void AmaxSection(const ProcessedSurvey& p, Page& page);
void KinematicSection(const ProcessedSurvey& p, Page& page);
// The speed profile along the chainage and the restrictions, where speeds.json has sections.
void ProfileSection(const ProcessedSurvey& p, Page& page);

// The fit of `quantity` whose A is `a` exactly (speeds.json inputs carry the fit's A), if any.
const RoughnessFit* FitOf(const ProcessedSurvey& p, const std::string& quantity, double a);
// The speeds.json input a check was run with: its quantity (the first word of the check's
// `input`, "vertical_profile A = 5.966e-08 ...") and, of several, the one whose A prints the same.
const Json* CheckInput(const ProcessedSurvey& p, const Json& check);

}  // namespace trackride::reports
