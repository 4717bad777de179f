// The spectrum artefact: "<stem>.psd.csv" (one row per bin) and "<stem>.psd.json" (metadata,
// estimation settings, quality, provenance). Written by `trackride psd` and `trackride
// invert`, read by `invert` and `fit`. Layout in docs/formats.md.
#pragma once

#include <filesystem>
#include <string>

#include "core/artefact.h"
#include "core/channel.h"
#include "core/spectrum.h"

namespace trackride {

struct SpectrumArtefact {
  SurveyInfo survey;
  Channel channel;   // the channel's metadata (segments' values are not carried)
  Spectrum spectrum;
  Json estimation;   // how the spectrum was estimated / inverted (window, segments, rule, ...)
  Json provenance;   // ToJson(Provenance)
};

// Writes the artefact atomically into `dir`; returns the JSON file's name (relative to dir).
std::string WriteSpectrumArtefact(const std::filesystem::path& dir, const SpectrumArtefact& a);
// Reads it back from its JSON file; the numbers are bit-identical to those written.
// Throws InputError on a malformed or inconsistent artefact.
SpectrumArtefact ReadSpectrumArtefact(const std::filesystem::path& json_path);

}  // namespace trackride
