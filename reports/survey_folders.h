// Reading a processed survey for the report: the five stage folders, checked against one
// another (one survey; each stage made from the files now beside it), and the reference
// spectra the fit compared with.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel_io.h"
#include "core/roughness.h"
#include "core/spectrum_io.h"
#include "reports/html_report.h"
#include "reports/reference_curves.h"

namespace trackride::reports {

// Something the report found that the engineer must see before signing.
struct Finding {
  enum class Level { kNote, kCaution, kStop };  // kStop: the folders do not belong together
  Level level = Level::kNote;
  std::string stage;  // "ingest", ..., "speeds", "report"
  std::string text;
};

// A stage folder: its index and every file of it the report read, with its SHA-256.
struct StageFolder {
  std::string stage;
  std::filesystem::path dir;
  StageIndex index;
  std::vector<InputFile> files;  // path relative to dir
};

struct ProcessedSurvey {
  SurveyInfo survey;
  struct {
    StageFolder ingest, psd, invert, fit, speeds;
  } stage;
  std::vector<ChannelArtefact> channels;  // ingest items, in index order
  std::vector<std::string> channel_items;
  std::vector<SpectrumArtefact> measured;  // psd items
  std::vector<std::string> measured_items;
  std::vector<SpectrumArtefact> track;  // invert items
  std::vector<std::string> track_items;
  FitsArtefact fits;
  Json speeds;  // speeds.json as written (docs/formats.md), its artefact and version checked
  ReferenceCurves references;
  std::vector<Finding> findings;
};

// Reads every stage. Throws InputError naming the file and field for a missing or malformed
// folder or artefact, a stage index of the wrong stage, a speeds artefact of a design study,
// or stages of different surveys. Stale stages (made from other files than those beside them)
// and reference data changed since the fit are findings, not errors: the page shows them.
ProcessedSurvey ReadProcessedSurvey(const ReportInput& in);

// A member of a speeds.json object, or InputError naming speeds.json and the field's path.
const Json& Member(const Json& j, const std::string& key, const std::string& path);

}  // namespace trackride::reports
