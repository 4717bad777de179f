// One survey run end to end in one process: ingest -> psd -> invert -> fit -> speeds (with the
// kinematic scan of the ingested record), each stage's folder inside the run's own
// (DIR/1-ingest ... DIR/5-speeds, the same bytes as the single commands write), the speed
// table at the top (speeds.csv, speeds.json, speeds.md), the report an engineer signs
// (report.html, reports/) and process.json naming the stages.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/output_folder.h"
#include "pipeline/sections.h"
#include "pipeline/stages.h"

namespace trackride::pipeline {

struct ProcessOptions {
  ingest::IngestOptions ingest;
  spectral::PsdOptions psd;
  inversion::InversionOptions invert;
  fit::StageOptions fit;
  std::filesystem::path references;  // folder of the reference spectra
  SpeedsStageOptions speeds;
  SectionOptions sections;  // fixed-length sections; the manifest's [[section]] tables otherwise
  StageOptionNames option_names;  // by stage, unprefixed, for errors found while it runs (not in ToJson)
  Json ToJson() const;  // every stage's options, by stage (sections' only where sections are made)
};

// The stage folders, in order.
inline constexpr const char* kProcessStageFolders[] = {"1-ingest", "2-psd", "3-invert", "4-fit", "5-speeds"};
inline constexpr char kProcessFileName[] = "process.json";
inline constexpr char kReportFileName[] = "report.html";

struct ProcessResult {
  ingest::IngestResult ingest;
  FitsArtefact fits;
  speeds::SpeedsArtefact speeds;  // with the sections and their profiles, where asked for
  std::vector<SectionFit> sections;
  std::vector<std::string> warnings;  // every stage's, in order, each prefixed by its stage
};

// Called when a stage starts and when it ends (seconds it took), for progress lines.
using StageProgress = std::function<void(const std::string& stage, double seconds)>;

// Runs every stage of `survey` (a survey folder or its survey.toml) into `out` (the run's
// folder; sub-folders as kProcessStageFolders). Any item that fails in any stage fails the whole
// run (InputError naming the file and field; the others are in `errors_before`): a road's table
// is never made from part of its survey. The caller commits `out`.
ProcessResult ProcessSurvey(const std::filesystem::path& survey, const ProcessOptions& o, FolderWriter& out,
                            const StageProgress& progress, std::vector<InputError>* errors_before = nullptr);

}  // namespace trackride::pipeline
