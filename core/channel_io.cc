#include "core/channel_io.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/csv.h"
#include "core/error.h"
#include "core/huge_pages.h"
#include "core/physical_ranges.h"

namespace trackride {
namespace {

constexpr const char* kChannelArtefact = "trackride.channel";
constexpr const char* kStageIndexArtefact = "trackride.stage_index";

// Checks `format_version` of the artefact `j` read from `file`.
void CheckFormatVersion(const Json& j, const std::string& file) {
  if (JsonCount(j, "format_version", file) != static_cast<std::uint64_t>(kChannelFormatVersion)) {
    throw InputError({.file = file, .field = "format_version"},
                     "expected " + std::to_string(kChannelFormatVersion) +
                         " (a folder written by another trackride version: run its stage again)");
  }
}

}  // namespace

double ResamplingResponse::PowerGainAt(double f_cpm) const {
  const std::size_t n = frequency_cpm.size();
  if (n < 2 || power_gain.size() != n) return 1.0;
  // The table ends at the grid's Nyquist frequency; the psd's top bin n/2 * 1/(n dx) can land an
  // ulp above it. Anything further outside is a table that does not cover its own grid.
  const double tol = 1e-9 * frequency_cpm.back();
  if (!(f_cpm >= frequency_cpm.front() - tol) || !(f_cpm <= frequency_cpm.back() + tol)) {
    throw std::out_of_range("ResamplingResponse::PowerGainAt: " + FormatDouble(f_cpm) +
                            " cycles/m lies outside the table");
  }
  f_cpm = std::clamp(f_cpm, frequency_cpm.front(), frequency_cpm.back());
  const double step = (frequency_cpm.back() - frequency_cpm.front()) / static_cast<double>(n - 1);
  const double u = (f_cpm - frequency_cpm.front()) / step;
  const std::size_t i = std::min(static_cast<std::size_t>(u), n - 2);
  const double w = u - static_cast<double>(i);
  return (1 - w) * power_gain[i] + w * power_gain[i + 1];
}

std::size_t Channel::total_samples() const {
  std::size_t n = 0;
  for (const Segment& s : segments) n += s.values.size();
  return n;
}

Json ToJson(const SurveyInfo& s) {
  Json j{{"colliery", s.colliery}, {"road", s.road}, {"date", s.date}, {"gauge_m", s.gauge_m}};
  if (!s.bed.empty()) j["bed"] = s.bed;
  if (!s.vehicles.empty()) j["vehicles"] = s.vehicles;
  return j;
}

SurveyInfo SurveyInfoFromJson(const Json& j, const std::string& file) {
  SurveyInfo s;
  s.colliery = JsonMember<std::string>(j, "colliery", file);
  s.road = JsonMember<std::string>(j, "road", file);
  s.date = JsonMember<std::string>(j, "date", file);
  s.gauge_m = JsonNumber(j, "gauge_m", file, "survey.", kTrackGauge_m.min, kTrackGauge_m.max,
                         "a track gauge in m");
  if (j.contains("bed")) s.bed = JsonMember<std::string>(j, "bed", file);
  if (j.contains("vehicles")) s.vehicles = JsonMember<std::vector<std::string>>(j, "vehicles", file, "survey.");
  return s;
}

namespace {

// The per-row table of a channel, "distance_m,<value column>,segment", as CSV text; its SHA-256.
std::string WriteChannelCsv(const std::filesystem::path& path, const Channel& c) {
  // Written as it is formatted: a record's text is several times its doubles.
  StreamedFile csv(path);
  csv.Append("distance_m," + c.value_column() + ",segment\n");
  for (std::size_t k = 0; k < c.segments.size(); ++k) {
    const Segment& s = c.segments[k];
    const std::string seg = "," + std::to_string(k) + "\n";
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      AppendDouble(csv.text(), s.start_m + static_cast<double>(i) * c.spacing_m);
      csv.text() += ',';
      AppendDouble(csv.text(), s.values[i]);
      csv.Append(seg);
    }
  }
  return csv.Finish();
}

// The same table as HDF5 datasets; the values are written from the segments themselves, the
// distances and segment indices a block at a time, so memory stays at the record's.
std::string WriteChannelHdf5(const std::filesystem::path& path, const Channel& c) {
  Hdf5TableWriter h5(path, c.total_samples());
  const std::size_t distance = h5.AddColumn("distance_m", "m");
  const std::size_t value =
      h5.AddColumn(c.value_column(), std::string(SiUnitName(c.value_dimension())));
  const std::size_t segment = h5.AddColumn("segment", "1", Hdf5Type::kUint32);
  constexpr std::size_t kBlock = 1 << 16;
  std::vector<double> block;
  std::uint64_t row = 0;
  for (std::size_t k = 0; k < c.segments.size(); ++k) {
    const Segment& s = c.segments[k];
    h5.Write(value, row, s.values);
    for (std::size_t i = 0; i < s.values.size(); i += kBlock) {
      const std::size_t n = std::min(kBlock, s.values.size() - i);
      block.resize(n);
      for (std::size_t j = 0; j < n; ++j)
        block[j] = s.start_m + static_cast<double>(i + j) * c.spacing_m;
      h5.Write(distance, row + i, block);
      block.assign(n, static_cast<double>(k));
      h5.Write(segment, row + i, block);
    }
    row += s.values.size();
  }
  return h5.Finish();
}

// The HDF5 form of a channel's rows, read straight into its segments a block at a time, each
// value checked as it comes: memory stays at the record's values. The segment dataset is checked
// for its shape and unit but its indices are not read: the file's hash, checked first, ties it to
// this JSON, whose segments[] its writer wrote them from (they are there for other tools).
void ReadChannelHdf5(const Json& j, const std::filesystem::path& json_path,
                     const DataFileName& data, std::uint64_t samples,
                     const std::vector<std::uint64_t>& seg_samples, Channel& c) {
  const std::string file = json_path.string();
  std::uint64_t listed = 0;
  for (const std::uint64_t n : seg_samples) {
    if (n > samples - listed) {
      throw InputError(
          {.file = file, .field = "segments.samples"},
          "expected segments of " + std::to_string(samples) + " samples in all (samples)");
    }
    listed += n;
  }
  if (listed != samples) {
    throw InputError({.file = file, .field = "segments.samples"},
                     "expected segments of " + std::to_string(samples) +
                         " samples in all (samples), found " + std::to_string(listed));
  }
  const std::filesystem::path path =
      FileInFolder(json_path.parent_path(), data.name, file, data.name_field);
  const std::string display = path.string();
  Hdf5TableReader h5(path, display, JsonMember<std::string>(j, data.hash_field.c_str(), file), file,
                     data.hash_field);
  const std::string value_column = c.value_column();
  const std::size_t value =
      h5.Column(value_column, std::string(SiUnitName(c.value_dimension())), samples);
  h5.Column("segment", "1", samples, Hdf5Type::kUint32);
  // Through a block that stays in cache, so that the segment's memory is written once (a
  // resize would first fill it with zeros).
  constexpr std::size_t kBlock = 1 << 15;
  std::vector<double> block(kBlock);
  std::uint64_t row = 0;
  for (std::size_t k = 0; k < c.segments.size(); ++k) {
    std::vector<double>& values = c.segments[k].values;
    values.reserve(seg_samples[k]);  // the dataset has these rows: checked against samples above
    AdviseHugePages(values);
    for (std::uint64_t i = 0; i < seg_samples[k]; i += kBlock) {
      const std::span<double> part(block.data(),
                                   std::min<std::uint64_t>(kBlock, seg_samples[k] - i));
      h5.Read(value, row + i, part);
      for (std::size_t b = 0; b < part.size(); ++b) {
        if (!(std::abs(part[b]) <= kMaxReadingSi)) {
          throw InputError(
              {.file = display, .field = value_column + "[" + std::to_string(row + i + b) + "]"},
              "expected a value within " + FormatDouble(kMaxReadingSi) + " (SI), got " +
                  FormatDouble(part[b]));
        }
      }
      values.insert(values.end(), part.begin(), part.end());
    }
    row += seg_samples[k];
  }
}

}  // namespace

std::string WriteChannelArtefact(const std::filesystem::path& dir, const ChannelArtefact& a,
                                 DataFormat format) {
  const Channel& c = a.channel;
  const std::string stem = SafeFileStem(c.name);
  const bool hdf5 = format == DataFormat::kHdf5;
  const std::string data_name = stem + (hdf5 ? ".h5" : ".csv");
  Json segments = Json::array();
  for (std::size_t k = 0; k < c.segments.size(); ++k) {
    const Segment& s = c.segments[k];
    segments.push_back({{"index", k},
                        {"start_m", s.start_m},
                        {"samples", s.values.size()},
                        {"length_m", static_cast<double>(s.values.size()) * c.spacing_m}});
  }
  Json gaps = Json::array();
  for (const Gap& g : c.gaps) {
    gaps.push_back({{"start_m", g.start_m},
                    {"end_m", g.end_m},
                    {"samples", g.samples},
                    {"interpolated", g.interpolated}});
  }
  const std::string data_sha256 =
      hdf5 ? WriteChannelHdf5(dir / data_name, c) : WriteChannelCsv(dir / data_name, c);
  const std::string name_field(DataFormatName(format));
  Json j{{"artefact", kChannelArtefact},
         {"format_version", kChannelFormatVersion},
         {"write_id", a.write_id},
         {"survey", ToJson(a.survey)},
         {"channel", ChannelBlockToJson(c, ChannelBlockIn::kChannelArtefact)},
         {name_field, data_name},
         {name_field + "_sha256", data_sha256},
         {"samples", c.total_samples()},
         {"segments", segments},
         {"gaps", gaps},
         {"report", a.report.is_null() ? Json::object() : a.report},
         {"provenance", a.provenance}};
  WriteFile(dir / (stem + ".json"), j.dump(2) + "\n");
  return stem;
}

ChannelArtefact ReadChannelArtefact(const std::filesystem::path& json_path) {
  const std::string file = json_path.string();
  const Json j = ReadJsonFile(json_path);
  if (!j.is_object() || j.value("artefact", "") != kChannelArtefact) {
    throw InputError({.file = file, .field = "artefact"},
                     std::string("expected \"") + kChannelArtefact + "\" (is this an ingest output?)");
  }
  CheckFormatVersion(j, file);
  ChannelArtefact a;
  a.write_id = JsonMember<std::string>(j, "write_id", file);
  a.survey = SurveyInfoFromJson(JsonMember<Json>(j, "survey", file), file);
  a.channel = ChannelBlockFromJson(JsonMember<Json>(j, "channel", file), file,
                                   ChannelBlockIn::kChannelArtefact);
  Channel& c = a.channel;
  for (const Json& g : JsonMember<Json>(j, "gaps", file)) {
    c.gaps.push_back({JsonNumber(g, "start_m", file, "gaps.", -kMaxDistance_m, kMaxDistance_m, "a distance in m"),
                      JsonNumber(g, "end_m", file, "gaps.", -kMaxDistance_m, kMaxDistance_m, "a distance in m"),
                      static_cast<std::int64_t>(JsonCount(g, "samples", file, "gaps.")),
                      JsonMember<bool>(g, "interpolated", file)});
  }
  a.report = j.value("report", Json::object());
  a.provenance = j.value("provenance", Json::object());

  // The counts the JSON states are checked against the data file's rows; memory is sized by
  // the rows.
  const std::uint64_t samples = JsonCount(j, "samples", file);
  const Json segs = JsonMember<Json>(j, "segments", file);
  if (!segs.is_array()) throw InputError({.file = file, .field = "segments"}, "expected an array");
  std::vector<std::uint64_t> seg_samples;
  for (const Json& seg : segs) seg_samples.push_back(JsonCount(seg, "samples", file, "segments."));
  const DataFileName data_name = DataFileOf(j, file);
  if (data_name.format == DataFormat::kHdf5) {
    c.segments.resize(segs.size());
    for (std::size_t k = 0; k < segs.size(); ++k) {
      c.segments[k].start_m = JsonNumber(segs[k], "start_m", file, "segments.", -kMaxDistance_m,
                                         kMaxDistance_m, "a distance in m");
    }
    ReadChannelHdf5(j, json_path, data_name, samples, seg_samples, c);
    a.data_file = {data_name.name, JsonMember<std::string>(j, data_name.hash_field.c_str(), file)};
    return a;
  }
  ArtefactRows data = ReadArtefactRows(j, json_path, {c.value_column(), "segment"},
                                       {std::string(SiUnitName(c.value_dimension())), "1"},
                                       {Hdf5Type::kFloat64, Hdf5Type::kUint32}, samples);
  CsvColumns& cols = data.columns;
  const std::string data_file = data.path.string();
  if (cols.rows() != samples) {
    throw InputError({.file = file, .field = "samples"},
                     "expected the " + std::to_string(cols.rows()) + " rows of " +
                         data.path.filename().string() + ", found " + std::to_string(samples));
  }
  c.segments.resize(segs.size());
  // One segment (a logged record without gaps) takes the value column itself: no copy.
  const bool one_segment = segs.size() == 1;
  for (std::size_t k = 0; k < segs.size(); ++k) {
    c.segments[k].start_m = JsonNumber(segs[k], "start_m", file, "segments.", -kMaxDistance_m,
                                       kMaxDistance_m, "a distance in m");
    if (!one_segment) c.segments[k].values.reserve(std::min<std::uint64_t>(seg_samples[k], cols.rows()));
  }
  for (std::size_t r = 0; r < cols.rows(); ++r) {
    const double seg = cols.values[1][r];
    const double v = cols.values[0][r];
    if (IsMissing(v) || IsMissing(seg) || seg < 0 || seg >= static_cast<double>(segs.size()) ||
        seg != std::floor(seg)) {
      throw InputError(data.At(0, r, false),
                       "expected a value and a segment index listed in " + file);
    }
    if (!(std::abs(v) <= kMaxReadingSi)) {
      throw InputError(data.At(0, r), "expected a value within " + FormatDouble(kMaxReadingSi) +
                                          " (SI), got " + FormatDouble(v));
    }
    if (!one_segment) c.segments[static_cast<std::size_t>(seg)].values.push_back(v);
  }
  if (one_segment) c.segments[0].values = std::move(cols.values[0]);
  for (std::size_t k = 0; k < segs.size(); ++k) {
    if (c.segments[k].values.size() != seg_samples[k]) {
      throw InputError({.file = data_file, .field = "segment " + std::to_string(k)},
                       "expected as many samples as " + file + " lists");
    }
  }
  data.CheckHash(file);
  a.data_file = {data.data.name, data.written_sha256};
  return a;
}

DataFileName DataFileOf(const Json& j, const std::string& file) {
  if (j.contains("hdf5") && j.contains("csv")) {
    throw InputError({.file = file, .field = "hdf5"},
                     "expected one data file, hdf5 or csv, not both");
  }
  // Without either, the message a JSON without its "csv" always had.
  const DataFormat format = j.contains("hdf5") ? DataFormat::kHdf5 : DataFormat::kCsv;
  const std::string field(DataFormatName(format));
  return {format, JsonMember<std::string>(j, field.c_str(), file), field, field + "_sha256"};
}

InputLocation ArtefactRows::At(std::size_t c, std::size_t r, bool with_field) const {
  if (data.format == DataFormat::kHdf5) {
    return {.file = path.string(), .field = columns.names[c] + "[" + std::to_string(r) + "]"};
  }
  if (!with_field) return {.file = path.string(), .line = columns.LineOfRow(r)};
  return {.file = path.string(),
          .line = columns.LineOfRow(r),
          .column = columns.field_index[c],
          .field = columns.names[c]};
}

void ArtefactRows::CheckHash(const std::string& json_file) const {
  if (data.format == DataFormat::kCsv)
    CheckCsvHash(columns.sha256, written_sha256, json_file, data.name);
}

ArtefactRows ReadArtefactRows(const Json& j, const std::filesystem::path& json_path,
                              const std::vector<std::string>& names,
                              const std::vector<std::string>& units,
                              const std::vector<Hdf5Type>& types, std::uint64_t rows) {
  const std::string file = json_path.string();
  ArtefactRows r;
  r.data = DataFileOf(j, file);
  r.path = FileInFolder(json_path.parent_path(), r.data.name, file, r.data.name_field);
  r.written_sha256 = JsonMember<std::string>(j, r.data.hash_field.c_str(), file);
  if (r.data.format == DataFormat::kCsv) {
    r.columns = ReadCsvColumns(r.path, r.path.string(), names);
    return r;
  }
  r.columns.names = names;
  r.columns.values = ReadHdf5Columns(r.path, r.path.string(), r.written_sha256, file,
                                     r.data.hash_field, names, units, types, rows);
  return r;
}

void WriteStageIndex(const std::filesystem::path& dir, const StageIndex& index) {
  Json j{{"artefact", kStageIndexArtefact},
         {"format_version", kChannelFormatVersion},
         {"write_id", index.write_id},
         {"stage", index.stage},
         {"survey", ToJson(index.survey)},
         {"items", index.items},
         {"provenance", index.provenance}};
  WriteFile(dir / "index.json", j.dump(2) + "\n");
}

StageIndex ReadStageIndex(const std::filesystem::path& dir, const std::string& expected_stage) {
  const std::filesystem::path path = dir / "index.json";
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError({.file = dir.string()},
                     "expected a stage output folder with an index.json" +
                         (expected_stage.empty() ? std::string() : " (from trackride " + expected_stage + ")"));
  }
  const Json j = ReadJsonFile(path);
  if (!j.is_object() || j.value("artefact", "") != kStageIndexArtefact) {
    throw InputError({.file = file, .field = "artefact"},
                     std::string("expected \"") + kStageIndexArtefact + "\" (is this a trackride output folder?)");
  }
  CheckFormatVersion(j, file);
  StageIndex index;
  index.stage = JsonMember<std::string>(j, "stage", file);
  if (!expected_stage.empty() && index.stage != expected_stage) {
    throw InputError({.file = file, .field = "stage"},
                     "expected output of trackride " + expected_stage + ", found " + index.stage);
  }
  index.write_id = JsonMember<std::string>(j, "write_id", file);
  index.survey = SurveyInfoFromJson(JsonMember<Json>(j, "survey", file), file);
  index.items = JsonMember<std::vector<std::string>>(j, "items", file);
  for (std::size_t i = 0; i < index.items.size(); ++i) {
    FileInFolder(dir, index.items[i], file, "items");
    if (std::find(index.items.begin(), index.items.begin() + static_cast<std::ptrdiff_t>(i), index.items[i]) !=
        index.items.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw InputError({.file = file, .field = "items"}, "expected distinct items; \"" + index.items[i] + "\" is listed twice");
    }
  }
  index.provenance = j.value("provenance", Json::object());
  return index;
}

void CheckSameWrite(const StageIndex& index, const std::string& write_id, const std::string& file) {
  if (write_id != index.write_id) {
    throw ForeignFileError({.file = file, .field = "write_id"},
                           "expected " + index.write_id + ", the write of the folder's index.json; found " +
                               write_id + ": the folder mixes files of two writes (write it again)");
  }
}

void CheckCsvHash(const std::string& read_sha256, const std::string& written_sha256, const std::string& file,
                  const std::string& csv_name) {
  if (read_sha256 != written_sha256) {
    throw ForeignFileError({.file = file, .field = "csv_sha256"},
                           "expected the SHA-256 of the CSV written with this file; " + csv_name +
                               " is another (from another write, or changed since)");
  }
}

ChannelArtefact ReadChannelItem(const std::filesystem::path& dir, const StageIndex& index, const std::string& item) {
  const std::filesystem::path path = FileInFolder(dir, item, (dir / "index.json").string(), "items");
  ChannelArtefact a = ReadChannelArtefact(path);
  CheckSameWrite(index, a.write_id, path.string());
  return a;
}

}  // namespace trackride
