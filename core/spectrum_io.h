// The spectrum artefact: "<stem>.psd.h5" or "<stem>.psd.csv" (one row per bin) and
// "<stem>.psd.json" (metadata, estimation settings, quality, provenance). Written by `trackride
// psd` and `trackride invert`, read by `invert` and `fit`. Layout in docs/formats.md.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel.h"
#include "core/channel_io.h"
#include "core/spectrum.h"

namespace trackride {

// An additional per-bin column of a spectrum artefact, e.g. the diagnostic of `trackride
// invert` (the measured density and |H|^2 beside the inverted one). One value per bin.
struct SpectrumColumn {
  std::string name;  // CSV header and HDF5 dataset name, snake_case, e.g. "response_sq"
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
  std::string write_id;  // the write of the folder it is in (OutputFolder::write_id)
  // Read back: the data file (HDF5 or CSV) in the folder, with the SHA-256 checked against it.
  InputFile data_file;
};

// The format_version of the spectrum artefact (2: the write id, and the SHA-256 of its data file).
inline constexpr int kSpectrumFormatVersion = 2;

// Unit text of a density, e.g. "rad2/cpm" for value_unit "rad" per cycles/m, "m2/s4/Hz" for
// "m/s2" per Hz ("cpm" = cycles per metre).
std::string DensityUnitName(const std::string& value_unit, FrequencyUnit f);
// "cycles/m" or "Hz".
std::string FrequencyUnitName(FrequencyUnit f);
// The CSV header of the frequency column: "frequency_cpm" or "frequency_hz".
std::string FrequencyColumnName(FrequencyUnit f);

// Writes the artefact into `dir` (an OutputFolder's staging folder), its per-bin table as HDF5
// or (`format` kCsv) CSV; returns the JSON file's name (relative to dir).
std::string WriteSpectrumArtefact(const std::filesystem::path& dir, const SpectrumArtefact& a,
                                  DataFormat format = DataFormat::kHdf5);
// Reads it back from its JSON file; the numbers are bit-identical to those written.
// Throws InputError on a malformed or inconsistent artefact (a format_version other than 2, a
// bin count that disagrees with the data file), ForeignFileError for a data file name leading
// out of the folder or a data file whose SHA-256 is not the one written with the JSON.
SpectrumArtefact ReadSpectrumArtefact(const std::filesystem::path& json_path);
// Reads item `item` of the stage folder `dir` whose index is `index` (ReadStageIndex): a file
// in the folder, of the index's write (CheckSameWrite).
SpectrumArtefact ReadSpectrumItem(const std::filesystem::path& dir, const StageIndex& index, const std::string& item);

}  // namespace trackride
