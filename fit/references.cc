#include "fit/references.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/data_dir.h"
#include "core/error.h"
#include "core/toml_reader.h"
#include "core/units.h"

namespace trackride::fit {
namespace {

// The keys of a [[reference]] table: those of every form, then each form's own.
constexpr const char* kReferenceKeys[] = {
    "id", "label", "quantity", "form", "citation", "confirmed", "estimate",
    "n", "a", "a_unit",                                                         // power
    "k", "a_source", "a_source_unit", "omega_c_source", "omega_c_source_unit"};  // fra_profile

ReferenceSpectrum ReadReference(const TomlTable& t, const std::string& name, std::set<std::string>& ids) {
  ReferenceSpectrum r;
  r.file = name;
  r.id = t.String("id");
  if (!ids.insert(r.id).second) throw t.Error("id", "expected a unique id, \"" + r.id + "\" repeats");
  r.label = t.String("label");
  r.citation = t.String("citation");
  r.confirmed = t.Bool("confirmed");
  r.estimate = t.Bool("estimate");
  r.quantity = t.Enum("quantity", kQuantityNames);
  r.form = t.Enum("form", kReferenceFormNames);
  if (r.form == ReferenceForm::kPower) {
    r.n = t.PositiveNumber("n", "exponent n");
    r.a = t.PositiveNumber("a", "coefficient a in m^2 (cycles/m)^(n-1)");
    // The unit is written out in the file so a reader sees it; it must agree with n.
    const std::string unit = t.String("a_unit");
    const std::string expected = "m^2 (cycles/m)^" + FormatDouble(r.n - 1);
    if (unit != expected) throw t.Error("a_unit", "expected \"" + expected + "\" for n = " + FormatDouble(r.n));
  } else {
    r.fra_k = t.PositiveNumber("k", "factor k");
    r.fra_a = t.PositiveNumber("a_source", "A in cm^2 rad/m");
    r.fra_wc = t.PositiveNumber("omega_c_source", "w_c in rad/m");
    if (t.String("a_source_unit") != "cm^2 rad/m" || t.String("omega_c_source_unit") != "rad/m") {
      throw t.Error("a_source_unit", "expected a_source_unit \"cm^2 rad/m\" and omega_c_source_unit \"rad/m\"");
    }
  }
  return r;
}

}  // namespace

double ReferenceSpectrum::DensityAt(double omega_cpm) const {
  if (form == ReferenceForm::kPower) return a / std::pow(omega_cpm, n);
  // Source units: w in rad/m, S_rad in cm^2/(rad/m). One-sided density in cycles/m:
  // S(Omega) dOmega = S_rad(w) dw with w = 2 pi Omega, and 1 cm^2 = 1e-4 m^2.
  const double w = 2 * kPi * omega_cpm;
  const double s_rad_cm2 = fra_k * fra_a * fra_wc * fra_wc / (w * w * (w * w + fra_wc * fra_wc));
  return 2 * kPi * 1e-4 * s_rad_cm2;
}

std::filesystem::path DefaultReferenceDir() { return DataPath(DataKind::kReferences); }

ReferenceSet LoadReferences(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError({.file = dir.string(), .field = "--references"}, "expected a folder of reference *.toml files");
  }
  std::vector<std::filesystem::path> paths;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".toml") paths.push_back(e.path());
  }
  std::sort(paths.begin(), paths.end());
  if (paths.empty()) {
    throw InputError({.file = dir.string(), .field = "--references"}, "expected at least one *.toml file");
  }
  ReferenceSet set;
  std::set<std::string> ids;
  for (const auto& path : paths) {
    const std::string name = path.filename().string();
    const std::string file = path.string();
    const toml::table doc = ParseTomlFile(path, file);
    set.files.push_back({name, Sha256File(path)});
    const TomlTable top(doc, file, "", {"reference"});
    for (const toml::table* t : top.Tables("reference", true)) {
      set.spectra.push_back(ReadReference(TomlTable(*t, file, "", kReferenceKeys), name, ids));
    }
  }
  return set;
}

std::vector<ReferenceComparison> CompareWithReferences(const RoughnessFit& fit,
                                                       std::span<const double> omega_cpm,
                                                       std::span<const double> weights,
                                                       const ReferenceSet& references, double max_spread) {
  std::vector<ReferenceComparison> out;
  for (const ReferenceSpectrum& r : references.spectra) {
    if (r.quantity != fit.quantity) continue;
    ReferenceComparison c;
    c.id = r.id;
    c.label = r.label;
    c.citation = r.citation;
    c.file = r.file;
    c.confirmed = r.confirmed;
    c.estimate = r.estimate;
    double num = 0, den = 0, lo = INFINITY, hi = 0;
    for (std::size_t k = 0; k < omega_cpm.size(); ++k) {
      const double ratio =
          r.DensityAt(omega_cpm[k]) / RoughnessShape(fit.law, fit.n, fit.break_cpm.value_or(0), omega_cpm[k]);
      num += weights[k] * ratio;
      den += weights[k];
      lo = std::min(lo, ratio);
      hi = std::max(hi, ratio);
    }
    c.shape_spread = hi / lo;
    if (omega_cpm.empty() || !(den > 0)) {
      c.reason = "no bins";
    } else if (!(c.shape_spread <= max_spread)) {
      c.reason = "the reference's shape departs from the fitted law by a factor " + FormatDouble(c.shape_spread) +
                 " over the bins (allowed " + FormatDouble(max_spread) + "): different n or band";
    } else {
      c.comparable = true;
      c.a_reference = num / den;
      c.ratio = fit.a / c.a_reference;
    }
    out.push_back(std::move(c));
  }
  return out;
}

namespace {

// A unit slip in the reading: readings in `large` declared as `small` make every amplitude k
// times too small (A k^2 too small); the other way round, k^2 too large.
struct UnitSlip {
  const char* small;
  const char* large;
  double k;
  std::vector<Instrument> instruments;
};

const std::vector<UnitSlip>& UnitSlips() {
  static const std::vector<UnitSlip> slips = {
      {"mrad", "deg", 1000 * kPi / 180, {Instrument::kTilt, Instrument::kGradient}},
      {"mrad", "rad", 1000, {Instrument::kTilt, Instrument::kGradient}},
      {"mm", "m", 1000, {Instrument::kMidChord, Instrument::kDirect}},
      {"ft", "m", 1 / 0.3048, {Instrument::kMidChord, Instrument::kDirect}},
      {"m/s2", "g", 9.80665, {Instrument::kAxleAccelerometer}},
  };
  return slips;
}

std::string People(double v) { return RoundForPeople(v); }

}  // namespace

void AssessPlausibility(RoughnessFit& fit, std::span<const double> omega_cpm, const ReferenceSet& references,
                        Instrument instrument) {
  fit.reference_band_ratios.clear();
  fit.plausible = true;
  fit.plausibility_note.clear();
  fit.plausibility_factor = 0;
  if (omega_cpm.empty()) return;
  const ReferenceSpectrum* smoothest = nullptr;
  const ReferenceSpectrum* roughest = nullptr;
  double lo = INFINITY, hi = 0;
  for (const ReferenceSpectrum& r : references.spectra) {
    if (r.quantity != fit.quantity) continue;
    double mean_log = 0;
    for (double om : omega_cpm) {
      mean_log += std::log(fit.a * RoughnessShape(fit.law, fit.n, fit.break_cpm.value_or(0), om) / r.DensityAt(om));
    }
    const double ratio = std::exp(mean_log / static_cast<double>(omega_cpm.size()));
    fit.reference_band_ratios.emplace_back(r.id, ratio);
    if (ratio < lo) lo = ratio, roughest = &r;
    if (ratio > hi) hi = ratio, smoothest = &r;
  }
  if (fit.reference_band_ratios.empty()) {
    fit.plausibility_note = "no reference spectrum of " + std::string(QuantityName(fit.quantity)) +
                            " is held: the magnitude is not checked";
    return;
  }
  fit.plausibility_factor = kPlausibilityFactor;
  // A correction c of A (c = k^2 or 1 / k^2) makes the fit plausible if some ratio then lies
  // within the factor or the ratios straddle 1.
  const auto plausible_after = [&](double c) { return !(lo * c > kPlausibilityFactor || hi * c < 1 / kPlausibilityFactor); };
  if (plausible_after(1)) return;
  fit.plausible = false;
  const bool too_smooth = hi < 1 / kPlausibilityFactor;
  const ReferenceSpectrum& nearest = too_smooth ? *smoothest : *roughest;
  const double ratio = too_smooth ? hi : lo;
  std::string note = "A = " + People(fit.a) + " " + fit.AUnit() + ": the fitted spectrum is " + People(ratio) + " x " +
                     nearest.label + " over the fit's bins, the nearest reference held, so " +
                     (too_smooth ? "smoother" : "rougher") + " than every reference spectrum by more than a factor " +
                     People(kPlausibilityFactor) + " (docs/fit.md, \"Plausibility\"). A unit slip by k in the readings is k^2 in A: ";
  std::vector<std::string> explains, others;
  for (const UnitSlip& u : UnitSlips()) {
    const double k2 = u.k * u.k;
    const std::string wrong = too_smooth ? std::string("readings in ") + u.large + " declared as " + u.small
                                         : std::string("readings in ") + u.small + " declared as " + u.large;
    const std::string text = u.small + std::string(" <-> ") + u.large + " " + People(u.k) + " (" + People(k2) + " in A)";
    const bool relevant = std::find(u.instruments.begin(), u.instruments.end(), instrument) != u.instruments.end();
    if (relevant && plausible_after(too_smooth ? k2 : 1 / k2)) {
      explains.push_back(wrong + " (A " + People(k2) + " x too " + (too_smooth ? "small" : "large") + ")");
    }
    others.push_back(text);
  }
  for (std::size_t i = 0; i < others.size(); ++i) note += (i ? ", " : "") + others[i];
  note += "; a slip by k in the distance unit changes A by k^(n-1).";
  if (!explains.empty()) {
    note += " For this " + std::string(InstrumentName(instrument)) + " record, ";
    for (std::size_t i = 0; i < explains.size(); ++i) note += (i ? " or " : "") + explains[i];
    note += " would explain it (the units of y in survey.toml).";
  } else {
    note += " No single slip of the " + std::string(InstrumentName(instrument)) +
            " record's units explains it: check the units in survey.toml, the gauge and the instrument geometry.";
  }
  fit.plausibility_note = note;
}

}  // namespace trackride::fit
