// The speeds stage's artefact: speeds.json (everything, full precision), speeds.csv (one row
// per class and occupant or wheel), speeds.md (the table an engineer reads and signs) and
// amax.csv (the largest permissible roughness against speed). Layout in docs/formats.md.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel.h"
#include "speeds/profile.h"
#include "speeds/search.h"

namespace trackride::speeds {

struct SpeedsArtefact {
  std::optional<SurveyInfo> survey;  // nullopt: a design study without a survey
  std::vector<Roughness> inputs;
  std::vector<ClassResult> classes;
  Json criteria;  // CriteriaSet::ToJson()
  SearchOptions options;
  std::string bands;  // "one-third-octave bands 1 to 20 Hz (nominal centres)"
  std::vector<std::string> warnings;
  Json provenance;
  std::string write_id;  // of the folder it is written into (OutputFolder::write_id)
  // Sections (docs/speeds.md, "Sections"): empty unless asked for. profiles: one per class.
  std::vector<SectionSpeeds> sections;
  std::vector<ClassProfile> profiles;
  Json section_options;  // how the sections were made (SectionOptions::ToJson)
};

inline constexpr char kSpeedsJsonName[] = "speeds.json";
inline constexpr char kSpeedsCsvName[] = "speeds.csv";
inline constexpr char kSpeedsMarkdownName[] = "speeds.md";
inline constexpr char kAmaxCsvName[] = "amax.csv";

std::string SpeedsJson(const SpeedsArtefact& a);
std::string SpeedsCsv(const SpeedsArtefact& a);
std::string SpeedsMarkdown(const SpeedsArtefact& a);
std::string AmaxCsv(const SpeedsArtefact& a);
// The short table printed by `trackride speeds`: a line per class.
std::string SpeedsText(const SpeedsArtefact& a);

// What governs a class's speed: "ride vertical 4 h at driver (seat), band 8 Hz".
std::string GoverningText(const ClassResult& c);

// Number for people: about 4 significant digits ("0.0123", "1.234e-07").
std::string HumanNumber(double v);
// A speed in mph with its km/h, "12.34 mph (19.86 km/h)".
std::string HumanSpeed(double mph);

}  // namespace trackride::speeds
