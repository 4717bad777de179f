#include "core/survey_manifest.h"

#include <algorithm>
#include <cstdio>
#include <span>
#include <sstream>

#include "core/error.h"

namespace trackride {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Words(std::span<const char* const> words) {
  return {words.begin(), words.end()};
}

bool IsOneOf(const std::string& word, std::span<const char* const> words) {
  return std::find(words.begin(), words.end(), word) != words.end();
}

// "chart | logged"
std::string Alternatives(std::span<const char* const> words) {
  std::string out;
  for (const char* w : words) out += (out.empty() ? "" : " | ") + std::string(w);
  return out;
}

// A problem of `key`, or none.
std::optional<ManifestProblem> At(const std::string& key, std::optional<std::string> problem) {
  if (!problem) return std::nullopt;
  return ManifestProblem{key, std::move(*problem)};
}

// Throws the problem, if any, at `key` of `table`.
void Refuse(const TomlTable& table, const std::string& key,
            const std::optional<std::string>& problem) {
  if (problem) throw table.Error(key, *problem);
}

std::optional<double> ReadNumber(const TomlTable& table, const NumberKey& k) {
  return table.OptionalNumber(k.key, k.range.min, k.range.max, k.what);
}

std::optional<std::string> RangeProblem(const NumberKey& k, const std::optional<double>& v) {
  if (!v || k.range.Contains(*v)) return std::nullopt;
  return OutOfRangeProblem(k.what, k.range.min, k.range.max, FormatDouble(*v));
}

// ---- the survey ----

std::string FormatDate(const toml::date& d) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02d", static_cast<int>(d.year),
                static_cast<int>(d.month), static_cast<int>(d.day));
  return buf;
}

// "YYYY-MM-DD" that TOML reads as a date (so that it can be written unquoted).
bool IsDateText(const std::string& s) {
  if (s.size() != 10 || s[4] != '-' || s[7] != '-') return false;
  for (std::size_t i : {0, 1, 2, 3, 5, 6, 8, 9}) {
    if (s[i] < '0' || s[i] > '9') return false;
  }
  try {
    return toml::parse("d = " + s)["d"].is_date();
  } catch (const toml::parse_error&) {
    return false;  // a month or day out of range
  }
}

std::optional<std::string> DateProblem(const std::string& date) {
  if (IsDateText(date)) return std::nullopt;
  return "expected a date YYYY-MM-DD";
}

std::string ReadDate(const TomlTable& s, DateForm dates) {
  const toml::node* d = s.Get("date");
  if (d == nullptr) throw s.Error("date", "expected this key (a date such as 1983-10-04)");
  if (const auto* date = d->as_date()) return FormatDate(date->get());
  if (dates == DateForm::kTomlDateOrText && d->is_string()) {
    std::string text(*d->value<std::string_view>());
    Refuse(s, "date", DateProblem(text));
    return text;
  }
  throw s.Error("date", "expected a TOML date such as 1983-10-04");
}

std::optional<std::string> BedProblem(const std::string& bed) {
  if (bed.empty() || IsOneOf(bed, kBedNames)) return std::nullopt;
  return "expected " + Alternatives(kBedNames) + ", got \"" + bed + "\"" +
         DidYouMean(bed, Words(kBedNames));
}

// Vehicle class `name` after the classes `before`.
std::optional<std::string> VehicleProblem(const std::string& name,
                                          const std::vector<std::string>& before) {
  if (name.empty() || HasControl(name)) {
    return "expected a list of non-empty strings (vehicle class names or class files) without "
           "control characters";
  }
  if (std::find(before.begin(), before.end(), name) != before.end()) {
    return "names \"" + name + "\" twice";
  }
  return std::nullopt;
}

std::vector<std::string> ReadVehicles(const TomlTable& s) {
  std::vector<std::string> vehicles;
  const toml::node* v = s.Get("vehicles");
  if (v == nullptr) return vehicles;
  const toml::array* list = v->as_array();
  if (list == nullptr) {
    throw s.Error("vehicles", "expected a list of vehicle class names, e.g. [\"two_axle_car\"]");
  }
  for (const toml::node& e : *list) {
    const std::string name = e.value<std::string>().value_or("");
    Refuse(s, "vehicles", VehicleProblem(name, vehicles));
    vehicles.push_back(name);
  }
  if (vehicles.empty()) {
    throw s.Error("vehicles", "expected at least one vehicle class (or leave the key out)");
  }
  return vehicles;
}

// ---- a channel ----

std::optional<std::string> HalfBaseRequired(const ChannelSpec& c) {
  if (!NeedsHalfBase(c.instrument) || c.half_base_m) return std::nullopt;
  return "expected this key: a " + std::string(InstrumentName(c.instrument)) +
         " record needs the half base b of the measuring vehicle (m)";
}

std::optional<std::string> SpacingApplies(const ChannelSpec& c) {
  if (!c.spacing_m || c.format == ChannelFormat::kChart) return std::nullopt;
  return "applies to charts only; a logged record keeps its own sample step";
}

std::optional<std::string> SpeedRequired(const ChannelSpec& c) {
  if (c.speed_mph) return std::nullopt;
  if (c.x.unit.dimension == Dimension::kTime) {
    return "expected this key: a record against time (x in s) needs the constant speed to turn "
           "time into distance";
  }
  if (c.instrument == Instrument::kAxleAccelerometer) {
    return "expected this key: an axle accelerometer record needs the vehicle's speed "
           "(eq 3.19-3.20)";
  }
  return std::nullopt;
}

// A format that is not chart | logged, with "did you mean".
std::optional<std::string> FormatProblem(const std::string& format) {
  if (kChannelFormatNames.Parse(format)) return std::nullopt;
  return "expected " + kChannelFormatNames.Alternatives() + ", got \"" + format + "\"" +
         DidYouMean(format, kChannelFormatNames.Names());
}

std::optional<std::string> DelimiterProblem(const std::string& delimiter) {
  if (IsOneOf(delimiter, kDelimiters)) return std::nullopt;
  return "expected \",\", \";\" or \"\\t\"";
}

// The form of a data file's name: relative to survey.toml, no control characters, each part
// a name the system allows.
std::optional<std::string> FileFormProblem(const std::string& file) {
  const fs::path rel(file);
  if (file.empty() || rel.is_absolute()) {
    return "expected a path relative to survey.toml, got \"" + file + "\"";
  }
  if (HasControl(file)) {  // NUL among them: the system would read only the part before it
    return "expected a file name without NUL or control characters, got \"" + file + "\"";
  }
  constexpr std::size_t kMaxName = 255;  // NAME_MAX on Linux
  for (const fs::path& part : rel) {
    if (part.native().size() > kMaxName) {
      return "expected file and folder names of at most " + std::to_string(kMaxName) +
             " bytes; one part of \"" + file.substr(0, 60) + "...\" has " +
             std::to_string(part.native().size());
    }
  }
  return std::nullopt;
}

// The channel's file, resolved; it must stay inside the survey folder (no "..", no absolute
// path, no symbolic link out). Each refusal says which: a name too long for the system, a link
// loop, or a path leading out.
fs::path ResolveInside(const TomlTable& channel, const fs::path& dir, const std::string& file) {
  Refuse(channel, "file", FileFormProblem(file));
  const fs::path rel(file);
  constexpr std::size_t kMaxPath = 4095;  // PATH_MAX - 1 on Linux
  if ((dir / rel).native().size() > kMaxPath) {
    throw channel.Error("file", "expected a path of at most " + std::to_string(kMaxPath) +
                                    " bytes, got " + std::to_string((dir / rel).native().size()));
  }
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(dir, ec);
  const fs::path full = fs::weakly_canonical(dir / rel, ec);
  if (ec == std::errc::too_many_symbolic_link_levels) {
    throw channel.Error("file",
                        "expected a file, but \"" + file + "\" is a loop of symbolic links");
  }
  if (ec) {
    throw channel.Error("file", "cannot resolve \"" + file + "\": " + ec.message());
  }
  const auto [b, f] = std::mismatch(base.begin(), base.end(), full.begin(), full.end());
  if (b != base.end() || full == base) {
    throw channel.Error("file", "expected a file inside the survey folder, but \"" + file +
                                    "\" resolves outside it");
  }
  return full;
}

// The column named in the inline table `key` ({ column, units }) of `channel`.
ColumnSpec ReadColumn(const TomlTable& channel, const std::string& key, bool is_x,
                      Dimension y_dim) {
  const toml::node* node = channel.Get(key);
  if (node == nullptr || !node->is_table()) {
    throw channel.Error(key, "expected an inline table { column = \"...\", units = \"...\" }");
  }
  const TomlTable t(*node->as_table(), channel.file(), channel.prefix() + key + ".", kColumnKeys);
  ColumnSpec spec;
  spec.column = t.Name("column");
  const std::string units = t.Name("units");
  Refuse(t, "units", UnitProblem(units, is_x, y_dim));
  spec.unit = *FindUnit(units);
  return spec;
}

// The checks ReadColumn makes of column `axis` ("x" or "y").
std::optional<ManifestProblem> ColumnSpecProblem(const std::string& axis, const ColumnSpec& c,
                                                 bool is_x, Dimension y_dim) {
  if (auto p = At(axis + ".column", NameProblem(c.column))) return p;
  return At(axis + ".units", UnitProblem(std::string(c.unit.name), is_x, y_dim));
}

char ReadDelimiter(const TomlTable& c) {
  const std::string delimiter = c.OptionalString("delimiter").value_or(",");
  Refuse(c, "delimiter", DelimiterProblem(delimiter));
  return delimiter[0];
}

// A key naming an enumerator of `names` ("quantity", "instrument").
template <typename E, std::size_t N>
E ReadEnumerator(const TomlTable& c, const std::string& key, const EnumNames<E, N>& names) {
  const std::string word = c.Name(key);
  const auto value = names.Parse(word);
  if (!value) throw c.Error(key, names.Unknown(key, word));
  return *value;
}

// ---- writing ----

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

std::string ColumnText(const ColumnSpec& c) {
  return "{ column = " + TomlString(c.column) +
         ", units = " + TomlString(std::string(c.unit.name)) + " }";
}

std::string ChannelText(const ChannelSpec& c) {
  std::string out = "\n[[channel]]\n";
  out += "name = " + TomlString(c.name) + "\n";
  out += "file = " + TomlString(c.file_relative) + "\n";
  out += "quantity = " + TomlString(std::string(QuantityName(c.quantity))) + "\n";
  out += "instrument = " + TomlString(std::string(InstrumentName(c.instrument))) + "\n";
  out += "format = " + TomlString(std::string(kChannelFormatNames.Name(c.format))) + "\n";
  out += "x = " + ColumnText(c.x) + "\n";
  out += "y = " + ColumnText(c.y) + "\n";
  if (c.half_base_m) out += "half_base_m = " + TomlFloat(*c.half_base_m) + "\n";
  if (c.spacing_m) out += "spacing_m = " + TomlFloat(*c.spacing_m) + "\n";
  if (c.speed_mph) out += "speed_mph = " + TomlFloat(*c.speed_mph) + "\n";
  if (c.delimiter != ',') out += "delimiter = " + TomlString(std::string(1, c.delimiter)) + "\n";
  return out;
}

}  // namespace

// ---- reading ----

SurveyInfo ReadSurvey(const toml::table& table, const std::string& file, DateForm dates) {
  const TomlTable s(table, file, "survey.", kSurveyKeys);
  SurveyInfo info;
  info.colliery = s.Name("colliery");
  info.road = s.Name("road");
  info.date = ReadDate(s, dates);
  info.gauge_m = s.Number(kGaugeKey.key, kGaugeKey.range.min, kGaugeKey.range.max, kGaugeKey.what);
  info.bed = s.OptionalName("bed").value_or("");
  Refuse(s, "bed", BedProblem(info.bed));
  info.vehicles = ReadVehicles(s);
  return info;
}

Quantity ReadQuantity(const TomlTable& c) { return ReadEnumerator(c, "quantity", kQuantityNames); }

Instrument ReadInstrument(const TomlTable& c) {
  return ReadEnumerator(c, "instrument", kInstrumentNames);
}

ChannelFormat ReadFormat(const TomlTable& c) {
  const std::string format = c.Name("format");
  Refuse(c, "format", FormatProblem(format));
  return *kChannelFormatNames.Parse(format);
}

ChannelSpec ReadChannel(const toml::table& table, const std::string& file,
                        const fs::path& survey_dir, const std::vector<ChannelSpec>& earlier) {
  const TomlTable c(table, file, "channel.", kChannelKeys);
  ChannelSpec spec;
  spec.manifest_line = static_cast<std::int64_t>(table.source().begin.line);
  spec.name = c.Name("name");
  const auto same_name = [&](const ChannelSpec& e) { return e.name == spec.name; };
  if (std::any_of(earlier.begin(), earlier.end(), same_name)) {
    throw c.Error("name", RepeatedNameProblem(spec.name));
  }
  spec.quantity = ReadQuantity(c);
  spec.instrument = ReadInstrument(c);
  Refuse(c, "instrument", InstrumentProblem(spec));
  spec.format = ReadFormat(c);
  const std::string file_as_written = c.String("file");
  spec.file = ResolveInside(c, survey_dir, file_as_written);
  spec.file_relative = fs::path(file_as_written).lexically_normal().string();
  spec.file_display = (survey_dir / file_as_written).lexically_normal().string();
  spec.x = ReadColumn(c, "x", true, Dimension::kLength);
  spec.y = ReadColumn(c, "y", false, MeasuredDimension(spec.instrument));
  spec.half_base_m = ReadNumber(c, kHalfBaseKey);
  Refuse(c, "half_base_m", HalfBaseRequired(spec));
  spec.spacing_m = ReadNumber(c, kSpacingKey);
  Refuse(c, "spacing_m", SpacingApplies(spec));
  spec.speed_mph = ReadNumber(c, kSpeedKey);
  Refuse(c, "speed_mph", SpeedRequired(spec));
  spec.delimiter = ReadDelimiter(c);
  // The table as written, for provenance (toml++ gives JSON text of a table).
  std::ostringstream json;
  json << toml::json_formatter{table};
  spec.as_written = Json::parse(json.str());
  return spec;
}

// ---- the checks ----

std::optional<std::string> InstrumentProblem(const ChannelSpec& c) {
  if (InstrumentMeasures(c.instrument, c.quantity)) return std::nullopt;
  return "a " + std::string(InstrumentName(c.instrument)) + " instrument cannot measure " +
         std::string(QuantityName(c.quantity)) + "; it measures " +
         QuantitiesMeasuredBy(c.instrument);
}

std::optional<std::string> ColumnsProblem(const ChannelSpec& c) {
  if (c.x.column != c.y.column) return std::nullopt;
  return "expected x and y to name different columns";
}

std::optional<std::string> UnitProblem(const std::string& units, bool is_x, Dimension y_dim) {
  const auto unit = FindUnit(units);
  const std::string allowed = is_x ? UnitNamesOf(Dimension::kLength) + ", s" : UnitNamesOf(y_dim);
  if (!unit) {
    return "unknown unit \"" + units + "\"" + DidYouMean(units, AllUnitNames()) +
           "; expected one of " + allowed;
  }
  const bool fits =
      is_x ? (unit->dimension == Dimension::kLength || unit->dimension == Dimension::kTime)
           : unit->dimension == y_dim;
  if (fits) return std::nullopt;
  return "\"" + units + "\" is a unit of " + std::string(DimensionName(unit->dimension)) +
         "; expected " +
         (is_x ? std::string("a distance or time unit")
               : "a unit of " + std::string(DimensionName(y_dim))) +
         ": " + allowed;
}

std::string RepeatedNameProblem(const std::string& name) {
  return "expected a unique channel name; \"" + name + "\" is used twice";
}

std::optional<std::string> FileStemProblem(const std::string& name,
                                           const std::vector<std::string>& stems) {
  const std::string stem = SafeFileStem(name);
  if (std::find(stems.begin(), stems.end(), stem) == stems.end() && stem != "index") {
    return std::nullopt;
  }
  return "expected channel names that give distinct file names; \"" + name + "\" gives \"" + stem +
         "\" like another (or the reserved \"index\")";
}

std::optional<ManifestProblem> SurveyProblem(const SurveyInfo& s) {
  if (auto p = At("colliery", NameProblem(s.colliery))) return p;
  if (auto p = At("road", NameProblem(s.road))) return p;
  if (auto p = At("date", DateProblem(s.date))) return p;
  if (auto p = At("gauge_m", RangeProblem(kGaugeKey, s.gauge_m))) return p;
  if (auto p = At("bed", BedProblem(s.bed))) return p;
  for (std::size_t i = 0; i < s.vehicles.size(); ++i) {
    const std::vector<std::string> before(s.vehicles.begin(),
                                          s.vehicles.begin() + static_cast<std::ptrdiff_t>(i));
    if (auto p = At("vehicles", VehicleProblem(s.vehicles[i], before))) return p;
  }
  return std::nullopt;
}

std::optional<ManifestProblem> ChannelProblem(const ChannelSpec& c) {
  if (auto p = At("name", NameProblem(c.name))) return p;
  if (auto p = At("instrument", InstrumentProblem(c))) return p;
  if (auto p = At("file", FileFormProblem(c.file_relative))) return p;
  if (auto p = ColumnSpecProblem("x", c.x, true, Dimension::kLength)) return p;
  if (auto p = ColumnSpecProblem("y", c.y, false, MeasuredDimension(c.instrument))) return p;
  if (auto p = At("y.column", ColumnsProblem(c))) return p;
  if (auto p = At("half_base_m", RangeProblem(kHalfBaseKey, c.half_base_m))) return p;
  if (auto p = At("half_base_m", HalfBaseRequired(c))) return p;
  if (auto p = At("spacing_m", RangeProblem(kSpacingKey, c.spacing_m))) return p;
  if (auto p = At("spacing_m", SpacingApplies(c))) return p;
  if (auto p = At("speed_mph", RangeProblem(kSpeedKey, c.speed_mph))) return p;
  if (auto p = At("speed_mph", SpeedRequired(c))) return p;
  return At("delimiter", DelimiterProblem(std::string(1, c.delimiter)));
}

// ---- writing ----

std::string ManifestText(const SurveyInfo& s, const std::vector<ChannelSpec>& channels) {
  std::string out = "[survey]\n";
  out += "colliery = " + TomlString(s.colliery) + "\n";
  out += "road = " + TomlString(s.road) + "\n";
  out += "date = " + s.date + "\n";
  out += "gauge_m = " + TomlFloat(s.gauge_m) + "\n";
  if (!s.bed.empty()) out += "bed = " + TomlString(s.bed) + "\n";
  if (!s.vehicles.empty()) {
    std::string list;
    for (const std::string& v : s.vehicles) list += (list.empty() ? "" : ", ") + TomlString(v);
    out += "vehicles = [" + list + "]\n";
  }
  for (const ChannelSpec& c : channels) out += ChannelText(c);
  return out;
}

}  // namespace trackride
