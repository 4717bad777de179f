// The spectrum artefact: "<stem>.psd.csv" (one row per bin) and "<stem>.psd.json" (metadata,
// estimation settings, quality, provenance). Written by `trackride psd` and `trackride
// invert`, read by `invert` and `fit`. Layout in docs/formats.md.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel.h"
#include "core/spectrum.h"

namespace trackride {

// An additional per-bin column of a spectrum artefact, e.g. the diagnostic of `trackride
// invert` (the measured density and |H|^2 beside the inverted one). One value per bin.
struct SpectrumColumn {
  std::string name;  // CSV header, snake_case, e.g. "response_sq"
  std::string unit;  // unit of the values, e.g. "m2/cpm", "rad2/m2", "1"
  std::vector<double> values;
};

struct SpectrumArtefact {
  SurveyInfo survey;
  Channel channel;   // the channel's metadata (segments' values are not carried: read back,
                     // each segment has its start_m and no values)
  Spectrum spectrum;
  Json estimation;   // how the spectrum was estimated / inverted (window, segments, rule, ...)
  Json provenance;   // ToJson(Provenance)
  std::vector<SpectrumColumn> extra_columns;  // written after the standard CSV columns
  // Samples in each of channel.segments. On writing, used where a segment carries no values
  // (an artefact read back); on reading, filled from the file.
  std::vector<std::size_t> segment_samples;
};

// Unit text of a density, e.g. "rad2/cpm" for value_unit "rad" per cycles/m, "m2/s4/Hz" for
// "m/s2" per Hz ("cpm" = cycles per metre).
std::string DensityUnitName(const std::string& value_unit, FrequencyUnit f);
// "cycles/m" or "Hz".
std::string FrequencyUnitName(FrequencyUnit f);
// The CSV header of the frequency column: "frequency_cpm" or "frequency_hz".
std::string FrequencyColumnName(FrequencyUnit f);

// Writes the artefact atomically into `dir`; returns the JSON file's name (relative to dir).
std::string WriteSpectrumArtefact(const std::filesystem::path& dir, const SpectrumArtefact& a);
// Reads it back from its JSON file; the numbers are bit-identical to those written.
// Throws InputError on a malformed or inconsistent artefact.
SpectrumArtefact ReadSpectrumArtefact(const std::filesystem::path& json_path);

}  // namespace trackride
