// The survey manifest, survey.toml: which road, and how each channel was recorded. Its keys and
// their checks are core/survey_manifest.h; every key, its unit and default: docs/formats.md
// "survey.toml".
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/channel.h"
#include "core/survey_manifest.h"

namespace trackride::ingest {

using trackride::ChannelSpec;
using trackride::ColumnSpec;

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
