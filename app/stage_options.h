// Each stage's command-line options, declared once from its options struct's defaults and read
// back into it: `trackride psd` declares them as `--overlap`, `trackride process` as
// `--psd.overlap` (prefix "psd."), and an error names the option as the user typed it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/cli.h"
#include "fit/stage.h"
#include "ingest/ingest.h"
#include "inversion/invert.h"
#include "pipeline/process.h"
#include "pipeline/run.h"
#include "pipeline/speeds_stage.h"
#include "spectral/psd.h"
#include "vehicle_response/report.h"
#include "vehicle_response/spectra.h"
#include "vehicle_response/step_table.h"

namespace trackride::app {

// --csv: the stages' per-row data as CSV files instead of HDF5 (docs/formats.md).
void AddDataFormatOption(po::options_description& d);
DataFormat DataFormatFrom(const po::variables_map& v);

void AddIngestOptions(po::options_description& d, const std::string& prefix = "");
ingest::IngestOptions IngestOptionsFrom(const po::variables_map& v, const std::string& prefix = "");
// The option each of ingest's quantities is read from, without a prefix (WithOptionNames).
OptionNames IngestOptionNames();

void AddPsdOptions(po::options_description& d, const std::string& prefix = "");
spectral::PsdOptions PsdOptionsFrom(const po::variables_map& v, const std::string& prefix = "");
// The option each of psd's quantities is read from, without a prefix (WithOptionNames).
OptionNames PsdOptionNames();

void AddInvertOptions(po::options_description& d, const std::string& prefix = "");
inversion::InversionOptions InvertOptionsFrom(const po::variables_map& v, const std::string& prefix = "");
// The option each of invert's quantities is read from, without a prefix (WithOptionNames).
OptionNames InvertOptionNames();

// fit's options, and the folder of reference spectra (--references; default the shipped data's).
void AddFitOptions(po::options_description& d, const std::string& prefix = "");
fit::StageOptions FitOptionsFrom(const po::variables_map& v, const std::string& prefix = "");
// The option each of fit's quantities is read from, without a prefix (WithOptionNames).
OptionNames FitOptionNames();
std::filesystem::path ReferencesFrom(const po::variables_map& v, const std::string& prefix = "");

// speeds' options (the scan, the bands, --class); --data-dir is the command's own.
void AddSpeedsOptions(po::options_description& d, const std::string& prefix = "");
pipeline::SpeedsStageOptions SpeedsOptionsFrom(const po::variables_map& v, const std::string& prefix = "");
// The option each of speeds' quantities is read from, without the prefix (WithOptionNames).
OptionNames SpeedsOptionNames(const po::variables_map& v, const std::string& prefix = "");

// --data-dir (criteria/, classes/, vehicles/, references/), `what` naming which the command reads.
void AddDataDirOption(po::options_description& d, const std::string& what);
// Sets the data folder if --data-dir was given: before anything reads the data.
void UseDataDirFrom(const po::variables_map& v);
// What an output folder must not overlap besides the command's own inputs: --data-dir and each
// class given as a file.
std::vector<std::filesystem::path> DataInputsFrom(const po::variables_map& v, const std::vector<std::string>& classes);
// A design study's roughness from repeatable --input quantity:A:n.
std::vector<speeds::TrackInput> DesignInputsFrom(const po::variables_map& v);

// process: every stage's options as --STAGE.OPTION, in a group per stage.
void AddProcessOptions(po::options_description& d);
pipeline::ProcessOptions ProcessOptionsFrom(const po::variables_map& v);

// run: --jobs, --force, --shard I/N, --merge, --wait, --trend.limits-mph (RunOptions' defaults);
// RunOptionsFrom reads them with the process options and validates.
void AddRunOptions(po::options_description& d);
pipeline::RunOptions RunOptionsFrom(const po::variables_map& v);

// respond's options: the speed (mph or km/h), what to compute and its settings, and the provenance
// options and inputs they give (the vehicle's file is the command's).
struct RespondRequest {
  enum class Kind { kBands, kTransfer, kStep } kind = Kind::kBands;
  double speed_mph = 0;
  std::optional<vehicle_response::InputSpectrum> input;  // --input, or --spectrum's table
  vehicle_response::RespondOptions bands;
  vehicle_response::FrequencyGridOptions grid;
  vehicle_response::StepTableOptions step;
  Json provenance_options;
  std::vector<InputFile> inputs;  // --spectrum's file
  // The options the library's quantities were read from, for its errors (WithOptionNames).
  std::vector<OptionName> option_names;
};
void AddRespondOptions(po::options_description& d);
RespondRequest RespondRequestFrom(const po::variables_map& v);

}  // namespace trackride::app
