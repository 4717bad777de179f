// Every stage as an in-process call from its input (a survey folder or the previous stage's
// folder) and its options struct to its output folder's files. The single commands
// (`trackride ingest`, `psd`, `invert`, `fit`, `speeds`) and `trackride process` call the same
// functions, so a stage's folder is the same bytes whichever wrote it.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "core/artefact.h"
#include "core/channel_io.h"
#include "core/error.h"
#include "core/output_folder.h"
#include "core/roughness.h"
#include "fit/stage.h"
#include "ingest/ingest.h"
#include "inversion/invert.h"
#include "pipeline/speeds_stage.h"
#include "spectral/psd.h"

namespace trackride::pipeline {

// The artefact `item` of the folder `dir` read with `index` (a JSON file) and the data file it
// names (its "hdf5" or "csv" member), with their SHA-256, for provenance. The data file is not
// read here: its hash is the one the JSON states ("hdf5_sha256", "csv_sha256"), which every
// reader of the item checks against the file's bytes (ReadChannelItem, ReadSpectrumItem).
// Throws InputError for an unreadable item; ForeignFileError for an item of another write than
// the index's or a data file name leading out of `dir`.
std::vector<InputFile> ArtefactFiles(const std::filesystem::path& dir, const StageIndex& index,
                                     const std::string& item);

// The option each stage's quantities were read from, by stage name ("psd"), spelled without the
// stage's prefix ({"segment_m", "--segment-m"}): a command fills it so that an error found while
// a stage runs names the option the user typed (WithOptionNames). A stage not in it names its
// quantities.
struct StageOptionNames {
  std::map<std::string, OptionNames, std::less<>> by_stage;
  const OptionNames& Of(std::string_view stage) const;
};

// `e` with `folder` + "/" taken out of its file and its text. A run writes its stage folders in
// a staging folder that is gone once the run fails: an error about one of their files names it
// within the run ("1-ingest/cross-level.json"), the same on every run.
InputError WithinFolder(const InputError& e, const std::filesystem::path& folder);

// What a stage run over the items of its input folder (psd, invert) did: a bad item costs only
// itself (its error is kept); the folder's index is written if any item was.
struct BatchOutcome {
  std::size_t items = 0;            // in the input folder
  std::vector<std::string> written;  // artefact file names
  std::vector<InputError> errors;    // one per item that failed, in order
};

// Ingest (ingest::IngestSurvey): a survey folder, or its survey.toml, into `out`.
ingest::IngestResult IngestStage(const std::filesystem::path& survey, const ingest::IngestOptions& o,
                                 FolderWriter& out);

// psd (spectral::EstimatePsd) of every channel of an ingest folder. `log` (may be null) gets
// one line per channel.
BatchOutcome PsdStage(const std::filesystem::path& ingest_dir, const spectral::PsdOptions& o, FolderWriter& out,
                      std::ostream* log);

// invert (inversion::Invert) of every spectrum of a psd folder, with the diagnostic columns the
// fit reads (measured density, |H|^2, mask reasons, resampling gain).
BatchOutcome InvertStage(const std::filesystem::path& psd_dir, const inversion::InversionOptions& o,
                         FolderWriter& out, std::ostream* log, std::ostream* warnings);

// fit (fit::FitStage) of every spectrum of an invert folder, against the reference spectra in
// `references` (their files named "references/<file>" in provenance).
FitsArtefact FitFolderStage(const std::filesystem::path& invert_dir, const fit::StageOptions& o,
                            const std::filesystem::path& references, FolderWriter& out);

// speeds (SpeedsStage) of a fit folder, with the kinematic limits on an ingest folder if given,
// and the road's sections if any (their fits_file relative to the fit folder's parent).
speeds::SpeedsArtefact SpeedsFolderStage(const std::filesystem::path& fit_dir,
                                         const std::optional<std::filesystem::path>& ingest_dir,
                                         const SpeedsStageOptions& o, FolderWriter& out,
                                         const SectionsInput& sections = {});
// The speeds of a design study (no survey), written into `out` if it is given; `source` says
// where the inputs were given, as the rows show it.
speeds::SpeedsArtefact SpeedsDesignStage(const std::vector<speeds::TrackInput>& inputs, const std::string& source,
                                         const SpeedsStageOptions& o, const Json& options_for_provenance,
                                         FolderWriter* out);

}  // namespace trackride::pipeline
