#include "fit/references.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <toml++/toml.h>

#include "core/error.h"
#include "core/units.h"

namespace trackride::fit {
namespace {

InputLocation At(const std::string& file, const toml::node& node, const std::string& key) {
  return {.file = file, .line = static_cast<std::int64_t>(node.source().begin.line),
          .column = static_cast<int>(node.source().begin.column), .field = key};
}

std::string RequireString(const toml::table& t, const std::string& file, const char* key) {
  const auto v = t[key].value<std::string>();
  if (!v || v->empty()) throw InputError(At(file, t, key), "expected a non-empty string");
  return *v;
}

double RequireNumber(const toml::table& t, const std::string& file, const char* key) {
  const auto v = t[key].value<double>();
  if (!v || !std::isfinite(*v) || !(*v > 0)) throw InputError(At(file, t, key), "expected a number > 0");
  return *v;
}

bool RequireBool(const toml::table& t, const std::string& file, const char* key) {
  const auto v = t[key].value<bool>();
  if (!v) throw InputError(At(file, t, key), "expected true or false");
  return *v;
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

std::filesystem::path DefaultReferenceDir() { return TRACKRIDE_REFERENCE_DIR; }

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
    toml::table doc;
    try {
      doc = toml::parse_file(file);
    } catch (const toml::parse_error& e) {
      throw InputError({.file = file, .line = static_cast<std::int64_t>(e.source().begin.line),
                        .column = static_cast<int>(e.source().begin.column)},
                       "expected valid TOML: " + std::string(e.description()));
    }
    set.files.push_back({name, Sha256File(path)});
    const toml::array* list = doc["reference"].as_array();
    if (list == nullptr) throw InputError({.file = file, .field = "reference"}, "expected [[reference]] tables");
    for (const toml::node& node : *list) {
      const toml::table* t = node.as_table();
      if (t == nullptr) throw InputError(At(file, node, "reference"), "expected a table");
      ReferenceSpectrum r;
      r.file = name;
      r.id = RequireString(*t, file, "id");
      if (!ids.insert(r.id).second) throw InputError(At(file, *t, "id"), "expected a unique id, \"" + r.id + "\" repeats");
      r.label = RequireString(*t, file, "label");
      r.citation = RequireString(*t, file, "citation");
      r.confirmed = RequireBool(*t, file, "confirmed");
      r.estimate = RequireBool(*t, file, "estimate");
      const auto q = ParseQuantity(RequireString(*t, file, "quantity"));
      if (!q) throw InputError(At(file, *t, "quantity"), "expected " + AllQuantityNames());
      r.quantity = *q;
      const std::string form = RequireString(*t, file, "form");
      if (form == "power") {
        r.form = ReferenceForm::kPower;
        r.n = RequireNumber(*t, file, "n");
        r.a = RequireNumber(*t, file, "a");
        // The unit is written out in the file so a reader sees it; it must agree with n.
        const std::string unit = RequireString(*t, file, "a_unit");
        const std::string expected = "m^2 (cycles/m)^" + FormatDouble(r.n - 1);
        if (unit != expected) throw InputError(At(file, *t, "a_unit"), "expected \"" + expected + "\" for n = " + FormatDouble(r.n));
      } else if (form == "fra_profile") {
        r.form = ReferenceForm::kFraProfile;
        r.fra_k = RequireNumber(*t, file, "k");
        r.fra_a = RequireNumber(*t, file, "a_source");
        r.fra_wc = RequireNumber(*t, file, "omega_c_source");
        if (RequireString(*t, file, "a_source_unit") != "cm^2 rad/m" ||
            RequireString(*t, file, "omega_c_source_unit") != "rad/m") {
          throw InputError(At(file, *t, "a_source_unit"), "expected a_source_unit \"cm^2 rad/m\" and omega_c_source_unit \"rad/m\"");
        }
      } else {
        throw InputError(At(file, *t, "form"), "expected power | fra_profile");
      }
      set.spectra.push_back(std::move(r));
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

}  // namespace trackride::fit
