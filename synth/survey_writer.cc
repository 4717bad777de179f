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

std::string TomlString(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

// A TOML float: FormatDouble's shortest text, with ".0" added where it would read as an integer.
std::string TomlFloat(double v) {
  std::string s = FormatDouble(v);
  if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
  return s;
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

ChannelOutput MakeChannel(const SurveySpec& spec, std::size_t index) {
  const ChannelSpec& c = spec.channels[index];
  const ChannelPlan p = PlanChannel(spec, index);
  const Irregularity irregularity(p.irregularity);
  const double x_to_si = FindUnit(p.x_units)->to_si;
  const double y_to_si = FindUnit(p.y_units)->to_si;
  const bool chart = c.format == "chart";
  std::mt19937_64 engine(p.record_seed);

  ChannelOutput out;
  out.csv = CsvHeader(spec, c, p, chart);
  const std::int64_t first_data_line = kCommentLines + 2;
  std::int64_t line = first_data_line;

  auto reading = [&](double si) {  // the value written: in y_units, with noise, rounded
    double y = si / y_to_si;
    if (c.reading_noise > 0) y += c.reading_noise * StandardNormal(engine);
    return RoundTo(y, c.y_resolution);
  };
  auto append_row = [&](double x_file, const double* y_file) {
    AppendDouble(out.csv, x_file);
    out.csv += ',';
    if (y_file != nullptr) AppendDouble(out.csv, *y_file);
    out.csv += '\n';
    ++line;
  };

  std::vector<double> x_m, values, track;
  Json record = Json::object();
  if (chart) {
    // Digitised points: mean spacing point_spacing_m, each step jittered uniformly by
    // +-jitter of it, from 0 to length_m.
    for (double x = 0; x <= c.length_m;) {
      x_m.push_back(x);
      x += c.point_spacing_m * (1 + c.jitter * (2 * UniformHalfOpen(engine) - 1));
    }
    for (double& x : x_m) x = RoundTo(x / x_to_si, c.x_resolution) * x_to_si;
    values = irregularity.Measure(p.geometry, x_m);
    track = irregularity.Value(x_m);
    const std::size_t n = x_m.size();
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
      const double x_file = x_m[k] / x_to_si;
      const double y = reading(values[k]);
      const std::int64_t first = line;
      append_row(x_file, &y);
      if (dups.contains(k)) {  // the digitiser clicked the point twice: same x, a second reading
        const double y2 = reading(values[k]);
        dup_json.push_back(Json{{"x", x_file}, {"lines", Json::array({first, line})}});
        append_row(x_file, &y2);
      }
    };
    std::size_t next_run = 0;
    for (std::size_t k = 0; k < n;) {
      if (next_run < runs.size() && runs[next_run] == k) {  // a short run written backwards
        const std::int64_t first = line;
        for (std::size_t j = k + run_length; j-- > k;) emit(j);
        run_json.push_back(Json{{"x_min", x_m[k] / x_to_si},
                                {"x_max", x_m[k + run_length - 1] / x_to_si},
                                {"lines", Json::array({first, line - 1})}});
        k += run_length;
        ++next_run;
      } else {
        emit(k);
        ++k;
      }
    }
    record["points"] = n;
    record["rows"] = line - first_data_line;
    record["point_spacing_m"] = c.point_spacing_m;
    record["jitter"] = c.jitter;
    record["grid_spacing_m"] = c.grid_spacing_m;
    record["duplicated_points"] = dup_json;
    record["reversed_runs"] = run_json;
  } else {
    const std::size_t n = p.samples;
    const auto period_samples =
        static_cast<std::size_t>(std::llround(p.irregularity.period_m / p.step_m));
    values = irregularity.MeasureOnGrid(p.geometry, p.step_m, period_samples);
    values.resize(n);
    InstrumentGeometry direct;
    track = irregularity.MeasureOnGrid(direct, p.step_m, period_samples);
    track.resize(n);
    const auto run_length = static_cast<std::size_t>(c.missing_run_samples);
    const std::vector<std::size_t> runs = PickRuns(engine, 2, n - 2, c.missing_runs, run_length, {});
    std::set<std::size_t> missing;
    Json run_json = Json::array();
    for (std::size_t s : runs) {
      for (std::size_t k = s; k < s + run_length; ++k) missing.insert(k);
      const auto first = first_data_line + static_cast<std::int64_t>(s);
      run_json.push_back(Json{{"x_start", static_cast<double>(s) * c.sample_step},
                              {"x_end", static_cast<double>(s + run_length - 1) * c.sample_step},
                              {"distance_start_m", static_cast<double>(s) * p.step_m},
                              {"distance_end_m", static_cast<double>(s + run_length - 1) * p.step_m},
                              {"samples", run_length},
                              {"lines", Json::array({first, first + static_cast<std::int64_t>(run_length) - 1})}});
    }
    for (std::size_t k = 0; k < n; ++k) {
      x_m.push_back(static_cast<double>(k) * p.step_m);
      const double x_file = static_cast<double>(k) * c.sample_step;
      if (missing.contains(k)) {
        append_row(x_file, nullptr);
      } else {
        const double y = reading(values[k]);
        append_row(x_file, &y);
      }
    }
    record["samples"] = n;
    record["rows"] = n;
    record["sample_step"] = c.sample_step;
    record["sample_step_units"] = p.x_units;
    record["step_m"] = p.step_m;
    record["missing_runs"] = run_json;
  }

  const Summary reading_summary = Summarise(values);
  // What ingest would refuse as impossible for a track is not written.
  const double limit =
      PlausibilityLimitOf(c.instrument, c.quantity, spec.survey.gauge_m).max_abs_si;
  if (reading_summary.max_abs > limit) {
    throw OptionError("channel[" + std::to_string(index + 1) + "].a",
                      "the reading reaches " + FormatDouble(reading_summary.max_abs) + " " +
                          std::string(SiUnitName(MeasuredDimension(c.instrument))) +
                          ", beyond what a track can show (" + FormatDouble(limit) +
                          "); expected a smaller A or a narrower band");
  }
  const std::string si_unit(SiUnitName(MeasuredDimension(c.instrument)));
  Json geometry = Json::object();
  if (NeedsHalfBase(c.instrument)) geometry["half_base_m"] = p.geometry.half_base_m;
  if (c.instrument == Instrument::kTilt) geometry["gauge_m"] = p.geometry.gauge_m;
  if (c.instrument == Instrument::kAxleAccelerometer) {
    geometry["speed_mps"] = p.geometry.speed_mps;
    geometry["axle_follows_rail"] = true;  // z''(t) = V^2 u''(x): no resilience or suspension
  }
  if (c.speed_mph > 0) geometry["speed_mph"] = c.speed_mph;
  const auto& omega = irregularity.frequencies_cpm();

  Json t;
  t["name"] = c.name;
  t["file"] = p.file;
  t["quantity"] = QuantityName(c.quantity);
  t["instrument"] = InstrumentName(c.instrument);
  t["format"] = c.format;
  t["source_axis"] = c.by_time ? "time" : "distance";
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
  t["geometry"] = geometry;
  t["track_variance_m2"] = irregularity.Variance();
  t["reading_variance"] = irregularity.MeasuredVariance(p.geometry);
  t["reading_units"] = si_unit;
  t["reading_variance_units"] = si_unit + "^2";
  const Summary track_summary = Summarise(track);
  record["x_column"] = p.x_column;
  record["x_units"] = p.x_units;
  record["y_column"] = p.y_column;
  record["y_units"] = p.y_units;
  record["length_m"] = x_m.empty() ? 0.0 : x_m.back() - x_m.front();
  record["track_rms_m"] = track_summary.rms;
  record["reading_rms"] = reading_summary.rms;
  record["reading_max_abs"] = reading_summary.max_abs;
  record["first_data_line"] = first_data_line;
  t["record"] = record;
  t["noise"] = Json{{"sigma", c.reading_noise},
                    {"units", p.y_units},
                    {"sigma_si", c.reading_noise * y_to_si},
                    {"distribution", "gaussian, independent per written value"},
                    {"x_resolution", c.x_resolution},
                    {"y_resolution", c.y_resolution}};
  out.truth = std::move(t);
  return out;
}

std::string SurveyToml(const SurveySpec& spec) {
  const SurveyInfo& s = spec.survey;
  std::string out = "# Survey run written by trackride synth (seed " + std::to_string(spec.seed) +
                    "); truth.json holds the spectra behind it.\n";
  out += "[survey]\n";
  out += "colliery = " + TomlString(s.colliery) + "\n";
  out += "road = " + TomlString(s.road) + "\n";
  out += "date = " + s.date + "\n";
  out += "gauge_m = " + TomlFloat(s.gauge_m) + "\n";
  if (!s.bed.empty()) out += "bed = " + TomlString(s.bed) + "\n";
  for (std::size_t i = 0; i < spec.channels.size(); ++i) {
    const ChannelSpec& c = spec.channels[i];
    const ChannelPlan p = PlanChannel(spec, i);
    out += "\n[[channel]]\n";
    out += "name = " + TomlString(c.name) + "\n";
    out += "file = " + TomlString(p.file) + "\n";
    out += "quantity = " + TomlString(std::string(QuantityName(c.quantity))) + "\n";
    out += "instrument = " + TomlString(std::string(InstrumentName(c.instrument))) + "\n";
    out += "format = " + TomlString(c.format) + "\n";
    out += "x = { column = " + TomlString(p.x_column) + ", units = " + TomlString(p.x_units) + " }\n";
    out += "y = { column = " + TomlString(p.y_column) + ", units = " + TomlString(p.y_units) + " }\n";
    if (NeedsHalfBase(c.instrument)) out += "half_base_m = " + TomlFloat(c.half_base_m) + "\n";
    if (c.format == "chart") out += "spacing_m = " + TomlFloat(c.grid_spacing_m) + "\n";
    if (c.by_time || c.instrument == Instrument::kAxleAccelerometer) {
      out += "speed_mph = " + TomlFloat(c.speed_mph) + "\n";
    }
  }
  return out;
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
