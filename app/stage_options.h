// Each stage's command-line options, declared once from its options struct's defaults and read
// back into it: `trackride psd` declares them as `--overlap`, `trackride process` as
// `--psd.overlap` (prefix "psd."), and an error names the option as the user typed it.
#pragma once

#include <string>

#include "app/cli.h"
#include "fit/stage.h"
#include "ingest/ingest.h"
#include "inversion/invert.h"
#include "pipeline/process.h"
#include "pipeline/speeds_stage.h"
#include "spectral/psd.h"

namespace trackride::app {

void AddIngestOptions(po::options_description& d, const std::string& prefix = "");
ingest::IngestOptions IngestOptionsFrom(const po::variables_map& v, const std::string& prefix = "");

void AddPsdOptions(po::options_description& d, const std::string& prefix = "");
spectral::PsdOptions PsdOptionsFrom(const po::variables_map& v, const std::string& prefix = "");

void AddInvertOptions(po::options_description& d, const std::string& prefix = "");
inversion::InversionOptions InvertOptionsFrom(const po::variables_map& v, const std::string& prefix = "");

// fit's options, and the folder of reference spectra (--references; default the shipped data's).
void AddFitOptions(po::options_description& d, const std::string& prefix = "");
fit::StageOptions FitOptionsFrom(const po::variables_map& v, const std::string& prefix = "");
std::filesystem::path ReferencesFrom(const po::variables_map& v, const std::string& prefix = "");

// speeds' options (the scan, the bands, --class); --data-dir is the command's own.
void AddSpeedsOptions(po::options_description& d, const std::string& prefix = "");
pipeline::SpeedsStageOptions SpeedsOptionsFrom(const po::variables_map& v, const std::string& prefix = "");

// Every stage's options with the stage's name before them (--psd.segment-m), as trackride
// process and trackride run take them, and read back into ProcessOptions.
void AddProcessOptions(po::options_description& d);
pipeline::ProcessOptions ProcessOptionsFrom(const po::variables_map& v);

}  // namespace trackride::app
