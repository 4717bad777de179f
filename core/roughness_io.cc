#include <cmath>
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

}  // namespace

std::string_view RoughnessLawName(RoughnessLaw law) {
  return law == RoughnessLaw::kPower ? "power" : "broken";
}

std::string_view ExponentModeName(ExponentMode m) {
  switch (m) {
    case ExponentMode::kFixed: return "fixed";
    case ExponentMode::kFree: return "free";
    case ExponentMode::kSelected: return "selected";
  }
  return "?";
}

double RoughnessShape(RoughnessLaw law, double n, double break_cpm, double omega_cpm) {
  if (law == RoughnessLaw::kPower) return std::pow(omega_cpm, -n);
  // eq 3.33: continuous at Omega_c, slope -2 below and -4 above.
  return omega_cpm <= break_cpm ? 1.0 / (omega_cpm * omega_cpm)
                                : break_cpm * break_cpm / std::pow(omega_cpm, 4);
}

std::string_view FitQualityName(FitQuality q) {
  switch (q) {
    case FitQuality::kGood: return "good";
    case FitQuality::kDoubtful: return "doubtful";
    case FitQuality::kRejected: return "rejected";
  }
  return "?";
}

std::optional<FitQuality> ParseFitQuality(std::string_view s) {
  if (s == "good") return FitQuality::kGood;
  if (s == "doubtful") return FitQuality::kDoubtful;
  if (s == "rejected") return FitQuality::kRejected;
  return std::nullopt;
}

std::string RoughnessFit::AUnit() const {
  return "m^2 (cycles/m)^" + FormatDouble(n - 1);
}

std::string RoughnessFit::BriefReport() const {
  std::ostringstream out;
  out.precision(3);
  out << QuantityName(quantity);
  if (!channel.empty()) out << " [" << channel << "]";
  if (estimated) out << " (ESTIMATED from " << estimated_from << " x " << estimate_factor << ")";
  out << ": A = " << a << " " << AUnit() << " (95 % CI " << a_ci95[0] << " .. " << a_ci95[1]
      << "), n = " << n << " (" << ExponentModeName(exponent_mode);
  if (n_ci95) out << ", 95 % CI " << (*n_ci95)[0] << " .. " << (*n_ci95)[1];
  out << ")";
  if (law == RoughnessLaw::kBroken && break_cpm) {
    out << ", broken law, Omega_c = " << *break_cpm << " cycles/m";
    if (break_ci95) out << " (95 % CI " << (*break_ci95)[0] << " .. " << (*break_ci95)[1] << ")";
    else out << " (fixed)";
  }
  if (noise_floor) {
    out << "; reading-noise floor " << *noise_floor << " " << noise_floor_unit << " (" << 100 * noise_share_top
        << " % of the model at the top bin, likelihood ratio " << noise_floor_lr << ")";
  }
  if (!estimated) {
    out << "; band " << band_cpm[0] << " .. " << band_cpm[1] << " cycles/m, " << bins
        << " bins, " << dof << " dof; dispersion " << goodness.dispersion_index << ", KS p "
        << goodness.ks_p_value;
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
    j["noise_floor"] = {{"density", *f.noise_floor},
                        {"unit", f.noise_floor_unit},
                        {"share_at_top_bin", f.noise_share_top},
                        {"likelihood_ratio", f.noise_floor_lr},
                        {"significant_at_5_percent", f.noise_floor_lr >= 2.706},
                        {"interval", "none: N is a nuisance parameter"},
                        {"model", "A g(Omega) + N / (|H(Omega)|^2 G(Omega)): N white in the measured domain"}};
  } else {
    j["noise_floor"] = nullptr;
  }
  j["candidate_log_likelihood"] = candidates;
  j["goodness_of_fit"] = Json{{"dispersion_index", f.goodness.dispersion_index},
                              {"ks_statistic", f.goodness.ks_statistic},
                              {"ks_p_value", f.goodness.ks_p_value},
                              {"residual_lag1_correlation", f.goodness.residual_lag1_correlation},
                              {"fraction_outside_90", f.goodness.fraction_outside_90}};
  j["quality"] = {{"verdict", std::string(FitQualityName(f.quality))}, {"reasons", f.quality_reasons}};
  j["plausibility"] = {{"plausible", f.plausible}, {"note", f.plausibility_note}};
  j["comparisons"] = comparisons;
  j["notes"] = f.notes;
  return j;
}

RoughnessFit RoughnessFitFromJson(const Json& j, const std::string& file) {
  RoughnessFit f;
  const std::string w = "fits[].";
  const auto q = ParseQuantity(JsonMember<std::string>(j, "quantity", file, w));
  if (!q) throw InputError({.file = file, .field = w + "quantity"}, "expected " + AllQuantityNames());
  f.quantity = *q;
  f.channel = JsonMember<std::string>(j, "channel", file, w);
  f.source = JsonMember<std::string>(j, "source", file, w);
  f.estimated = JsonMember<bool>(j, "estimated", file, w);
  if (f.estimated) {
    f.estimated_from = JsonMember<std::string>(j, "estimated_from", file, w);
    f.estimate_factor = JsonMember<double>(j, "estimate_factor", file, w);
  }
  const std::string law = JsonMember<std::string>(j, "law", file, w);
  if (law == "power") f.law = RoughnessLaw::kPower;
  else if (law == "broken") f.law = RoughnessLaw::kBroken;
  else throw InputError({.file = file, .field = w + "law"}, "expected power | broken");
  f.method = JsonMember<std::string>(j, "method", file, w);
  f.n = JsonMember<double>(j, "n", file, w);
  const std::string mode = JsonMember<std::string>(j, "n_mode", file, w);
  if (mode == "fixed") f.exponent_mode = ExponentMode::kFixed;
  else if (mode == "free") f.exponent_mode = ExponentMode::kFree;
  else if (mode == "selected") f.exponent_mode = ExponentMode::kSelected;
  else throw InputError({.file = file, .field = w + "n_mode"}, "expected fixed | free | selected");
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
  if (j.contains("noise_floor") && !j.at("noise_floor").is_null()) {
    const Json nf = j.at("noise_floor");
    f.noise_floor = JsonMember<double>(nf, "density", file, w + "noise_floor.");
    f.noise_floor_unit = JsonMember<std::string>(nf, "unit", file, w + "noise_floor.");
    f.noise_share_top = JsonMember<double>(nf, "share_at_top_bin", file, w + "noise_floor.");
    f.noise_floor_lr = JsonMember<double>(nf, "likelihood_ratio", file, w + "noise_floor.");
  }
  const Json candidates = JsonMember<Json>(j, "candidate_log_likelihood", file, w);
  for (const auto& [key, value] : candidates.items()) {
    f.candidate_log_likelihood.emplace_back(std::stoi(key), value.get<double>());
  }
  const Json g = JsonMember<Json>(j, "goodness_of_fit", file, w);
  const std::string wg = w + "goodness_of_fit.";
  f.goodness.dispersion_index = JsonMember<double>(g, "dispersion_index", file, wg);
  f.goodness.ks_statistic = JsonMember<double>(g, "ks_statistic", file, wg);
  f.goodness.ks_p_value = JsonMember<double>(g, "ks_p_value", file, wg);
  f.goodness.residual_lag1_correlation = JsonMember<double>(g, "residual_lag1_correlation", file, wg);
  f.goodness.fraction_outside_90 = JsonMember<double>(g, "fraction_outside_90", file, wg);
  {
    const Json jq = JsonMember<Json>(j, "quality", file, w);
    const auto verdict = ParseFitQuality(JsonMember<std::string>(jq, "verdict", file, w + "quality."));
    if (!verdict) throw InputError({.file = file, .field = w + "quality.verdict"}, "expected good | doubtful | rejected");
    f.quality = *verdict;
    f.quality_reasons = JsonMember<std::vector<std::string>>(jq, "reasons", file, w + "quality.");
    const Json jp = JsonMember<Json>(j, "plausibility", file, w);
    f.plausible = JsonMember<bool>(jp, "plausible", file, w + "plausibility.");
    f.plausibility_note = JsonMember<std::string>(jp, "note", file, w + "plausibility.");
  }
  const std::string wc = w + "comparisons[].";
  for (const Json& c : JsonMember<Json>(j, "comparisons", file, w)) {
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
    f.comparisons.push_back(std::move(rc));
  }
  f.notes = JsonMember<std::vector<std::string>>(j, "notes", file, w);
  return f;
}

std::string WriteFitsArtefact(const std::filesystem::path& dir, const FitsArtefact& a) {
  Json fits = Json::array();
  for (const RoughnessFit& f : a.fits) fits.push_back(ToJson(f));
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
  return a;
}

}  // namespace trackride
