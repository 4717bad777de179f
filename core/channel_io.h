// The channel artefact: "<stem>.csv" (distance_m, value in SI, segment) and "<stem>.json"
// (metadata, segments, the producing stage's report, provenance). docs/formats.md.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel.h"

namespace trackride {

struct ChannelArtefact {
  SurveyInfo survey;
  Channel channel;
  Json report;        // stage-specific details (e.g. ingest's duplicate and gap counts)
  Json provenance;    // ToJson(Provenance)
};

// Writes "<dir>/<stem>.csv" and "<dir>/<stem>.json" atomically; returns the stem used.
std::string WriteChannelArtefact(const std::filesystem::path& dir, const ChannelArtefact& a);

// Reads a channel artefact back from its JSON file (the CSV named in it sits beside it).
// Values read back are bit-identical to those written. Throws InputError on a malformed or
// inconsistent artefact.
ChannelArtefact ReadChannelArtefact(const std::filesystem::path& json_path);

// The stage index "<dir>/index.json" lists a stage's outputs so the next stage finds them
// without globbing (stale files in a reused folder are ignored).
struct StageIndex {
  std::string stage;               // "ingest", "psd", ...
  SurveyInfo survey;
  std::vector<std::string> items;  // JSON file names of the artefacts, relative to the folder
  Json provenance;
};
void WriteStageIndex(const std::filesystem::path& dir, const StageIndex& index);
// Reads "<dir>/index.json"; if `expected_stage` is not empty, checks it matches.
StageIndex ReadStageIndex(const std::filesystem::path& dir, const std::string& expected_stage);

Json ToJson(const SurveyInfo& s);
// A chart's resampling response, as the "resampling" member of a channel (both artefacts).
Json ToJson(const ResamplingResponse& r);
// Checks the table: uniform from 0 to the grid's Nyquist frequency 0.5 / spacing_m.
ResamplingResponse ResamplingFromJson(const Json& j, const std::string& file, const std::string& prefix,
                                      double spacing_m);
SurveyInfo SurveyInfoFromJson(const Json& j, const std::string& file);

}  // namespace trackride
