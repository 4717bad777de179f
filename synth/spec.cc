// The synthesis spec: validation, defaults (PlanChannel) and the TOML reader.
#include <toml++/toml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/physical_ranges.h"
#include "core/survey_manifest.h"
#include "core/toml_reader.h"
#include "core/units.h"
#include "synth/checks.h"
#include "synth/random.h"
#include "synth/synth.h"

namespace trackride::synth {
namespace {

std::string Key(std::size_t index, const std::string& key) {
  return "channel[" + std::to_string(index + 1) + "]." + key;
}

// The spec's key for a key of survey.toml (core/survey_manifest.h) that a channel states. An
// instrument that cannot measure the quantity is reported on the spec's quantity (docs/synth.md),
// where survey.toml reports it on the instrument.
std::string SpecKey(const std::string& manifest_key) {
  static const std::map<std::string, std::string> kSpecKeys{
      {"instrument", "quantity"}, {"spacing_m", "grid_spacing_m"}, {"x.column", "x_column"},
      {"y.column", "y_column"},   {"x.units", "x_units"},          {"y.units", "y_units"}};
  const auto it = kSpecKeys.find(manifest_key);
  return it == kSpecKeys.end() ? manifest_key : it->second;
}

std::string DefaultYColumn(Instrument i, Quantity q) {
  switch (i) {
    case Instrument::kTilt: return "roll";
    case Instrument::kGradient: return "gradient";
    case Instrument::kMidChord: return "versine";
    case Instrument::kAxleAccelerometer: return "accel";
    case Instrument::kDirect: return std::string(QuantityName(q));
  }
  return "value";
}

// The names and units a channel is written with, its defaults resolved.
std::string FileOf(const ChannelSpec& c) {
  return c.file.empty() ? SafeFileStem(c.name) + ".csv" : c.file;
}
std::string XColumnOf(const ChannelSpec& c) {
  return !c.x_column.empty() ? c.x_column : (c.by_time ? "time" : "distance");
}
std::string YColumnOf(const ChannelSpec& c) {
  return !c.y_column.empty() ? c.y_column : DefaultYColumn(c.instrument, c.quantity);
}
std::string YUnitsOf(const ChannelSpec& c) {
  return !c.y_units.empty() ? c.y_units : std::string(SiUnitName(MeasuredDimension(c.instrument)));
}

// The band top a record can carry: its grid's Nyquist frequency [cycles/m].
double DefaultOmegaMax(const ChannelSpec& c, double step_m) {
  return c.format == ChannelFormat::kChart ? 0.5 / c.grid_spacing_m : 0.5 / step_m;
}

void CheckLaw(const ChannelSpec& c, std::size_t i) {
  if (!PositiveFinite(c.law.a))
    throw OptionError(Key(i, "a"), "expected A > 0 [m^2 (cycles/m)^(n-1)]");
  if (!std::isfinite(c.law.n) || c.law.n <= 0 || c.law.n > 8) {
    throw OptionError(Key(i, "n"), "expected an exponent 0 < n <= 8");
  }
}

// The digitised points of a chart; its step is 0 (it has none).
double CheckChart(const ChannelSpec& c, std::size_t i) {
  if (c.by_time)
    throw OptionError(Key(i, "by_time"), "expected false for a chart (charts are by distance)");
  if (!PositiveFinite(c.point_spacing_m)) {
    throw OptionError(Key(i, "point_spacing_m"), "expected a mean point spacing > 0 [m]");
  }
  if (!std::isfinite(c.jitter) || c.jitter < 0 || c.jitter >= 1) {
    throw OptionError(Key(i, "jitter"), "expected a relative jitter in [0, 1)");
  }
  if (!PositiveFinite(c.grid_spacing_m))
    throw OptionError(Key(i, "grid_spacing_m"), "expected a grid spacing > 0 [m]");
  const double points = c.length_m / c.point_spacing_m;
  if (points < 16)
    throw OptionError(Key(i, "point_spacing_m"), "expected at least 16 points over length_m");
  // Sizes are bounded before anything is allocated for them.
  if (points > 5e6)
    throw OptionError(Key(i, "point_spacing_m"), "expected at most 5e6 points over length_m");
  if (c.length_m / c.grid_spacing_m > 5e6) {
    throw OptionError(Key(i, "grid_spacing_m"), "expected at most 5e6 grid samples over length_m");
  }
  if (c.duplicates < 0) throw OptionError(Key(i, "duplicates"), "expected a count >= 0");
  if (c.shuffled_runs < 0) throw OptionError(Key(i, "shuffled_runs"), "expected a count >= 0");
  if (c.shuffled_run_points < 2)
    throw OptionError(Key(i, "shuffled_run_points"), "expected at least 2");
  if (c.duplicates + c.shuffled_runs * (c.shuffled_run_points + 2) > points / 4) {
    throw OptionError(Key(i, "duplicates"),
                      "expected duplicates and shuffled runs to touch at most a "
                      "quarter of the points");
  }
  return 0;
}

// The samples of a logged record; returns the distance between them [m].
double CheckLogged(const ChannelSpec& c, std::size_t i) {
  if (!PositiveFinite(c.sample_step)) {
    throw OptionError(Key(i, "sample_step"), c.by_time ? "expected a sample interval > 0 [s]"
                                                       : "expected a sample spacing > 0 [m]");
  }
  if (c.by_time && c.speed_mph <= 0) {
    throw OptionError(Key(i, "speed_mph"),
                      "expected a speed > 0 [mph] for a record logged by time");
  }
  const auto unit = FindUnit(c.x_units);
  const double to_m = (unit && unit->dimension == Dimension::kLength) ? unit->to_si : 1.0;
  const double step_m = c.by_time ? c.sample_step * MphToMps(c.speed_mph) : c.sample_step * to_m;
  const double samples = std::round(c.length_m / step_m);
  if (samples < 16)
    throw OptionError(Key(i, "sample_step"), "expected at least 16 samples over length_m");
  if (samples > 5e6) throw OptionError(Key(i, "sample_step"), "expected at most 5e6 samples");
  if (c.missing_runs < 0) throw OptionError(Key(i, "missing_runs"), "expected a count >= 0");
  if (c.missing_run_samples < 1)
    throw OptionError(Key(i, "missing_run_samples"), "expected at least 1");
  if (static_cast<double>(c.missing_runs) * (c.missing_run_samples + 2) > samples / 4) {
    throw OptionError(Key(i, "missing_runs"),
                      "expected the missing runs to cover at most a quarter "
                      "of the samples");
  }
  return step_m;
}

// x in a time unit if by_time, else in a distance unit; y in a unit of what the instrument reads.
void CheckUnits(const ChannelSpec& c, std::size_t i) {
  const auto xu = FindUnit(c.x_units);
  const Dimension x_dim = c.by_time ? Dimension::kTime : Dimension::kLength;
  if (!xu || xu->dimension != x_dim) {
    throw OptionError(Key(i, "x_units"), "expected a " + std::string(DimensionName(x_dim)) +
                                             " unit: " + UnitNamesOf(x_dim));
  }
  if (!c.y_units.empty()) {
    if (const auto problem = UnitProblem(c.y_units, false, MeasuredDimension(c.instrument))) {
      throw OptionError(Key(i, "y_units"), *problem);
    }
  }
}

// Noise, rounding and the band of the cosines, which must fit the record's grid.
void CheckBand(const ChannelSpec& c, std::size_t i, double step_m) {
  if (!NonNegativeFinite(c.reading_noise))
    throw OptionError(Key(i, "reading_noise"), "expected >= 0 [y_units]");
  if (!NonNegativeFinite(c.x_resolution))
    throw OptionError(Key(i, "x_resolution"), "expected >= 0 [x_units]");
  if (!NonNegativeFinite(c.y_resolution))
    throw OptionError(Key(i, "y_resolution"), "expected >= 0 [y_units]");
  if (!NonNegativeFinite(c.omega_min_cpm))
    throw OptionError(Key(i, "omega_min_cpm"), "expected >= 0 [cycles/m]");
  if (!NonNegativeFinite(c.omega_max_cpm))
    throw OptionError(Key(i, "omega_max_cpm"), "expected >= 0 [cycles/m]");
  if (!NonNegativeFinite(c.period_m) || (c.period_m > 0 && c.period_m < c.length_m)) {
    throw OptionError(Key(i, "period_m"), "expected a period >= length_m [m] (or 0 for 2 * length_m)");
  }
  const double top = c.omega_max_cpm > 0 ? c.omega_max_cpm : DefaultOmegaMax(c, step_m);
  const double bottom = c.omega_min_cpm > 0 ? c.omega_min_cpm : 1.0 / c.length_m;
  if (top < bottom) throw OptionError(Key(i, "omega_max_cpm"), "expected omega_max_cpm >= omega_min_cpm");
  // One harmonic k / period per 1/period of the band: bounded before they are allocated.
  const double period = c.period_m > 0 ? c.period_m : 2 * c.length_m;
  if ((top - bottom) * period > 2e7) {
    throw OptionError(
        Key(i, c.period_m > 0 ? "period_m" : "length_m"),
        "expected at most 2e7 harmonics (omega_max_cpm - omega_min_cpm) x period, got " +
            FormatDouble((top - bottom) * period));
  }
  if (c.format == ChannelFormat::kLogged && top > 0.5 / step_m * (1 + 1e-12)) {
    throw OptionError(Key(i, "omega_max_cpm"), "expected at most the record's Nyquist frequency 1/(2 step) = " +
                                                   FormatDouble(0.5 / step_m) + " cycles/m");
  }
}

}  // namespace

trackride::ChannelSpec ManifestChannel(const ChannelSpec& c) {
  trackride::ChannelSpec m;
  m.name = c.name;
  m.file_relative = FileOf(c);
  m.quantity = c.quantity;
  m.instrument = c.instrument;
  m.format = c.format;
  m.x = {XColumnOf(c), FindUnit(c.x_units).value_or(Unit{})};
  m.y = {YColumnOf(c), FindUnit(YUnitsOf(c)).value_or(Unit{})};
  // 0 is "not given" in the spec.
  if (NeedsHalfBase(c.instrument) && c.half_base_m != 0) m.half_base_m = c.half_base_m;
  if (c.format == ChannelFormat::kChart) m.spacing_m = c.grid_spacing_m;
  if ((c.by_time || c.instrument == Instrument::kAxleAccelerometer) && c.speed_mph != 0)
    m.speed_mph = c.speed_mph;
  return m;
}

void ChannelSpec::Validate(const SurveyInfo& survey, std::size_t i) const {
  CheckLaw(*this, i);
  if (!PositiveFinite(length_m))
    throw OptionError(Key(i, "length_m"), "expected a surveyed length > 0 [m]");
  if (!(speed_mph == 0 || kSurveySpeed_mph.Contains(speed_mph))) {
    throw OptionError(Key(i, "speed_mph"),
                      "expected a speed in " + kSurveySpeed_mph.Text() + " mph, or 0 for none");
  }
  if (instrument == Instrument::kTilt && !kTrackGauge_m.Contains(survey.gauge_m)) {
    throw OptionError("survey.gauge_m", "expected a track gauge 2a in " + kTrackGauge_m.Text() +
                                            " m for a tilt channel");
  }
  const double step_m =
      format == ChannelFormat::kChart ? CheckChart(*this, i) : CheckLogged(*this, i);
  CheckUnits(*this, i);
  CheckBand(*this, i, step_m);
  // What ingest would refuse of survey.toml is not written.
  if (const auto p = ChannelProblem(ManifestChannel(*this)))
    throw OptionError(Key(i, SpecKey(p->key)), p->problem);
}

void SurveySpec::Validate() const {
  if (const auto p = SurveyProblem(survey)) throw OptionError("survey." + p->key, p->problem);
  if (channels.empty()) throw OptionError("channel", "expected at least one [[channel]]");
  std::set<std::string> names, files;
  std::vector<std::string> stems;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const ChannelSpec& c = channels[i];
    c.Validate(survey, i);
    if (!names.insert(c.name).second)
      throw OptionError(Key(i, "name"), RepeatedNameProblem(c.name));
    const std::string file = FileOf(c);
    if (file == "survey.toml" || file == "truth.json" || file == "synth.toml" ||
        !files.insert(file).second) {
      throw OptionError(Key(i, "file"), "expected a file name unique in the survey; \"" + file +
                                            "\" is taken");
    }
    if (const auto problem = FileStemProblem(c.name, stems))
      throw OptionError(Key(i, "name"), *problem);
    stems.push_back(SafeFileStem(c.name));
  }
}

ChannelPlan PlanChannel(const SurveySpec& spec, std::size_t index) {
  const ChannelSpec& c = spec.channels.at(index);
  ChannelPlan p;
  p.irregularity.law = c.law;
  p.irregularity.random_amplitudes = c.random_amplitudes;
  p.irregularity.seed = MixSeed(spec.seed, 2 * index);
  p.record_seed = MixSeed(spec.seed, 2 * index + 1);
  p.geometry.instrument = c.instrument;
  p.geometry.half_base_m = NeedsHalfBase(c.instrument) ? c.half_base_m : 0;
  p.geometry.gauge_m = c.instrument == Instrument::kTilt ? spec.survey.gauge_m : 0;
  p.geometry.speed_mps = c.instrument == Instrument::kAxleAccelerometer ? MphToMps(c.speed_mph) : 0;
  const double period = c.period_m > 0 ? c.period_m : 2 * c.length_m;
  if (c.format == ChannelFormat::kLogged) {
    const auto unit = FindUnit(c.x_units);
    const double to_m = (unit && unit->dimension == Dimension::kLength) ? unit->to_si : 1.0;
    p.step_m = c.by_time ? c.sample_step * MphToMps(c.speed_mph) : c.sample_step * to_m;
    p.samples = static_cast<std::size_t>(std::round(c.length_m / p.step_m));
    // The period is a whole number of samples, so the record is one inverse FFT.
    const double period_samples = std::max(std::round(period / p.step_m), static_cast<double>(p.samples));
    p.irregularity.period_m = period_samples * p.step_m;
  } else {
    p.irregularity.period_m = period;
  }
  p.irregularity.omega_min_cpm = c.omega_min_cpm > 0 ? c.omega_min_cpm : 1.0 / c.length_m;
  p.irregularity.omega_max_cpm = c.omega_max_cpm > 0 ? c.omega_max_cpm : DefaultOmegaMax(c, p.step_m);
  p.file = FileOf(c);
  p.x_column = XColumnOf(c);
  p.y_column = YColumnOf(c);
  p.x_units = c.x_units;
  p.y_units = YUnitsOf(c);
  return p;
}

// ---------------------------------------------------------------------------------------------
// The TOML reader.
namespace {

// Where each key of the spec was stated, so that a check of Validate, made after the whole spec
// is read, is located at the key's line, or at its table's for a key left at its default.
class KeyLines {
 public:
  void Note(const toml::table& t, const std::string& prefix) {
    for (auto&& [key, node] : t) lines_[prefix + std::string(key.str())] = node.source().begin.line;
  }
  void NoteTable(const std::string& field, const toml::table& t) { lines_[field] = t.source().begin.line; }
  std::int64_t LineOf(const std::string& field) const {
    const auto it = lines_.find(field);
    if (it != lines_.end()) return it->second;
    const auto dot = field.find('.');
    if (dot != std::string::npos) {
      const auto table = lines_.find(field.substr(0, dot));
      if (table != lines_.end()) return table->second;
    }
    return 0;
  }

 private:
  std::map<std::string, std::int64_t> lines_;
};

// An optional number of the spec; its range is checked with the others by Validate.
double NumberOr(const TomlTable& t, const char* key, const char* what, double fallback) {
  return t.OptionalNumber(key, what).value_or(fallback);
}

// An optional count of the spec.
int CountOr(const TomlTable& t, const char* key, int fallback) {
  return t.Has(key) ? static_cast<int>(t.Integer(key, 0, 1000000)) : fallback;
}

// The keys of a spec's [[channel]] table (docs/synth.md); name, quantity, instrument and format
// are those of survey.toml.
// clang-format off
constexpr std::array<const char*, 31> kSpecChannelKeys{
    "name", "quantity", "instrument", "a", "n", "format", "length_m", "half_base_m", "speed_mph",
    "point_spacing_m", "jitter", "grid_spacing_m", "duplicates", "shuffled_runs",
    "shuffled_run_points", "by_time", "sample_step", "missing_runs", "missing_run_samples",
    "x_units", "y_units", "reading_noise", "omega_max_cpm", "omega_min_cpm", "period_m", "file",
    "x_column", "y_column", "x_resolution", "y_resolution", "random_amplitudes"};
// clang-format on

// [survey]: the table of survey.toml, whose date may also be a string "YYYY-MM-DD".
SurveyInfo ReadSpecSurvey(const TomlTable& root, KeyLines& lines) {
  const toml::node* survey = root.Get("survey");
  if (survey == nullptr || !survey->is_table()) throw root.Error("survey", "expected a [survey] table");
  lines.NoteTable("survey", *survey->as_table());
  return ReadSurvey(*survey->as_table(), root.file(), DateForm::kTomlDateOrText);
}

// The surveyed length and what the record is made of: a chart's points or a log's samples.
void ReadRecordKeys(const TomlTable& t, ChannelSpec& c) {
  c.length_m = NumberOr(t, "length_m", "a surveyed length in m", c.length_m);
  c.half_base_m = NumberOr(t, "half_base_m", "a half base in m", c.half_base_m);
  c.speed_mph = NumberOr(t, "speed_mph", "a survey speed in mph", c.speed_mph);
  c.point_spacing_m = NumberOr(t, "point_spacing_m", "a point spacing in m", c.point_spacing_m);
  c.jitter = NumberOr(t, "jitter", "a fraction of the point spacing", c.jitter);
  c.grid_spacing_m = NumberOr(t, "grid_spacing_m", "a grid spacing in m", c.grid_spacing_m);
  c.duplicates = CountOr(t, "duplicates", c.duplicates);
  c.shuffled_runs = CountOr(t, "shuffled_runs", c.shuffled_runs);
  c.shuffled_run_points = CountOr(t, "shuffled_run_points", c.shuffled_run_points);
  c.by_time = t.OptionalBool("by_time").value_or(c.by_time);
  c.sample_step = NumberOr(t, "sample_step", "a sample step in m or s", c.sample_step);
  c.missing_runs = CountOr(t, "missing_runs", c.missing_runs);
  c.missing_run_samples = CountOr(t, "missing_run_samples", c.missing_run_samples);
}

// How the file is written (units, noise, names, rounding) and the band of the cosines.
void ReadFileKeys(const TomlTable& t, ChannelSpec& c) {
  c.x_units = t.OptionalName("x_units").value_or(c.by_time ? "s" : "m");
  c.y_units = t.OptionalName("y_units").value_or("");
  c.reading_noise = NumberOr(t, "reading_noise", "a reading noise in the y unit", c.reading_noise);
  c.omega_max_cpm = NumberOr(t, "omega_max_cpm", "a spatial frequency in cycles/m", c.omega_max_cpm);
  c.omega_min_cpm = NumberOr(t, "omega_min_cpm", "a spatial frequency in cycles/m", c.omega_min_cpm);
  c.period_m = NumberOr(t, "period_m", "a period in m", c.period_m);
  c.file = t.OptionalName("file").value_or("");
  if (!c.file.empty() && (c.file.find('/') != std::string::npos || c.file.find('\\') != std::string::npos ||
                          c.file.front() == '.' || c.file.size() > 255)) {
    throw t.Error("file", "expected a plain file name inside the survey folder (at most 255 bytes, no control "
                          "characters)");
  }
  c.x_column = t.OptionalName("x_column").value_or("");
  c.y_column = t.OptionalName("y_column").value_or("");
  c.x_resolution = NumberOr(t, "x_resolution", "a resolution in the x unit", c.x_resolution);
  c.y_resolution = NumberOr(t, "y_resolution", "a resolution in the y unit", c.y_resolution);
  c.random_amplitudes = t.OptionalBool("random_amplitudes").value_or(false);
}

ChannelSpec ReadSpecChannel(const toml::table& t, const std::string& file, std::size_t index, KeyLines& lines) {
  const std::string prefix = "channel[" + std::to_string(index + 1) + "].";
  lines.NoteTable("channel[" + std::to_string(index + 1) + "]", t);
  const TomlTable stated(t, file, prefix, kSpecChannelKeys);
  lines.Note(t, prefix);
  ChannelSpec c;
  c.name = stated.Name("name");
  c.quantity = ReadQuantity(stated);
  c.instrument = ReadInstrument(stated);
  c.law.a = stated.Number("a", "a roughness A");
  c.law.n = stated.Number("n", "an exponent n");
  if (stated.Has("format")) c.format = ReadFormat(stated);
  ReadRecordKeys(stated, c);
  ReadFileKeys(stated, c);
  return c;
}

std::vector<ChannelSpec> ReadSpecChannels(const TomlTable& root, KeyLines& lines) {
  std::vector<ChannelSpec> out;
  for (const toml::table* t : root.Tables("channel", true)) out.push_back(ReadSpecChannel(*t, root.file(), out.size(), lines));
  return out;
}

}  // namespace

SurveySpec ReadSurveySpec(const std::filesystem::path& toml_path) {
  const std::string file = toml_path.string();
  const toml::table root_table = ParseTomlFile(toml_path, file);
  const TomlTable root(root_table, file, "", {"seed", "survey", "channel"});
  KeyLines lines;
  lines.Note(root_table, "");
  SurveySpec spec;
  if (root.Has("seed")) {
    spec.seed = static_cast<std::uint64_t>(root.Integer("seed", 0, std::numeric_limits<std::int64_t>::max()));
  }
  spec.survey = ReadSpecSurvey(root, lines);
  spec.channels = ReadSpecChannels(root, lines);
  try {
    spec.Validate();
  } catch (const InputError& e) {
    // At the key's line, or at its table's for a key left at its default.
    const std::string& field = e.where().field;
    throw InputError(InputLocation{.file = file, .line = lines.LineOf(field), .field = field}, e.problem());
  }
  return spec;
}

}  // namespace trackride::synth
