#include "core/spectrum_io.h"

#include <cmath>
#include <fstream>

#include "core/channel_io.h"
#include "core/csv.h"
#include "core/error.h"

namespace trackride {
namespace {

constexpr const char* kSpectrumArtefact = "trackride.spectrum";

// A value that could not be computed (NaN, e.g. an inverted density at a masked bin) is
// written as an empty field, never as a number.
void AppendValue(std::string& out, double v) {
  if (std::isfinite(v)) AppendDouble(out, v);
}

std::string SquaredUnit(const std::string& u) {
  if (u.find('/') != std::string::npos) return "(" + u + ")^2";
  return u + "^2";
}

// Names of the standard CSV columns, in file order.
std::vector<std::string> StandardColumns(const Spectrum& s, bool with_limits) {
  std::vector<std::string> c{FrequencyColumnName(s.frequency_unit), "density", "dof"};
  if (with_limits) {
    c.push_back("lower");
    c.push_back("upper");
  }
  c.push_back("masked");
  return c;
}

void CheckSizes(const SpectrumArtefact& a) {
  const Spectrum& s = a.spectrum;
  const std::size_t n = s.frequency.size();
  const bool limits = !s.lower.empty() || !s.upper.empty();
  bool ok = s.density.size() == n && s.dof.size() == n && s.masked.size() == n;
  if (limits) ok = ok && s.lower.size() == n && s.upper.size() == n;
  for (const SpectrumColumn& c : a.extra_columns) ok = ok && c.values.size() == n && !c.name.empty();
  if (!ok) throw std::logic_error("WriteSpectrumArtefact: per-bin vectors of unequal length");
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(s.frequency[k]) || !std::isfinite(s.dof[k]) ||
        (!s.masked[k] && !std::isfinite(s.density[k]))) {
      throw std::logic_error("WriteSpectrumArtefact: a non-finite value at an unmasked bin");
    }
  }
}

// The per-bin table as CSV text, columns in the order `columns` lists; its SHA-256.
std::string WriteSpectrumCsv(const std::filesystem::path& path, const SpectrumArtefact& a,
                             const Json& columns) {
  const Spectrum& s = a.spectrum;
  const bool limits = !s.lower.empty();
  const std::size_t n = s.frequency.size();
  std::string csv;
  csv.reserve(32 * (6 + a.extra_columns.size()) * (n + 1));
  bool first = true;
  for (const Json& col : columns) {
    if (!first) csv += ',';
    csv += col["name"].get<std::string>();
    first = false;
  }
  csv += '\n';
  for (std::size_t k = 0; k < n; ++k) {
    AppendDouble(csv, s.frequency[k]);
    csv += ',';
    AppendValue(csv, s.density[k]);
    csv += ',';
    AppendDouble(csv, s.dof[k]);
    if (limits) {
      csv += ',';
      AppendValue(csv, s.lower[k]);
      csv += ',';
      AppendValue(csv, s.upper[k]);
    }
    csv += s.masked[k] ? ",1" : ",0";
    for (const SpectrumColumn& e : a.extra_columns) {
      csv += ',';
      AppendValue(csv, e.values[k]);
    }
    csv += '\n';
  }
  WriteFile(path, csv);
  return Sha256Hex(csv);
}

// The same table as HDF5 datasets, one per column of `columns`; a value that could not be
// computed is NaN there, as it is empty in the CSV.
std::string WriteSpectrumHdf5(const std::filesystem::path& path, const SpectrumArtefact& a,
                              const Json& columns) {
  const Spectrum& s = a.spectrum;
  const bool limits = !s.lower.empty();
  std::vector<const std::vector<double>*> values{&s.frequency, &s.density, &s.dof};
  if (limits) {
    values.push_back(&s.lower);
    values.push_back(&s.upper);
  }
  const std::vector<double> masked(s.masked.begin(), s.masked.end());
  values.push_back(&masked);
  const std::size_t mask_column = values.size() - 1;
  for (const SpectrumColumn& e : a.extra_columns) values.push_back(&e.values);
  Hdf5TableWriter h5(path, s.frequency.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::size_t c =
        h5.AddColumn(columns[i]["name"].get<std::string>(), columns[i]["unit"].get<std::string>(),
                     i == mask_column ? Hdf5Type::kUint8 : Hdf5Type::kFloat64);
    h5.Write(c, 0, *values[i]);
  }
  return h5.Finish();
}

// Checks that `j`, read from `file`, is a spectrum artefact of this trackride's format_version.
void CheckSpectrumHeader(const Json& j, const std::string& file) {
  if (!j.is_object() || j.value("artefact", "") != kSpectrumArtefact) {
    throw InputError({.file = file, .field = "artefact"},
                     std::string("expected \"") + kSpectrumArtefact +
                         "\" (is this an output of trackride psd or invert?)");
  }
  if (JsonCount(j, "format_version", file) != static_cast<std::uint64_t>(kSpectrumFormatVersion)) {
    throw InputError({.file = file, .field = "format_version"},
                     "expected " + std::to_string(kSpectrumFormatVersion) +
                         " (a folder written by another trackride version: run its stage again)");
  }
}

// The segments the channel block `ch` lists, where it lists them: each one's start_m into
// a.channel (without values), its samples into a.segment_samples.
void ReadSpectrumSegments(const Json& ch, const std::string& file, SpectrumArtefact& a) {
  if (!ch.contains("segments")) return;
  for (const Json& seg : ch.at("segments")) {
    a.channel.segments.push_back({JsonNumber(seg, "start_m", file, "channel.segments.",
                                             -kMaxDistance_m, kMaxDistance_m, "a distance in m"),
                                  {}});
    a.segment_samples.push_back(JsonCount(seg, "samples", file, "channel.segments."));
  }
}

// The spectrum block `sp` into `s`, all but the per-bin values (the data file's); returns the
// number of bins it states.
std::uint64_t SpectrumFromJson(const Json& sp, const std::string& file, Spectrum& s) {
  s.name = JsonMember<std::string>(sp, "name", file, "spectrum.");
  const auto q = ParseQuantity(JsonMember<std::string>(sp, "quantity", file, "spectrum."));
  const auto ins = ParseInstrument(JsonMember<std::string>(sp, "instrument", file, "spectrum."));
  if (!q) {
    throw InputError({.file = file, .field = "spectrum.quantity"},
                     "expected " + AllQuantityNames());
  }
  if (!ins) {
    throw InputError({.file = file, .field = "spectrum.instrument"},
                     "expected " + AllInstrumentNames());
  }
  s.quantity = *q;
  s.instrument = *ins;
  const std::string dn = JsonMember<std::string>(sp, "domain", file, "spectrum.");
  const auto domain = kSpectrumDomainNames.Parse(dn);
  if (!domain) {
    throw InputError({.file = file, .field = "spectrum.domain"},
                     "expected \"measured\" or \"track\"");
  }
  s.domain = *domain;
  s.value_unit = JsonMember<std::string>(sp, "value_unit", file, "spectrum.");
  const std::string fu = JsonMember<std::string>(sp, "frequency_unit", file, "spectrum.");
  const auto unit = kFrequencyUnitNames.Parse(fu);
  if (!unit) {
    throw InputError({.file = file, .field = "spectrum.frequency_unit"},
                     "expected \"cycles/m\" or \"Hz\"");
  }
  s.frequency_unit = *unit;
  s.bin_width = JsonNumber(sp, "bin_width", file, "spectrum.", 0, 1e6, "a bin width");
  if (!(s.bin_width > 0)) {
    throw InputError({.file = file, .field = "spectrum.bin_width"}, "expected > 0");
  }
  const std::uint64_t bins = JsonCount(sp, "bins", file, "spectrum.");
  if (sp.contains("confidence_level")) {
    s.confidence_level =
        JsonNumber(sp, "confidence_level", file, "spectrum.", 0, 1, "a probability");
    if (!(s.confidence_level > 0 && s.confidence_level < 1)) {
      throw InputError({.file = file, .field = "spectrum.confidence_level"},
                       "expected a probability strictly between 0 and 1, got " +
                           FormatDouble(s.confidence_level));
    }
  }
  return bins;
}

// The columns an artefact's JSON lists, standard ones first (StandardColumns), then the extra
// ones.
struct ColumnList {
  std::vector<std::string> names;
  std::vector<std::string> units;
  bool limits = false;  // with lower and upper

  std::size_t mask_column() const { return limits ? 5 : 3; }
  std::vector<Hdf5Type> Types() const {
    std::vector<Hdf5Type> types(names.size(), Hdf5Type::kFloat64);
    types[mask_column()] = Hdf5Type::kUint8;
    return types;
  }
};

// The "columns" of `j`; throws InputError unless the standard columns of `s` come first.
ColumnList ReadColumnList(const Json& j, const std::string& file, const Spectrum& s) {
  ColumnList list;
  for (const Json& col : JsonMember<Json>(j, "columns", file)) {
    list.names.push_back(JsonMember<std::string>(col, "name", file, "columns."));
    list.units.push_back(JsonMember<std::string>(col, "unit", file, "columns."));
  }
  const std::vector<std::string>& names = list.names;
  list.limits = names.size() >= 5 && names[3] == "lower" && names[4] == "upper";
  const std::vector<std::string> standard = StandardColumns(s, list.limits);
  for (std::size_t i = 0; i < standard.size(); ++i) {
    if (i >= names.size() || names[i] != standard[i]) {
      throw InputError({.file = file, .field = "columns"},
                       "expected the standard columns first: " + standard[i] + " at position " +
                           std::to_string(i + 1));
    }
  }
  return list;
}

// Frequency, dof and mask are always present; the other columns may be empty only at a masked
// bin (a value that could not be computed there). Throws InputError at the first empty cell
// that may not be, column by column.
void CheckEmptyCells(const ArtefactRows& data, const ColumnList& list) {
  const CsvColumns& cols = data.columns;
  const std::size_t mask_col = list.mask_column();
  for (std::size_t col = 0; col < list.names.size(); ++col) {
    for (std::size_t r = 0; r < cols.rows(); ++r) {
      if (!IsMissing(cols.values[col][r])) continue;
      const bool may_be_empty =
          col != 0 && col != 2 && col != mask_col && cols.values[mask_col][r] == 1;
      if (!may_be_empty) {
        throw InputError(data.At(col, r),
                         "expected a number (only a masked bin may leave it empty)");
      }
    }
  }
}

// The standard columns of `data` into `s`, each bin checked in turn: a mask of 0 or 1,
// frequencies ascending from 0, densities a power, degrees of freedom > 0.
void TakeBins(const ArtefactRows& data, const ColumnList& list, Spectrum& s) {
  const CsvColumns& cols = data.columns;
  const std::size_t bins = cols.rows();
  s.frequency = cols.values[0];
  s.density = cols.values[1];
  s.dof = cols.values[2];
  if (list.limits) {
    s.lower = cols.values[3];
    s.upper = cols.values[4];
  }
  const std::size_t mask_col = list.mask_column();
  const std::vector<double>& m = cols.values[mask_col];
  s.masked.resize(bins);
  for (std::size_t r = 0; r < bins; ++r) {
    if (m[r] != 0 && m[r] != 1) {
      throw InputError(data.At(mask_col, r), "expected 0 or 1");
    }
    s.masked[r] = m[r] == 1 ? 1 : 0;
    if (r > 0 && !(s.frequency[r] > s.frequency[r - 1])) {
      throw InputError(data.At(0, r), "expected frequencies in ascending order");
    }
    // A spectral density is a mean power: never negative, and a bin that is used has power
    // (a zero would be divided into, or its logarithm taken).
    const bool used = s.masked[r] == 0;
    constexpr std::size_t kDensityColumns[] = {1, 3, 4};  // density, lower, upper
    for (std::size_t d = 0; d < (list.limits ? 3u : 1u); ++d) {
      const std::size_t col = kDensityColumns[d];
      const double v = cols.values[col][r];
      if (IsMissing(v) || (v > 0 && v < 1e100) || (v == 0 && !used)) continue;
      throw InputError(data.At(col, r), std::string("expected a density > 0") +
                                            (used ? "" : " (or 0 at a masked bin)") +
                                            " and below 1e100, got " + FormatDouble(v));
    }
    if (!(s.frequency[r] >= 0)) {
      throw InputError(data.At(0, r), "expected a frequency >= 0");
    }
    if (!(s.dof[r] > 0)) {
      throw InputError(data.At(2, r), "expected degrees of freedom > 0");
    }
  }
}

}  // namespace

std::string FrequencyUnitName(FrequencyUnit f) { return std::string(kFrequencyUnitNames.Name(f)); }

std::string FrequencyColumnName(FrequencyUnit f) {
  return f == FrequencyUnit::kCyclesPerMetre ? "frequency_cpm" : "frequency_hz";
}

std::string DensityUnitName(const std::string& value_unit, FrequencyUnit f) {
  return SquaredUnit(value_unit) + (f == FrequencyUnit::kCyclesPerMetre ? "/(cycles/m)" : "/Hz");
}

std::string WriteSpectrumArtefact(const std::filesystem::path& dir, const SpectrumArtefact& a,
                                  DataFormat format) {
  CheckSizes(a);
  const Spectrum& s = a.spectrum;
  const Channel& c = a.channel;
  const std::string stem = SafeFileStem(s.name.empty() ? c.name : s.name);
  const std::string json_name = stem + ".psd.json";
  const bool limits = !s.lower.empty();
  const std::size_t n = s.frequency.size();

  const std::string density_unit = DensityUnitName(s.value_unit, s.frequency_unit);
  Json columns = Json::array();
  columns.push_back({{"name", FrequencyColumnName(s.frequency_unit)},
                     {"unit", FrequencyUnitName(s.frequency_unit)}});
  columns.push_back({{"name", "density"}, {"unit", density_unit}});
  columns.push_back({{"name", "dof"}, {"unit", "1"}});
  if (limits) {
    columns.push_back({{"name", "lower"}, {"unit", density_unit}});
    columns.push_back({{"name", "upper"}, {"unit", density_unit}});
  }
  columns.push_back({{"name", "masked"}, {"unit", "0|1"}});
  for (const SpectrumColumn& e : a.extra_columns) {
    columns.push_back({{"name", e.name}, {"unit", e.unit}});
  }

  std::size_t masked_count = 0;
  for (std::size_t k = 0; k < n; ++k) masked_count += s.masked[k] ? 1 : 0;
  const bool hdf5 = format == DataFormat::kHdf5;
  const std::string data_name = stem + (hdf5 ? ".psd.h5" : ".psd.csv");
  const std::string data_sha256 = hdf5 ? WriteSpectrumHdf5(dir / data_name, a, columns)
                                       : WriteSpectrumCsv(dir / data_name, a, columns);

  Json segments = Json::array();
  for (std::size_t i = 0; i < c.segments.size(); ++i) {
    const Segment& seg = c.segments[i];
    const std::size_t samples = !seg.values.empty() || i >= a.segment_samples.size()
                                    ? seg.values.size()
                                    : a.segment_samples[i];
    segments.push_back({{"start_m", seg.start_m}, {"samples", samples}});
  }
  Json channel = ChannelBlockToJson(c, ChannelBlockIn::kSpectrumArtefact);
  channel["segments"] = segments;

  Json spectrum{{"name", s.name},
                {"quantity", std::string(QuantityName(s.quantity))},
                {"instrument", std::string(InstrumentName(s.instrument))},
                {"domain", std::string(kSpectrumDomainNames.Name(s.domain))},
                {"one_sided", true},
                {"value_unit", s.value_unit},
                {"frequency_unit", FrequencyUnitName(s.frequency_unit)},
                {"density_unit", density_unit},
                {"bins", n},
                {"bin_width", s.bin_width},
                {"masked_bins", masked_count}};
  if (limits) spectrum["confidence_level"] = s.confidence_level;

  Json j{{"artefact", kSpectrumArtefact},
         {"format_version", kSpectrumFormatVersion},
         {"write_id", a.write_id},
         {"survey", ToJson(a.survey)},
         {"channel", channel},
         {"spectrum", spectrum},
         {std::string(DataFormatName(format)), data_name},
         {std::string(DataFormatName(format)) + "_sha256", data_sha256},
         {"columns", columns},
         {"estimation", a.estimation.is_null() ? Json::object() : a.estimation},
         {"provenance", a.provenance.is_null() ? Json::object() : a.provenance}};
  WriteFile(dir / json_name, j.dump(2) + "\n");
  return json_name;
}

SpectrumArtefact ReadSpectrumArtefact(const std::filesystem::path& json_path) {
  const std::string file = json_path.string();
  const Json j = ReadJsonFile(json_path);
  CheckSpectrumHeader(j, file);
  SpectrumArtefact a;
  a.write_id = JsonMember<std::string>(j, "write_id", file);
  a.survey = SurveyInfoFromJson(JsonMember<Json>(j, "survey", file), file);
  const Json ch = JsonMember<Json>(j, "channel", file);
  a.channel = ChannelBlockFromJson(ch, file, ChannelBlockIn::kSpectrumArtefact);
  ReadSpectrumSegments(ch, file, a);
  const std::uint64_t bins =
      SpectrumFromJson(JsonMember<Json>(j, "spectrum", file), file, a.spectrum);
  a.estimation = j.value("estimation", Json::object());
  a.provenance = j.value("provenance", Json::object());

  const ColumnList list = ReadColumnList(j, file, a.spectrum);
  ArtefactRows data = ReadArtefactRows(j, json_path, list.names, list.units, list.Types(), bins);
  if (const std::size_t rows = data.columns.rows(); rows != bins) {
    throw InputError({.file = data.path.string()}, "expected " + std::to_string(bins) +
                                                       " rows as " + file + " lists, found " +
                                                       std::to_string(rows));
  }
  CheckEmptyCells(data, list);
  TakeBins(data, list, a.spectrum);
  for (std::size_t col = list.mask_column() + 1; col < list.names.size(); ++col) {
    a.extra_columns.push_back({list.names[col], list.units[col], data.columns.values[col]});
  }
  data.CheckHash(file);
  a.data_file = {data.data.name, data.written_sha256};
  return a;
}

SpectrumArtefact ReadSpectrumItem(const std::filesystem::path& dir, const StageIndex& index, const std::string& item) {
  const std::filesystem::path path = FileInFolder(dir, item, (dir / "index.json").string(), "items");
  SpectrumArtefact a = ReadSpectrumArtefact(path);
  CheckSameWrite(index, a.write_id, path.string());
  return a;
}

}  // namespace trackride
