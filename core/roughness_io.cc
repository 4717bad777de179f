#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/channel_io.h"
#include "core/error.h"
#include "core/roughness.h"

namespace trackride {
namespace {

constexpr char kFitsArtefact[] = "trackride.fits";
constexpr int kFitsFormatVersion = 2;  // 2: the write id

Json Pair(const std::array<double, 2>& p) { return Json::array({p[0], p[1]}); }

std::array<double, 2> GetPair(const Json& j, const char* key, const std::string& file,
                              const std::string& where) {
  const auto v = JsonMember<std::vector<double>>(j, key, file, where);
  if (v.size() != 2) {
    throw InputError({.file = file, .field = where + key}, "expected a pair [low, high]");
  }
  return {v[0], v[1]};
}

std::optional<std::array<double, 2>> GetOptionalPair(const Json& j, const char* key,
                                                     const std::string& file,
                                                     const std::string& where) {
  if (!j.contains(key) || j.at(key).is_null()) return std::nullopt;
  return GetPair(j, key, file, where);
}

// A CSV field: quoted (quotes doubled) where it holds a comma, a quote or a line break.
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// residuals.csv, as WriteFitsArtefact writes it: its SHA-256 must be the one fits.json carries;
// each row's fit index must name a fit. Rows are "fit,quantity,channel,<8 numbers>", the channel
// possibly quoted, so the numbers are taken from the right.
void ReadResiduals(const std::filesystem::path& dir, const Json& j, const std::string& file, FitsArtefact& a) {
  if (!j.contains("residuals_csv")) return;  // a fits.json made by hand holds none
  const std::string name = JsonMember<std::string>(j, "residuals_csv", file, "");
  const std::filesystem::path path = FileInFolder(dir, name, file, "residuals_csv");
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  if (!in) throw InputError({.file = path.string()}, "expected the fit's residuals CSV");
  const std::string text = bytes.str();
  if (Sha256Hex(text) != JsonMember<std::string>(j, "residuals_csv_sha256", file, "")) {
    throw ForeignFileError({.file = path.string(), .field = "residuals_csv_sha256"},
                           "expected the residuals.csv written with " + file + " (its SHA-256 differs)");
  }
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);  // header
  for (std::int64_t row = 2; std::getline(lines, line); ++row) {
    const InputLocation at{.file = path.string(), .line = row};
    std::vector<double> v(8);
    std::size_t end = line.size();
    for (int i = 7; i >= 0; --i) {
      const std::size_t comma = line.rfind(',', end - 1);
      if (comma == std::string::npos) throw InputError(at, "expected 11 fields");
      const std::string field = line.substr(comma + 1, end - comma - 1);
      const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v[i]);
      if (ec != std::errc() || ptr != field.data() + field.size()) throw InputError(at, "expected a number, got \"" + field + "\"");
      end = comma;
    }
    std::size_t index = 0;
    const auto [ptr, ec] = std::from_chars(line.data(), line.data() + line.size(), index);
    if (ec != std::errc() || *ptr != ',' || index >= a.fits.size()) throw InputError(at, "expected the index of a fit");
    a.fits[index].residuals.push_back({.omega_cpm = v[0], .density = v[1], .dof = v[2], .model = v[3], .law = v[4],
                                       .floor = v[5], .ratio = v[6], .normal_score = v[7]});
  }
}

}  // namespace

double RoughnessShape(RoughnessLaw law, double n, double break_cpm, double omega_cpm) {
  if (law == RoughnessLaw::kPower) return std::pow(omega_cpm, -n);
  // eq 3.33: continuous at Omega_c, slope -2 below and -4 above.
  return omega_cpm <= break_cpm ? 1.0 / (omega_cpm * omega_cpm)
                                : break_cpm * break_cpm / std::pow(omega_cpm, 4);
}

std::string RoughnessFit::AUnit() const {
  return "m^2 (cycles/m)^" + FormatDouble(n - 1);
}

std::string RoughnessFit::BriefReport() const {
  const auto p = [](double v) { return RoundForPeople(v); };
  const auto ci = [&p](const std::array<double, 2>& c) { return "95 % CI " + p(c[0]) + " .. " + p(c[1]); };
  std::ostringstream out;
  out << QuantityName(quantity);
  if (!channel.empty()) out << " [" << channel << "]";
  if (estimated) out << " (ESTIMATED from " << estimated_from << " x " << p(estimate_factor) << ")";
  out << ": A = " << p(a) << " " << AUnit() << " (" << ci(a_ci95) << "), n = " << p(n) << " ("
      << ExponentModeName(exponent_mode);
  if (n_ci95) out << ", 95 % CI " << p((*n_ci95)[0]) << " .. " << p((*n_ci95)[1]);
  out << ")";
  if (law == RoughnessLaw::kBroken && break_cpm) {
    out << ", broken law, Omega_c = " << p(*break_cpm) << " cycles/m";
    if (break_ci95) out << " (95 % CI " << p((*break_ci95)[0]) << " .. " << p((*break_ci95)[1]) << ")";
    else out << " (fixed)";
  }
  out << "; fit " << (quality == FitQuality::kGood ? "good" : quality == FitQuality::kDoubtful ? "DOUBTFUL" : "REJECTED");
  if (!plausible) out << ", IMPLAUSIBLE magnitude";
  if (!estimated) {
    out << "\n  band " << p(band_cpm[0]) << " .. " << p(band_cpm[1]) << " cycles/m";
    if (content_edge && content_edge->applied) out << " (stopped where the spectrum falls below the law)";
    out << ", " << bins << " bins, " << p(dof) << " dof; dispersion " << p(goodness.normal_score_dispersion)
        << " per bin (1 expected), " << ShapeTestName(goodness.shape_test) << " score " << p(goodness.shape_score)
        << ", KS p " << p(goodness.ks_p_value);
  }
  if (noise_floor) {
    const NoiseFloorTest& t = *noise_floor;
    out << "\n  reading-noise floor: ";
    if (t.used) {
      out << "used" << (t.rule == NoiseFloorTestRule::kOn ? " (--noise-floor on)" : "") << ", " << p(t.density) << " " << t.unit << " ("
          << p(100 * t.share_top) << " % of the model at the top bin, likelihood ratio " << p(t.likelihood_ratio)
          << "); without it A = " << p(t.a_without) << " (" << ci(t.a_ci95_without) << ")";
      if (t.n_without != t.n_with) out << " with n = " << p(t.n_without);
    } else {
      out << "not significant (likelihood ratio " << p(t.likelihood_ratio) << " < " << p(t.threshold)
          << ", 1 %), not used; with it A = " << p(t.a_with) << " (" << ci(t.a_ci95_with) << ")";
      if (t.n_without != t.n_with) out << " with n = " << p(t.n_with);
    }
  }
  std::vector<std::string> compared;
  for (const ReferenceComparison& c : comparisons) {
    if (c.comparable) compared.push_back(p(c.ratio) + " x " + c.label + (c.confirmed ? "" : " (UNCONFIRMED)"));
  }
  if (!compared.empty()) {
    out << "\n  A is ";
    for (std::size_t i = 0; i < compared.size(); ++i) out << (i ? "; " : "") << compared[i];
  } else if (!reference_band_ratios.empty()) {
    // No reference is of this law: say how the spectra compare over the bins instead.
    out << "\n  no reference of this law; over the fit's bins the spectrum is ";
    for (std::size_t i = 0; i < reference_band_ratios.size(); ++i) {
      std::string label = reference_band_ratios[i].first;
      for (const ReferenceComparison& c : comparisons) {
        if (c.id == label) label = c.label;
      }
      out << (i ? "; " : "") << p(reference_band_ratios[i].second) << " x " << label;
    }
  }
  return out.str();
}

Json ToJson(const RoughnessFit& f) {
  Json comparisons = Json::array();
  for (const ReferenceComparison& c : f.comparisons) {
    Json jc{{"id", c.id},           {"label", c.label},         {"citation", c.citation},
            {"file", c.file},       {"confirmed", c.confirmed}, {"reference_is_estimate", c.estimate},
            {"comparable", c.comparable}, {"shape_spread", c.shape_spread}};
    if (c.comparable) {
      jc["A_reference"] = c.a_reference;
      jc["ratio"] = c.ratio;
    } else {
      jc["A_reference"] = nullptr;
      jc["ratio"] = nullptr;
      jc["reason"] = c.reason;
    }
    comparisons.push_back(std::move(jc));
  }
  Json candidates = Json::object();
  for (const auto& [n, ll] : f.candidate_log_likelihood) candidates[std::to_string(n)] = ll;
  Json j{{"quantity", std::string(QuantityName(f.quantity))},
         {"channel", f.channel},
         {"source", f.source},
         {"estimated", f.estimated}};
  if (f.estimated) {
    j["estimated_from"] = f.estimated_from;
    j["estimate_factor"] = f.estimate_factor;
  }
  j["law"] = std::string(RoughnessLawName(f.law));
  j["model"] = f.law == RoughnessLaw::kPower
                   ? "S(Omega) = A / Omega^n"
                   : "S(Omega) = A / Omega^2 (Omega <= Omega_c), A Omega_c^2 / Omega^4 (Omega > Omega_c)";
  j["method"] = f.method;
  j["n"] = f.n;
  j["n_mode"] = std::string(ExponentModeName(f.exponent_mode));
  j["n_ci95"] = f.n_ci95 ? Pair(*f.n_ci95) : Json(nullptr);
  j["A"] = f.a;
  j["A_unit"] = f.AUnit();
  j["A_ci95"] = Pair(f.a_ci95);
  j["A_ci_method"] = f.a_ci_method;
  j["break_cpm"] = f.break_cpm ? Json(*f.break_cpm) : Json(nullptr);
  j["break_fitted"] = f.break_fitted;
  j["break_ci95"] = f.break_ci95 ? Pair(*f.break_ci95) : Json(nullptr);
  j["band_cpm"] = Pair(f.band_cpm);
  j["bins_cpm"] = Pair(f.bins_cpm);
  j["bins"] = f.bins;
  j["dof"] = f.dof;
  j["bin_variance_inflation"] = f.bin_variance_inflation;
  j["log_likelihood"] = f.log_likelihood;
  if (f.noise_floor) {
    const NoiseFloorTest& t = *f.noise_floor;
    j["noise_floor"] = {{"used", t.used},
                        {"rule", t.rule == NoiseFloorTestRule::kOn ? "on: A is the fit with the floor"
                                                : "auto: A is the fit with the floor where its likelihood ratio "
                                                  "reaches the threshold (1 %)"},
                        {"density", t.density},
                        {"unit", t.unit},
                        {"share_at_top_bin", t.share_top},
                        {"likelihood_ratio", t.likelihood_ratio},
                        {"threshold", t.threshold},
                        {"with_floor", {{"n", t.n_with}, {"A", t.a_with}, {"A_ci95", Pair(t.a_ci95_with)}}},
                        {"without_floor", {{"n", t.n_without}, {"A", t.a_without}, {"A_ci95", Pair(t.a_ci95_without)}}},
                        {"interval", "none: N is a nuisance parameter"},
                        {"model", "A g(Omega) + N / (|H(Omega)|^2 G(Omega)): N white in the measured domain"}};
  } else {
    j["noise_floor"] = nullptr;
  }
  if (f.content_edge) {
    const ContentEdge& e = *f.content_edge;
    j["content_edge"] = {{"applied", e.applied},
                         {"top_cpm", e.top_cpm},
                         {"next_cpm", e.next_cpm},
                         {"tail_ratio", e.tail_ratio},
                         {"p_value", e.p_value}};
  } else {
    j["content_edge"] = nullptr;
  }
  j["candidate_log_likelihood"] = candidates;
  j["goodness_of_fit"] = Json{{"dispersion_index", f.goodness.dispersion_index},
                              {"ks_statistic", f.goodness.ks_statistic},
                              {"ks_p_value", f.goodness.ks_p_value},
                              {"residual_lag1_correlation", f.goodness.residual_lag1_correlation},
                              {"fraction_outside_90", f.goodness.fraction_outside_90},
                              {"normal_score_dispersion", f.goodness.normal_score_dispersion},
                              {"dispersion_correlation_factor", f.goodness.dispersion_correlation_factor},
                              {"dispersion_p_above", f.goodness.dispersion_p_above},
                              {"dispersion_p_below", f.goodness.dispersion_p_below},
                              {"shape_test", ShapeTestName(f.goodness.shape_test)},
                              {"shape_score", f.goodness.shape_score},
                              {"shape_p_value", f.goodness.shape_p_value},
                              {"largest_departure_cpm", f.goodness.largest_departure_cpm},
                              {"largest_departure_ratio", f.goodness.largest_departure_ratio},
                              {"verdict_p_value", f.goodness.verdict_p_value}};
  j["quality"] = {{"verdict", std::string(FitQualityName(f.quality))}, {"reasons", f.quality_reasons}};
  Json ratios = Json::array();
  for (const auto& [id, r] : f.reference_band_ratios) ratios.push_back({{"id", id}, {"ratio", r}});
  j["plausibility"] = {{"plausible", f.plausible},
                       {"note", f.plausibility_note},
                       {"factor", f.plausibility_factor},
                       {"band_ratios", ratios}};
  j["comparisons"] = comparisons;
  j["notes"] = f.notes;
  return j;
}

namespace {

// The fit's noise-floor test, where it made one.
std::optional<NoiseFloorTest> NoiseFloorFromJson(const Json& j, const std::string& file,
                                                 const std::string& w) {
  if (!j.contains("noise_floor") || j.at("noise_floor").is_null()) return std::nullopt;
  const Json nf = j.at("noise_floor");
  const std::string wn = w + "noise_floor.";
  NoiseFloorTest t;
  t.used = JsonMember<bool>(nf, "used", file, wn);
  // The rule is written with its explanation ("on: A is the fit with the floor"): text starting
  // with "on" reads as on and any other as auto, as fits.json has always been read.
  const bool on = JsonMember<std::string>(nf, "rule", file, wn).rfind("on", 0) == 0;
  t.rule = on ? NoiseFloorTestRule::kOn : NoiseFloorTestRule::kAuto;
  t.density = JsonMember<double>(nf, "density", file, wn);
  t.unit = JsonMember<std::string>(nf, "unit", file, wn);
  t.share_top = JsonMember<double>(nf, "share_at_top_bin", file, wn);
  t.likelihood_ratio = JsonMember<double>(nf, "likelihood_ratio", file, wn);
  t.threshold = JsonMember<double>(nf, "threshold", file, wn);
  const Json with = JsonMember<Json>(nf, "with_floor", file, wn);
  const Json without = JsonMember<Json>(nf, "without_floor", file, wn);
  t.n_with = JsonMember<double>(with, "n", file, wn + "with_floor.");
  t.a_with = JsonMember<double>(with, "A", file, wn + "with_floor.");
  t.a_ci95_with = GetPair(with, "A_ci95", file, wn + "with_floor.");
  t.n_without = JsonMember<double>(without, "n", file, wn + "without_floor.");
  t.a_without = JsonMember<double>(without, "A", file, wn + "without_floor.");
  t.a_ci95_without = GetPair(without, "A_ci95", file, wn + "without_floor.");
  return t;
}

// Where the fit's band was cut at the top of the record's content, if it was tested.
std::optional<ContentEdge> ContentEdgeFromJson(const Json& j, const std::string& file,
                                               const std::string& w) {
  if (!j.contains("content_edge") || j.at("content_edge").is_null()) return std::nullopt;
  const Json ce = j.at("content_edge");
  const std::string we = w + "content_edge.";
  return ContentEdge{.applied = JsonMember<bool>(ce, "applied", file, we),
                     .top_cpm = JsonMember<double>(ce, "top_cpm", file, we),
                     .next_cpm = JsonMember<double>(ce, "next_cpm", file, we),
                     .tail_ratio = JsonMember<double>(ce, "tail_ratio", file, we),
                     .p_value = JsonMember<double>(ce, "p_value", file, we)};
}

GoodnessOfFit GoodnessFromJson(const Json& j, const std::string& file, const std::string& w) {
  GoodnessOfFit goodness;
  const Json g = JsonMember<Json>(j, "goodness_of_fit", file, w);
  const std::string wg = w + "goodness_of_fit.";
  goodness.dispersion_index = JsonMember<double>(g, "dispersion_index", file, wg);
  goodness.ks_statistic = JsonMember<double>(g, "ks_statistic", file, wg);
  goodness.ks_p_value = JsonMember<double>(g, "ks_p_value", file, wg);
  goodness.residual_lag1_correlation = JsonMember<double>(g, "residual_lag1_correlation", file, wg);
  goodness.fraction_outside_90 = JsonMember<double>(g, "fraction_outside_90", file, wg);
  // The verdict's statistics (absent from fits written before the verdict existed).
  if (g.contains("verdict_p_value")) {
    goodness.normal_score_dispersion = JsonMember<double>(g, "normal_score_dispersion", file, wg);
    goodness.dispersion_correlation_factor =
        JsonMember<double>(g, "dispersion_correlation_factor", file, wg);
    goodness.dispersion_p_above = JsonMember<double>(g, "dispersion_p_above", file, wg);
    goodness.dispersion_p_below = JsonMember<double>(g, "dispersion_p_below", file, wg);
    goodness.shape_test = JsonEnum(g, "shape_test", file, wg, kShapeTestNames);
    goodness.shape_score = JsonMember<double>(g, "shape_score", file, wg);
    goodness.shape_p_value = JsonMember<double>(g, "shape_p_value", file, wg);
    goodness.largest_departure_cpm = JsonMember<double>(g, "largest_departure_cpm", file, wg);
    goodness.largest_departure_ratio = JsonMember<double>(g, "largest_departure_ratio", file, wg);
    goodness.verdict_p_value = JsonMember<double>(g, "verdict_p_value", file, wg);
  }
  return goodness;
}

// The quality verdict with its reasons, and the plausibility against the reference tracks.
void ReadVerdicts(const Json& j, const std::string& file, const std::string& w, RoughnessFit& f) {
  const Json jq = JsonMember<Json>(j, "quality", file, w);
  f.quality = JsonEnum(jq, "verdict", file, w + "quality.", kFitQualityNames);
  f.quality_reasons = JsonMember<std::vector<std::string>>(jq, "reasons", file, w + "quality.");
  const Json jp = JsonMember<Json>(j, "plausibility", file, w);
  f.plausible = JsonMember<bool>(jp, "plausible", file, w + "plausibility.");
  f.plausibility_note = JsonMember<std::string>(jp, "note", file, w + "plausibility.");
  if (jp.contains("factor")) {
    f.plausibility_factor = JsonMember<double>(jp, "factor", file, w + "plausibility.");
    for (const Json& r : JsonMember<Json>(jp, "band_ratios", file, w + "plausibility.")) {
      f.reference_band_ratios.emplace_back(
          JsonMember<std::string>(r, "id", file, w + "plausibility.band_ratios[]."),
          JsonMember<double>(r, "ratio", file, w + "plausibility.band_ratios[]."));
    }
  }
}

ReferenceComparison ComparisonFromJson(const Json& c, const std::string& file,
                                       const std::string& wc) {
  ReferenceComparison rc;
  rc.id = JsonMember<std::string>(c, "id", file, wc);
  rc.label = JsonMember<std::string>(c, "label", file, wc);
  rc.citation = JsonMember<std::string>(c, "citation", file, wc);
  rc.file = JsonMember<std::string>(c, "file", file, wc);
  rc.confirmed = JsonMember<bool>(c, "confirmed", file, wc);
  rc.estimate = JsonMember<bool>(c, "reference_is_estimate", file, wc);
  rc.comparable = JsonMember<bool>(c, "comparable", file, wc);
  rc.shape_spread = JsonMember<double>(c, "shape_spread", file, wc);
  if (rc.comparable) {
    rc.a_reference = JsonMember<double>(c, "A_reference", file, wc);
    rc.ratio = JsonMember<double>(c, "ratio", file, wc);
  } else {
    rc.reason = JsonMember<std::string>(c, "reason", file, wc);
  }
  return rc;
}

}  // namespace

RoughnessFit RoughnessFitFromJson(const Json& j, const std::string& file) {
  RoughnessFit f;
  const std::string w = "fits[].";
  f.quantity = JsonEnum(j, "quantity", file, w, kQuantityNames);
  f.channel = JsonMember<std::string>(j, "channel", file, w);
  f.source = JsonMember<std::string>(j, "source", file, w);
  f.estimated = JsonMember<bool>(j, "estimated", file, w);
  if (f.estimated) {
    f.estimated_from = JsonMember<std::string>(j, "estimated_from", file, w);
    f.estimate_factor = JsonMember<double>(j, "estimate_factor", file, w);
  }
  f.law = JsonEnum(j, "law", file, w, kRoughnessLawNames);
  f.method = JsonMember<std::string>(j, "method", file, w);
  f.n = JsonMember<double>(j, "n", file, w);
  f.exponent_mode = JsonEnum(j, "n_mode", file, w, kExponentModeNames);
  f.n_ci95 = GetOptionalPair(j, "n_ci95", file, w);
  f.a = JsonMember<double>(j, "A", file, w);
  if (!(f.a > 0) || !std::isfinite(f.a)) {
    throw InputError({.file = file, .field = w + "A"}, "expected a finite value > 0");
  }
  f.a_ci95 = GetPair(j, "A_ci95", file, w);
  f.a_ci_method = JsonMember<std::string>(j, "A_ci_method", file, w);
  if (j.contains("break_cpm") && !j.at("break_cpm").is_null()) {
    f.break_cpm = JsonMember<double>(j, "break_cpm", file, w);
  }
  f.break_fitted = JsonMember<bool>(j, "break_fitted", file, w);
  f.break_ci95 = GetOptionalPair(j, "break_ci95", file, w);
  if (f.law == RoughnessLaw::kBroken && !f.break_cpm) {
    throw InputError({.file = file, .field = w + "break_cpm"}, "expected a number for a broken law");
  }
  f.band_cpm = GetPair(j, "band_cpm", file, w);
  f.bins_cpm = GetPair(j, "bins_cpm", file, w);
  f.bins = JsonMember<std::int64_t>(j, "bins", file, w);
  f.dof = JsonMember<double>(j, "dof", file, w);
  f.bin_variance_inflation = JsonMember<double>(j, "bin_variance_inflation", file, w);
  f.log_likelihood = JsonMember<double>(j, "log_likelihood", file, w);
  f.noise_floor = NoiseFloorFromJson(j, file, w);
  f.content_edge = ContentEdgeFromJson(j, file, w);
  const Json candidates = JsonMember<Json>(j, "candidate_log_likelihood", file, w);
  for (const auto& [key, value] : candidates.items()) {
    f.candidate_log_likelihood.emplace_back(std::stoi(key), value.get<double>());
  }
  f.goodness = GoodnessFromJson(j, file, w);
  ReadVerdicts(j, file, w, f);
  const std::string wc = w + "comparisons[].";
  for (const Json& c : JsonMember<Json>(j, "comparisons", file, w)) {
    f.comparisons.push_back(ComparisonFromJson(c, file, wc));
  }
  f.notes = JsonMember<std::vector<std::string>>(j, "notes", file, w);
  return f;
}

std::string WriteFitsArtefact(const std::filesystem::path& dir, const FitsArtefact& a) {
  Json fits = Json::array();
  for (const RoughnessFit& f : a.fits) fits.push_back(ToJson(f));
  // The residuals, one row per fitted bin (docs/formats.md, "residuals.csv").
  std::string csv =
      "fit,quantity,channel,frequency_cpm,density,dof,model,law,floor,ratio,normal_score\n";
  for (std::size_t i = 0; i < a.fits.size(); ++i) {
    const RoughnessFit& f = a.fits[i];
    for (const FitBin& b : f.residuals) {
      csv += std::to_string(i) + "," + std::string(QuantityName(f.quantity)) + "," + CsvField(f.channel);
      for (double v : {b.omega_cpm, b.density, b.dof, b.model, b.law, b.floor, b.ratio, b.normal_score}) {
        csv += ",";
        AppendDouble(csv, v);
      }
      csv += "\n";
    }
  }
  WriteFileAtomically(dir / kResidualsFileName, csv);
  Json j{{"artefact", kFitsArtefact},
         {"format_version", kFitsFormatVersion},
         {"write_id", a.write_id},
         {"conventions",
          {{"frequency", "spatial frequency Omega in cycles/m"},
           {"density", "one-sided: integral over Omega >= 0 of S = variance; S in m^2/(cycles/m)"},
           {"A", "roughness coefficient of S(Omega) = A / Omega^n, in m^2 (cycles/m)^(n-1) (thesis eq 3.32)"},
           {"intervals", "95 % two-sided"}}},
         {"survey", ToJson(a.survey)},
         {"fits", fits},
         {"residuals_csv", kResidualsFileName},
         {"residuals_csv_sha256", Sha256Hex(csv)},
         {"warnings", a.warnings},
         {"provenance", a.provenance}};
  WriteFileAtomically(dir / kFitsFileName, j.dump(2) + "\n");
  return kFitsFileName;
}

FitsArtefact ReadFitsArtefact(const std::filesystem::path& json_path) {
  const std::string file = json_path.string();
  const Json j = ReadJsonFile(json_path);
  if (JsonMember<std::string>(j, "artefact", file, "") != kFitsArtefact) {
    throw InputError({.file = file, .field = "artefact"}, std::string("expected ") + kFitsArtefact);
  }
  if (JsonMember<int>(j, "format_version", file, "") != kFitsFormatVersion) {
    throw InputError({.file = file, .field = "format_version"},
                     "expected " + std::to_string(kFitsFormatVersion));
  }
  FitsArtefact a;
  a.write_id = JsonMember<std::string>(j, "write_id", file, "");
  a.survey = SurveyInfoFromJson(JsonMember<Json>(j, "survey", file, ""), file);
  for (const Json& f : JsonMember<Json>(j, "fits", file, "")) a.fits.push_back(RoughnessFitFromJson(f, file));
  a.warnings = JsonMember<std::vector<std::string>>(j, "warnings", file, "");
  a.provenance = j.value("provenance", Json::object());
  ReadResiduals(json_path.parent_path(), j, file, a);
  return a;
}

}  // namespace trackride
