// The reference track spectra a fit was compared with (fits.json `comparisons`, defined in
// data/references/*.toml and read by core/reference_spectra.h), as curves to draw beside the
// road's own spectrum.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/artefact.h"
#include "core/reference_spectra.h"

namespace trackride::reports {

struct ReferenceCurves {
  std::vector<ReferenceSpectrum> curves;  // in the order asked for
  std::vector<InputFile> files;           // "references/<file>" and the SHA-256 of the bytes read
};

// Reads the references with the given (file, id) pairs from `dir` (DataPath(kReferences)), each
// file once and whole (ReadReferenceFile). A file or id that is not there is skipped and named in
// `missing` ("thesis_mine.toml: id"); a malformed file throws InputError with file, line and key.
ReferenceCurves LoadReferenceCurves(const std::filesystem::path& dir,
                                    const std::vector<std::pair<std::string, std::string>>& wanted,
                                    std::vector<std::string>& missing);

}  // namespace trackride::reports
