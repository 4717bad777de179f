// The channel artefact: "<stem>.h5" or "<stem>.csv" (distance_m, value in SI, segment) and
// "<stem>.json" (metadata, segments, the producing stage's report, provenance). docs/formats.md.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel.h"
#include "core/channel_block.h"
#include "core/csv.h"
#include "core/hdf5_table.h"

namespace trackride {

// The format_version of the channel artefact and of the stage index this trackride writes and
// reads (2: every file carries the write id of its folder, every JSON the SHA-256 of its data
// file).
inline constexpr int kChannelFormatVersion = 2;

struct ChannelArtefact {
  SurveyInfo survey;
  Channel channel;
  Json report;        // stage-specific details (e.g. ingest's duplicate and gap counts)
  Json provenance;    // ToJson(Provenance)
  std::string write_id;  // the write of the folder it is in (OutputFolder::write_id)
  // Read back: the data file (HDF5 or CSV) in the folder, with the SHA-256 checked against it.
  InputFile data_file;
};

// Writes "<dir>/<stem>.h5" (or, `format` kCsv, "<stem>.csv") and "<dir>/<stem>.json" (into an
// OutputFolder's staging folder, which makes the whole folder atomic); returns the stem used.
std::string WriteChannelArtefact(const std::filesystem::path& dir, const ChannelArtefact& a,
                                 DataFormat format = DataFormat::kHdf5);

// Reads a channel artefact back from its JSON file (the data file named in it sits beside it).
// Values read back are bit-identical to those written. Throws InputError on a malformed or
// inconsistent artefact (a format_version other than 2, a count that disagrees with the data
// file), ForeignFileError for a data file name leading out of the folder or a data file whose
// SHA-256 is not the one written with the JSON.
ChannelArtefact ReadChannelArtefact(const std::filesystem::path& json_path);

// The file an artefact's JSON `j` (read from `file`) names for its per-row data: member "hdf5"
// (with "hdf5_sha256") or "csv" (with "csv_sha256"). Throws InputError if it names neither, or
// both.
struct DataFileName {
  DataFormat format = DataFormat::kHdf5;
  std::string name;        // file name, in the JSON's folder
  std::string name_field;  // "hdf5" | "csv"
  std::string hash_field;  // "hdf5_sha256" | "csv_sha256"
};
DataFileName DataFileOf(const Json& j, const std::string& file);

// An artefact's per-row data as read from its data file: the columns in request order.
struct ArtefactRows {
  DataFileName data;
  std::filesystem::path path;  // the data file
  CsvColumns columns;          // values[c][r] (names too; from a CSV also its lines and fields)
  std::string written_sha256;  // the hash the JSON states

  // Where row `r` of column `c` is, for a message: the CSV's line and field (`with_field`:
  // also its index and name), or the HDF5 dataset's name and row index, "value[12]".
  InputLocation At(std::size_t c, std::size_t r, bool with_field = true) const;
  // A CSV's bytes were hashed while it was parsed: checks them against the JSON's hash, last,
  // so that a malformed CSV is reported by what is wrong in it. (An HDF5 file is checked
  // before it is parsed.) Throws ForeignFileError naming `json_file`.
  void CheckHash(const std::string& json_file) const;
};
// Reads `names` (with units `units` and types `types`, checked against an HDF5 file's
// datasets) from the data file the JSON `j` of `json_path` names. `rows` is the count the JSON
// states: an HDF5 dataset must have it; a CSV's row count is the caller's to check.
ArtefactRows ReadArtefactRows(const Json& j, const std::filesystem::path& json_path,
                              const std::vector<std::string>& names,
                              const std::vector<std::string>& units,
                              const std::vector<Hdf5Type>& types, std::uint64_t rows);

// The stage index "<dir>/index.json" lists a stage's outputs so the next stage finds them
// without globbing.
struct StageIndex {
  std::string stage;               // "ingest", "psd", ...
  SurveyInfo survey;
  std::vector<std::string> items;  // JSON file names of the artefacts, in the folder
  Json provenance;
  std::string write_id;            // the write every item belongs to (OutputFolder::write_id)
};
void WriteStageIndex(const std::filesystem::path& dir, const StageIndex& index);
// Reads "<dir>/index.json": a trackride stage index of format_version 2 whose items are
// distinct file names in `dir` (ForeignFileError for a name leading out of it); if
// `expected_stage` is not empty, checks the stage matches. Throws InputError otherwise.
StageIndex ReadStageIndex(const std::filesystem::path& dir, const std::string& expected_stage);

// Checks that `write_id`, read from `file` (a file the index of `dir` names), is the index's:
// throws ForeignFileError (field "write_id") for a folder that mixes files of two writes.
void CheckSameWrite(const StageIndex& index, const std::string& write_id, const std::string& file);

// Checks that the CSV `csv_name` as read (SHA-256 `read_sha256`) is the one `file`, the JSON
// naming it, was written with (its "csv_sha256"): throws ForeignFileError otherwise.
void CheckCsvHash(const std::string& read_sha256, const std::string& written_sha256, const std::string& file,
                  const std::string& csv_name);

// Reads item `item` of the stage folder `dir` whose index is `index` (ReadStageIndex): a file
// in the folder, of the index's write (CheckSameWrite).
ChannelArtefact ReadChannelItem(const std::filesystem::path& dir, const StageIndex& index, const std::string& item);

Json ToJson(const SurveyInfo& s);
SurveyInfo SurveyInfoFromJson(const Json& j, const std::string& file);

}  // namespace trackride
