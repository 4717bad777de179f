#include "ingest/ingest.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <vector>

#include "core/csv.h"
#include "core/error.h"
#include "core/huge_pages.h"
#include "core/physical_ranges.h"
#include "ingest/resample.h"

namespace trackride::ingest {
namespace {

namespace fs = std::filesystem;

// The rows of a channel file, in SI: x as distance in m, y in the instrument's SI unit.
struct Rows {
  std::vector<double> x_m, y;
  CsvColumns csv;  // for line numbers (its value columns are moved out)
};

Rows ReadRows(const Survey& survey, const ChannelSpec& spec, const IngestOptions& options) {
  const std::string file = spec.file_display;
  CsvReadOptions csv_options;
  csv_options.delimiter = spec.delimiter;
  std::vector<std::string> columns{spec.x.column, spec.y.column};
  if (const auto problem = ColumnsProblem(spec)) {
    throw InputError(
        {.file = survey.manifest_display, .line = spec.manifest_line, .field = "channel.y.column"},
        *problem);
  }
  Rows rows;
  rows.csv = ReadCsvColumns(spec.file, file, columns, csv_options);
  rows.x_m = std::move(rows.csv.values[0]);
  rows.y = std::move(rows.csv.values[1]);
  const double x_scale = spec.x.unit.dimension == Dimension::kTime
                             ? spec.x.unit.to_si * MphToMps(*spec.speed_mph)
                             : spec.x.unit.to_si;
  const PlausibilityLimit limit =
      PlausibilityLimitOf(spec.instrument, spec.quantity, survey.info.gauge_m);
  const bool chart = spec.format == ChannelFormat::kChart;
  for (std::size_t r = 0; r < rows.x_m.size(); ++r) {
    auto where = [&](int slot) {
      return InputLocation{.file = file,
                           .line = rows.csv.LineOfRow(r),
                           .column = rows.csv.field_index[slot],
                           .field = "column \"" + columns[slot] + "\""};
    };
    if (IsMissing(rows.x_m[r])) {
      throw InputError(where(0), "expected a distance or time; the x column may not be missing");
    }
    if (chart && IsMissing(rows.y[r])) {
      throw InputError(where(1), "expected a value: a digitised chart point needs both x and y "
                                 "(leave the point out instead)");
    }
    rows.x_m[r] *= x_scale;
    if (!(std::abs(rows.x_m[r]) <= kMaxDistance_m)) {
      throw InputError(where(0), "expected a distance within " + FormatDouble(kMaxDistance_m / 1000) +
                                     " km of the start (no survey is longer), got " + FormatDouble(rows.x_m[r]) +
                                     " m");
    }
    if (IsMissing(rows.y[r])) continue;
    const double v = rows.y[r] * spec.y.unit.to_si;
    if (!(std::abs(v) <= kMaxReadingSi)) {
      throw InputError(where(1), "expected a reading within " + FormatDouble(kMaxReadingSi) + " " +
                                     std::string(SiUnitName(spec.y.unit.dimension)) +
                                     " (beyond any instrument, with or without the magnitude check), got " +
                                     FormatDouble(rows.y[r]) + " " + std::string(spec.y.unit.name));
    }
    if (options.check_magnitudes && std::abs(v) > limit.max_abs_si) {
      throw InputError(where(1), "expected " + std::string(limit.what) + " (no track has more), got " +
                                     FormatDouble(rows.y[r]) + " " + std::string(spec.y.unit.name));
    }
    rows.y[r] = v;
  }
  return rows;
}

// What the resampling did to the chart's spectrum (docs/spectral.md, "Chart resampling"): the
// mean power gain of the linear interpolation, tabulated on 257 frequencies from 0 to the
// grid's Nyquist frequency, which invert divides out. Dividing is exact while the points are
// dense against the grid; with sparser points the interpolation error folded into the band
// grows and dividing overshoots. In the Monte Carlo study of docs/spectral.md the compensated A
// is within 0.5 % of the truth up to a point spacing of 0.6 grid steps, +3 % at 0.7, +5 % at 0.8
// and +14 % at 1, where uncompensated it is 21-26 % low: compensating is always the nearer and
// the safe side, so it is always done, with a note (and ingest's warning) where the overshoot
// this layout's gain predicts (CompensationSize x OvershootShare) reaches 1 %: points on the
// grid are passed exactly and predict none. pchip has no closed-form response and is not
// compensated.
ResamplingResponse ChartResamplingResponse(const LinearResamplingGain& gain, bool pchip, double median_m,
                                           double spacing_m) {
  ResamplingResponse r;
  r.method = pchip ? ResampleMethod::kPchip : ResampleMethod::kLinear;
  r.median_point_spacing_m = median_m;
  if (pchip) {
    r.note = "pchip interpolation has no closed-form response: the spectrum is not compensated for it";
    return r;
  }
  constexpr int kTable = 256;
  const double nyquist = 0.5 / spacing_m;
  for (int i = 0; i <= kTable; ++i) r.frequency_cpm.push_back(nyquist * i / kTable);
  r.power_gain = gain.At(r.frequency_cpm);
  // Rounded to 1e-12: std::cos may differ in the last bit between CPUs (glibc picks an FMA
  // variant at run time), and the artefact's bytes should not.
  for (double& g : r.power_gain) g = std::round(g * 1e12) / 1e12;
  r.compensate = true;
  const double size = CompensationSize(r.power_gain);
  const double overshoot = size * OvershootShare(median_m / spacing_m);
  if (overshoot >= 0.01) {
    const auto percent = [](double v) { return std::to_string(static_cast<int>(std::lround(100 * v))); };
    const auto round4 = [](double v) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.4g", v);
      return std::string(buf);
    };
    const std::string steps = round4(median_m / spacing_m);
    r.note = "the digitised points (median spacing " + round4(median_m) + " m) are " + steps +
             (steps == "1" ? " grid step (" : " grid steps (") + round4(spacing_m) +
             " m) apart: the compensation of the interpolation's attenuation raises a fitted A by about " +
             percent(size) + " %, of which about " + percent(overshoot) +
             " % overshoots (docs/spectral.md); a grid (spacing_m) of at least twice the point spacing avoids it";
  }
  return r;
}

void IngestChart(Rows& rows, const Survey& survey, const ChannelSpec& spec,
                 const IngestOptions& options, IngestedChannel& out) {
  Channel& c = out.channel;
  ChannelReport& report = out.report;
  for (std::size_t i = 1; i < rows.x_m.size(); ++i) {
    if (rows.x_m[i] < rows.x_m[i - 1]) report.was_sorted = false;
  }
  Points p{std::move(rows.x_m), std::move(rows.y)};
  report.duplicates_merged = SortAndMerge(p);
  const double median = MedianSpacing(p.x);
  if (p.x.size() < 2 || !(median > 0)) {
    throw InputError({.file = spec.file_display},
                     "expected a chart of at least 2 distinct points, found " + std::to_string(p.x.size()));
  }
  c.spacing_m = spec.spacing_m ? *spec.spacing_m : DefaultChartSpacing(p);
  const double span = p.x.back() - p.x.front();
  if (span / c.spacing_m > 50.0 * static_cast<double>(p.x.size()) + 1e6) {
    throw InputError({.file = survey.manifest_display, .line = spec.manifest_line, .field = "channel.spacing_m"},
                     "expected a grid comparable to the digitised points (median spacing " +
                         FormatDouble(median) + " m); " + FormatDouble(c.spacing_m) + " m would make " +
                         FormatDouble(std::floor(span / c.spacing_m)) + " samples");
  }
  const double max_hole = (options.max_gap_samples + 1) * c.spacing_m;
  const auto pieces = SplitAtHoles(p.x, max_hole);
  LinearResamplingGain gain;
  bool any_pchip = false;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const auto [begin, end] = pieces[k];
    if (k > 0) {
      const double before = p.x[begin - 1], after = p.x[begin];
      c.gaps.push_back({before, after,
                        static_cast<std::int64_t>(std::ceil((after - before) / c.spacing_m)) - 1, false});
    }
    Points piece{{p.x.begin() + begin, p.x.begin() + end}, {p.y.begin() + begin, p.y.begin() + end}};
    for (std::size_t i = 1; i < piece.x.size(); ++i) {
      const double hole = piece.x[i] - piece.x[i - 1];
      if (hole > 2 * c.spacing_m) {
        const auto missing = static_cast<std::int64_t>(std::ceil(hole / c.spacing_m)) - 1;
        c.gaps.push_back({piece.x[i - 1], piece.x[i], missing, true});
        report.interpolated_samples += missing;
      }
    }
    if (piece.x.size() < 2) {
      // A lone point between two long holes cannot be resampled; it stays a one-sample segment.
      c.segments.push_back({piece.x.front(), {piece.y.front()}});
      continue;
    }
    const bool pchip = options.resample == ResampleMethod::kPchip && piece.x.size() >= 4;
    c.segments.push_back({piece.x.front(), ResampleUniform(piece, c.spacing_m, pchip)});
    if (pchip) {
      any_pchip = true;
    } else {
      gain.Add(piece, c.spacing_m);
    }
  }
  c.resampling = ChartResamplingResponse(gain, any_pchip, median, c.spacing_m);
}

void IngestLogged(Rows& rows, const ChannelSpec& spec, const IngestOptions& options,
                  IngestedChannel& out) {
  Channel& c = out.channel;
  ChannelReport& report = out.report;
  const std::string axis(kSourceAxisNames.Name(c.source_axis));
  const std::size_t n = rows.x_m.size();
  for (std::size_t r = 1; r < n; ++r) {
    if (!(rows.x_m[r] > rows.x_m[r - 1])) {
      throw InputError({.file = spec.file_display,
                        .line = rows.csv.LineOfRow(r),
                        .column = rows.csv.field_index[0],
                        .field = "column \"" + spec.x.column + "\""},
                       "expected a strictly increasing " + axis + " axis in a logged record");
    }
  }
  if (n < 2) {
    throw InputError({.file = spec.file_display}, "expected a logged record of at least 2 rows");
  }
  // Each row's sample index from the median step; every step must be a whole number of
  // sample steps (a jump of k steps means k - 1 rows are missing).
  // The bounds of core/channel.h, checked even with --no-magnitude-check.
  const double rough_step = MedianSpacing(rows.x_m);
  if (!(rough_step >= kMinSpacing_m)) {
    throw InputError({.file = spec.file_display, .column = rows.csv.field_index[0],
                      .field = "column \"" + spec.x.column + "\""},
                     "expected a sample step of at least " + FormatDouble(kMinSpacing_m) + " m, got " +
                         FormatDouble(rough_step) + " m");
  }
  // Memory: only the rows that follow missing rows are listed, and x goes once it is read.
  struct Jump {
    std::size_t row;           // the first row after the missing ones
    std::int64_t missing_rows;
  };
  std::vector<Jump> jumps;
  std::int64_t last_index = 0;  // the last row's sample index
  for (std::size_t r = 1; r < n; ++r) {
    const double steps = (rows.x_m[r] - rows.x_m[r - 1]) / rough_step;
    const double whole = std::round(steps);
    if (whole < 1 || std::abs(steps - whole) > 0.1) {
      throw InputError({.file = spec.file_display,
                        .line = rows.csv.LineOfRow(r),
                        .column = rows.csv.field_index[0],
                        .field = "column \"" + spec.x.column + "\""},
                       "expected uniform samples: this step is " + FormatDouble(std::round(steps * 1000) / 1000) +
                           " times the record's sample step (a whole number, within 0.1, is "
                           "expected of a logged record; digitised points belong in format = \"chart\")");
    }
    if (whole > 1) jumps.push_back({r, static_cast<std::int64_t>(whole) - 1});
    last_index += static_cast<std::int64_t>(whole);
  }
  // The step over the whole record is exact to rounding, unlike a single difference.
  const double step = (rows.x_m[n - 1] - rows.x_m[0]) / static_cast<double>(last_index);
  const double x0 = rows.x_m[0];
  std::vector<double>().swap(rows.x_m);
  c.spacing_m = step;
  for (double v : rows.y) report.missing_values += IsMissing(v) ? 1 : 0;

  // A block is a run of rows whose missing rows are few enough to interpolate: rows.y itself
  // where no row is missing inside it, else a copy with the missing rows as NaN.
  auto x_at = [&](std::int64_t i) { return x0 + static_cast<double>(i) * step; };
  std::size_t next_jump = 0;
  std::int64_t row_index = 0;  // the sample index of the row `first`
  for (std::size_t first = 0; first < n;) {
    std::size_t end = n;  // one past the block's last row
    std::size_t j = next_jump;
    for (; j < jumps.size(); ++j) {
      if (jumps[j].missing_rows > options.max_gap_samples) {
        end = jumps[j].row;
        break;
      }
    }
    const std::span<const double> rows_y(rows.y.data() + first, end - first);
    std::vector<double> filled;
    if (j > next_jump) {  // rows missing inside the block
      std::int64_t samples = static_cast<std::int64_t>(end - first);
      for (std::size_t k = next_jump; k < j; ++k) samples += jumps[k].missing_rows;
      filled.reserve(static_cast<std::size_t>(samples));
      AdviseHugePages(filled);
      std::size_t r = first;
      for (std::size_t k = next_jump; k < j; ++k) {
        filled.insert(filled.end(), rows.y.begin() + static_cast<std::ptrdiff_t>(r),
                      rows.y.begin() + static_cast<std::ptrdiff_t>(jumps[k].row));
        filled.insert(filled.end(), static_cast<std::size_t>(jumps[k].missing_rows), kMissing);
        r = jumps[k].row;
      }
      filled.insert(filled.end(), rows.y.begin() + static_cast<std::ptrdiff_t>(r),
                    rows.y.begin() + static_cast<std::ptrdiff_t>(end));
    }
    FilledSeries f = FillAndSplit(j > next_jump ? std::span<const double>(filled) : rows_y, x_at(row_index), step,
                                  options.max_gap_samples, c.gaps);
    report.interpolated_samples += f.interpolated;
    report.trimmed_samples += f.trimmed;
    for (Segment& seg : f.segments) c.segments.push_back(std::move(seg));
    row_index += static_cast<std::int64_t>(end - first) - 1;
    for (std::size_t k = next_jump; k < j; ++k) row_index += jumps[k].missing_rows;
    if (end == n) break;
    // The long run of missing rows before `end`: a gap that is not filled.
    const std::int64_t missing_rows = jumps[j].missing_rows;
    c.gaps.push_back({x_at(row_index + 1), x_at(row_index + missing_rows), missing_rows, false});
    row_index += missing_rows + 1;
    first = end;
    next_jump = j + 1;
  }
  std::sort(c.gaps.begin(), c.gaps.end(), [](const Gap& a, const Gap& b) { return a.start_m < b.start_m; });
  if (c.segments.empty()) {
    throw InputError({.file = spec.file_display, .field = "column \"" + spec.y.column + "\""},
                     "expected at least one value; every value of the record is missing");
  }
}

}  // namespace

void IngestOptions::Validate() const {
  if (max_gap_samples < 0 || max_gap_samples > 1000) {
    throw ValueError("max_gap_samples", "expected 0 to 1000 samples, got " + std::to_string(max_gap_samples));
  }
  if (min_points < 8) {
    throw ValueError("min_points", "expected at least 8 points, got " + std::to_string(min_points));
  }
}

Json IngestOptions::ToJson() const {
  Json j{{"resample", std::string(kResampleMethodNames.Name(resample))},
         {"max_gap_samples", max_gap_samples},
         {"min_points", min_points},
         {"check_magnitudes", check_magnitudes}};
  // Absent for CSV, so that a CSV form's JSON is the bytes it was before HDF5 was the default.
  if (data_format != DataFormat::kCsv) j["data_format"] = std::string(DataFormatName(data_format));
  return j;
}

Json ChannelReport::ToJson() const {
  return Json{{"rows_read", rows_read},
              {"was_sorted", was_sorted},
              {"duplicates_merged", duplicates_merged},
              {"missing_values", missing_values},
              {"interpolated_samples", interpolated_samples},
              {"trimmed_samples", trimmed_samples},
              {"segments_below_min_points", short_segments}};
}

IngestedChannel IngestChannel(const Survey& survey, const ChannelSpec& spec,
                              const IngestOptions& options) {
  IngestedChannel out;
  Channel& c = out.channel;
  c.name = spec.name;
  c.quantity = spec.quantity;
  c.instrument = spec.instrument;
  c.format = spec.format;
  c.source_axis =
      spec.x.unit.dimension == Dimension::kTime ? SourceAxis::kTime : SourceAxis::kDistance;
  c.half_base_m = spec.half_base_m;
  if (spec.speed_mph) c.speed_mps = MphToMps(*spec.speed_mph);

  Rows rows = ReadRows(survey, spec, options);
  out.input = {spec.file_relative, rows.csv.sha256};
  out.report.rows_read = static_cast<std::int64_t>(rows.x_m.size());
  if (spec.format == ChannelFormat::kChart) {
    IngestChart(rows, survey, spec, options, out);
  } else {
    IngestLogged(rows, spec, options, out);
  }

  std::size_t longest = 0;
  for (std::size_t k = 0; k < c.segments.size(); ++k) {
    longest = std::max(longest, c.segments[k].values.size());
    if (c.segments[k].values.size() < static_cast<std::size_t>(options.min_points)) {
      out.report.short_segments.push_back(k);
    }
  }
  if (longest < static_cast<std::size_t>(options.min_points)) {
    // The file is too short for the option's threshold: the command names the option.
    throw InputError({.file = spec.file_display, .field = "min_points", .quantity = true},
                     "expected at least " + std::to_string(options.min_points) +
                         " samples in a segment for a spectrum estimate; the longest has " +
                         std::to_string(longest) + " at " + FormatDouble(c.spacing_m) + " m spacing");
  }
  return out;
}

IngestResult IngestSurvey(const fs::path& path, const IngestOptions& options) {
  options.Validate();
  IngestResult result;
  result.survey = ReadManifest(path);
  result.manifest_sha256 = Sha256File(result.survey.manifest);
  for (const ChannelSpec& spec : result.survey.channels) {
    result.channels.push_back(IngestChannel(result.survey, spec, options));
  }
  return result;
}

std::vector<std::string> WriteIngestOutput(const IngestResult& result, const IngestOptions& options,
                                           const fs::path& out_dir, const std::string& write_id) {
  std::error_code ec;
  if (fs::weakly_canonical(out_dir, ec) == fs::weakly_canonical(result.survey.dir, ec)) {
    throw ValueError("out_dir", "expected a folder other than the survey folder " + result.survey.dir.string() +
                                    " (its data files could be overwritten)");
  }
  EnsureOutputDir(out_dir);
  // Channel names map to file stems; two names with the same stem would overwrite each other.
  std::vector<std::string> stems;
  for (const IngestedChannel& ch : result.channels) {
    if (const auto problem = FileStemProblem(ch.channel.name, stems)) {
      throw InputError({.file = result.survey.manifest_display, .field = "channel.name"}, *problem);
    }
    stems.push_back(SafeFileStem(ch.channel.name));
  }
  const InputFile manifest{"survey.toml", result.manifest_sha256};
  std::vector<std::string> items;
  Provenance index_provenance{"ingest", options.ToJson(), {manifest}};
  for (const IngestedChannel& ch : result.channels) {
    const auto spec = std::find_if(result.survey.channels.begin(), result.survey.channels.end(),
                                   [&](const ChannelSpec& s) { return s.name == ch.channel.name; });
    Json opts = options.ToJson();
    opts["manifest_channel"] = spec->as_written;
    ChannelArtefact a{result.survey.info, ch.channel, ch.report.ToJson(),
                      ToJson(Provenance{"ingest", opts, {manifest, ch.input}}), write_id};
    items.push_back(WriteChannelArtefact(out_dir, a, options.data_format) + ".json");
    index_provenance.inputs.push_back(ch.input);
  }
  WriteStageIndex(out_dir, {"ingest", result.survey.info, items, ToJson(index_provenance), write_id});
  return items;
}

}  // namespace trackride::ingest
