// Reference track spectra (data/references/*.toml, each value cited; docs/formats.md,
// "Reference spectra"): their one reader, for the fit's comparisons and the report's curves.
#pragma once

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/enum_names.h"
#include "core/track.h"

namespace trackride {

enum class ReferenceForm {
  kPower,       // S(Omega) = a / Omega^n, Omega in cycles/m, a in m^2 (cycles/m)^(n-1)
  // US FRA (Hamid et al. 1983) profile/alignment form, given in the source's units
  // (Omega in rad/m, S in cm^2/(rad/m)): S_rad(w) = k A w_c^2 / [w^2 (w^2 + w_c^2)], A in
  // cm^2 rad/m, w_c in rad/m. Converted to trackride's convention by
  //   S(Omega) = 2 pi * 1e-4 * S_rad(2 pi Omega)  [m^2/(cycles/m)], one-sided.
  kFraProfile,
};
inline constexpr auto kReferenceFormNames = MakeEnumNames<ReferenceForm>(
    {{ReferenceForm::kPower, "power"}, {ReferenceForm::kFraProfile, "fra_profile"}});

struct ReferenceSpectrum {
  std::string id;        // unique, e.g. "thesis-cross-level-newly-laid"
  std::string label;
  Quantity quantity = Quantity::kCrossLevel;
  ReferenceForm form = ReferenceForm::kPower;
  double n = 0, a = 0;                        // kPower
  double fra_k = 0, fra_a = 0, fra_wc = 0;    // kFraProfile, source units
  std::string citation;
  bool confirmed = true;  // false: recalled, not read from a primary source
  bool estimate = false;  // the value is itself an estimate in its source
  std::string file;       // data file name it was read from

  // One-sided density at Omega [m^2/(cycles/m)], Omega in cycles/m (> 0).
  double DensityAt(double omega_cpm) const;
};

struct ReferenceSet {
  std::vector<ReferenceSpectrum> spectra;
  std::vector<InputFile> files;  // name (relative to the folder) and SHA-256, for provenance
};

// The references of one file (core/toml_reader.h), named in messages by `path`. Throws
// InputError with file, line and key for a malformed file, a key the format does not have, an
// unknown quantity or form, a missing citation, or a unit string of A that does not match n; and
// for an id already in `ids`, to which each id read is added.
std::vector<ReferenceSpectrum> ReadReferenceFile(const std::filesystem::path& path, std::set<std::string>& ids);

// Reads every "*.toml" of `dir` in name order (ReadReferenceFile), with each file's hash. Throws
// InputError as ReadReferenceFile does, for an id repeated across files, and for a folder that
// is not one or holds no *.toml file (quantity "references", with the folder as the file).
ReferenceSet LoadReferences(const std::filesystem::path& dir);

// The data's references/ (core/data_dir.h).
std::filesystem::path DefaultReferenceDir();

}  // namespace trackride
