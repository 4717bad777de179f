// survey.toml, the manifest of a survey run: its tables and keys, the types and units of their
// values, and the checks of a survey and of a channel as a manifest states them. ingest reads
// manifests with it; synth reads the [survey] table of its spec with it, and checks and writes
// every survey.toml through it, so that synth writes only what ingest reads.
// Every key, its unit and default: docs/formats.md "survey.toml".
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel.h"
#include "core/physical_ranges.h"
#include "core/toml_reader.h"
#include "core/track.h"
#include "core/units.h"

namespace trackride {

// ---- the keys ----

inline constexpr std::array<const char*, 3> kManifestTables{"survey", "channel", "section"};
inline constexpr std::array<const char*, 6> kSurveyKeys{"colliery", "road", "date",
                                                        "gauge_m",  "bed",  "vehicles"};
inline constexpr std::array<const char*, 11> kChannelKeys{
    "name", "file",        "quantity",  "instrument", "format",   "x",
    "y",    "half_base_m", "spacing_m", "speed_mph",  "delimiter"};
inline constexpr std::array<const char*, 2> kColumnKeys{"column", "units"};

// The words a key takes (format's: kChannelFormatNames, core/channel.h).
inline constexpr std::array<const char*, 3> kBedNames{"concrete", "ballast", "floor"};
inline constexpr std::array<const char*, 3> kDelimiters{",", ";", "\t"};

// A number key, the range its values must lie in and what it is with its unit, for messages.
// Physical bounds (core/physical_ranges.h; the spacing's in core/channel.h), so that nothing
// absurd reaches the arithmetic of ingest (a speed of 1e17 mph, a spacing of 5e-324 m).
struct NumberKey {
  const char* key;
  PhysicalRange range;
  const char* what;
};
inline constexpr NumberKey kGaugeKey{"gauge_m", kTrackGauge_m, "a track gauge 2a in m"};
inline constexpr NumberKey kHalfBaseKey{"half_base_m", kHalfBase_m,
                                        "a half base b of the measuring vehicle in m"};
inline constexpr NumberKey kSpacingKey{
    "spacing_m", {.min = kMinSpacing_m, .max = kMaxSpacing_m}, "a grid spacing in m"};
inline constexpr NumberKey kSpeedKey{"speed_mph", kSurveySpeed_mph, "a manriding speed in mph"};

// ---- what a manifest states ----

// A column of a data file and the unit its values are written in.
struct ColumnSpec {
  std::string column;
  Unit unit{};
};

// One [[channel]] table of a manifest: names resolve, units fit the instrument.
struct ChannelSpec {
  std::string name;
  std::filesystem::path file;      // resolved, inside the survey folder (ReadChannel; else empty)
  std::string file_relative;       // as written in the manifest (relative to the survey folder)
  std::string file_display;        // the survey folder joined with file_relative, for messages
  std::int64_t manifest_line = 0;  // line of the [[channel]] header, for messages
  Quantity quantity = Quantity::kCrossLevel;
  Instrument instrument = Instrument::kDirect;
  ChannelFormat format = ChannelFormat::kChart;
  ColumnSpec x;  // length unit, or s (then speed_mph is required)
  ColumnSpec y;  // dimension of MeasuredDimension(instrument)
  std::optional<double> half_base_m;
  std::optional<double> spacing_m;  // charts only
  std::optional<double> speed_mph;
  char delimiter = ',';
  Json as_written;  // the table as the manifest gives it, for provenance (ReadChannel)
};

// ---- reading, with located errors (file:line:column, the key, "did you mean") ----

// Whether a [survey] date may also be a string "YYYY-MM-DD" (synth's spec) or must be a TOML
// date (survey.toml).
enum class DateForm { kTomlDate, kTomlDateOrText };

// The [survey] table `table` of `file`: colliery, road, date, gauge_m, bed, vehicles (sections
// are tables of their own).
SurveyInfo ReadSurvey(const toml::table& table, const std::string& file, DateForm dates);

// One [[channel]] table of `file`, its data file resolved inside `survey_dir`; `earlier` are the
// channels before it, whose names it must not repeat.
ChannelSpec ReadChannel(const toml::table& table, const std::string& file,
                        const std::filesystem::path& survey_dir,
                        const std::vector<ChannelSpec>& earlier);

// The keys a synthesis spec's [[channel]] table states as survey.toml does.
Quantity ReadQuantity(const TomlTable& channel);
Instrument ReadInstrument(const TomlTable& channel);
ChannelFormat ReadFormat(const TomlTable& channel);

// ---- the checks, of a survey or a channel built in code ----

// What is wrong with a value: the key it is reported on, as survey.toml names it
// ("half_base_m", "y.units"), and what was expected.
struct ManifestProblem {
  std::string key;
  std::string problem;
};

// The checks ReadSurvey makes, in its order, of values already typed.
std::optional<ManifestProblem> SurveyProblem(const SurveyInfo& survey);
// The checks ReadChannel makes, in its order, of values already typed, and that x and y name
// different columns; of the file only its form (relative, no control characters, names of at
// most 255 bytes), since no folder is at hand.
std::optional<ManifestProblem> ChannelProblem(const ChannelSpec& channel);

// That the instrument measures the quantity (reported on "instrument").
std::optional<std::string> InstrumentProblem(const ChannelSpec& channel);
// That x and y name different columns (reported on "y.column").
std::optional<std::string> ColumnsProblem(const ChannelSpec& channel);
// The unit `units` of the x column (is_x: a distance or a time) or of the y column of an
// instrument measuring `y_dim`: unknown ("did you mean"), or of another dimension.
std::optional<std::string> UnitProblem(const std::string& units, bool is_x, Dimension y_dim);
// A channel's name that an earlier channel has.
std::string RepeatedNameProblem(const std::string& name);
// Channel `name`, whose output files are named by its SafeFileStem, after channels whose stems
// are `stems`: the same stem as one of them, or the reserved "index".
std::optional<std::string> FileStemProblem(const std::string& name,
                                           const std::vector<std::string>& stems);

// ---- writing ----

// The text of a survey.toml that states `survey` (but its sections) and `channels`, which
// ReadSurvey and ReadChannel read back: numbers as TOML floats, the date as a TOML date, the
// optional keys where stated.
std::string ManifestText(const SurveyInfo& survey, const std::vector<ChannelSpec>& channels);

}  // namespace trackride
