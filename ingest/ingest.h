// Ingest: a survey run's channels onto uniform distance grids in SI units.
//
// Charts (digitised points at any spacing) are sorted by distance, duplicates merged (mean
// of their values) and resampled onto a uniform grid trimmed to the covered range. Logged
// records (uniform in time or distance) keep their own step; time becomes distance by the
// stated speed. Missing samples: runs up to IngestOptions::max_gap_samples are filled by
// linear interpolation and counted; longer runs split the record into segments, each kept
// and reported.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/channel.h"
#include "core/channel_io.h"
#include "ingest/manifest.h"

namespace trackride::ingest {

struct IngestOptions {
  ResampleMethod resample = ResampleMethod::kLinear;
  // Longest run of missing samples (grid steps) that is interpolated; a longer one splits
  // the record. For a chart, a stretch between digitised points longer than
  // (max_gap_samples + 1) grid steps is such a gap.
  int max_gap_samples = 4;
  // Fewest samples a segment needs for a spectrum estimate; shorter segments are kept but
  // flagged, and a channel with no segment this long is an error.
  int min_points = 64;
  // Reject values no track can have (docs/formats.md "Plausibility limits").
  bool check_magnitudes = true;
  // The per-row data file each artefact is written with: HDF5 (binary) or CSV (docs/formats.md).
  DataFormat data_format = DataFormat::kHdf5;

  void Validate() const;  // throws OptionError naming the option
  Json ToJson() const;
};

// What ingest did to one channel: counts a user can check against the file.
struct ChannelReport {
  std::int64_t rows_read = 0;           // data rows in the file
  std::int64_t duplicates_merged = 0;   // chart points sharing an x with another point
  bool was_sorted = true;               // chart points came in increasing x
  std::int64_t missing_values = 0;      // empty / NA fields in a logged record
  std::int64_t interpolated_samples = 0;
  std::int64_t trimmed_samples = 0;     // missing at the ends of a logged record
  std::vector<std::size_t> short_segments;  // indices of segments below min_points
  Json ToJson() const;
};

struct IngestedChannel {
  Channel channel;
  ChannelReport report;
  InputFile input;  // the data file, relative to the survey folder, and its SHA-256
};

struct IngestResult {
  Survey survey;
  std::string manifest_sha256;
  std::vector<IngestedChannel> channels;
};

// Reads every channel of the survey at `path` (folder or survey.toml). All channels are
// read and checked before anything is returned; the first bad input throws InputError.
IngestResult IngestSurvey(const std::filesystem::path& path, const IngestOptions& options);

// One channel (exposed for tests).
IngestedChannel IngestChannel(const Survey& survey, const ChannelSpec& spec,
                              const IngestOptions& options);

// Writes the channel artefacts and index.json (stage "ingest") into `out_dir` (an
// OutputFolder's staging folder), each carrying `write_id`. Returns the artefact JSON names.
std::vector<std::string> WriteIngestOutput(const IngestResult& result, const IngestOptions& options,
                                           const std::filesystem::path& out_dir, const std::string& write_id = "");

}  // namespace trackride::ingest
