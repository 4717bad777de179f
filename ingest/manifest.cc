#include "ingest/manifest.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "core/error.h"

namespace trackride::ingest {
namespace {

namespace fs = std::filesystem;

// Reads keys of one TOML table with locations for messages, and checks no key is unknown.
class TableReader {
 public:
  // Rejects any key not in `allowed` first: a misspelt key is named as such, not reported
  // as the required key it was meant to be.
  TableReader(const toml::table& table, std::string file, std::string prefix,
              std::initializer_list<const char*> allowed)
      : table_(table), file_(std::move(file)), prefix_(std::move(prefix)) {
    for (const auto& [key, node] : table_) {
      const std::string k(key.str());
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; })) {
        const auto& src = key.source();
        throw InputError({.file = file_,
                          .line = static_cast<std::int64_t>(src.begin.line),
                          .column = static_cast<int>(src.begin.column),
                          .field = prefix_ + k},
                         "unknown key (see docs/formats.md for the keys of survey.toml)");
      }
    }
  }

  InputError Error(const std::string& key, const std::string& problem) const {
    const toml::node* node = table_.get(key);
    const auto& src = node ? node->source() : table_.source();
    return InputError({.file = file_,
                       .line = static_cast<std::int64_t>(src.begin.line),
                       .column = static_cast<int>(src.begin.column),
                       .field = prefix_ + key},
                      problem);
  }

  const toml::node* Get(const std::string& key) const { return table_.get(key); }

  std::string String(const std::string& key, bool required) {
    const toml::node* node = Get(key);
    if (node == nullptr) {
      if (required) throw Error(key, "expected this key (a string)");
      return {};
    }
    const auto v = node->value<std::string>();
    if (!v) throw Error(key, "expected a string");
    return *v;
  }

  std::optional<double> Number(const std::string& key, bool required, const std::string& what) {
    const toml::node* node = Get(key);
    if (node == nullptr) {
      if (required) throw Error(key, "expected this key (" + what + ")");
      return std::nullopt;
    }
    if (!node->is_number()) throw Error(key, "expected a number (" + what + ")");
    const double v = *node->value<double>();
    if (!std::isfinite(v)) throw Error(key, "expected a finite number (" + what + ")");
    return v;
  }

  std::optional<double> Positive(const std::string& key, bool required, const std::string& what) {
    const auto v = Number(key, required, what);
    if (v && !(*v > 0)) throw Error(key, "expected a positive number (" + what + "), got " + FormatDouble(*v));
    return v;
  }

  const toml::table& table() const { return table_; }
  const std::string& file() const { return file_; }

 private:
  const toml::table& table_;
  std::string file_;
  std::string prefix_;
};

std::string FormatDate(const toml::date& d) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02d", static_cast<int>(d.year),
                static_cast<int>(d.month), static_cast<int>(d.day));
  return buf;
}

ColumnSpec ReadColumn(TableReader& channel, const std::string& key, bool is_x, Dimension y_dim) {
  const toml::node* node = channel.Get(key);
  if (node == nullptr || !node->is_table()) {
    throw channel.Error(key, "expected an inline table { column = \"...\", units = \"...\" }");
  }
  TableReader t(*node->as_table(), channel.file(), "channel." + key + ".", {"column", "units"});
  ColumnSpec spec;
  spec.column = t.String("column", true);
  if (spec.column.empty()) throw t.Error("column", "expected a column name");
  const std::string units = t.String("units", true);
  const auto unit = FindUnit(units);
  const std::string allowed = is_x ? UnitNamesOf(Dimension::kLength) + ", s"
                                   : UnitNamesOf(y_dim);
  if (!unit) throw t.Error("units", "unknown unit \"" + units + "\"; expected one of " + allowed);
  const bool fits = is_x ? (unit->dimension == Dimension::kLength || unit->dimension == Dimension::kTime)
                         : unit->dimension == y_dim;
  if (!fits) {
    throw t.Error("units", "\"" + units + "\" is a unit of " + std::string(DimensionName(unit->dimension)) +
                               "; expected " + (is_x ? std::string("a distance or time unit") : "a unit of " + std::string(DimensionName(y_dim))) +
                               ": " + allowed);
  }
  spec.unit = *unit;
  return spec;
}

// The channel's file, resolved; it must stay inside the survey folder (no "..", no
// absolute path, no symbolic link out).
fs::path ResolveInside(TableReader& channel, const fs::path& dir, const std::string& file) {
  const fs::path rel(file);
  if (file.empty() || rel.is_absolute()) {
    throw channel.Error("file", "expected a path relative to survey.toml, got \"" + file + "\"");
  }
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(dir, ec);
  const fs::path full = fs::weakly_canonical(dir / rel, ec);
  const auto [b, f] = std::mismatch(base.begin(), base.end(), full.begin(), full.end());
  if (ec || b != base.end() || full == base) {
    throw channel.Error("file", "expected a file inside the survey folder, but \"" + file +
                                    "\" resolves outside it");
  }
  return full;
}

// The [[section]] tables: named, not reversed, not overlapping (the record's extent is checked
// where the record is known, pipeline/sections.cc).
void ReadSections(const TableReader& top, std::vector<NamedSection>& out) {
  const toml::node* list = top.Get("section");
  if (list == nullptr) return;
  if (!list->is_array_of_tables()) throw top.Error("section", "expected [[section]] tables (name, from_m, to_m)");
  for (const toml::node& node : *list->as_array()) {
    TableReader t(*node.as_table(), top.file(), "section.", {"name", "from_m", "to_m"});
    NamedSection s{.name = t.String("name", true), .manifest_line = static_cast<std::int64_t>(node.source().begin.line)};
    if (s.name.empty()) throw t.Error("name", "expected a non-empty section name");
    s.from_m = *t.Number("from_m", true, "chainage in m where the section starts");
    s.to_m = *t.Number("to_m", true, "chainage in m where the section ends");
    if (!(s.to_m > s.from_m)) {
      throw t.Error("to_m", "expected to_m > from_m, got " + FormatDouble(s.from_m) + " to " + FormatDouble(s.to_m));
    }
    for (const NamedSection& o : out) {
      if (o.name == s.name) throw t.Error("name", "expected a unique section name; \"" + s.name + "\" is used twice");
      if (s.from_m < o.to_m && o.from_m < s.to_m) {
        throw t.Error("from_m", "overlaps section \"" + o.name + "\" (" + FormatDouble(o.from_m) + " to " +
                                    FormatDouble(o.to_m) + " m, line " + std::to_string(o.manifest_line) + ")");
      }
    }
    out.push_back(std::move(s));
  }
  std::sort(out.begin(), out.end(), [](const NamedSection& a, const NamedSection& b) { return a.from_m < b.from_m; });
}

}  // namespace

Survey ReadManifest(const fs::path& path) {
  Survey survey;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    survey.manifest = path / "survey.toml";
  } else {
    survey.manifest = path;
  }
  survey.manifest_display = survey.manifest.lexically_normal().string();
  survey.dir = survey.manifest.parent_path().empty() ? fs::path(".") : survey.manifest.parent_path();
  const std::string file = survey.manifest_display;
  if (!fs::is_regular_file(survey.manifest, ec)) {
    throw InputError({.file = file}, "expected a survey folder with a survey.toml, or a survey.toml");
  }

  toml::table root;
  try {
    root = toml::parse_file(survey.manifest.string());
  } catch (const toml::parse_error& e) {
    throw InputError({.file = file,
                      .line = static_cast<std::int64_t>(e.source().begin.line),
                      .column = static_cast<int>(e.source().begin.column)},
                     "expected valid TOML: " + std::string(e.description()));
  }

  TableReader top(root, file, "", {"survey", "channel", "section"});
  const toml::node* survey_node = top.Get("survey");
  if (survey_node == nullptr || !survey_node->is_table()) {
    throw InputError({.file = file, .field = "survey"}, "expected a [survey] table");
  }
  TableReader s(*survey_node->as_table(), file, "survey.",
                {"colliery", "road", "date", "gauge_m", "bed", "vehicles"});
  SurveyInfo& info = survey.info;
  info.colliery = s.String("colliery", true);
  info.road = s.String("road", true);
  if (info.colliery.empty()) throw s.Error("colliery", "expected a colliery name");
  if (info.road.empty()) throw s.Error("road", "expected a road name");
  {
    const toml::node* d = s.Get("date");
    if (d == nullptr) throw s.Error("date", "expected this key (a date such as 1983-10-04)");
    if (const auto* date = d->as_date()) {
      info.date = FormatDate(date->get());
    } else {
      throw s.Error("date", "expected a TOML date such as 1983-10-04");
    }
  }
  info.gauge_m = *s.Positive("gauge_m", true, "track gauge 2a in m");
  if (info.gauge_m < 0.3 || info.gauge_m > 2.0) {
    throw s.Error("gauge_m", "expected a track gauge between 0.3 and 2.0 m, got " + FormatDouble(info.gauge_m));
  }
  info.bed = s.String("bed", false);
  if (!info.bed.empty() && info.bed != "concrete" && info.bed != "ballast" && info.bed != "floor") {
    throw s.Error("bed", "expected concrete | ballast | floor, got \"" + info.bed + "\"");
  }
  if (const toml::node* v = s.Get("vehicles")) {
    const toml::array* list = v->as_array();
    if (list == nullptr) throw s.Error("vehicles", "expected a list of vehicle class names, e.g. [\"two_axle_car\"]");
    for (const toml::node& e : *list) {
      const auto name = e.value<std::string>();
      if (!name || name->empty()) throw s.Error("vehicles", "expected a list of non-empty strings (vehicle class names or class files)");
      if (std::find(info.vehicles.begin(), info.vehicles.end(), *name) != info.vehicles.end()) {
        throw s.Error("vehicles", "names \"" + *name + "\" twice");
      }
      info.vehicles.push_back(*name);
    }
    if (info.vehicles.empty()) throw s.Error("vehicles", "expected at least one vehicle class (or leave the key out)");
  }

  const toml::node* channels_node = top.Get("channel");
  if (channels_node == nullptr || !channels_node->is_array_of_tables()) {
    throw InputError({.file = file, .field = "channel"}, "expected at least one [[channel]] table");
  }

  std::set<std::string> names;
  for (const toml::node& node : *channels_node->as_array()) {
    if (!node.is_table()) throw InputError({.file = file, .field = "channel"}, "expected [[channel]] tables");
    TableReader c(*node.as_table(), file, "channel.",
                  {"name", "file", "quantity", "instrument", "format", "x", "y", "half_base_m",
                   "spacing_m", "speed_mph", "delimiter"});
    ChannelSpec spec;
    spec.manifest_line = static_cast<std::int64_t>(node.source().begin.line);
    spec.name = c.String("name", true);
    if (spec.name.empty()) throw c.Error("name", "expected a non-empty channel name");
    if (!names.insert(spec.name).second) {
      throw c.Error("name", "expected a unique channel name; \"" + spec.name + "\" is used twice");
    }
    const std::string quantity = c.String("quantity", true);
    const auto q = ParseQuantity(quantity);
    if (!q) throw c.Error("quantity", "unknown quantity \"" + quantity + "\"; expected " + AllQuantityNames());
    spec.quantity = *q;
    const std::string instrument = c.String("instrument", true);
    const auto ins = ParseInstrument(instrument);
    if (!ins) throw c.Error("instrument", "unknown instrument \"" + instrument + "\"; expected " + AllInstrumentNames());
    spec.instrument = *ins;
    if (!InstrumentMeasures(spec.instrument, spec.quantity)) {
      throw c.Error("instrument", "a " + instrument + " instrument cannot measure " + quantity +
                                      "; it measures " + QuantitiesMeasuredBy(spec.instrument));
    }
    spec.format = c.String("format", true);
    if (spec.format != "chart" && spec.format != "logged") {
      throw c.Error("format", "expected chart | logged, got \"" + spec.format + "\"");
    }
    const std::string file_as_written = c.String("file", true);
    spec.file = ResolveInside(c, survey.dir, file_as_written);
    spec.file_relative = fs::path(file_as_written).lexically_normal().string();
    spec.file_display = (survey.dir / file_as_written).lexically_normal().string();
    spec.x = ReadColumn(c, "x", true, Dimension::kLength);
    spec.y = ReadColumn(c, "y", false, MeasuredDimension(spec.instrument));
    spec.half_base_m = c.Positive("half_base_m", false, "half base b of the measuring vehicle in m");
    if (NeedsHalfBase(spec.instrument) && !spec.half_base_m) {
      throw c.Error("half_base_m", "expected this key: a " + instrument +
                                       " record needs the half base b of the measuring vehicle (m)");
    }
    if (spec.half_base_m && *spec.half_base_m > 20) {
      throw c.Error("half_base_m", "expected a half base of at most 20 m, got " + FormatDouble(*spec.half_base_m));
    }
    spec.spacing_m = c.Positive("spacing_m", false, "grid spacing in m");
    if (spec.spacing_m && spec.format != "chart") {
      throw c.Error("spacing_m", "applies to charts only; a logged record keeps its own sample step");
    }
    spec.speed_mph = c.Positive("speed_mph", false, "speed in mph");
    if (spec.x.unit.dimension == Dimension::kTime && !spec.speed_mph) {
      throw c.Error("speed_mph", "expected this key: a record against time (x in s) needs the "
                                 "constant speed to turn time into distance");
    }
    if (spec.instrument == Instrument::kAxleAccelerometer && !spec.speed_mph) {
      throw c.Error("speed_mph", "expected this key: an axle accelerometer record needs the "
                                 "vehicle's speed (eq 3.19-3.20)");
    }
    if (spec.speed_mph && *spec.speed_mph > 100) {
      throw c.Error("speed_mph", "expected a manriding speed of at most 100 mph, got " + FormatDouble(*spec.speed_mph));
    }
    const std::string delimiter = c.String("delimiter", false);
    if (!delimiter.empty()) {
      if (delimiter != "," && delimiter != ";" && delimiter != "\t") {
        throw c.Error("delimiter", "expected \",\", \";\" or \"\\t\"");
      }
      spec.delimiter = delimiter[0];
    }
    // The table as written, for provenance (toml++ gives JSON text of a table).
    std::ostringstream json;
    json << toml::json_formatter{*node.as_table()};
    spec.as_written = Json::parse(json.str());
    survey.channels.push_back(std::move(spec));
  }
  ReadSections(top, info.sections);
  return survey;
}

}  // namespace trackride::ingest
