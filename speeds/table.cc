#include "speeds/table.h"

#include <cmath>
#include <sstream>

#include "core/artefact.h"
#include "core/channel_io.h"
#include "core/units.h"

namespace trackride::speeds {
namespace {

constexpr char kSpeedsArtefact[] = "trackride.speeds";
constexpr int kSpeedsFormatVersion = 1;

double Kmh(double mph) { return MpsToKmh(MphToMps(mph)); }

Json SpeedJson(double mph) { return Json{{"mph", mph}, {"km_per_h", Kmh(mph)}}; }

Json MarginJson(const Margin& m, CriterionKind k) {
  Json j{{"margin", std::isfinite(m.margin) ? Json(m.margin) : Json(nullptr)}};
  if (m.unstable) {
    j["unstable"] = {{"growing_mode_hz", m.freq_hz}, {"meaning", "a mode of the model grows at this speed (hunting, "
                                                                  "thesis §5.4): no steady response exists"}};
    return j;
  }
  if (k == CriterionKind::kRide) {
    j["band_hz"] = m.band_hz ? Json(*m.band_hz) : Json(nullptr);
    j["rms_mps2"] = m.value;
    j["limit_mps2"] = m.limit;
  } else {
    j["dominant_hz"] = m.freq_hz;
    j[k == CriterionKind::kWheelClimb ? "q_over_p" : "delta_p_over_p"] = m.value;
    j["limit"] = m.limit;
  }
  return j;
}

Json LimitJson(const SpeedLimit& s, const Check& c, const std::vector<BandInfo>& bands) {
  const CriterionKind k = c.kind;
  Json j{{"below_min_speed", s.below_min}, {"at_max_speed", s.at_max}};
  j["speed"] = s.below_min ? Json(nullptr) : SpeedJson(s.speed_mph);
  j["at_limit"] = MarginJson(s.at_limit, k);
  // The output's rms in every band at the permissible speed (at walking pace if it fails there).
  Json b = Json::array();
  for (std::size_t i = 0; i < s.band_rms_at_limit.size() && i < bands.size(); ++i) {
    Json x{{"nominal_hz", bands[i].nominal_hz}, {"rms_mps2", s.band_rms_at_limit[i]}};
    if (k == CriterionKind::kRide) x["limit_mps2"] = c.band_limit_mps2[i];
    b.push_back(std::move(x));
  }
  j["bands_at_limit"] = b;
  j["total_rms_at_limit_mps2"] = s.total_rms_at_limit;
  j["at_first_failure"] = s.at_failure ? MarginJson(*s.at_failure, k) : Json(nullptr);
  Json w = Json::array();
  for (const auto& p : s.passing_windows_mph) w.push_back({p[0], p[1]});
  j["faster_passing_windows_mph"] = w;
  return j;
}

std::string CriterionLabel(const Check& c) {
  if (c.kind == CriterionKind::kRide) {
    return "ride " + std::string(kRideAxisNames.Name(c.axis)) + " " + c.exposure.label;
  }
  return c.kind == CriterionKind::kWheelClimb ? "wheel climb Q/P" : "wheel lift dP/P";
}

// What limits a check at its permissible speed: the band (ride) or frequency (wheels).
std::string Where(const CheckResult& r) {
  const SpeedLimit& s = r.conservative;
  const Margin& m = s.at_failure ? *s.at_failure : s.at_limit;
  if (m.unstable) return "unstable: a mode at " + HumanNumber(m.freq_hz) + " Hz grows (hunting)";
  if (r.check.kind == CriterionKind::kRide) return m.band_hz ? "band " + HumanNumber(*m.band_hz) + " Hz" : "";
  return "all bands (dominant " + HumanNumber(m.freq_hz) + " Hz)";
}

std::string SpeedCell(const SpeedLimit& s) {
  if (s.below_min) return "none";
  return (s.at_max ? ">= " : "") + FormatFixed(s.speed_mph, 2);
}

std::string Join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string CsvNumber(std::optional<double> v) { return v ? FormatDouble(*v) : ""; }

std::vector<std::string> RowFlags(const ClassResult& c, const CheckResult& k) {
  std::vector<std::string> f = k.flags;
  for (const std::string& x : c.flags) {
    if ((x == "KINEMATIC" || x == "MISSING INPUT") && std::find(f.begin(), f.end(), x) == f.end()) f.insert(f.begin(), x);
  }
  if (k.conservative.at_max) f.push_back("AT SCAN MAX");
  if (k.conservative.below_min) f.push_back("NOT PERMITTED");
  if (!k.conservative.passing_windows_mph.empty()) f.push_back("FASTER WINDOW");
  return f;
}

bool KinematicChecked(const ClassResult& c) {
  for (const KinematicResult& k : c.kinematic) {
    if (k.checked) return true;
  }
  return false;
}

std::string ClassSpeedText(const ClassResult& c) {
  if (!c.permissible_mph) return "none";
  return (c.at_max ? ">= " : "") + HumanSpeed(*c.permissible_mph);
}

std::string Governing(const ClassResult& c) { return GoverningText(c); }

// A section's fit verdict: the worst over its inputs ("good", "doubtful", "poor"), "not fitted".
std::string SectionVerdict(const SectionSpeeds& s) {
  if (!s.gap.empty()) return "not fitted";
  FitQuality worst = FitQuality::kGood;
  for (const Roughness& r : s.inputs) worst = std::max(worst, r.quality);
  return std::string(FitQualityName(worst));
}

std::string MphCell(std::optional<double> v) {
  return v ? FormatFixed(*v, 2) : std::string("none");
}

Json SectionsJson(const SpeedsArtefact& a) {
  Json list = Json::array();
  for (const SectionSpeeds& s : a.sections) {
    Json inputs = Json::array();
    for (const Roughness& r : s.inputs) {
      inputs.push_back({{"quantity", std::string(QuantityName(r.fitted.quantity))},
                        {"A", r.fitted.a},
                        {"n", r.fitted.n},
                        {"A_upper", r.upper.empty() ? Json(nullptr) : Json(r.upper.front().a)},
                        {"fit_quality", std::string(FitQualityName(r.quality))},
                        {"fit_quality_reasons", r.quality_reasons}});
    }
    Json classes = Json::array();
    for (std::size_t i = 0; i < s.classes.size(); ++i) {
      const ClassResult& c = s.classes[i];
      classes.push_back({{"class", c.vehicle_class.name},
                         {"permissible", c.permissible_mph ? SpeedJson(*c.permissible_mph) : Json(nullptr)},
                         {"at_max_speed", c.at_max},
                         {"at_fitted_A", c.at_fitted_mph && c.gap.empty() ? SpeedJson(*c.at_fitted_mph) : Json(nullptr)},
                         {"governing", c.checks.empty() ? Json(nullptr) : Json(Governing(c))},
                         {"flags", c.flags},
                         {"gap", c.gap.empty() ? Json(nullptr) : Json(c.gap)}});
    }
    list.push_back({{"name", s.section.name},
                    {"from_m", s.section.from_m},
                    {"to_m", s.section.to_m},
                    {"fits", s.fits_file.empty() ? Json(nullptr) : Json(s.fits_file)},
                    {"fit_verdict", SectionVerdict(s)},
                    {"gap", s.gap.empty() ? Json(nullptr) : Json(s.gap)},
                    {"inputs", inputs},
                    {"classes", classes}});
  }
  Json profiles = Json::array();
  for (std::size_t i = 0; i < a.profiles.size(); ++i) {
    const ClassProfile& p = a.profiles[i];
    Json restrictions = Json::array();
    for (const Restriction& r : p.restrictions) {
      restrictions.push_back({{"kind", r.kind}, {"from_m", r.from_m}, {"to_m", r.to_m},
                              {"speed", r.speed_mph ? SpeedJson(*r.speed_mph) : Json(nullptr)},
                              {"governing", r.governing}, {"sections", r.sections}});
    }
    Json repair = Json::array();
    for (const RepairItem& r : p.repair) {
      repair.push_back({{"section", r.section}, {"from_m", r.from_m}, {"to_m", r.to_m},
                        {"section_mph", r.section_mph}, {"line_speed_gain_mph", r.line_gain_mph},
                        {"local_gain_mph", r.local_gain_mph}});
    }
    profiles.push_back({{"class", a.classes[i].vehicle_class.name},
                        {"line_speed", p.line_speed_mph ? SpeedJson(*p.line_speed_mph) : Json(nullptr)},
                        {"line_speed_rule", p.line_rule},
                        {"at_median_roughness", p.median_mph ? SpeedJson(*p.median_mph) : Json(nullptr)},
                        {"restrictions", restrictions},
                        {"repair", repair}});
  }
  return {{"options", a.section_options}, {"sections", list}, {"profiles", profiles}};
}

}  // namespace

std::string GoverningText(const ClassResult& c) {
  if (c.checks.empty()) return "";
  const CheckResult& k = c.checks[c.governing_check];
  return CriterionLabel(k.check) + " at " + k.check.name + " (" + k.check.output + "), " + Where(k);
}

std::string HumanNumber(double v) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

std::string HumanSpeed(double mph) {
  return FormatFixed(mph, 2) + " mph (" + FormatFixed(Kmh(mph), 2) + " km/h)";
}

std::string SpeedsJson(const SpeedsArtefact& a) {
  Json inputs = Json::array();
  for (const Roughness& r : a.inputs) {
    const Quantity q = r.fitted.quantity;
    Json upper = Json::array();
    for (const TrackInput& t : r.upper) upper.push_back({{"A", t.a}, {"n", t.n}});
    inputs.push_back({{"quantity", std::string(QuantityName(q))},
                      {"law", std::string(RoughnessLawName(r.fitted.law))},
                      {"A", r.fitted.a},
                      {"A_unit", "m^2 (cycles/m)^" + FormatDouble(r.fitted.n - 1)},
                      {"n", r.fitted.n},
                      {"break_cpm", r.fitted.break_cpm ? Json(*r.fitted.break_cpm) : Json(nullptr)},
                      {"conservative_inputs", upper},
                      {"source", r.source},
                      {"estimated", r.estimated},
                      {"fit_quality", std::string(FitQualityName(r.quality))},
                      {"fit_quality_reasons", r.quality_reasons},
                      {"plausible", r.plausible}});
  }
  Json classes = Json::array();
  for (const ClassResult& c : a.classes) {
    Json checks = Json::array();
    for (const CheckResult& k : c.checks) {
      Json jc{{"name", k.check.name},
              {"criterion", std::string(kCriterionNames.Name(k.check.kind))},
              {"model", std::string(kModelPlaneNames.Name(k.check.model))},
              {"output", k.check.output}};
      if (k.check.kind == CriterionKind::kRide) {
        jc["role"] = std::string(kRoleNames.Name(k.check.role));
        jc["axis"] = std::string(kRideAxisNames.Name(k.check.axis));
        jc["exposure"] = k.check.exposure.label;
      } else {
        jc["force_mass_kg"] = k.check.force_mass_kg;
        jc["wheel_load_n"] = k.check.wheel_load_n;
      }
      jc["input"] = k.input;
      jc["permissible"] = LimitJson(k.conservative, k.check, k.bands);
      jc["at_fitted_A"] = LimitJson(k.at_fitted, k.check, k.bands);
      jc["flags"] = RowFlags(c, k);
      if (!k.amax.empty()) {
        Json rows = Json::array();
        for (const auto& r : k.amax) {
          rows.push_back({{"speed_mph", r.speed_mph}, {"speed_km_per_h", Kmh(r.speed_mph)}, {"A_max", r.a_max},
                          {"band_hz", r.band_hz}});
        }
        jc["A_max"] = {{"unit", k.amax_unit}, {"rows", rows}};
      }
      checks.push_back(std::move(jc));
    }
    Json kin = Json::array();
    for (const KinematicResult& k : c.kinematic) kin.push_back(k.ToJson());
    Json jc{{"class", c.vehicle_class.ToJson()},
            {"permissible", c.permissible_mph ? SpeedJson(*c.permissible_mph) : Json(nullptr)},
            {"permissible_rule", "the lowest over the checks of each check's limit at the conservative end of the "
                                 "roughness interval (A at its upper 95 % bound, and each end of n's interval where n was fitted)"},
            {"at_max_speed", c.at_max},
            {"at_fitted_A", c.checks.empty() || c.below_min || !c.gap.empty() ? Json(nullptr) : SpeedJson(c.at_fitted_mph.value_or(0))},
            {"governing", c.checks.empty() ? Json(nullptr) : Json(Governing(c))},
            {"flags", c.flags},
            {"gap", c.gap.empty() ? Json(nullptr) : Json(c.gap)},
            {"kinematic", kin},
            {"checks", checks}};
    classes.push_back(std::move(jc));
  }
  Json j{{"artefact", kSpeedsArtefact},
         {"format_version", kSpeedsFormatVersion},
         {"write_id", a.write_id},
         {"conventions",
          {{"speed", "mph and km/h (1 mph = 0.44704 m/s)"},
           {"roughness", "S(Omega) = A / Omega^n, Omega in cycles/m, one-sided; A in m^2 (cycles/m)^(n-1)"},
           {"rms", "m/s^2 in base-10 one-third-octave bands, integrated over the band edges (eq 4.1)"},
           {"margin", "limit / value at the speed named: >= 1 passes"}}},
         {"survey", a.survey ? ToJson(*a.survey) : Json(nullptr)},
         {"inputs", inputs},
         {"bands", a.bands},
         {"search", a.options.ToJson()},
         {"criteria", a.criteria},
         {"classes", classes},
         {"warnings", a.warnings},
         {"provenance", a.provenance}};
  if (!a.sections.empty()) j["sections"] = SectionsJson(a);
  return j.dump(2) + "\n";
}

std::string SpeedsCsv(const SpeedsArtefact& a) {
  std::string out =
      "colliery,road,survey_date,class,check,output,criterion,axis,exposure,permissible_mph,permissible_kmh,"
      "at_fitted_mph,at_fitted_kmh,governing,margin,class_permissible_mph,class_permissible_kmh,governs_class,flags,note";
  // With sections: where each row applies (empty: the whole road) and the class's line speed.
  const bool sections = !a.sections.empty();
  out += sections ? ",section,from_m,to_m,fit_verdict,line_speed_mph,restricted\n" : "\n";
  const std::string whole_road = sections ? ",,,,,,\n" : "\n";
  const std::string colliery = a.survey ? a.survey->colliery : "";
  const std::string road = a.survey ? a.survey->road : "";
  const std::string date = a.survey ? a.survey->date : "";
  for (const ClassResult& c : a.classes) {
    const std::optional<double> cls = c.permissible_mph;
    const auto speed = [&](const SpeedLimit& s) {
      return c.gap.empty() && !s.below_min ? std::optional<double>(s.speed_mph) : std::nullopt;
    };
    if (c.checks.empty()) {
      out += CsvField(colliery) + "," + CsvField(road) + "," + date + "," + CsvField(c.vehicle_class.name) +
             ",,,,,,,,,,,,,,," + CsvField(Join(c.flags, ";")) + "," + CsvField(c.gap) + whole_road;
      continue;
    }
    for (std::size_t i = 0; i < c.checks.size(); ++i) {
      const CheckResult& k = c.checks[i];
      const bool ride = k.check.kind == CriterionKind::kRide;
      const auto p = speed(k.conservative), f = speed(k.at_fitted);
      std::string note = c.gap;
      if (note.empty() && k.conservative.at_max) note = "no criterion fails up to the scan's end";
      if (!k.conservative.passing_windows_mph.empty()) {
        std::string w;
        for (const auto& x : k.conservative.passing_windows_mph) {
          w += (w.empty() ? "" : " ") + FormatDouble(x[0]) + "-" + FormatDouble(x[1]);
        }
        note += (note.empty() ? "" : "; ") + std::string("passes again at ") + w + " mph (not offered)";
      }
      out += CsvField(colliery) + "," + CsvField(road) + "," + date + "," +
             CsvField(c.vehicle_class.name) + "," + CsvField(k.check.name) + "," +
             CsvField(k.check.output) + "," + std::string(kCriterionNames.Name(k.check.kind)) +
             "," + (ride ? std::string(kRideAxisNames.Name(k.check.axis)) : "") + "," +
             (ride ? k.check.exposure.label : "") + "," + CsvNumber(p) + "," +
             CsvNumber(p ? std::optional<double>(Kmh(*p)) : std::nullopt) + "," + CsvNumber(f) +
             "," + CsvNumber(f ? std::optional<double>(Kmh(*f)) : std::nullopt) + "," +
             CsvField(p ? Where(k) : "") + "," +
             CsvNumber(p && std::isfinite(k.conservative.at_limit.margin)
                           ? std::optional<double>(k.conservative.at_limit.margin)
                           : std::nullopt) +
             "," + CsvNumber(cls) + "," +
             CsvNumber(cls ? std::optional<double>(Kmh(*cls)) : std::nullopt) + "," +
             (i == c.governing_check && c.gap.empty() ? "yes" : "no") + "," +
             CsvField(Join(RowFlags(c, k), ";")) + "," + CsvField(note) + whole_road;
    }
  }
  for (const SectionSpeeds& sec : a.sections) {
    for (std::size_t i = 0; i < a.classes.size(); ++i) {
      const ClassProfile& p = a.profiles[i];
      const std::string where = "," + CsvField(sec.section.name) + "," + FormatDouble(sec.section.from_m) + "," +
                                FormatDouble(sec.section.to_m) + "," + CsvField(SectionVerdict(sec)) + "," +
                                CsvNumber(p.line_speed_mph) + ",";
      const std::string head = CsvField(colliery) + "," + CsvField(road) + "," + date + "," +
                               CsvField(a.classes[i].vehicle_class.name) + ",";
      if (!sec.gap.empty()) {
        out += head + ",,,,,,,,,,,,,,NOT FITTED," + CsvField(sec.gap) + where + "\n";
        continue;
      }
      const ClassResult& c = sec.classes[i];
      const std::optional<double> v = c.permissible_mph;
      const bool restricted = !v || (p.line_speed_mph && *v < *p.line_speed_mph - 1e-9);
      if (c.checks.empty() || !c.gap.empty()) {
        out += head + ",,,,,,,,,,,,,," + CsvField(Join(c.flags, ";")) + "," + CsvField(c.gap) + where +
               (restricted ? "yes" : "no") + "\n";
        continue;
      }
      const CheckResult& k = c.checks[c.governing_check];
      const bool ride = k.check.kind == CriterionKind::kRide;
      const std::optional<double> f = c.at_fitted_mph;
      out += head + CsvField(k.check.name) + "," + CsvField(k.check.output) + "," +
             std::string(kCriterionNames.Name(k.check.kind)) + "," +
             (ride ? std::string(kRideAxisNames.Name(k.check.axis)) : "") + "," +
             (ride ? k.check.exposure.label : "") + "," + CsvNumber(v) + "," +
             CsvNumber(v ? std::optional<double>(Kmh(*v)) : std::nullopt) + "," + CsvNumber(f) +
             "," + CsvNumber(f ? std::optional<double>(Kmh(*f)) : std::nullopt) + "," +
             CsvField(Where(k)) + "," +
             CsvNumber(std::isfinite(k.conservative.at_limit.margin)
                           ? std::optional<double>(k.conservative.at_limit.margin)
                           : std::nullopt) +
             "," + CsvNumber(v) + "," +
             CsvNumber(v ? std::optional<double>(Kmh(*v)) : std::nullopt) + ",yes," +
             CsvField(Join(RowFlags(c, k), ";")) + "," + where + (restricted ? "yes" : "no") + "\n";
    }
  }
  return out;
}

std::string AmaxCsv(const SpeedsArtefact& a) {
  std::string out = "class,check,output,axis,exposure,n,speed_mph,speed_kmh,A_max,A_unit,band_hz\n";
  for (const ClassResult& c : a.classes) {
    for (const CheckResult& k : c.checks) {
      for (const auto& r : k.amax) {
        out += CsvField(c.vehicle_class.name) + "," + CsvField(k.check.name) + "," +
               CsvField(k.check.output) + "," + std::string(kRideAxisNames.Name(k.check.axis)) +
               "," + k.check.exposure.label + "," + FormatDouble(k.amax_n) + "," +
               FormatDouble(r.speed_mph) + "," + FormatDouble(Kmh(r.speed_mph)) + "," +
               FormatDouble(r.a_max) + "," + CsvField(k.amax_unit) + "," + FormatDouble(r.band_hz) +
               "\n";
      }
    }
  }
  return out;
}

namespace {

std::string SectionsMarkdown(const SpeedsArtefact& a) {
  std::ostringstream out;
  out << "\n## Speed profile by section\n\n"
      << "Each section fitted on its own stretch of the record; its permissible speed at the conservative end of "
      << "its own 95 % interval (a short section has a wide one).\n\n| section | from [m] | to [m] | fit | A (95 % upper) |";
  for (const ClassResult& c : a.classes) out << " " << c.vehicle_class.name << " [mph] |";
  out << "\n|---|---|---|---|---|";
  for (std::size_t i = 0; i < a.classes.size(); ++i) out << "---|";
  out << "\n";
  for (const SectionSpeeds& s : a.sections) {
    std::string amp;
    for (const Roughness& r : s.inputs) {
      amp += (amp.empty() ? "" : "; ") + std::string(QuantityName(r.fitted.quantity)) + " " + HumanNumber(r.fitted.a) +
             " (" + HumanNumber(r.upper.empty() ? r.fitted.a : r.upper.front().a) + ")";
    }
    out << "| " << s.section.name << " | " << FormatFixed(s.section.from_m, 1) << " | "
        << FormatFixed(s.section.to_m, 1) << " | " << SectionVerdict(s) << " | "
        << (s.gap.empty() ? amp : s.gap) << " |";
    for (std::size_t i = 0; i < a.classes.size(); ++i) {
      out << " " << (s.gap.empty() ? (s.classes[i].at_max ? ">= " : "") + MphCell(s.classes[i].permissible_mph) : "-")
          << " |";
    }
    out << "\n";
  }
  for (std::size_t i = 0; i < a.profiles.size(); ++i) {
    const ClassProfile& p = a.profiles[i];
    out << "\n### " << a.classes[i].vehicle_class.name << ": line speed "
        << (p.line_speed_mph ? HumanSpeed(*p.line_speed_mph) : std::string("none")) << "\n\nLine speed: " << p.line_rule
        << ".\n\n";
    if (p.restrictions.empty()) {
      out << "No local restriction.\n";
    } else {
      out << "| restriction | from [m] | to [m] | speed | governed by | sections |\n|---|---|---|---|---|---|\n";
      for (const Restriction& r : p.restrictions) {
        out << "| " << r.kind << " | " << FormatFixed(r.from_m, 1) << " | "
            << FormatFixed(r.to_m, 1) << " | "
            << (r.speed_mph ? HumanSpeed(*r.speed_mph)
                            : std::string(r.kind == "not fitted" ? "unknown: not fitted"
                                                                 : "none: may not run"))
            << " | " << r.governing << " | " << Join(r.sections, ", ") << " |\n";
      }
    }
    out << "\nWhere to repair (each section in turn at the road's median roughness, "
        << (p.median_mph ? HumanSpeed(*p.median_mph) : std::string("no speed")) << "):\n\n";
    if (p.repair.empty()) {
      out << "No section costs speed.\n";
    } else {
      out << "| section | from [m] | to [m] | speed as surveyed [mph] | line speed gained [mph] | own speed gained [mph] |\n"
          << "|---|---|---|---|---|---|\n";
      for (const RepairItem& r : p.repair) {
        out << "| " << r.section << " | " << FormatFixed(r.from_m, 1) << " | "
            << FormatFixed(r.to_m, 1) << " | " << FormatFixed(r.section_mph, 2) << " | "
            << FormatFixed(r.line_gain_mph, 2) << " | " << FormatFixed(r.local_gain_mph, 2)
            << " |\n";
      }
    }
  }
  return out.str();
}

}  // namespace

std::string SpeedsMarkdown(const SpeedsArtefact& a) {
  std::ostringstream out;
  if (a.survey) {
    out << "# Permissible speeds: " << a.survey->colliery << ", " << a.survey->road << "\n\n";
    out << "Survey of " << a.survey->date << ", gauge " << HumanNumber(a.survey->gauge_m) << " m"
        << (a.survey->bed.empty() ? "" : ", " + a.survey->bed + " bed") << ".\n\n";
  } else {
    out << "# Permissible speeds: design study\n\n";
  }
  out << "## Track inputs\n\n| quantity | A | n | conservative A (95 % upper) | fit | source |\n|---|---|---|---|---|---|\n";
  for (const Roughness& r : a.inputs) {
    const Quantity q = r.fitted.quantity;
    std::string fit = std::string(FitQualityName(r.quality));
    if (r.estimated) fit += ", ESTIMATED from " + r.estimated_from;
    if (!r.plausible) fit += ", IMPLAUSIBLE";
    out << "| " << QuantityName(q) << " | " << HumanNumber(r.fitted.a) << " m^2 (cycles/m)^" << HumanNumber(r.fitted.n - 1)
        << " | " << HumanNumber(r.fitted.n) << " | " << HumanNumber(r.upper.front().a) << " | " << fit << " | "
        << r.source << " |\n";
  }
  out << "\n## Permissible speed by class\n\n"
      << "The permissible speed is the highest at which every criterion holds at every speed from "
      << HumanNumber(a.options.min_speed_mph) << " mph up, at the conservative end of the roughness's 95 % interval; "
      << "the speed at the fitted roughness is shown beside it.\n\n"
      << "| class | permissible | at fitted A | governed by | flags |\n|---|---|---|---|---|\n";
  for (const ClassResult& c : a.classes) {
    out << "| " << c.vehicle_class.name << " | " << ClassSpeedText(c) << " | "
        << (c.gap.empty() && c.at_fitted_mph ? HumanSpeed(*c.at_fitted_mph) : std::string("-")) << " | "
        << (c.gap.empty() ? Governing(c) : c.gap) << " | " << Join(c.flags, ", ") << " |\n";
  }
  for (const ClassResult& c : a.classes) {
    out << "\n### " << c.vehicle_class.name << "\n\n" << c.vehicle_class.description << " (" << c.vehicle_class.source
        << "; " << c.vehicle_class.file << ").\n\n";
    if (!c.checks.empty()) {
      out << "| check | output | criterion | permissible [mph] | at fitted A [mph] | governing | margin | flags |\n"
          << "|---|---|---|---|---|---|---|---|\n";
      for (const CheckResult& k : c.checks) {
        out << "| " << k.check.name << " | " << k.check.output << " | " << CriterionLabel(k.check) << " | "
            << SpeedCell(k.conservative) << " | " << SpeedCell(k.at_fitted) << " | " << Where(k) << " | "
            << HumanNumber(k.conservative.at_limit.margin) << " | " << Join(RowFlags(c, k), ", ") << " |\n";
      }
      for (const CheckResult& k : c.checks) {
        for (const auto& w : k.conservative.passing_windows_mph) {
          out << "\n"
              << k.check.name << ": passes again from " << FormatFixed(w[0], 2) << " to "
              << FormatFixed(w[1], 2) << " mph, above a failing speed; not offered as a limit.\n";
        }
      }
    }
    if (!c.gap.empty()) out << "\nNo speed: " << c.gap << ".\n";
    out << "\nKinematic limits:\n\n";
    for (const KinematicResult& k : c.kinematic) out << "- " << k.Summary() << "\n";
    if (!KinematicChecked(c)) out << "- not checked: no survey record was given\n";
    if (!c.vehicle_class.notes.empty()) {
      out << "\nNotes:\n\n";
      for (const std::string& n : c.vehicle_class.notes) out << "- " << n << "\n";
    }
  }
  out << "\n## Criteria\n\n- ride: " << a.criteria["ride"]["name"].get<std::string>() << " ("
      << a.criteria["ride"]["file"].get<std::string>() << "; " << a.criteria["ride"]["caveat"].get<std::string>()
      << "), " << a.bands << "\n"
      << "- wheel climb: Q/P <= " << HumanNumber(a.criteria["wheel_climb"]["steady_limit"].get<double>())
      << " (eq 4.20), or " << HumanNumber(a.criteria["wheel_climb"]["impulse_limit_s"].get<double>())
      << " s / t1 for an oscillation of frequency f, t1 = 1/(2f) (eq 4.23, 4.26)\n"
      << "- wheel lift: dP/P <= " << HumanNumber(a.criteria["wheel_lift"]["limit"].get<double>()) << " (eq 4.28)\n";
  if (!a.sections.empty()) out << SectionsMarkdown(a);
  if (!a.warnings.empty()) {
    out << "\n## Warnings\n\n";
    for (const std::string& w : a.warnings) out << "- " << w << "\n";
  }
  return out.str();
}

std::string SpeedsText(const SpeedsArtefact& a) {
  std::ostringstream out;
  for (const ClassResult& c : a.classes) {
    out << c.vehicle_class.name << ": " << ClassSpeedText(c);
    if (c.gap.empty()) {
      if (c.at_fitted_mph) out << "; at the fitted A " << HumanSpeed(*c.at_fitted_mph);
      out << "; governed by " << Governing(c);
    } else {
      out << " (" << c.gap << ")";
    }
    if (!c.flags.empty()) out << " [" << Join(c.flags, ", ") << "]";
    out << "\n";
  }
  return out.str();
}

}  // namespace trackride::speeds
