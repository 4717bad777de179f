// Writing a synthetic survey run: survey.toml, one CSV per channel, truth.json.
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel_io.h"
#include "core/error.h"
#include "core/physical_ranges.h"
#include "core/units.h"
#include "synth/random.h"
#include "synth/synth.h"

namespace trackride::synth {
namespace {

constexpr int kCommentLines = 2;  // '#' lines before the header row of every CSV written

// Rounds v to a multiple of `step` (0: unchanged). When 1/step is a whole number, divides by
// it, so 1234 / 10000 gives the double nearest 0.1234 and prints as "0.1234".
double RoundTo(double v, double step) {
  if (step <= 0) return v;
  const double inverse = std::round(1.0 / step);
  if (inverse >= 1 && std::abs(inverse * step - 1.0) < 1e-12) return std::round(v * inverse) / inverse;
  return std::round(v / step) * step;
}

std::string AUnits(double n) {
  return "m^2 (cycles/m)^" + FormatDouble(n - 1);
}

// Picks `count` non-overlapping runs of `length` consecutive indices in [lo, hi), each kept at
// least one index clear of the others. Deterministic for a given engine state.
std::vector<std::size_t> PickRuns(std::mt19937_64& engine, std::size_t lo, std::size_t hi, int count,
                                  std::size_t length, const std::set<std::size_t>& taken) {
  std::vector<std::size_t> starts;
  std::set<std::size_t> used = taken;
  if (hi <= lo + length) return starts;
  for (int attempt = 0; attempt < 1000 && static_cast<int>(starts.size()) < count; ++attempt) {
    const std::size_t s = lo + UniformIndex(engine, hi - lo - length);
    bool clear = true;
    for (std::size_t k = (s == 0 ? 0 : s - 1); k <= s + length && clear; ++k) clear = !used.contains(k);
    if (!clear) continue;
    for (std::size_t k = s; k < s + length; ++k) used.insert(k);
    starts.push_back(s);
  }
  if (static_cast<int>(starts.size()) < count) {
    throw std::logic_error("PickRuns: could not place the runs (Validate should have refused)");
  }
  std::sort(starts.begin(), starts.end());
  return starts;
}

struct Summary {
  double rms = 0, max_abs = 0;
};
Summary Summarise(const std::vector<double>& v) {
  Summary s;
  double sum = 0;
  for (double x : v) {
    sum += x * x;
    s.max_abs = std::max(s.max_abs, std::abs(x));
  }
  s.rms = v.empty() ? 0 : std::sqrt(sum / static_cast<double>(v.size()));
  return s;
}

struct ChannelOutput {
  std::string csv;
  Json truth;
};

std::string CsvHeader(const SurveySpec& spec, const ChannelSpec& c, const ChannelPlan& p, bool chart) {
  std::string out;
  if (chart) {
    out += "# Digitised chart \"" + c.name + "\" (" + std::string(QuantityName(c.quantity)) + ", " +
           std::string(InstrumentName(c.instrument)) + "), " + spec.survey.colliery + ", " +
           spec.survey.road + ", " + spec.survey.date + "\n";
    out += "# " + p.x_column + " in " + p.x_units + ", " + p.y_column + " in " + p.y_units +
           "; written by trackride synth (truth.json)\n";
  } else {
    out += "# Logger export \"" + c.name + "\" (" + std::string(QuantityName(c.quantity)) + ", " +
           std::string(InstrumentName(c.instrument)) + "), " + spec.survey.colliery + ", " +
           spec.survey.road + ", " + spec.survey.date + "\n";
    out += "# " + p.x_column + " in " + p.x_units + " every " + FormatDouble(c.sample_step) + " " +
           p.x_units + ", " + p.y_column + " in " + p.y_units +
           "; empty field = no reading; written by trackride synth (truth.json)\n";
  }
  out += p.x_column + "," + p.y_column + "\n";
  return out;
}

// A channel's CSV text, row by row, and the values written: each reading in y_units, with its
// noise drawn from the record's engine, rounded.
class RowWriter {
 public:
  RowWriter(std::string header, const ChannelSpec& c, double y_to_si, std::mt19937_64& engine)
      : csv_(std::move(header)), c_(c), y_to_si_(y_to_si), engine_(engine) {}

  double Reading(double si) {
    double y = si / y_to_si_;
    if (c_.reading_noise > 0) y += c_.reading_noise * StandardNormal(engine_);
    return RoundTo(y, c_.y_resolution);
  }
  // A row x,y; y null: an empty field (a missing value).
  void Row(double x_file, const double* y_file) {
    AppendDouble(csv_, x_file);
    csv_ += ',';
    if (y_file != nullptr) AppendDouble(csv_, *y_file);
    csv_ += '\n';
    ++line_;
  }
  // The line the next row goes on.
  std::int64_t line() const { return line_; }
  std::string& csv() { return csv_; }

  static constexpr std::int64_t kFirstDataLine = kCommentLines + 2;

 private:
  std::string csv_;
  const ChannelSpec& c_;
  double y_to_si_;
  std::mt19937_64& engine_;
  std::int64_t line_ = kFirstDataLine;
};

// Where a record's points lie [m], the reading and the track there (SI).
struct Record {
  std::vector<double> x_m, values, track;
  Json json = Json::object();
};

// Digitised points: mean spacing point_spacing_m, each step jittered uniformly by +-jitter of
// it, from 0 to length_m; a few written twice, a few short runs written backwards.
Record WriteChart(const ChannelSpec& c, const ChannelPlan& p, const Irregularity& irregularity,
                  std::mt19937_64& engine, RowWriter& rows) {
  const double x_to_si = FindUnit(p.x_units)->to_si;
  Record r;
  for (double x = 0; x <= c.length_m;) {
    r.x_m.push_back(x);
    x += c.point_spacing_m * (1 + c.jitter * (2 * UniformHalfOpen(engine) - 1));
  }
  for (double& x : r.x_m) x = RoundTo(x / x_to_si, c.x_resolution) * x_to_si;
  r.values = irregularity.Measure(p.geometry, r.x_m);
  r.track = irregularity.Value(r.x_m);
  const std::size_t n = r.x_m.size();
  const auto run_length = static_cast<std::size_t>(c.shuffled_run_points);
  const std::vector<std::size_t> runs = PickRuns(engine, 2, n - 2, c.shuffled_runs, run_length, {});
  std::set<std::size_t> in_runs;
  for (std::size_t s : runs) {
    for (std::size_t k = s; k < s + run_length; ++k) in_runs.insert(k);
  }
  const std::vector<std::size_t> dup_list = PickRuns(engine, 2, n - 2, c.duplicates, 1, in_runs);
  const std::set<std::size_t> dups(dup_list.begin(), dup_list.end());
  Json dup_json = Json::array(), run_json = Json::array();
  auto emit = [&](std::size_t k) {
    const double x_file = r.x_m[k] / x_to_si;
    const double y = rows.Reading(r.values[k]);
    const std::int64_t first = rows.line();
    rows.Row(x_file, &y);
    if (dups.contains(k)) {  // the digitiser clicked the point twice: same x, a second reading
      const double y2 = rows.Reading(r.values[k]);
      dup_json.push_back(Json{{"x", x_file}, {"lines", Json::array({first, rows.line()})}});
      rows.Row(x_file, &y2);
    }
  };
  std::size_t next_run = 0;
  for (std::size_t k = 0; k < n;) {
    if (next_run < runs.size() && runs[next_run] == k) {  // a short run written backwards
      const std::int64_t first = rows.line();
      for (std::size_t j = k + run_length; j-- > k;) emit(j);
      run_json.push_back(Json{{"x_min", r.x_m[k] / x_to_si},
                              {"x_max", r.x_m[k + run_length - 1] / x_to_si},
                              {"lines", Json::array({first, rows.line() - 1})}});
      k += run_length;
      ++next_run;
    } else {
      emit(k);
      ++k;
    }
  }
  r.json["points"] = n;
  r.json["rows"] = rows.line() - RowWriter::kFirstDataLine;
  r.json["point_spacing_m"] = c.point_spacing_m;
  r.json["jitter"] = c.jitter;
  r.json["grid_spacing_m"] = c.grid_spacing_m;
  r.json["duplicated_points"] = dup_json;
  r.json["reversed_runs"] = run_json;
  return r;
}

// Uniform samples every step_m, a few runs of them missing (empty fields).
Record WriteLogged(const ChannelSpec& c, const ChannelPlan& p, const Irregularity& irregularity,
                   std::mt19937_64& engine, RowWriter& rows) {
  Record r;
  const std::size_t n = p.samples;
  const auto period_samples =
      static_cast<std::size_t>(std::llround(p.irregularity.period_m / p.step_m));
  r.values = irregularity.MeasureOnGrid(p.geometry, p.step_m, period_samples);
  r.values.resize(n);
  r.track = irregularity.MeasureOnGrid(InstrumentGeometry{}, p.step_m, period_samples);
  r.track.resize(n);
  const auto run_length = static_cast<std::size_t>(c.missing_run_samples);
  const std::vector<std::size_t> runs = PickRuns(engine, 2, n - 2, c.missing_runs, run_length, {});
  std::set<std::size_t> missing;
  Json run_json = Json::array();
  for (std::size_t s : runs) {
    for (std::size_t k = s; k < s + run_length; ++k) missing.insert(k);
    const auto first = RowWriter::kFirstDataLine + static_cast<std::int64_t>(s);
    run_json.push_back(
        Json{{"x_start", static_cast<double>(s) * c.sample_step},
             {"x_end", static_cast<double>(s + run_length - 1) * c.sample_step},
             {"distance_start_m", static_cast<double>(s) * p.step_m},
             {"distance_end_m", static_cast<double>(s + run_length - 1) * p.step_m},
             {"samples", run_length},
             {"lines", Json::array({first, first + static_cast<std::int64_t>(run_length) - 1})}});
  }
  for (std::size_t k = 0; k < n; ++k) {
    r.x_m.push_back(static_cast<double>(k) * p.step_m);
    const double x_file = static_cast<double>(k) * c.sample_step;
    if (missing.contains(k)) {
      rows.Row(x_file, nullptr);
    } else {
      const double y = rows.Reading(r.values[k]);
      rows.Row(x_file, &y);
    }
  }
  r.json["samples"] = n;
  r.json["rows"] = n;
  r.json["sample_step"] = c.sample_step;
  r.json["sample_step_units"] = p.x_units;
  r.json["step_m"] = p.step_m;
  r.json["missing_runs"] = run_json;
  return r;
}

// What ingest would refuse as impossible for a track is not written.
void RefuseImplausible(const SurveySpec& spec, std::size_t index, const Summary& reading) {
  const ChannelSpec& c = spec.channels[index];
  const double limit =
      PlausibilityLimitOf(c.instrument, c.quantity, spec.survey.gauge_m).max_abs_si;
  if (reading.max_abs > limit) {
    throw OptionError("channel[" + std::to_string(index + 1) + "].a",
                      "the reading reaches " + FormatDouble(reading.max_abs) + " " +
                          std::string(SiUnitName(MeasuredDimension(c.instrument))) +
                          ", beyond what a track can show (" + FormatDouble(limit) +
                          "); expected a smaller A or a narrower band");
  }
}

Json GeometryJson(const ChannelSpec& c, const ChannelPlan& p) {
  Json geometry = Json::object();
  if (NeedsHalfBase(c.instrument)) geometry["half_base_m"] = p.geometry.half_base_m;
  if (c.instrument == Instrument::kTilt) geometry["gauge_m"] = p.geometry.gauge_m;
  if (c.instrument == Instrument::kAxleAccelerometer) {
    geometry["speed_mps"] = p.geometry.speed_mps;
    geometry["axle_follows_rail"] = true;  // z''(t) = V^2 u''(x): no resilience or suspension
  }
  if (c.speed_mph > 0) geometry["speed_mph"] = c.speed_mph;
  return geometry;
}

// truth.json's entry for the channel: its law and band, seeds, geometry, exact variances, the
// record as written and its noise.
Json ChannelTruth(const ChannelSpec& c, const ChannelPlan& p, const Irregularity& irregularity,
                  Record& record, const Summary& reading_summary) {
  const std::string si_unit(SiUnitName(MeasuredDimension(c.instrument)));
  const auto& omega = irregularity.frequencies_cpm();
  Json t;
  t["name"] = c.name;
  t["file"] = p.file;
  t["quantity"] = QuantityName(c.quantity);
  t["instrument"] = InstrumentName(c.instrument);
  t["format"] = kChannelFormatNames.Name(c.format);
  t["source_axis"] = kSourceAxisNames.Name(c.by_time ? SourceAxis::kTime : SourceAxis::kDistance);
  t["law"] = Json{{"a", c.law.a},
                  {"a_units", AUnits(c.law.n)},
                  {"n", c.law.n},
                  {"density", "S(omega) = a / omega^n, one-sided, m^2/(cycles/m), omega in cycles/m"}};
  t["band_cpm"] = Json::array({omega.front(), omega.back()});
  t["requested_band_cpm"] = Json::array({p.irregularity.omega_min_cpm, p.irregularity.omega_max_cpm});
  t["components"] = omega.size();
  t["period_m"] = p.irregularity.period_m;
  t["amplitudes"] = c.random_amplitudes ? "rayleigh" : "exact";
  t["irregularity_seed"] = p.irregularity.seed;
  t["record_seed"] = p.record_seed;
  t["geometry"] = GeometryJson(c, p);
  t["track_variance_m2"] = irregularity.Variance();
  t["reading_variance"] = irregularity.MeasuredVariance(p.geometry);
  t["reading_units"] = si_unit;
  t["reading_variance_units"] = si_unit + "^2";
  const Summary track_summary = Summarise(record.track);
  Json& r = record.json;
  r["x_column"] = p.x_column;
  r["x_units"] = p.x_units;
  r["y_column"] = p.y_column;
  r["y_units"] = p.y_units;
  r["length_m"] = record.x_m.empty() ? 0.0 : record.x_m.back() - record.x_m.front();
  r["track_rms_m"] = track_summary.rms;
  r["reading_rms"] = reading_summary.rms;
  r["reading_max_abs"] = reading_summary.max_abs;
  r["first_data_line"] = RowWriter::kFirstDataLine;
  t["record"] = std::move(r);
  const double y_to_si = FindUnit(p.y_units)->to_si;
  t["noise"] = Json{{"sigma", c.reading_noise},
                    {"units", p.y_units},
                    {"sigma_si", c.reading_noise * y_to_si},
                    {"distribution", "gaussian, independent per written value"},
                    {"x_resolution", c.x_resolution},
                    {"y_resolution", c.y_resolution}};
  return t;
}

ChannelOutput MakeChannel(const SurveySpec& spec, std::size_t index) {
  const ChannelSpec& c = spec.channels[index];
  const ChannelPlan p = PlanChannel(spec, index);
  const Irregularity irregularity(p.irregularity);
  std::mt19937_64 engine(p.record_seed);
  const bool chart = c.format == ChannelFormat::kChart;
  RowWriter rows(CsvHeader(spec, c, p, chart), c, FindUnit(p.y_units)->to_si, engine);
  Record record = chart ? WriteChart(c, p, irregularity, engine, rows)
                        : WriteLogged(c, p, irregularity, engine, rows);
  const Summary reading_summary = Summarise(record.values);
  RefuseImplausible(spec, index, reading_summary);
  return {std::move(rows.csv()), ChannelTruth(c, p, irregularity, record, reading_summary)};
}

std::string SurveyToml(const SurveySpec& spec) {
  std::vector<trackride::ChannelSpec> channels;
  for (const ChannelSpec& c : spec.channels) channels.push_back(ManifestChannel(c));
  return "# Survey run written by trackride synth (seed " + std::to_string(spec.seed) +
         "); truth.json holds the spectra behind it.\n" + ManifestText(spec.survey, channels);
}

}  // namespace

std::vector<std::string> WriteSurvey(const SurveySpec& spec, const std::filesystem::path& dir,
                                     const Json& provenance) {
  spec.Validate();
  // Build everything first, so a channel refused (an implausible magnitude) leaves no files.
  std::vector<ChannelOutput> channels;
  for (std::size_t i = 0; i < spec.channels.size(); ++i) channels.push_back(MakeChannel(spec, i));
  Json truth;
  truth["what"] = "truth behind a synthetic survey run (trackride synth; docs/synth.md)";
  truth["conventions"] = Json{
      {"frequency", "spatial frequency omega in cycles/m"},
      {"density", "one-sided: the integral of S over omega from 0 to infinity is the variance"},
      {"variances", "exact over one period L of the realisation: sum of a_k^2/2 (track) and of "
                    "|H(omega_k)|^2 a_k^2/2 (reading), SI units"},
      {"lines", "1-based line numbers in the CSV file, counting comment and header lines"}};
  truth["survey"] = ToJson(spec.survey);
  truth["seed"] = spec.seed;
  Json list = Json::array();
  for (auto& c : channels) list.push_back(std::move(c.truth));
  truth["channels"] = std::move(list);
  if (provenance.is_null()) {
    truth["provenance"] = ToJson(Provenance{.command = "synth", .options = Json{{"seed", spec.seed}}});
  } else {
    truth["provenance"] = provenance;
  }

  EnsureOutputDir(dir);
  std::vector<std::string> written;
  for (std::size_t i = 0; i < spec.channels.size(); ++i) {
    const std::string file = PlanChannel(spec, i).file;
    WriteFileAtomically(dir / file, channels[i].csv);
    written.push_back(file);
  }
  WriteFileAtomically(dir / "truth.json", truth.dump(2) + "\n");
  written.push_back("truth.json");
  // survey.toml last: a folder with a manifest is a complete survey run.
  WriteFileAtomically(dir / "survey.toml", SurveyToml(spec));
  written.push_back("survey.toml");
  return written;
}

}  // namespace trackride::synth
