#include "reports/reference_curves.h"

#include <cmath>
#include <map>

#include "core/toml_reader.h"
#include "core/units.h"

namespace trackride::reports {

double ReferenceCurve::DensityAt(double omega_cpm) const {
  if (!fra) return a / std::pow(omega_cpm, n);
  const double w = 2 * kPi * omega_cpm;
  const double wc2 = fra_wc_rad_per_m * fra_wc_rad_per_m;
  // S(Omega) dOmega = S_rad(w) dw, dw = 2 pi dOmega; 1 cm^2 = 1e-4 m^2.
  return 2 * kPi * 1e-4 * fra_k * fra_a * wc2 / (w * w * (w * w + wc2));
}

ReferenceCurves LoadReferenceCurves(const std::filesystem::path& dir,
                                    const std::vector<std::pair<std::string, std::string>>& wanted,
                                    std::vector<std::string>& missing) {
  ReferenceCurves out;
  std::map<std::string, toml::table> docs;  // file name -> parsed, each file read once
  for (const auto& [file, id] : wanted) {
    const std::filesystem::path path = dir / file;
    if (!docs.count(file)) {
      if (!std::filesystem::is_regular_file(path)) {
        missing.push_back(file + ": " + id);
        continue;
      }
      docs.emplace(file, ParseTomlFile(path, path.string()));
      out.files.push_back({"references/" + file, Sha256File(path)});
    }
    const toml::array* list = docs.at(file)["reference"].as_array();
    const toml::table* found = nullptr;
    for (std::size_t i = 0; list != nullptr && i < list->size(); ++i) {
      const toml::table* t = list->get(i)->as_table();
      if (t != nullptr && t->get("id") != nullptr && t->get("id")->value_or(std::string()) == id)
        found = t;
    }
    if (found == nullptr) {
      missing.push_back(file + ": " + id);
      continue;
    }
    const TomlTable t(
        *found, path.string(), "reference[" + id + "].",
        {"id", "label", "quantity", "form", "n", "a", "a_unit", "k", "a_source", "a_source_unit",
         "omega_c_source", "omega_c_source_unit", "citation", "confirmed", "estimate"});
    ReferenceCurve c;
    c.id = id;
    c.file = file;
    c.label = t.String("label");
    c.quantity = t.String("quantity");
    c.citation = t.String("citation");
    c.confirmed = t.Bool("confirmed");
    c.estimate = t.Bool("estimate");
    const std::string form = t.String("form");
    if (form == "power") {
      c.n = t.Number("n", 0, 8, "the exponent n");
      c.a = t.Number("a", 0, 1, "A [m^2 (cycles/m)^(n-1)]");
    } else if (form == "fra_profile") {
      c.fra = true;
      c.fra_k = t.Number("k", 0, 10, "k");
      c.fra_a = t.Number("a_source", 0, 1e3, "A [cm^2 rad/m]");
      c.fra_wc_rad_per_m = t.Number("omega_c_source", 0, 1e3, "w_c [rad/m]");
    } else {
      throw t.Error("form", "expected power | fra_profile");
    }
    out.curves.push_back(std::move(c));
  }
  return out;
}

}  // namespace trackride::reports
