#include "reports/html_report.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "core/units.h"
#include "reports/assets.h"
#include "reports/html.h"
#include "reports/report_page.h"

namespace trackride::reports {
namespace fs = std::filesystem;

ReportInput ProcessLayout(const fs::path& dir) {
  return {dir / "1-ingest", dir / "2-psd", dir / "3-invert", dir / "4-fit", dir / "5-speeds"};
}

// ---------------------------------------------------------------------------------------------
// Shared helpers (report_page.h)

void Page::Figure(const std::string& caption_html, const std::string& label, Json spec,
                  const std::string& size) {
  const std::string id = "plot-" + std::to_string(next_id_++);
  charts[id] = std::move(spec);
  html += "<figure><figcaption>" + caption_html + "</figcaption><div class=\"chart" +
          (size.empty() ? "" : " " + size) + "\"><canvas data-chart=\"" + id +
          "\" role=\"img\" aria-label=\"" + Esc(label) + "\"></canvas></div></figure>\n";
}

namespace {

struct FlagInfo {
  const char* flag;
  const char* level;  // css class
  const char* meaning;
};
// docs/speeds.md, "How sure: the conservative limit and the flags".
constexpr FlagInfo kFlags[] = {
    {"POOR FIT", "stop",
     "the fit's own statistics reject the law: the speed rests on a roughness that does not "
     "describe the track"},
    {"DOUBTFUL FIT", "caution",
     "the fit's statistics are unlikely under the law: look at the fit's residuals (section 4)"},
    {"IMPLAUSIBLE", "stop",
     "the fitted A is far outside every reference track (a unit slip is likely)"},
    {"ESTIMATED", "caution",
     "lateral alignment was not measured: 100 × the cross-level A (thesis §3.4)"},
    {"KINEMATIC", "stop",
     "the class exceeds twist or change of gradient somewhere on the road: no dynamic speed"},
    {"MISSING INPUT", "stop",
     "the road has no roughness for one of the class's models: no speed for the class"},
    {"AT SCAN MAX", "caution", "passes to the scan's end: the limit is at least that speed"},
    {"NOT PERMITTED", "stop", "fails at walking pace"},
    {"FASTER WINDOW", "caution", "a faster window passes again (reported, not offered)"},
};

const FlagInfo* FindFlag(const std::string& flag) {
  for (const FlagInfo& f : kFlags) {
    if (flag == f.flag) return &f;
  }
  return nullptr;
}

}  // namespace

std::string FlagBadge(const std::string& flag) {
  const FlagInfo* f = FindFlag(flag);
  return "<span class=\"flag " + std::string(f ? f->level : "stop") + "\">" + Esc(flag) + "</span>";
}

std::string FlagBadges(const Json& flags) {
  std::string out;
  if (!flags.is_array()) return out;
  for (const Json& f : flags) {
    if (f.is_string()) out += FlagBadge(Text(f));
  }
  return out;
}

std::string FlagMeaning(const std::string& flag) {
  const FlagInfo* f = FindFlag(flag);
  return f ? f->meaning : "";
}

std::string SpeedHtml(const Json& speed, bool at_max) {
  if (!speed.is_object()) return "none";
  return std::string(at_max ? "\u2265 " : "") + Fixed(Number(speed, "mph"), 2) + " mph (" +
         Fixed(Number(speed, "km_per_h"), 2) + " km/h)";
}

std::string QuantityText(const std::string& quantity) {
  std::string s = quantity;
  for (char& c : s) {
    if (c == '_') c = ' ';
  }
  return s == "cross level" ? "cross-level" : s;
}

std::string Text(const Json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

double AsNumber(const Json& v) { return v.is_number() ? v.get<double>() : NAN; }

double Number(const Json& j, const char* key) {
  if (!j.is_object()) return NAN;
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}

std::string UnstableText(const Json& margin) {
  if (!margin.is_object() || !margin.contains("unstable") || !margin["unstable"].is_object())
    return "";
  return "unstable: a mode at " + Num(Number(margin["unstable"], "growing_mode_hz")) +
         " Hz grows (hunting, thesis §5.4), no steady response";
}

std::string MarginText(double margin) {
  if (!(margin > 0) || !std::isfinite(margin)) return "n/a";
  // Four significant digits, rounded down: a failing margin never reads as 1.
  const int decimals = std::max(0, 3 - static_cast<int>(std::floor(std::log10(margin))));
  const double scale = std::pow(10.0, decimals);
  return Fixed(std::floor(margin * scale) / scale, decimals);
}

double PlotValue(double v) {
  if (!std::isfinite(v) || v == 0) return v;
  return std::stod(Num(v, 6));
}

Json PlotPoint(double x, double y) {
  return Json::array({PlotValue(x), std::isfinite(y) ? Json(PlotValue(y)) : Json(nullptr)});
}

const RoughnessFit* FitOf(const ProcessedSurvey& p, const std::string& quantity, double a) {
  for (const RoughnessFit& f : p.fits.fits) {
    if (QuantityName(f.quantity) == quantity && f.a == a) return &f;
  }
  return nullptr;
}

const Json* CheckInput(const ProcessedSurvey& p, const Json& check) {
  const std::string text = check.value("input", "");
  const std::string quantity = text.substr(0, text.find(' '));
  std::vector<const Json*> same;
  for (const Json& in : p.speeds["inputs"]) {
    if (in.value("quantity", "") == quantity) same.push_back(&in);
  }
  if (same.size() == 1) return same.front();
  for (const Json* in : same) {
    // speeds/ writes A with 4 significant digits in the check's `input`.
    std::ostringstream a;
    a.precision(4);
    a << Number(*in, "A");
    if (text.find(" A = " + a.str() + " ") != std::string::npos) return in;
  }
  return nullptr;
}

namespace {

using Level = Finding::Level;

std::string LevelBadge(Level l) {
  switch (l) {
    case Level::kStop:
      return "<span class=\"flag stop\">STOP</span>";
    case Level::kCaution:
      return "<span class=\"flag caution\">CAUTION</span>";
    case Level::kNote:
      break;
  }
  return "<span class=\"flag note\">NOTE</span>";
}

std::string GaugeText(double gauge_m) {
  const double inches = gauge_m / 0.0254;
  const int feet = static_cast<int>(std::floor(inches / 12 + 1e-9));
  const double rest = inches - 12 * feet;
  std::string in = Num(std::round(rest * 10) / 10, 3);
  return Num(gauge_m, 4) + " m (" + std::to_string(feet) + " ft " + in + " in)";
}

std::string InstrumentText(const Channel& c) {
  std::string s;
  switch (c.instrument) {
    case Instrument::kTilt:
      s = "tilt transducer";
      break;
    case Instrument::kGradient:
      s = "gradient (tilt transducer turned)";
      break;
    case Instrument::kMidChord:
      s = "mid-chord versine";
      break;
    case Instrument::kAxleAccelerometer:
      s = "axle accelerometer";
      break;
    case Instrument::kDirect:
      s = "direct measurement";
      break;
  }
  if (c.half_base_m) s += ", half base b = " + Num(*c.half_base_m) + " m";
  return s;
}

std::string RecordText(const ChannelArtefact& a) {
  const Channel& c = a.channel;
  std::string s;
  if (c.format == ChannelFormat::kChart) {
    s = "chart, digitised";
    if (a.report.contains("rows_read"))
      s += " (" + std::to_string(a.report.value("rows_read", 0)) + " points)";
    if (c.resampling)
      s += "; " + std::string(kResampleMethodNames.Name(c.resampling->method)) + " resampling";
  } else {
    s = "logged";
  }
  if (c.source_axis == SourceAxis::kTime) {
    s += " by time";
    if (c.speed_mps)
      s += " at " + Num(MpsToMph(*c.speed_mps)) + " mph (" + Num(*c.speed_mps) + " m/s)";
  } else if (c.format != ChannelFormat::kChart) {
    s += " by distance";
  }
  if (c.speed_mps && c.source_axis != SourceAxis::kTime)
    s += ", run at " + Num(MpsToMph(*c.speed_mps)) + " mph";
  return s;
}

std::string OptionsText(const Json& options) {
  std::string out;
  if (!options.is_object()) return out;
  for (auto it = options.begin(); it != options.end(); ++it) {
    if (it.key() == "manifest_channel") continue;  // per channel, in appendix A
    const Json& v = it.value();
    std::string text;
    if (v.is_string())
      text = v.get<std::string>();
    else if (v.is_null())
      text = "default";
    else if (v.is_object())
      text = OptionsText(v);
    else
      text = v.dump();
    out += (out.empty() ? "" : "; ") + it.key() + " " + (v.is_object() ? "{" + text + "}" : text);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

void Header(const ProcessedSurvey& p, Page& page) {
  const SurveyInfo& s = p.survey;
  page.html +=
      "<header><h1>Permissible speeds: " + Esc(s.colliery) + ", " + Esc(s.road) + "</h1>\n";
  page.html += "<p class=\"subtitle\">Survey of " + Esc(s.date) + " \u00b7 report by trackride " +
               Esc(std::string(TrackrideVersion())) +
               " \u00b7 method of P. van Manen (NCB)</p></header>\n";
  page.html += "<div id=\"plot-status\" class=\"banner\" role=\"alert\" hidden></div>\n";
  page.html +=
      "<noscript><div class=\"banner\">The plots of this report need JavaScript; the tables are "
      "complete "
      "without it.</div></noscript>\n";
  std::vector<const Finding*> stops;
  for (const Finding& f : p.findings) {
    if (f.level == Level::kStop) stops.push_back(&f);
  }
  if (!stops.empty()) {
    page.html +=
        "<div class=\"banner\">These stage folders do not belong together, so this report may mix "
        "results of different inputs. Run the stages again before using it:<ul class=\"findings\">";
    for (const Finding* f : stops) page.html += "<li>" + Esc(f->text) + "</li>";
    page.html += "</ul></div>\n";
  }
}

void SurveySection(const ProcessedSurvey& p, Page& page) {
  const SurveyInfo& s = p.survey;
  page.html +=
      "<section id=\"survey\"><h2>1 Survey</h2>\n<table "
      "class=\"compact\"><tr><th>Colliery</th><th>Road</th>"
      "<th>Date of the run</th><th>Track bed</th><th>Gauge 2a</th></tr><tr><td>" +
      Esc(s.colliery) + "</td><td>" + Esc(s.road) + "</td><td>" + Esc(s.date) + "</td><td>" +
      (s.bed.empty() ? std::string("not stated") : Esc(s.bed)) + "</td><td>" +
      GaugeText(s.gauge_m) + "</td></tr></table>\n";
  std::string classes;
  for (const Json& c : p.speeds["classes"]) {
    classes += (classes.empty() ? "" : ", ") + Esc(c["class"].value("name", ""));
  }
  page.html += "<p class=\"small\">Vehicle classes assessed: " + classes +
               (s.vehicles.empty() ? " (the survey names none, so every manriding class)."
                                   : " (named by the survey).") +
               "</p>\n";
  page.html +=
      "<table "
      "class=\"compact\"><tr><th>Channel</th><th>Quantity</th><th>Instrument</th><th>Record</th>"
      "<th class=\"num\">Grid step</th><th class=\"num\">Length</th><th>Gaps</th></tr>\n";
  for (const ChannelArtefact& a : p.channels) {
    const Channel& c = a.channel;
    double length = 0;  // as ingest states it: samples x grid step, over the segments
    for (const Segment& seg : c.segments)
      length += static_cast<double>(seg.values.size()) * c.spacing_m;
    int filled = 0, split = 0;
    for (const Gap& g : c.gaps) (g.interpolated ? filled : split) += 1;
    std::string gaps = c.gaps.empty() ? "none" : "";
    if (filled) gaps += std::to_string(filled) + " filled";
    if (split)
      gaps += std::string(filled ? ", " : "") + std::to_string(split) + " split the record";
    page.html +=
        "<tr><td>" + Esc(c.name) + "</td><td>" +
        Esc(QuantityText(std::string(QuantityName(c.quantity)))) + "</td><td>" +
        Esc(InstrumentText(c)) + "</td><td>" + Esc(RecordText(a)) + "</td><td class=\"num\">" +
        Num(c.spacing_m) + " m</td><td class=\"num\">" + Num(length, 5) + " m" +
        (c.segments.size() > 1
             ? "<br><span class=\"small\">" + std::to_string(c.segments.size()) + " segments</span>"
             : "") +
        "</td><td>" + gaps + "</td></tr>\n";
  }
  page.html += "</table></section>\n";
}

void ProvenanceSection(const ProcessedSurvey& p, Page& page) {
  page.html += "<section id=\"provenance\"><h2>2 Provenance</h2>\n";
  page.html += "<p class=\"small\">Stages made by trackride " +
               Esc(p.stage.ingest.index.provenance.value("trackride_version", "?")) +
               ", this page by trackride " + Esc(std::string(TrackrideVersion())) + " (Chart.js " +
               Esc(std::string(assets::ChartJsVersion())) +
               " inlined). The survey files ingest read, and each stage's options:</p>\n";
  page.html += "<table class=\"compact\"><tr><th>File</th><th>SHA-256</th></tr>";
  for (const Json& i : p.stage.ingest.index.provenance.value("inputs", Json::array())) {
    page.html += "<tr><td>" + Esc(i.value("path", "")) + "</td><td class=\"hash\">" +
                 Esc(i.value("sha256", "")) + "</td></tr>";
  }
  page.html += "</table>\n<p class=\"options\">";
  const std::pair<const char*, const Json*> stages[] = {
      {"ingest", &p.stage.ingest.index.provenance},
      {"psd", &p.stage.psd.index.provenance},
      {"invert", &p.stage.invert.index.provenance},
      {"fit", &p.fits.provenance},
      {"speeds", &p.speeds["provenance"]}};
  for (const auto& [name, prov] : stages) {
    page.html += "<b>" + std::string(name) +
                 "</b>: " + Esc(OptionsText(prov->value("options", Json::object()))) + ". ";
  }
  page.html +=
      "Every file of every stage with its SHA-256, and the options in full: appendix "
      "A.</p></section>\n";
}

// How the permissible speed is searched for, stated under the table.
std::string SearchRule(const Json& search) {
  return "<p class=\"small\">The permissible speed of a class is the highest at which every "
         "criterion "
         "of every occupant and "
         "wheel holds at every speed from " +
         Num(Number(search, "min_speed_mph")) +
         " mph up, at the conservative (rough) end of the fitted roughness's 95 % interval; the "
         "speed "
         "at the "
         "fitted roughness is shown beside it. Speeds scanned to " +
         Num(Number(search, "max_speed_mph")) + " mph in steps of " +
         Num(Number(search, "step_mph")) + " mph, the first failure refined to " +
         Num(Number(search, "refine_mph")) + " mph.</p>\n";
}

// A class's row of the speed table: its permissible speed, the speed at the fitted A, what
// governs it and its flags.
std::string ClassSpeedRow(const Json& c) {
  const Json& info = c["class"];
  const bool none = !c["permissible"].is_object();
  std::string speed =
      none ? "NO SPEED" : SpeedHtml(c["permissible"], c.value("at_max_speed", false));
  if (!none) {
    const std::size_t cut = speed.find(" (");
    speed = speed.substr(0, cut) + "<br><span class=\"small\">" +
            speed.substr(cut + 2, speed.size() - cut - 3) + "</span>";
  }
  const std::string governed = none ? "<span class=\"verdict-rejected\">" +
                                          Esc(c.value("gap", std::string("no speed"))) + "</span>"
                                    : Esc(c.value("governing", std::string("")));
  std::string fitted = "\u2013";
  if (c["at_fitted_A"].is_object()) {
    fitted = Fixed(Number(c["at_fitted_A"], "mph"), 2) + " mph<br><span class=\"small\">" +
             Fixed(Number(c["at_fitted_A"], "km_per_h"), 2) + " km/h</span>";
  }
  return std::string("<tr") + (none ? " class=\"no-speed\"" : "") + "><td><b>" +
         Esc(info.value("name", "")) + "</b></td><td class=\"speed\">" + speed +
         "</td><td class=\"num\">" + fitted + "</td><td class=\"governed\">" + governed +
         "</td><td>" +
         (c["flags"].empty() ? std::string("<span class=\"small\">none</span>")
                             : FlagBadges(c["flags"])) +
         "</td></tr>\n";
}

// The meaning of each flag the classes or their checks raise: the known ones in kFlags order,
// then any this report does not describe.
void FlagLegend(const std::set<std::string>& seen_flags, Page& page) {
  if (seen_flags.empty()) return;
  page.html += "<table class=\"compact\"><tr><th>Flag</th><th>Meaning</th></tr>";
  for (const FlagInfo& f : kFlags) {
    if (seen_flags.count(f.flag))
      page.html += "<tr><td>" + FlagBadge(f.flag) + "</td><td>" + Esc(f.meaning) + "</td></tr>";
  }
  for (const std::string& f : seen_flags) {
    if (!FindFlag(f))
      page.html += "<tr><td>" + FlagBadge(f) + "</td><td>(not described by this report)</td></tr>";
  }
  page.html += "</table>\n";
}

void SpeedTable(const ProcessedSurvey& p, Page& page) {
  page.html +=
      "<table class=\"speeds\"><tr><th>Vehicle class</th><th>Permissible speed</th><th>At the "
      "fitted A</th>"
      "<th>Governed by</th><th>Flags</th></tr>\n";
  std::set<std::string> seen_flags;
  for (const Json& c : p.speeds["classes"]) {
    page.html += ClassSpeedRow(c);
    for (const Json& f : c["flags"]) seen_flags.insert(Text(f));
    for (const Json& k : c["checks"]) {
      for (const Json& f : k["flags"]) seen_flags.insert(Text(f));
    }
  }
  page.html += "</table>\n" + SearchRule(p.speeds["search"]);
  FlagLegend(seen_flags, page);
}

// The roughness each check was run with: one row per input of the speeds stage.
std::string RoughnessUsedRow(const ProcessedSurvey& p, const Json& in) {
  const std::string q = in.value("quantity", "");
  const RoughnessFit* f = FitOf(p, q, Number(in, "A"));
  std::string fit = "<span class=\"verdict-" + Esc(in.value("fit_quality", "")) + "\">" +
                    Esc(in.value("fit_quality", "")) + "</span>";
  if (in.value("estimated", false)) fit += " " + FlagBadge("ESTIMATED");
  if (!in.value("plausible", true)) fit += " " + FlagBadge("IMPLAUSIBLE");
  std::string upper;
  for (const Json& u : in.value("conservative_inputs", Json::array())) {
    upper += (upper.empty() ? "" : "<br>") + SciHtml(Number(u, "A")) +
             (Number(u, "n") != Number(in, "n") ? ", n = " + Num(Number(u, "n")) : "");
  }
  return "<tr><td>" + Esc(QuantityText(q)) + "</td><td>" + (f ? Esc(f->channel) : "?") +
         "</td><td>" +
         (in.value("law", "") == "broken"
              ? "broken, Ω<sub>c</sub> = " + Num(Number(in, "break_cpm")) + " cycles/m"
              : "A/Ω<sup>n</sup>, n = " + Num(Number(in, "n"))) +
         "</td><td class=\"num\">" + SciHtml(Number(in, "A")) + " " +
         UnitHtml(in.value("A_unit", "")) + "</td><td class=\"num\">" + upper + "</td><td>" + fit +
         "</td></tr>";
}

void RoughnessUsedTable(const ProcessedSurvey& p, Page& page) {
  page.html +=
      "<h3>3.1 Roughness used</h3><table "
      "class=\"compact\"><tr><th>Quantity</th><th>Channel</th><th>Law</th>"
      "<th class=\"num\">A fitted</th><th class=\"num\">A used (95 % upper)</th><th>Fit</th></tr>";
  for (const Json& in : p.speeds["inputs"]) page.html += RoughnessUsedRow(p, in);
  page.html += "</table>\n";
}

// The governing check: the lowest conservative limit, the first of equals (speeds/search.h);
// checks.size() when there is none.
std::size_t GoverningCheck(const Json& checks) {
  std::size_t governing = checks.size();
  double lowest = INFINITY;
  for (std::size_t i = 0; i < checks.size(); ++i) {
    const Json& s = checks[i]["permissible"]["speed"];
    const double v = s.is_object() ? Number(s, "mph") : -1;
    if (v < lowest) lowest = v, governing = i;
  }
  return governing;
}

// Where a check is judged: the ride band or the wheel's dominant frequency, or its instability.
std::string CheckWhere(const std::string& crit, const Json& lim) {
  const Json& at = lim["at_first_failure"].is_object() ? lim["at_first_failure"] : lim["at_limit"];
  std::string where = crit == "ride" ? (std::isfinite(Number(at, "band_hz"))
                                            ? "band " + Num(Number(at, "band_hz")) + " Hz"
                                            : "")
                                     : "dominant " + Num(Number(at, "dominant_hz")) + " Hz";
  if (!UnstableText(at).empty()) where = UnstableText(at);
  return where;
}

std::string CheckRow(const Json& k, bool governs) {
  const Json& lim = k["permissible"];
  const std::string crit = k.value("criterion", "");
  std::string criterion = crit == "ride"
                              ? "ride " + k.value("axis", "") + ", " + k.value("exposure", "")
                          : crit == "wheel_climb" ? "wheel climb Q/P"
                                                  : "wheel lift \u0394P/P";
  const auto cell = [](const Json& l) {
    if (l.value("below_min_speed", false)) return std::string("none");
    return (l.value("at_max_speed", false) ? "\u2265 " : "") + Fixed(Number(l["speed"], "mph"), 2) +
           " mph";
  };
  return std::string("<tr") + (governs ? " class=\"governs\"" : "") + "><td>" +
         Esc(k.value("name", "")) + "</td><td>" + Esc(criterion) + "</td><td>" +
         Esc(k.value("output", "")) + "</td><td class=\"num\">" + cell(lim) +
         "</td><td class=\"num\">" + cell(k["at_fitted_A"]) + "</td><td>" +
         Esc(CheckWhere(crit, lim)) + "</td><td class=\"num\">" +
         MarginText(Number(lim["at_limit"], "margin")) + "</td><td>" + FlagBadges(k["flags"]) +
         "</td></tr>";
}

// Faster speeds at which a check passes again, above a failing one: reported, not offered.
void FasterWindows(const Json& checks, Page& page) {
  for (const Json& k : checks) {
    for (const Json& w : k["permissible"].value("faster_passing_windows_mph", Json::array())) {
      page.html += "<p class=\"small\">" + Esc(k.value("name", "")) + ": passes again from " +
                   Fixed(AsNumber(w[0]), 2) + " to " + Fixed(AsNumber(w[1]), 2) +
                   " mph, above a failing speed; not offered as a limit.</p>\n";
    }
  }
}

void ClassChecks(const Json& c, Page& page) {
  const Json& info = c["class"];
  page.html += "<h4>" + Esc(info.value("name", "")) + " <span class=\"small\">" +
               Esc(info.value("description", "")) + " (" + Esc(info.value("file", "")) +
               ")</span></h4>\n";
  const bool gap = c["gap"].is_string();
  if (gap) {
    page.html +=
        "<p class=\"verdict-rejected\">No speed: " + Esc(c["gap"].get<std::string>()) + "</p>\n";
  }
  const Json& checks = c["checks"];
  if (checks.empty()) return;
  const std::size_t governing = GoverningCheck(checks);
  page.html +=
      "<table class=\"compact\"><tr><th>Check</th><th>Criterion</th><th>Output</th>"
      "<th class=\"num\">Permissible</th><th class=\"num\">At fitted A</th><th>Governing</th>"
      "<th class=\"num\">Margin</th><th>Flags</th></tr>";
  for (std::size_t i = 0; i < checks.size(); ++i) {
    page.html += CheckRow(checks[i], i == governing && !gap);
  }
  page.html += "</table>\n";
  FasterWindows(checks, page);
}

void SpeedSection(const ProcessedSurvey& p, Page& page) {
  page.html += "<section id=\"speeds\"><h2>3 Permissible speeds</h2>\n";
  SpeedTable(p, page);
  RoughnessUsedTable(p, page);
  page.html +=
      "<h3>3.2 Checks of each class</h3>\n<p class=\"small\">Each row is an occupant (ride, ISO "
      "2631) or a "
      "wheel (derailment). The margin is limit / value at the permissible speed (\u2265 1 passes). "
      "The row "
      "that sets the class's speed is shaded.</p>\n";
  for (const Json& c : p.speeds["classes"]) ClassChecks(c, page);
  page.html += "</section>\n";
}

// ---------------------------------------------------------------------------------------------
// Section 8: every warning, estimate and caveat, by the stage it comes from.

std::vector<Notice> Notices(const ProcessedSurvey& p) {
  std::vector<Notice> out;
  for (const Finding& f : p.findings) out.push_back({f.level, f.stage, "", f.text});
  for (const ChannelArtefact& a : p.channels) {
    const Channel& c = a.channel;
    for (const Gap& g : c.gaps) {
      out.push_back({g.interpolated ? Level::kNote : Level::kCaution, "ingest", "",
                     c.name + ": " + std::to_string(g.samples) + " missing samples from " +
                         Num(g.start_m, 6) + " to " + Num(g.end_m, 6) + " m " +
                         (g.interpolated ? "filled by linear interpolation" : "split the record")});
    }
    const Json below = a.report.value("segments_below_min_points", Json::array());
    if (!below.empty()) {
      out.push_back({Level::kCaution, "ingest", "",
                     c.name + ": " + std::to_string(below.size()) +
                         " segment(s) shorter than the minimum number of points"});
    }
    if (a.report.value("trimmed_samples", 0) > 0) {
      out.push_back({Level::kNote, "ingest", "",
                     c.name + ": " + std::to_string(a.report.value("trimmed_samples", 0)) +
                         " missing samples trimmed at the ends"});
    }
    if (c.resampling && !c.resampling->note.empty()) {
      out.push_back({Level::kCaution, "ingest", "", c.name + ": " + c.resampling->note});
    }
  }
  for (const SpectrumArtefact& m : p.measured) {
    const Json& e = m.estimation;
    if (e.contains("note") && e["note"].is_string() && !e["note"].get<std::string>().empty()) {
      out.push_back(
          {Level::kNote, "psd", "", m.channel.name + ": " + e["note"].get<std::string>()});
    }
    for (const Json& s : e.value("stretches_skipped", Json::array())) {
      out.push_back({Level::kCaution, "psd", "",
                     m.channel.name + ": a stretch of " + std::to_string(s.value("samples", 0)) +
                         " samples from " + Num(Number(s, "start_m"), 6) +
                         " m was too short to use"});
    }
  }
  for (const SpectrumArtefact& t : p.track) {
    const Json r =
        t.estimation.value("inversion", Json::object()).value("resampling", Json::object());
    if (r.contains("note") && r["note"].is_string() && !r["note"].get<std::string>().empty()) {
      out.push_back(
          {Level::kCaution, "invert", "", t.channel.name + ": " + r["note"].get<std::string>()});
    }
  }
  for (const std::string& w : p.fits.warnings) out.push_back({Level::kCaution, "fit", "", w});
  for (const RoughnessFit& f : p.fits.fits) {
    const std::string who =
        QuantityText(std::string(QuantityName(f.quantity))) + " [" + f.channel + "]";
    if (f.quality != FitQuality::kGood) {
      std::string reasons;
      for (const std::string& r : f.quality_reasons) reasons += (reasons.empty() ? ": " : "; ") + r;
      out.push_back(
          {f.quality == FitQuality::kRejected ? Level::kStop : Level::kCaution, "fit", "",
           who + ": the fit's verdict is " + std::string(FitQualityName(f.quality)) +
               (reasons.empty() ? ", and it states no reason (see its goodness of fit, section 4)"
                                : reasons)});
    }
    if (!f.plausible)
      out.push_back({Level::kStop, "fit", "", who + ": IMPLAUSIBLE: " + f.plausibility_note});
    for (const std::string& n : f.notes) out.push_back({Level::kNote, "fit", "", who + ": " + n});
  }
  for (const ReferenceSpectrum& r : p.references.curves) {
    if (!r.confirmed) {
      out.push_back(
          {Level::kNote, "fit", r.label,
           "drawn in section 4 with an UNCONFIRMED value (recalled, not read from its source)"});
    }
    if (r.estimate)
      out.push_back({Level::kNote, "fit", r.label,
                     "drawn in section 4: the reference is itself an estimate"});
  }
  for (const Json& w : p.speeds["warnings"])
    out.push_back({Level::kCaution, "speeds", "", Text(w)});
  for (const Json& c : p.speeds["classes"]) {
    const std::string name = c["class"].value("name", "");
    if (c["gap"].is_string())
      out.push_back({Level::kStop, "speeds", name, c["gap"].get<std::string>()});
    if (c["kinematic"].empty()) {
      out.push_back({Level::kCaution, "speeds", name,
                     "kinematic limits (twist, change of gradient) not checked"});
    }
    for (const Json& k : c["kinematic"]) {
      const std::string what = k.value("criterion", "") == "twist" ? "twist" : "change of gradient";
      if (!k.value("checked", false)) {
        out.push_back(
            {Level::kCaution, "speeds", name,
             what + " not checked on " + k.value("channel", "") + ": " + k.value("note", "")});
      } else if (!k.value("note", "").empty()) {
        out.push_back({Level::kNote, "speeds", name,
                       what + " on " + k.value("channel", "") + ": " + k.value("note", "")});
      }
    }
    for (const Json& k : c["checks"]) {
      for (const Json& f : k["flags"]) {
        const std::string flag = Text(f);
        if (flag == "AT SCAN MAX" || flag == "FASTER WINDOW" || flag == "NOT PERMITTED") {
          out.push_back({flag == "NOT PERMITTED" ? Level::kStop : Level::kNote, "speeds",
                         name + ", " + k.value("name", ""), flag + ": " + FlagMeaning(flag)});
        }
      }
    }
    for (const Json& n : c["class"].value("notes", Json::array())) {
      out.push_back({Level::kNote, "speeds", name, Text(n)});
    }
  }
  const Json& ride = p.speeds["criteria"]["ride"];
  if (ride.contains("caveat")) {
    out.push_back({Level::kCaution, "criteria", "",
                   ride.value("name", "") + ": " + ride.value("caveat", "")});
  }
  return out;
}

void WarningsSection(const ProcessedSurvey& p, Page& page) {
  page.html +=
      "<section id=\"warnings\" class=\"major\"><h2>8 Warnings, estimates and caveats</h2>\n"
      "<p class=\"small\">Everything the stages and this report said about their results, most "
      "serious "
      "first. STOP: the result must not be used as it is; CAUTION: read before signing; NOTE: a "
      "caveat "
      "that travels with the numbers.</p>\n";
  const std::vector<Notice> all = Notices(p);
  // The same words about several classes are one row naming them all.
  std::vector<std::pair<Notice, std::vector<std::string>>> rows;
  for (const Notice& n : all) {
    auto it = std::find_if(rows.begin(), rows.end(), [&](const auto& r) {
      return r.first.level == n.level && r.first.stage == n.stage && r.first.text == n.text;
    });
    if (it == rows.end()) it = rows.insert(rows.end(), {n, {}});
    if (!n.subject.empty()) it->second.push_back(n.subject);
  }
  page.html += "<table class=\"compact\"><tr><th>Level</th><th>Stage</th><th>What</th></tr>";
  for (const Level level : {Level::kStop, Level::kCaution, Level::kNote}) {
    for (const auto& [n, subjects] : rows) {
      if (n.level != level) continue;
      std::string who;
      for (const std::string& s : subjects) who += (who.empty() ? "" : ", ") + s;
      page.html += "<tr><td>" + LevelBadge(n.level) + "</td><td>" + Esc(n.stage) + "</td><td>" +
                   (who.empty() ? "" : "<b>" + Esc(who) + "</b>: ") + Esc(n.text) + "</td></tr>";
    }
  }
  if (all.empty()) page.html += "<tr><td colspan=\"3\">none</td></tr>";
  page.html += "</table></section>\n";
}

void SignOff(const ProcessedSurvey& p, Page& page) {
  page.html += "<section class=\"signoff\" id=\"sign-off\"><h3>Sign-off</h3>\n";
  bool stop = false;
  for (const Finding& f : p.findings) stop = stop || f.level == Level::kStop;
  if (stop) {
    page.html +=
        "<p class=\"verdict-rejected\">Not to be signed: the stage folders do not belong together "
        "(section "
        "8).</p>\n";
  }
  page.html +=
      "<p>I have examined this report, its warnings (section 8) included, and accept the "
      "permissible speeds "
      "of section 3 for " +
      Esc(p.survey.colliery) + ", " + Esc(p.survey.road) + " (survey of " + Esc(p.survey.date) +
      ").</p>\n<table>"
      "<tr><td>Name</td><td class=\"line\"></td><td>Position</td><td class=\"line\"></td></tr>"
      "<tr><td>Signature</td><td class=\"line\"></td><td>Date</td><td class=\"line\"></td></tr>"
      "</table></section>\n";
}

void AppendixProvenance(const ProcessedSurvey& p, Page& page) {
  page.html +=
      "<section id=\"appendix-provenance\" class=\"major\"><h2>A Provenance in full</h2>\n";
  const std::pair<const StageFolder*, const Json*> stages[] = {
      {&p.stage.ingest, &p.stage.ingest.index.provenance},
      {&p.stage.psd, &p.stage.psd.index.provenance},
      {&p.stage.invert, &p.stage.invert.index.provenance},
      {&p.stage.fit, &p.fits.provenance},
      {&p.stage.speeds, &p.speeds["provenance"]}};
  for (const auto& [stage, prov] : stages) {
    page.html +=
        "<h3>" + Esc(stage->stage) + " (folder " + Esc(stage->dir.filename().string()) + ")</h3>\n";
    page.html += "<p class=\"small\">trackride " + Esc(prov->value("trackride_version", "?")) +
                 ", command " + Esc(prov->value("command", "?")) + ". Options:</p><pre>" +
                 Esc(prov->value("options", Json::object()).dump(1)) + "</pre>\n";
    page.html += "<table class=\"compact\"><tr><th>Input the stage read</th><th>SHA-256</th></tr>";
    for (const Json& i : prov->value("inputs", Json::array())) {
      page.html += "<tr><td>" + Esc(i.value("path", "")) + "</td><td class=\"hash\">" +
                   Esc(i.value("sha256", "")) + "</td></tr>";
    }
    page.html +=
        "</table><table class=\"compact\"><tr><th>File of this folder the report "
        "read</th><th>SHA-256</th></tr>";
    for (const InputFile& f : stage->files) {
      page.html +=
          "<tr><td>" + Esc(f.path) + "</td><td class=\"hash\">" + Esc(f.sha256) + "</td></tr>";
    }
    page.html += "</table>\n";
  }
  for (const ChannelArtefact& a : p.channels) {
    const Json& o = a.provenance.value("options", Json::object());
    if (o.contains("manifest_channel")) {
      page.html += "<p class=\"small\">Channel " + Esc(a.channel.name) +
                   " as written in survey.toml:</p><pre>" + Esc(o["manifest_channel"].dump(1)) +
                   "</pre>\n";
    }
  }
  page.html +=
      "<h3>Reference spectra drawn</h3><table class=\"compact\"><tr><th>File (data folder "
      "now)</th><th>SHA-256</th></tr>";
  for (const InputFile& f : p.references.files) {
    page.html +=
        "<tr><td>" + Esc(f.path) + "</td><td class=\"hash\">" + Esc(f.sha256) + "</td></tr>";
  }
  page.html += "</table><p class=\"small\">Chart.js " + Esc(std::string(assets::ChartJsVersion())) +
               " (MIT licence), SHA-256 <span class=\"hash\">" +
               Esc(std::string(assets::ChartJsSha256())) +
               "</span>, inlined in this page.</p></section>\n";
}

void AppendixCriteria(const ProcessedSurvey& p, Page& page) {
  const Json& cr = p.speeds["criteria"];
  page.html += "<section id=\"appendix-criteria\"><h2>B Criteria used</h2>\n";
  const Json& ride = cr["ride"];
  page.html += "<p><b>Ride</b>: " + Esc(ride.value("name", "")) + " (" +
               Esc(ride.value("file", "")) + "; " + Esc(ride.value("source", "")) + "). " +
               Esc(ride.value("method", "")) + ".</p>\n";
  page.html += "<table class=\"compact\"><tr><th>Exposure</th>";
  const Json exposures = ride.value("exposures", Json::array());
  for (const Json& e : exposures) page.html += "<th class=\"num\">" + Esc(Text(e)) + "</th>";
  page.html += "</tr>";
  for (const char* axis : {"z", "xy"}) {
    page.html += "<tr><td>a<sub>ref</sub>, " + std::string(axis) + " [m/s²]</td>";
    for (const Json& v : ride[axis].value("reference_mps2", Json::array())) {
      page.html += "<td class=\"num\">" + Num(AsNumber(v), 3) + "</td>";
    }
    page.html += "</tr>";
  }
  page.html +=
      "</table>\n<p class=\"small\">Shape of the boundary (limit = a<sub>ref</sub> (f / "
      "f<sub>ref</sub>)"
      "<sup>k</sup> on each piece): ";
  for (const char* axis : {"z", "xy"}) {
    page.html += std::string(axis) + ": ";
    for (const Json& s : ride[axis].value("shape", Json::array())) {
      page.html += Num(Number(s, "from_hz")) + "\u2013" + Num(Number(s, "to_hz")) +
                   " Hz, f<sub>ref</sub> " + Num(Number(s, "reference_hz")) + " Hz, k " +
                   Num(Number(s, "exponent")) + "; ";
    }
  }
  page.html += "</p>\n";
  const Json& wc = cr["wheel_climb"];
  page.html += "<p><b>Wheel climb</b>: Q/P \u2264 " + Num(Number(wc, "steady_limit")) + " (Nadal " +
               Num(Number(wc, "nadal_ratio")) + " for flange angle " +
               Num(Number(wc, "flange_angle_deg")) + "\u00b0, friction " +
               Num(Number(wc, "friction")) + ", margin " + Num(Number(wc, "margin")) + "), or " +
               Num(Number(wc, "impulse_limit_s")) +
               " s / t<sub>1</sub> for an impulse of t<sub>1</sub> = "
               "1/(2f). " +
               Esc(wc.value("method", "")) + ".</p>\n";
  const Json& wl = cr["wheel_lift"];
  page.html += "<p><b>Wheel lift</b>: \u0394P/P \u2264 " + Num(Number(wl, "limit")) + ". " +
               Esc(wl.value("method", "")) + ".</p>\n";
  const Json& kin = cr["kinematic"];
  page.html += "<p><b>Kinematic</b>: twist margin " + Num(Number(kin, "twist_margin")) +
               ", change-of-gradient margin " + Num(Number(kin, "gradient_change_margin")) + ". " +
               Esc(kin.value("method", "")) + ".</p></section>\n";
}

}  // namespace

namespace {

std::string Html(const ProcessedSurvey& p) {
  Page page;
  Header(p, page);
  SurveySection(p, page);
  ProvenanceSection(p, page);
  SpeedSection(p, page);
  ProfileSection(p, page);
  TrackSpectraSection(p, page);
  RideSection(p, page);
  AmaxSection(p, page);
  KinematicSection(p, page);
  WarningsSection(p, page);
  SignOff(p, page);
  AppendixProvenance(p, page);
  AppendixCriteria(p, page);

  const SurveyInfo& s = p.survey;
  const std::string footer =
      s.colliery + ", " + s.road + ", survey of " + s.date + " \u2013 trackride report";
  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  // Nothing may be fetched: scripts and styles are inline, and there is nothing else.
  out +=
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src "
      "'unsafe-inline'; "
      "style-src 'unsafe-inline'; img-src data:\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += "<meta name=\"generator\" content=\"trackride " + Esc(std::string(TrackrideVersion())) +
         "\">\n";
  out += "<title>Permissible speeds: " + Esc(s.colliery) + ", " + Esc(s.road) + " (" + Esc(s.date) +
         ")</title>\n";
  out += "<style>\n" + std::string(assets::ReportStyle()) + "</style>\n";
  out += "<style>@page { @bottom-left { content: \"" + CssString(footer) + "\"; } }</style>\n";
  out += "</head>\n<body>\n" + page.html;
  out += "<script type=\"application/json\" id=\"report-data\">" +
         JsonForScript(Json{{"charts", page.charts}}) + "</script>\n";
  out += "<script>\n" + std::string(assets::ChartJs()) + "\n</script>\n";
  out += "<script>\n" + std::string(assets::ReportScript()) + "</script>\n";
  out += "</body>\n</html>\n";
  return out;
}

}  // namespace

std::string HtmlReport(const ReportInput& in) {
  try {
    return Html(ReadProcessedSurvey(in));
  } catch (const Json::exception& e) {
    // The layout of speeds.json is checked member by member; this is what is left: a member
    // of an unexpected type deeper in an artefact.
    throw InputError(
        {.file = in.speeds.parent_path().string()},
        std::string("an artefact holds a member of an unexpected type (") + e.what() + ")");
  }
}

}  // namespace trackride::reports
