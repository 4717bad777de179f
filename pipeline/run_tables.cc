#include "pipeline/run_tables.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include <boost/math/distributions/students_t.hpp>

#include "core/error.h"
#include "speeds/table.h"

namespace trackride::pipeline {
namespace {

constexpr double kZ95 = 1.959963984540054;  // two-sided 95 % of the normal
constexpr double kMphToKmh = 1.609344;

Json NumberOrNull(const Json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key] : Json();
}

std::string Quoted(const std::string& s) {  // a CSV field, quoted where it must be
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) {
    q += ch;
    if (ch == '"') q += '"';
  }
  return q + '"';
}

std::string Cell(const std::string& s) {  // a Markdown table cell
  std::string out;
  for (char ch : s) out += ch == '|' ? std::string("\\|") : ch == '\n' ? std::string(" ") : std::string(1, ch);
  return out;
}

std::string Num(const Json& v) { return v.is_number() ? FormatDouble(v.get<double>()) : std::string(); }

std::string Joined(const Json& list, const char* sep) {
  std::string s;
  for (const Json& x : list) s += (s.empty() ? "" : sep) + x.get<std::string>();
  return s;
}

struct Road {
  std::string colliery, road;
  std::vector<const Json*> ok, failed;  // state entries
};

std::string SurveyDate(const Json& e) {
  const Json& s = e.at("survey").is_object() ? e.at("survey") : e.at("result").at("survey");
  return s.value("date", "");
}
std::string ResultDate(const Json& e) { return e.at("result").at("survey").value("date", ""); }

// The trend of one roughness quantity of a road: ln A against the survey date in years, each
// point weighted by its interval (sd of ln A = width of the 95 % interval in ln A / (2 z)).
Json QuantityTrend(const std::string& quantity, const std::vector<const Json*>& history) {
  const Json* last_fit = nullptr;
  for (const Json* e : history) {
    for (const Json& f : e->at("result").at("fits")) {
      if (f.at("quantity") == quantity) last_fit = &f;
    }
  }
  if (last_fit == nullptr) return Json();
  const double n = last_fit->at("n").get<double>();
  std::vector<double> t, y, sd;
  Json points = Json::array();
  for (const Json* e : history) {
    const std::optional<double> year = DecimalYear(ResultDate(*e));
    for (const Json& f : e->at("result").at("fits")) {
      if (f.at("quantity") != quantity || f.at("n").get<double>() != n || !year) continue;
      const double a = f.at("A").get<double>(), lo = f.at("A_ci95")[0].get<double>(), hi = f.at("A_ci95")[1].get<double>();
      if (!(a > 0 && lo > 0 && hi > lo)) continue;
      t.push_back(*year);
      y.push_back(std::log(a));
      sd.push_back((std::log(hi) - std::log(lo)) / (2 * kZ95));
      points.push_back({{"run", e->at("id")}, {"date", ResultDate(*e)}, {"A", a}, {"A_ci95", f.at("A_ci95")}});
      break;  // one fit of the quantity per survey: the first
    }
  }
  Json j{{"quantity", quantity},
         {"n", n},
         {"A_unit", last_fit->value("A_unit", "")},
         {"estimated", last_fit->value("estimated", false)},
         {"points", points}};
  const std::optional<RateFit> r = FitRate(t, y, sd);
  if (!r) {
    j["rate_ln_A_per_year"] = nullptr;
    j["note"] = "fewer than two surveys on distinct dates";
    return j;
  }
  j["rate_ln_A_per_year"] = r->rate;
  j["rate_se_per_year"] = r->rate_se;
  j["rate_ci95_per_year"] = {r->rate_ci95[0], r->rate_ci95[1]};
  j["chi2"] = r->chi2;
  j["dof"] = static_cast<int>(r->points) - 2;
  j["significant"] = r->significant;
  j["t0_year"] = r->t0;
  j["ln_A_at_t0"] = r->intercept;
  return j;
}

// When the class's permissible speed would fall below the posted limit it holds now, at the
// trend of the quantity its governing check reads: the conservative A (the upper end of the
// latest survey's interval) growing at the fitted rate reaches the smallest A_max of that check
// at or below the limit (A_max(V) of docs/speeds.md, at the fitted n).
Json LimitForecast(const Json& cls, const Json& source, const std::map<std::string, Json>& trends,
                   const std::vector<double>& posted) {
  Json f{{"limit_mph", nullptr}, {"next_limit_mph", nullptr}, {"drops_on", nullptr}, {"note", nullptr}};
  const Json mph = NumberOrNull(cls, "permissible_mph");
  if (mph.is_null()) {
    f["note"] = "no permissible speed";
    return f;
  }
  double limit = 0, next = 0;
  for (double p : posted) {
    if (p <= mph.get<double>() + 1e-9) {
      next = limit;
      limit = p;
    }
  }
  if (limit == 0) {
    f["note"] = "below the lowest posted limit";
    return f;
  }
  f["limit_mph"] = limit;
  f["next_limit_mph"] = next > 0 ? Json(next) : Json();
  const std::string quantity = cls.value("governing_quantity", "");
  const auto t = trends.find(quantity);
  if (t == trends.end() || !t->second.value("significant", false)) {
    f["note"] = "no significant trend of the governing roughness";
    return f;
  }
  const double rate = t->second.at("rate_ln_A_per_year").get<double>();
  if (rate <= 0) {
    f["note"] = "the governing roughness is not growing";
    return f;
  }
  double a_crit = INFINITY;
  for (const Json& row : cls.value("A_max", Json::array())) {
    if (row[0].get<double>() <= limit + 1e-9) a_crit = std::min(a_crit, row[1].get<double>());
  }
  double a_now = NAN;
  for (const Json& fit : source.at("result").at("fits")) {
    if (fit.at("quantity") == quantity) {
      a_now = fit.at("A_ci95")[1].get<double>();
      break;
    }
  }
  const std::optional<double> year = DecimalYear(ResultDate(source));
  if (!std::isfinite(a_crit) || !(a_now > 0) || !year) {
    f["note"] = "the governing check has no A_max curve";
    return f;
  }
  const double when = *year + std::max(0.0, std::log(a_crit / a_now) / rate);
  f["drops_on"] = DateOfDecimalYear(when);
  return f;
}

// The roads of the state, each with its good and failed runs; the good ones by result date.
std::map<std::pair<std::string, std::string>, Road> GroupByRoad(const Json& runs) {
  std::map<std::pair<std::string, std::string>, Road> roads;
  for (const Json& e : runs) {
    const Json& s = e.at("survey").is_object()   ? e.at("survey")
                    : e.at("result").is_object() ? e.at("result").at("survey")
                                                 : Json();
    if (!s.is_object()) continue;  // a run whose road is not known: summary.json only
    Road& r = roads[{s.at("colliery").get<std::string>(), s.at("road").get<std::string>()}];
    r.colliery = s.at("colliery").get<std::string>();
    r.road = s.at("road").get<std::string>();
    (e.at("status") == "ok" ? r.ok : r.failed).push_back(&e);
  }
  return roads;
}

bool EarlierResult(const Json* a, const Json* b) {
  return std::make_pair(ResultDate(*a), a->at("id").get<std::string>()) <
         std::make_pair(ResultDate(*b), b->at("id").get<std::string>());
}

// The runs a road's rows are read from.
struct RoadSources {
  const Json* source = nullptr;    // the result the rows show
  const Json* previous = nullptr;  // the good survey before it, for the change
  bool stale = false;
  std::string reason;  // why stale: the failed runs since the latest good survey
};

// The row's source: the latest survey; if the latest (by its survey date) failed, the latest
// good result there is (the failed run's own last one, or an earlier survey's), STALE.
RoadSources ChooseSources(const Road& road) {
  RoadSources s;
  s.source = road.ok.empty() ? nullptr : road.ok.back();
  std::vector<std::string> reasons;
  for (const Json* f : road.failed) {
    const auto fkey = std::make_pair(SurveyDate(*f), f->at("id").get<std::string>());
    if (s.source != nullptr &&
        fkey < std::make_pair(ResultDate(*s.source), s.source->at("id").get<std::string>()))
      continue;
    reasons.push_back(f->at("path").get<std::string>() + " (survey of " + SurveyDate(*f) +
                      ") failed: " + f->at("error").at("text").get<std::string>());
  }
  s.stale = !reasons.empty();
  if (s.stale) {
    for (const Json* f : road.failed) {
      if (f->at("result").is_object() && (s.source == nullptr || EarlierResult(s.source, f)))
        s.source = f;
    }
  }
  s.reason = Joined(Json(reasons), "; ");
  for (const Json* e : road.ok) {
    if (s.source != nullptr && e != s.source && EarlierResult(e, s.source)) s.previous = e;
  }
  return s;
}

// The trend of each quantity the latest good survey fitted, by quantity and in its order.
struct RoadTrends {
  std::map<std::string, Json> by_quantity;
  Json list = Json::array();
};

RoadTrends TrendsOf(const Road& road) {
  RoadTrends trends;
  if (road.ok.empty()) return trends;
  std::vector<std::string> quantities;
  for (const Json& f : road.ok.back()->at("result").at("fits"))
    quantities.push_back(f.at("quantity").get<std::string>());
  for (const std::string& q : quantities) {
    if (trends.by_quantity.count(q) != 0) continue;
    const Json& trend = trends.by_quantity[q] = QuantityTrend(q, road.ok);
    if (!trend.is_null()) trends.list.push_back(trend);
  }
  return trends;
}

// Every good survey of the road: its fits and each class's permissible speed.
Json SurveyHistory(const Road& road) {
  Json surveys = Json::array();
  for (const Json* e : road.ok) {
    Json speeds = Json::array();
    for (const Json& c : e->at("result").at("classes"))
      speeds.push_back({{"class", c.at("class")}, {"permissible_mph", c.at("permissible_mph")}});
    surveys.push_back({{"run", e->at("id")},
                       {"path", e->at("path")},
                       {"date", ResultDate(*e)},
                       {"fits", e->at("result").at("fits")},
                       {"classes", speeds}});
  }
  return surveys;
}

Json PreviousMph(const Json* previous, const std::string& cls) {
  if (previous == nullptr) return Json();
  for (const Json& c : previous->at("result").at("classes")) {
    if (c.at("class") == cls) return c.at("permissible_mph");
  }
  return Json();
}

// One class's row: its speed from the source, the change since the previous survey, the trend
// of its governing roughness and when it would fall below its posted limit.
Json ClassRow(const Json& c, const RoadSources& s, const RoadTrends& trends,
              const std::vector<double>& posted) {
  Json flags = c.at("flags");
  if (s.stale) flags.insert(flags.begin(), "STALE");
  const Json prev = PreviousMph(s.previous, c.at("class").get<std::string>());
  const Json mph = c.at("permissible_mph");
  const auto governing_trend = trends.by_quantity.find(c.value("governing_quantity", ""));
  const Json trend = governing_trend != trends.by_quantity.end() ? governing_trend->second : Json();
  return Json{
      {"class", c.at("class")},
      {"permissible_mph", mph},
      {"permissible_kmh", mph.is_number() ? Json(mph.get<double>() * kMphToKmh) : Json()},
      {"at_scan_max", c.at("at_max_speed")},
      {"governing", c.at("governing")},
      {"gap", c.at("gap")},
      {"survey_date", ResultDate(*s.source)},
      {"run", s.source->at("id")},
      {"path", s.source->at("path")},
      {"flags", flags},
      {"stale_reason", s.stale ? Json(s.reason) : Json()},
      {"previous_survey_date", s.previous != nullptr ? Json(ResultDate(*s.previous)) : Json()},
      {"previous_permissible_mph", prev},
      {"change_mph",
       mph.is_number() && prev.is_number() ? Json(mph.get<double>() - prev.get<double>()) : Json()},
      {"governing_quantity", c.value("governing_quantity", "")},
      {"trend_ln_A_per_year", NumberOrNull(trend, "rate_ln_A_per_year")},
      {"trend_ci95_per_year", trend.is_object() && trend.contains("rate_ci95_per_year")
                                  ? trend["rate_ci95_per_year"]
                                  : Json()},
      {"forecast", LimitForecast(c, *s.source, trends.by_quantity, posted)}};
}

// A row per class of the source; a single STALE row without a class when the road has no result.
Json ClassRows(const RoadSources& s, const RoadTrends& trends, const std::vector<double>& posted) {
  Json rows = Json::array();
  if (s.source == nullptr) {
    rows.push_back({{"class", nullptr},
                    {"permissible_mph", nullptr},
                    {"flags", {"STALE"}},
                    {"stale_reason", s.reason}});
    return rows;
  }
  for (const Json& c : s.source->at("result").at("classes"))
    rows.push_back(ClassRow(c, s, trends, posted));
  return rows;
}

constexpr const char* kCsvHeader =
    "colliery,road,class,permissible_mph,permissible_kmh,at_scan_max,governing,survey_date,run,"
    "flags,stale_reason,"
    "previous_survey_date,previous_permissible_mph,change_mph,governing_quantity,trend_ln_A_per_"
    "year,"
    "trend_ci95_low,trend_ci95_high,posted_limit_mph,next_limit_mph,below_limit_from\n";

constexpr const char* kMarkdownHead =
    "# Permissible speeds by road\n\nFrom the latest survey of each road (trackride run). Speeds "
    "at the conservative "
    "end of the roughness interval; change since the road's previous survey; trend of the "
    "governing roughness "
    "(ln A per year, 95 % interval) and the date the speed would fall below its posted limit at "
    "that rate.\n\n"
    "| colliery | road | class | permissible | governs | survey | flags | change | trend ln A / yr "
    "| below limit from |\n"
    "|---|---|---|---|---|---|---|---|---|---|\n";

std::string CsvLine(const Road& road, const Json& r) {
  const Json& fc = r.value("forecast", Json());
  const Json ci = r.value("trend_ci95_per_year", Json());
  return Quoted(road.colliery) + "," + Quoted(road.road) + "," +
         Quoted(r.at("class").is_string() ? r.at("class").get<std::string>() : "") + "," +
         Num(r.at("permissible_mph")) + "," + Num(r.value("permissible_kmh", Json())) + "," +
         (r.value("at_scan_max", false) ? "yes" : "no") + "," +
         Quoted(r.at("permissible_mph").is_number() ? r.value("governing", "")
                                                    : r.value("gap", "")) +
         "," + r.value("survey_date", "") + "," + Quoted(r.value("path", "")) + "," +
         Quoted(Joined(r.at("flags"), ";")) + "," +
         Quoted(r.at("stale_reason").is_string() ? r.at("stale_reason").get<std::string>() : "") +
         "," +
         (r.value("previous_survey_date", Json()).is_string()
              ? r.at("previous_survey_date").get<std::string>()
              : "") +
         "," + Num(r.value("previous_permissible_mph", Json())) + "," +
         Num(r.value("change_mph", Json())) + "," + r.value("governing_quantity", "") + "," +
         Num(r.value("trend_ln_A_per_year", Json())) + "," +
         (ci.is_array() ? Num(ci[0]) + "," + Num(ci[1]) : std::string(",")) + "," +
         (fc.is_object()
              ? Num(fc.at("limit_mph")) + "," + Num(fc.at("next_limit_mph")) + "," +
                    (fc.at("drops_on").is_string() ? fc.at("drops_on").get<std::string>() : "")
              : std::string(",,")) +
         "\n";
}

// The change cell: the change since the previous survey, or why there is none.
std::string ChangeText(const Json& r) {
  const auto mph = [](const Json& v) {
    return v.is_number() ? FormatDouble(std::round(v.get<double>() * 100) / 100) + " mph"
                         : std::string("none");
  };
  return r.value("change_mph", Json()).is_number()
             ? (r.at("change_mph").get<double>() >= 0 ? "+" : "") + mph(r.at("change_mph")) +
                   " since " + r.at("previous_survey_date").get<std::string>()
         : r.value("previous_survey_date", Json()).is_string()
             ? "none before (" + r.at("previous_survey_date").get<std::string>() + ")"
             : std::string("first survey");
}

std::string TrendText(const Json& r) {
  const Json ci = r.value("trend_ci95_per_year", Json());
  if (!ci.is_array()) return "";
  std::ostringstream s;
  s.precision(3);
  s << r.at("trend_ln_A_per_year").get<double>() << " [" << ci[0].get<double>() << ", "
    << ci[1].get<double>() << "]";
  return s.str();
}

std::string MarkdownLine(const Road& road, const Json& r) {
  const Json& fc = r.value("forecast", Json());
  const std::string change = ChangeText(r);
  const std::string trend = TrendText(r);
  std::string below = fc.is_object() && fc.at("drops_on").is_string()
                          ? fc.at("drops_on").get<std::string>() + " (" +
                                FormatDouble(fc.at("limit_mph").get<double>()) + " mph)"
                          : "";
  std::string flags = Joined(r.at("flags"), ", ");
  if (r.at("stale_reason").is_string())
    flags += (flags.empty() ? "" : ": ") + r.at("stale_reason").get<std::string>();
  return "| " + Cell(road.colliery) + " | " + Cell(road.road) + " | " +
         Cell(r.at("class").is_string() ? r.at("class").get<std::string>() : "(no result)") +
         " | " +
         (r.value("at_scan_max", false) && r.at("permissible_mph").is_number() ? "&ge; " : "") +
         (r.at("permissible_mph").is_number()
              ? speeds::HumanSpeed(r.at("permissible_mph").get<double>())
              : "none") +
         " | " +
         Cell(r.at("permissible_mph").is_number() ? r.value("governing", "") : r.value("gap", "")) +
         " | " + r.value("survey_date", "") + " | " + Cell(flags) + " | " + change + " | " + trend +
         " | " + below + " |\n";
}

Json RoadsDocument(const std::vector<double>& posted, Json list) {
  return Json{
      {"artefact", "trackride.roads"},
      {"format_version", 1},
      {"trackride_version", std::string(TrackrideVersion())},
      {"conventions",
       {{"speed", "mph (km/h beside), at the conservative end of the roughness interval"},
        {"trend", "weighted least squares of ln A against the survey date in years; 95 % interval"},
        {"below_limit_from",
         "the date the permissible speed would fall below the posted limit it holds, "
         "at the trend's rate from the latest survey's conservative A"}}},
      {"posted_limits_mph", posted},
      {"roads", std::move(list)}};
}

}  // namespace

// ---------------------------------------------------------------------------------------------

Json RunResultOf(const Json& s, const Json& fits, const std::string& speeds_file) {
  try {
    Json classes = Json::array();
    for (const Json& c : s.at("classes")) {
      const Json mph = c.at("permissible").is_object() ? c.at("permissible").at("mph") : Json();
      Json row{{"class", c.at("class").at("name")},
               {"permissible_mph", mph},
               {"at_fitted_mph", c.at("at_fitted_A").is_object() ? c.at("at_fitted_A").at("mph") : Json()},
               {"at_max_speed", c.at("at_max_speed")},
               {"governing", c.at("governing").is_string() ? c.at("governing") : Json("")},
               {"flags", c.at("flags")},
               {"gap", c.at("gap").is_string() ? c.at("gap") : Json("")},
               {"governing_quantity", ""},
               {"A_max", Json::array()}};
      // The governing check: the first whose conservative limit is the class's.
      for (const Json& k : c.at("checks")) {
        const Json& p = k.at("permissible");
        if (mph.is_null() || !p.is_object() || !p.at("speed").is_object() || p.at("speed").at("mph") != mph) continue;
        const std::string input = k.value("input", "");
        row["governing_quantity"] = input.substr(0, input.find(' '));
        if (k.contains("A_max") && k.at("A_max").is_object()) {
          for (const Json& r : k.at("A_max").at("rows")) row["A_max"].push_back({r.at("speed_mph"), r.at("A_max")});
        }
        break;
      }
      classes.push_back(std::move(row));
    }
    Json fitted = Json::array();
    for (const Json& f : fits.at("fits")) {
      fitted.push_back({{"quantity", f.at("quantity")},
                        {"channel", f.at("channel")},
                        {"estimated", f.at("estimated")},
                        {"n", f.at("n")},
                        {"A", f.at("A")},
                        {"A_ci95", f.at("A_ci95")},
                        {"A_unit", f.at("A_unit")},
                        {"quality", f.value("quality", Json())}});
    }
    const Json& sv = s.at("survey");
    return Json{{"survey", {{"colliery", sv.at("colliery")}, {"road", sv.at("road")}, {"date", sv.at("date")}}},
                {"classes", classes},
                {"fits", fitted}};
  } catch (const Json::exception& e) {
    throw InputError({.file = speeds_file}, std::string("expected trackride's speeds and fits files: ") + e.what());
  }
}

std::optional<RateFit> FitRate(const std::vector<double>& t, const std::vector<double>& y, const std::vector<double>& sd) {
  const std::size_t k = t.size();
  if (k < 2 || y.size() != k || sd.size() != k) return std::nullopt;
  double sw = 0, st = 0, sy = 0;
  for (std::size_t i = 0; i < k; ++i) {
    if (!(sd[i] > 0) || !std::isfinite(t[i]) || !std::isfinite(y[i])) return std::nullopt;
    const double w = 1 / (sd[i] * sd[i]);
    sw += w;
    st += w * t[i];
    sy += w * y[i];
  }
  RateFit r;
  r.points = k;
  r.t0 = st / sw;
  const double ybar = sy / sw;
  double stt = 0, sty = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const double w = 1 / (sd[i] * sd[i]);
    stt += w * (t[i] - r.t0) * (t[i] - r.t0);
    sty += w * (t[i] - r.t0) * (y[i] - ybar);
  }
  if (!(stt > 0)) return std::nullopt;
  r.rate = sty / stt;
  r.intercept = ybar;
  for (std::size_t i = 0; i < k; ++i) {
    const double e = (y[i] - r.intercept - r.rate * (t[i] - r.t0)) / sd[i];
    r.chi2 += e * e;
  }
  r.rate_se = std::sqrt(1 / stt);
  double q = kZ95;
  const std::size_t dof = k - 2;
  if (dof > 0 && r.chi2 / static_cast<double>(dof) > 1) {
    // More scatter than the intervals say: the rate's error from the scatter itself.
    r.rate_se *= std::sqrt(r.chi2 / static_cast<double>(dof));
    q = boost::math::quantile(boost::math::complement(boost::math::students_t(static_cast<double>(dof)), 0.025));
  }
  r.rate_ci95 = {r.rate - q * r.rate_se, r.rate + q * r.rate_se};
  r.significant = r.rate_ci95[0] > 0 || r.rate_ci95[1] < 0;
  return r;
}

// Days from civil date (H. Hinnant's algorithm), proleptic Gregorian.
std::optional<double> DecimalYear(const std::string& date) {
  int y = 0, m = 0, d = 0;
  char extra = 0;
  if (std::sscanf(date.c_str(), "%d-%d-%d%c", &y, &m, &d, &extra) != 3 || m < 1 || m > 12 || d < 1 || d > 31) {
    return std::nullopt;
  }
  y -= m <= 2;
  const int era = (y >= 0 ? y : y - 399) / 400;
  const int yoe = y - era * 400;
  const int doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const int doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  const double days = era * 146097.0 + doe - 719468;
  return 1970 + days / 365.25;
}

std::string DateOfDecimalYear(double year) {
  long long z = static_cast<long long>(std::floor((year - 1970) * 365.25 + 1e-6)) + 719468;
  const long long era = (z >= 0 ? z : z - 146096) / 146097;
  const long long doe = z - era * 146097;
  const long long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long long mp = (5 * doy + 2) / 153;
  const long long d = doy - (153 * mp + 2) / 5 + 1;
  const long long m = mp < 10 ? mp + 3 : mp - 9;
  const long long y = yoe + era * 400 + (m <= 2);
  char buf[80];
  std::snprintf(buf, sizeof buf, "%04lld-%02lld-%02lld", y, m, d);
  return buf;
}

RoadTables BuildRoadTables(const Json& runs, const std::vector<double>& posted) {
  std::map<std::pair<std::string, std::string>, Road> roads = GroupByRoad(runs);
  RoadTables t;
  Json list = Json::array();
  std::string csv = kCsvHeader;
  std::string md = kMarkdownHead;
  for (auto& [key, road] : roads) {
    std::sort(road.ok.begin(), road.ok.end(), EarlierResult);
    const RoadSources sources = ChooseSources(road);
    const RoadTrends trends = TrendsOf(road);
    const Json surveys = SurveyHistory(road);
    const Json rows = ClassRows(sources, trends, posted);
    for (const Json& r : rows) {
      csv += CsvLine(road, r);
      md += MarkdownLine(road, r);
    }
    list.push_back({{"colliery", road.colliery},
                    {"road", road.road},
                    {"stale", sources.stale},
                    {"stale_reason", sources.stale ? Json(sources.reason) : Json()},
                    {"rows", rows},
                    {"surveys", surveys},
                    {"trends", trends.list}});
  }
  t.roads = RoadsDocument(posted, std::move(list));
  t.csv = csv;
  t.md = md;
  t.json = t.roads.dump(2) + "\n";
  return t;
}

}  // namespace trackride::pipeline
