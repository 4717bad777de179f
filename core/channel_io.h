// The channel artefact: "<stem>.csv" (distance_m, value in SI, segment) and "<stem>.json"
// (metadata, segments, the producing stage's report, provenance). docs/formats.md.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel.h"

namespace trackride {

// The format_version of the channel artefact and of the stage index this trackride writes and
// reads (2: every file carries the write id of its folder, every JSON the SHA-256 of its CSV).
inline constexpr int kChannelFormatVersion = 2;

struct ChannelArtefact {
  SurveyInfo survey;
  Channel channel;
  Json report;        // stage-specific details (e.g. ingest's duplicate and gap counts)
  Json provenance;    // ToJson(Provenance)
  std::string write_id;  // the write of the folder it is in (OutputFolder::write_id)
};

// Writes "<dir>/<stem>.csv" and "<dir>/<stem>.json" (into an OutputFolder's staging folder,
// which makes the whole folder atomic); returns the stem used.
std::string WriteChannelArtefact(const std::filesystem::path& dir, const ChannelArtefact& a);

// Reads a channel artefact back from its JSON file (the CSV named in it sits beside it).
// Values read back are bit-identical to those written. Throws InputError on a malformed or
// inconsistent artefact (a format_version other than 2, a count that disagrees with the CSV),
// ForeignFileError for a CSV name leading out of the folder or a CSV whose SHA-256 is not
// the one written with the JSON.
ChannelArtefact ReadChannelArtefact(const std::filesystem::path& json_path);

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
// A chart's resampling response, as the "resampling" member of a channel (both artefacts).
Json ToJson(const ResamplingResponse& r);
// Checks the table: uniform from 0 to the grid's Nyquist frequency 0.5 / spacing_m.
ResamplingResponse ResamplingFromJson(const Json& j, const std::string& file, const std::string& prefix,
                                      double spacing_m);
SurveyInfo SurveyInfoFromJson(const Json& j, const std::string& file);
// Reads spacing_m, half_base_m and speed_mps of the channel object `ch` (fields `prefix` + key)
// into `c`, each within the bounds of core/channel.h. Throws InputError otherwise.
void ReadChannelGeometry(const Json& ch, const std::string& file, const std::string& prefix, Channel& c);

}  // namespace trackride
