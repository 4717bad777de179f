#include "core/reference_spectra.h"

#include <algorithm>
#include <cmath>

#include "core/data_dir.h"
#include "core/error.h"
#include "core/toml_reader.h"
#include "core/units.h"

namespace trackride {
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

std::vector<ReferenceSpectrum> ReadReferenceFile(const std::filesystem::path& path, std::set<std::string>& ids) {
  const std::string name = path.filename().string();
  const std::string file = path.string();
  const toml::table doc = ParseTomlFile(path, file);
  const TomlTable top(doc, file, "", {"reference"});
  std::vector<ReferenceSpectrum> out;
  for (const toml::table* t : top.Tables("reference", true)) {
    out.push_back(ReadReference(TomlTable(*t, file, "", kReferenceKeys), name, ids));
  }
  return out;
}

ReferenceSet LoadReferences(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError({.file = dir.string(), .field = "references", .quantity = true}, "expected a folder of reference *.toml files");
  }
  std::vector<std::filesystem::path> paths;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".toml") paths.push_back(e.path());
  }
  std::sort(paths.begin(), paths.end());
  if (paths.empty()) {
    throw InputError({.file = dir.string(), .field = "references", .quantity = true}, "expected at least one *.toml file");
  }
  ReferenceSet set;
  std::set<std::string> ids;
  for (const auto& path : paths) {
    set.files.push_back({path.filename().string(), Sha256File(path)});
    for (ReferenceSpectrum& r : ReadReferenceFile(path, ids)) set.spectra.push_back(std::move(r));
  }
  return set;
}

}  // namespace trackride
