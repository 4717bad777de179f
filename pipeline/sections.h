// A road in sections (docs/speeds.md, "Sections"): fixed-length sections (--section-m, with an
// overlap if asked) or those named in the manifest ([[section]]), each a cut of the ingested
// channels to [from_m, to_m) run through the same psd, invert and fit stages as the whole road,
// into DIR/sections/NN-NAME/{1-ingest,2-psd,3-invert,4-fit}. The speeds stage searches each
// fitted section (pipeline/speeds_stage.h) and builds the profile (speeds/profile.h).
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel.h"
#include "core/roughness.h"
#include "fit/stage.h"
#include "ingest/ingest.h"
#include "inversion/invert.h"
#include "pipeline/stages.h"
#include "spectral/psd.h"

namespace trackride::pipeline {

struct SectionOptions {
  double length_m = 0;    // --section-m: fixed-length sections; 0: the manifest's [[section]] tables, if any
  double overlap_m = 0;   // --section-overlap-m: each fixed section starts length - overlap after the last
  double train_m = 100;   // --section-train-m: the train length of the line-speed rule (speeds/profile.h)
  void Validate() const;  // names --section-m, --section-overlap-m, --section-train-m
  Json ToJson() const;
};

inline constexpr char kSectionsFolder[] = "sections";

// A section's name as a folder name: letters, digits, '-' and '_' kept, others '-'.
std::string SectionFolderName(const std::string& name);

// The chainage covered by the channels: [lowest first sample, highest last sample + spacing).
std::array<double, 2> RecordExtent(const std::vector<ingest::IngestedChannel>& channels);

// The sections asked for: fixed-length ones over the record's extent (the last one ends at the
// record's end), else the manifest's. A named section outside the record is an InputError naming
// the manifest's line. Empty: no sections asked for.
std::vector<NamedSection> PlanSections(const ingest::IngestResult& road, const SectionOptions& o,
                                       std::vector<std::string>& warnings);

// The channels cut to [from_m, to_m): the samples whose chainage lies in it, the gaps within it.
// A channel without a sample there is left out.
ingest::IngestResult CutToSection(const ingest::IngestResult& road, const NamedSection& s, int min_points);

// One section fitted: its fits, or the reason it could not be (gap).
struct SectionFit {
  NamedSection section;
  std::string folder;  // "sections/NN-NAME", relative to the run's folder
  std::optional<FitsArtefact> fits;
  std::string gap;
};

// The section's psd -> invert -> fit in `dir` (the stage functions on the cut channels). An input
// the stages refuse (too short for a segment, fewer bins than the fit needs) is a gap with the
// stage's message (naming an option by `option_names`), and the section's folder is removed.
SectionFit FitSection(const ingest::IngestResult& road, const NamedSection& s, const ingest::IngestOptions& ingest,
                      const spectral::PsdOptions& psd, const inversion::InversionOptions& invert,
                      const fit::StageOptions& fit, const std::filesystem::path& references,
                      const std::filesystem::path& dir, const StageOptionNames& option_names = {});

}  // namespace trackride::pipeline
