#include "reports/roads_html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "reports/assets.h"
#include "reports/html.h"

namespace trackride::reports {
namespace {

constexpr const char* kColours[] = {"#1f4e9c", "#b5301f", "#2e7d32", "#8e44ad", "#c77700", "#00838f", "#555555"};

std::string StringOrEmpty(const Json& v) {
  return v.is_string() ? v.get<std::string>() : std::string();
}

std::string Mph(const Json& v) { return v.is_number() ? Fixed(v.get<double>(), 2) + " mph" : std::string("none"); }

// A date as a point on the plots' time axis: years (1983-10-04 is 1983.76).
double Year(const std::string& date) {
  int y = 0, m = 0, d = 0;
  if (std::sscanf(date.c_str(), "%d-%d-%d", &y, &m, &d) != 3) return NAN;
  static constexpr int kBefore[] = {0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334};
  return y + (kBefore[(m - 1) % 12] + d - 1) / 365.25;
}

Json XY(double x, double y) { return Json::array({x, y}); }

Json RoughnessChart(const Json& trend) {
  Json mid = Json::array(), lo = Json::array(), hi = Json::array();
  for (const Json& p : trend.at("points")) {
    const double t = Year(StringOrEmpty(p.at("date")));
    mid.push_back(XY(t, p.at("A").get<double>()));
    lo.push_back(XY(t, p.at("A_ci95")[0].get<double>()));
    hi.push_back(XY(t, p.at("A_ci95")[1].get<double>()));
  }
  Json series = Json::array();
  series.push_back({{"kind", "band"}, {"label", "95 % interval of A"}, {"color", "rgba(31,78,156,0.14)"},
                    {"fill", "rgba(31,78,156,0.14)"}, {"lower", lo}, {"upper", hi}});
  series.push_back({{"kind", "points"}, {"label", "fitted A"}, {"color", kColours[0]}, {"data", mid},
                    {"marker", "circle"}, {"hollow", false}, {"radius", 3}});
  if (trend.at("rate_ln_A_per_year").is_number() && !mid.empty()) {
    const double r = trend.at("rate_ln_A_per_year").get<double>(), t0 = trend.at("t0_year").get<double>(),
                 a0 = trend.at("ln_A_at_t0").get<double>();
    Json line = Json::array();
    for (const Json& p : {mid.front(), mid.back()}) {
      const double t = p[0].get<double>();
      line.push_back(XY(t, std::exp(a0 + r * (t - t0))));
    }
    series.push_back({{"kind", "line"}, {"label", "trend " + Num(r, 3) + " ln A per year"}, {"color", kColours[1]},
                      {"data", line}, {"width", 1.5}, {"dash", {6, 3}}});
  }
  return Json{
      {"x", {{"label", "survey date [year]"}, {"log", false}}},
      {"y", {{"label", "A [" + UnitText(StringOrEmpty(trend.at("A_unit"))) + "]"}, {"log", true}}},
      {"series", series}};
}

Json SpeedChart(const Json& road) {
  Json series = Json::array();
  std::vector<std::string> classes;
  for (const Json& s : road.at("surveys")) {
    for (const Json& c : s.at("classes")) {
      if (std::find(classes.begin(), classes.end(), StringOrEmpty(c.at("class"))) == classes.end())
        classes.push_back(StringOrEmpty(c.at("class")));
    }
  }
  for (std::size_t i = 0; i < classes.size(); ++i) {
    Json data = Json::array();
    for (const Json& s : road.at("surveys")) {
      for (const Json& c : s.at("classes")) {
        if (StringOrEmpty(c.at("class")) == classes[i] && c.at("permissible_mph").is_number()) {
          data.push_back(
              XY(Year(StringOrEmpty(s.at("date"))), c.at("permissible_mph").get<double>()));
        }
      }
    }
    series.push_back({{"kind", "line"}, {"label", classes[i]}, {"color", kColours[i % 7]}, {"data", data}, {"points", 3}});
  }
  return Json{{"x", {{"label", "survey date [year]"}, {"log", false}}},
              {"y", {{"label", "permissible speed [mph]"}, {"log", false}, {"min", 0}}},
              {"series", series}};
}

}  // namespace

std::string RoadsHtml(const Json& roads) {
  Json charts = Json::object();
  std::string body;
  int next = 0;
  const auto figure = [&](const std::string& caption, Json spec) {
    const std::string id = "plot-" + std::to_string(next++);
    charts[id] = std::move(spec);
    body += "<figure><figcaption>" + Esc(caption) + "</figcaption><div class=\"chart\"><canvas data-chart=\"" + id +
            "\" role=\"img\" aria-label=\"" + Esc(caption) + "\"></canvas></div></figure>\n";
  };
  body += "<h2>Permissible speeds</h2>\n<table class=\"compact\"><tr><th>Colliery</th><th>Road</th><th>Class</th>"
          "<th class=\"num\">Permissible</th><th>Governs</th><th>Survey</th><th>Flags</th><th>Change</th>"
          "<th>Below posted limit from</th></tr>\n";
  for (const Json& road : roads.at("roads")) {
    for (const Json& r : road.at("rows")) {
      const Json fc = r.value("forecast", Json());
      std::string change = r.value("change_mph", Json()).is_number()
                               ? Fixed(r.at("change_mph").get<double>(), 2) + " mph since " +
                                     StringOrEmpty(r.at("previous_survey_date"))
                               : "";
      std::string flags;
      for (const Json& f : r.at("flags"))
        flags += "<span class=\"flag\">" + Esc(StringOrEmpty(f)) + "</span> ";
      if (r.at("stale_reason").is_string()) flags += Esc(StringOrEmpty(r.at("stale_reason")));
      body +=
          "<tr><td>" + Esc(StringOrEmpty(road.at("colliery"))) + "</td><td>" +
          Esc(StringOrEmpty(road.at("road"))) + "</td><td>" +
          Esc(r.at("class").is_string() ? StringOrEmpty(r.at("class")) : "(no result)") +
          "</td><td class=\"num\">" +
          (r.value("at_scan_max", false) && r.at("permissible_mph").is_number() ? "&ge; " : "") +
          Esc(Mph(r.at("permissible_mph"))) + "</td><td>" +
          Esc(r.at("permissible_mph").is_number() ? r.value("governing", "") : r.value("gap", "")) +
          "</td><td>" + Esc(r.value("survey_date", "")) + "</td><td>" + flags + "</td><td>" +
          Esc(change) + "</td><td>" +
          Esc(fc.is_object() && fc.at("drops_on").is_string()
                  ? StringOrEmpty(fc.at("drops_on")) + " (below " +
                        Fixed(fc.at("limit_mph").get<double>(), 0) + " mph)"
              : fc.is_object() && fc.at("note").is_string() ? StringOrEmpty(fc.at("note"))
                                                            : "") +
          "</td></tr>\n";
    }
  }
  body += "</table>\n";
  for (const Json& road : roads.at("roads")) {
    if (road.at("surveys").size() < 2) continue;
    const std::string name =
        StringOrEmpty(road.at("colliery")) + ", " + StringOrEmpty(road.at("road"));
    body += "<h2>" + Esc(name) + "</h2>\n";
    figure("Permissible speed of each class against the survey date: " + name, SpeedChart(road));
    for (const Json& t : road.at("trends")) {
      std::string caption = StringOrEmpty(t.at("quantity")) +
                            " roughness A (n = " + Num(t.at("n").get<double>(), 3) + ")";
      if (t.at("rate_ln_A_per_year").is_number()) {
        caption += ": ln A changes by " + Num(t.at("rate_ln_A_per_year").get<double>(), 3) + " per year (95 % " +
                   Num(t.at("rate_ci95_per_year")[0].get<double>(), 3) + " to " +
                   Num(t.at("rate_ci95_per_year")[1].get<double>(), 3) + ")" +
                   (t.at("significant").get<bool>() ? "" : ", not significant");
      }
      figure(caption + ": " + name, RoughnessChart(t));
    }
  }
  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; "
         "style-src 'unsafe-inline'; img-src data:\">\n";
  out += "<meta name=\"generator\" content=\"trackride " + Esc(std::string(TrackrideVersion())) + "\">\n";
  out += "<title>Permissible speeds by road</title>\n<style>\n" + std::string(assets::ReportStyle()) + "</style>\n";
  out += "</head>\n<body>\n<header><h1>Permissible speeds by road</h1><p class=\"subtitle\">trackride " +
         Esc(std::string(TrackrideVersion())) + " \u00b7 the latest survey of each road, its trends</p></header>\n";
  out += "<div id=\"plot-status\" class=\"banner\" role=\"alert\" hidden></div>\n";
  out += body;
  out += "<script type=\"application/json\" id=\"report-data\">" + JsonForScript(Json{{"charts", charts}}) + "</script>\n";
  out += "<script>\n" + std::string(assets::ChartJs()) + "\n</script>\n";
  out += "<script>\n" + std::string(assets::ReportScript()) + "</script>\n";
  out += "</body>\n</html>\n";
  return out;
}

}  // namespace trackride::reports
