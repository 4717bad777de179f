// The survey manifest, survey.toml: which road, and how each channel was recorded.
// Every key, its unit and default: docs/formats.md "survey.toml".
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel.h"
#include "core/track.h"
#include "core/units.h"

namespace trackride::ingest {

// A column of a data file and the unit its values are written in.
struct ColumnSpec {
  std::string column;
  Unit unit;
};

// One [[channel]] table of the manifest, checked: names resolve, units fit the instrument.
struct ChannelSpec {
  std::string name;
  std::filesystem::path file;   // resolved, inside the survey folder
  std::string file_relative;    // as written in the manifest (relative to the survey folder)
  std::string file_display;     // the survey folder joined with file_relative, for messages
  std::int64_t manifest_line = 0;  // line of the [[channel]] header, for messages
  Quantity quantity = Quantity::kCrossLevel;
  Instrument instrument = Instrument::kDirect;
  std::string format;  // "chart" | "logged"
  ColumnSpec x;        // length unit, or s (then speed_mph is required)
  ColumnSpec y;        // dimension of MeasuredDimension(instrument)
  std::optional<double> half_base_m;
  std::optional<double> spacing_m;  // charts only
  std::optional<double> speed_mph;
  char delimiter = ',';
  Json as_written;  // the table as the manifest gives it, for provenance
};

struct Survey {
  SurveyInfo info;
  std::filesystem::path dir;       // the survey folder
  std::filesystem::path manifest;  // .../survey.toml
  std::string manifest_display;    // as the user named it
  std::vector<ChannelSpec> channels;
};

// Reads and checks `path`: a survey folder (containing survey.toml) or the manifest itself.
// Throws InputError with the manifest's line and the key for: a TOML syntax error, a missing
// or mistyped required key, an unknown key, an unknown quantity/instrument/format/unit, a
// unit that does not fit the instrument, an instrument that cannot measure the quantity, a
// missing half base or speed, duplicate channel names, a file path leaving the folder.
Survey ReadManifest(const std::filesystem::path& path);

}  // namespace trackride::ingest
