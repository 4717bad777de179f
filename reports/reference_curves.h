// The reference track spectra a fit was compared with (fits.json `comparisons`, defined in
// data/references/*.toml; docs/formats.md, "Reference spectra"), as curves to draw beside the
// road's own spectrum.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/artefact.h"

namespace trackride::reports {

struct ReferenceCurve {
  std::string id, label, quantity, citation;
  std::string file;  // the data file, e.g. "thesis_mine.toml"
  bool confirmed = true, estimate = false;
  bool fra = false;     // false: S = a / Omega^n; true: the FRA form, below
  double n = 0, a = 0;  // power law, a in m^2 (cycles/m)^(n-1)
  double fra_k = 0, fra_a = 0, fra_wc_rad_per_m = 0;  // FRA, in the source's units

  // One-sided density [m^2/(cycles/m)] at omega_cpm [cycles/m] > 0: a / Omega^n, or for the FRA
  // form S(Omega) = 2 pi 1e-4 k A w_c^2 / [w^2 (w^2 + w_c^2)] with w = 2 pi Omega rad/m
  // (Hamid et al. 1983 in cm^2/(rad/m), turned into m^2 per cycles/m).
  double DensityAt(double omega_cpm) const;
};

struct ReferenceCurves {
  std::vector<ReferenceCurve> curves;  // in the order asked for
  std::vector<InputFile> files;        // "references/<file>" and the SHA-256 of the bytes read
};

// Reads the references with the given (file, id) pairs from `dir` (DataPath(kReferences)).
// A file or id that is not there is skipped and named in `missing` ("thesis_mine.toml: id");
// a malformed entry throws InputError with file, line and key.
ReferenceCurves LoadReferenceCurves(const std::filesystem::path& dir,
                                    const std::vector<std::pair<std::string, std::string>>& wanted,
                                    std::vector<std::string>& missing);

}  // namespace trackride::reports
