// The speeds stage as a whole: a road's fitted roughness (or a design study's inputs) and its
// survey record, the vehicle classes that run on it, their models and the criteria, turned into
// the permissible-speed table. `trackride speeds` and the end-to-end commands call this.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel_io.h"
#include "core/roughness.h"
#include "speeds/table.h"

namespace trackride::pipeline {

class ModelStore;

struct SpeedsStageOptions {
  speeds::SearchOptions search;
  double band_lo_hz = 1;   // nominal centre of the first one-third-octave band (the thesis's range, §2.6.2)
  double band_hi_hz = 20;  // of the last
  // Simpson intervals a band has at least; more where the wheel delays' ripple or a mode's peak
  // needs them (vehicle_response::MakeResolvingBandGrid). 16 keeps every catalogue model's band rms
  // within 1e-3 of 512 (tests/speeds BandNodes).
  int points_per_band = 16;
  // Classes asked for on the command line; the survey's own list (`vehicles`) comes first.
  std::vector<std::string> classes;
  // The models to use and keep (trackride run shares one store over its survey runs); null:
  // the stage builds its own. Not an option of the result: no part of ToJson.
  ModelStore* models = nullptr;
  // Checks the search's options, 1 <= band_lo_hz < band_hi_hz <= 80 (the ride boundary's range)
  // and points_per_band, even in [8, 1024].
  void Validate() const;
  Json ToJson() const;
};

// Sections of a road: each with section, fits_file, inputs and gap filled in (the classes are
// searched by the stage), the train length of the line-speed rule, and how they were made.
// Empty: the whole road only.
struct SectionsInput {
  std::vector<speeds::SectionSpeeds> list;
  double train_m = 100;
  Json options;
};

struct SpeedsStageInput {
  // A road: its fits (fits.json of trackride fit), and optionally the channels of its ingest
  // output for the kinematic limits.
  std::optional<FitsArtefact> fits;
  std::string fits_file = "fits.json";  // as shown in messages and rows
  std::vector<ChannelArtefact> channels;
  bool channels_given = false;
  // A design study: power laws, no survey, and where they were given, as rows show it.
  std::vector<speeds::TrackInput> design;
  std::string design_source = "design";
  SectionsInput sections;
};

struct SpeedsStageResult {
  speeds::SpeedsArtefact artefact;
  // Every data file the result depends on (classes, vehicles, criteria), as InputFile entries
  // for provenance: "classes/NAME.toml", "catalogue/NAME.toml", "criteria/NAME.toml" or as given.
  std::vector<InputFile> data_files;
};

// Runs the search for every class that runs on the road: the survey's `vehicles`, else
// options.classes, else every class marked manriding. Throws InputError for an unknown class,
// a malformed class, vehicle or criteria file, or inputs that give no roughness at all.
SpeedsStageResult SpeedsStage(const SpeedsStageInput& in, const SpeedsStageOptions& o);

}  // namespace trackride::pipeline
