#include "ingest/manifest.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/physical_ranges.h"
#include "core/toml_reader.h"

namespace trackride::ingest {
namespace {

namespace fs = std::filesystem;

std::string FormatDate(const toml::date& d) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02d", static_cast<int>(d.year),
                static_cast<int>(d.month), static_cast<int>(d.day));
  return buf;
}

ColumnSpec ReadColumn(const TomlTable& channel, const std::string& key, bool is_x, Dimension y_dim) {
  const toml::node* node = channel.Get(key);
  if (node == nullptr || !node->is_table()) {
    throw channel.Error(key, "expected an inline table { column = \"...\", units = \"...\" }");
  }
  TomlTable t(*node->as_table(), channel.file(), "channel." + key + ".", {"column", "units"});
  ColumnSpec spec;
  spec.column = t.Name("column");
  const std::string units = t.Name("units");
  const auto unit = FindUnit(units);
  const std::string allowed = is_x ? UnitNamesOf(Dimension::kLength) + ", s"
                                   : UnitNamesOf(y_dim);
  if (!unit) {
    throw t.Error("units", "unknown unit \"" + units + "\"" + DidYouMean(units, AllUnitNames()) +
                               "; expected one of " + allowed);
  }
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
// absolute path, no symbolic link out). Each refusal says which: a name too long for the
// system, a link loop, or a path leading out.
fs::path ResolveInside(const TomlTable& channel, const fs::path& dir, const std::string& file) {
  const fs::path rel(file);
  if (file.empty() || rel.is_absolute()) {
    throw channel.Error("file", "expected a path relative to survey.toml, got \"" + file + "\"");
  }
  if (HasControl(file)) {  // NUL among them: the system would read only the part before it
    throw channel.Error("file", "expected a file name without NUL or control characters, got \"" + file + "\"");
  }
  constexpr std::size_t kMaxName = 255, kMaxPath = 4095;  // NAME_MAX and PATH_MAX - 1 on Linux
  for (const fs::path& part : rel) {
    if (part.native().size() > kMaxName) {
      throw channel.Error("file", "expected file and folder names of at most " + std::to_string(kMaxName) +
                                      " bytes; one part of \"" + file.substr(0, 60) + "...\" has " +
                                      std::to_string(part.native().size()));
    }
  }
  if ((dir / rel).native().size() > kMaxPath) {
    throw channel.Error("file", "expected a path of at most " + std::to_string(kMaxPath) + " bytes, got " +
                                    std::to_string((dir / rel).native().size()));
  }
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(dir, ec);
  const fs::path full = fs::weakly_canonical(dir / rel, ec);
  if (ec == std::errc::too_many_symbolic_link_levels) {
    throw channel.Error("file", "expected a file, but \"" + file + "\" is a loop of symbolic links");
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

// The [[section]] tables: named, not reversed, not overlapping (the record's extent is checked
// where the record is known, pipeline/sections.cc).
void ReadSections(const TomlTable& top, std::vector<NamedSection>& out) {
  const toml::node* list = top.Get("section");
  if (list == nullptr) return;
  if (!list->is_array_of_tables()) throw top.Error("section", "expected [[section]] tables (name, from_m, to_m)");
  for (const toml::node& node : *list->as_array()) {
    const TomlTable t(*node.as_table(), top.file(), "section.", {"name", "from_m", "to_m"});
    NamedSection s{.name = t.Name("name"), .manifest_line = static_cast<std::int64_t>(node.source().begin.line)};
    s.from_m = t.Number("from_m", -kMaxDistance_m, kMaxDistance_m, "chainage in m where the section starts");
    s.to_m = t.Number("to_m", -kMaxDistance_m, kMaxDistance_m, "chainage in m where the section ends");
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

  const TomlTable top(root, file, "", {"survey", "channel", "section"});
  const toml::node* survey_node = top.Get("survey");
  if (survey_node == nullptr || !survey_node->is_table()) {
    throw InputError({.file = file, .field = "survey"}, "expected a [survey] table");
  }
  const TomlTable s(*survey_node->as_table(), file, "survey.",
                    {"colliery", "road", "date", "gauge_m", "bed", "vehicles"});
  SurveyInfo& info = survey.info;
  info.colliery = s.Name("colliery");
  info.road = s.Name("road");
  {
    const toml::node* d = s.Get("date");
    if (d == nullptr) throw s.Error("date", "expected this key (a date such as 1983-10-04)");
    if (const auto* date = d->as_date()) {
      info.date = FormatDate(date->get());
    } else {
      throw s.Error("date", "expected a TOML date such as 1983-10-04");
    }
  }
  info.gauge_m = s.Number("gauge_m", kTrackGauge_m.min, kTrackGauge_m.max, "a track gauge 2a in m");
  info.bed = s.OptionalName("bed").value_or("");
  if (!info.bed.empty() && info.bed != "concrete" && info.bed != "ballast" && info.bed != "floor") {
    throw s.Error("bed", "expected concrete | ballast | floor, got \"" + info.bed + "\"" +
                             DidYouMean(info.bed, {"concrete", "ballast", "floor"}));
  }
  if (const toml::node* v = s.Get("vehicles")) {
    const toml::array* list = v->as_array();
    if (list == nullptr) throw s.Error("vehicles", "expected a list of vehicle class names, e.g. [\"two_axle_car\"]");
    for (const toml::node& e : *list) {
      const auto name = e.value<std::string>();
      if (!name || name->empty() || HasControl(*name)) throw s.Error("vehicles", "expected a list of non-empty strings (vehicle class names or class files) without control characters");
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
    const TomlTable c(*node.as_table(), file, "channel.",
                  {"name", "file", "quantity", "instrument", "format", "x", "y", "half_base_m",
                   "spacing_m", "speed_mph", "delimiter"});
    ChannelSpec spec;
    spec.manifest_line = static_cast<std::int64_t>(node.source().begin.line);
    spec.name = c.Name("name");
    if (!names.insert(spec.name).second) {
      throw c.Error("name", "expected a unique channel name; \"" + spec.name + "\" is used twice");
    }
    const std::string quantity = c.Name("quantity");
    const auto q = ParseQuantity(quantity);
    if (!q) {
      throw c.Error("quantity", "unknown quantity \"" + quantity + "\"" + DidYouMean(quantity, QuantityNames()) +
                                    "; expected " + AllQuantityNames());
    }
    spec.quantity = *q;
    const std::string instrument = c.Name("instrument");
    const auto ins = ParseInstrument(instrument);
    if (!ins) {
      throw c.Error("instrument", "unknown instrument \"" + instrument + "\"" +
                                      DidYouMean(instrument, InstrumentNames()) + "; expected " + AllInstrumentNames());
    }
    spec.instrument = *ins;
    if (!InstrumentMeasures(spec.instrument, spec.quantity)) {
      throw c.Error("instrument", "a " + instrument + " instrument cannot measure " + quantity +
                                      "; it measures " + QuantitiesMeasuredBy(spec.instrument));
    }
    spec.format = c.Name("format");
    if (spec.format != "chart" && spec.format != "logged") {
      throw c.Error("format", "expected chart | logged, got \"" + spec.format + "\"" +
                                  DidYouMean(spec.format, {"chart", "logged"}));
    }
    const std::string file_as_written = c.String("file");
    spec.file = ResolveInside(c, survey.dir, file_as_written);
    spec.file_relative = fs::path(file_as_written).lexically_normal().string();
    spec.file_display = (survey.dir / file_as_written).lexically_normal().string();
    spec.x = ReadColumn(c, "x", true, Dimension::kLength);
    spec.y = ReadColumn(c, "y", false, MeasuredDimension(spec.instrument));
    // Where a manifest's numbers must lie: physical bounds (core/physical_ranges.h; the
    // spacing's in core/channel.h), so that nothing absurd reaches the arithmetic of ingest (a
    // speed of 1e17 mph, a spacing of 5e-324 m).
    spec.half_base_m = c.OptionalNumber("half_base_m", kHalfBase_m.min, kHalfBase_m.max,
                                        "a half base b of the measuring vehicle in m");
    if (NeedsHalfBase(spec.instrument) && !spec.half_base_m) {
      throw c.Error("half_base_m", "expected this key: a " + instrument +
                                       " record needs the half base b of the measuring vehicle (m)");
    }
    spec.spacing_m = c.OptionalNumber("spacing_m", kMinSpacing_m, kMaxSpacing_m, "a grid spacing in m");
    if (spec.spacing_m && spec.format != "chart") {
      throw c.Error("spacing_m", "applies to charts only; a logged record keeps its own sample step");
    }
    spec.speed_mph = c.OptionalNumber("speed_mph", kSurveySpeed_mph.min, kSurveySpeed_mph.max,
                                      "a manriding speed in mph");
    if (spec.x.unit.dimension == Dimension::kTime && !spec.speed_mph) {
      throw c.Error("speed_mph", "expected this key: a record against time (x in s) needs the "
                                 "constant speed to turn time into distance");
    }
    if (spec.instrument == Instrument::kAxleAccelerometer && !spec.speed_mph) {
      throw c.Error("speed_mph", "expected this key: an axle accelerometer record needs the "
                                 "vehicle's speed (eq 3.19-3.20)");
    }
    const std::string delimiter = c.OptionalString("delimiter").value_or("");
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
