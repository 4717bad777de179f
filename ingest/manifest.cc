#include "ingest/manifest.h"

#include <toml++/toml.h>

#include <algorithm>

#include "core/error.h"
#include "core/toml_reader.h"

namespace trackride::ingest {
namespace {

namespace fs = std::filesystem;

// Where the manifest is: `path` names a survey folder or its survey.toml.
Survey LocateManifest(const fs::path& path) {
  Survey survey;
  std::error_code ec;
  survey.manifest = fs::is_directory(path, ec) ? path / "survey.toml" : path;
  survey.manifest_display = survey.manifest.lexically_normal().string();
  survey.dir =
      survey.manifest.parent_path().empty() ? fs::path(".") : survey.manifest.parent_path();
  if (!fs::is_regular_file(survey.manifest, ec)) {
    throw InputError({.file = survey.manifest_display},
                     "expected a survey folder with a survey.toml, or a survey.toml");
  }
  return survey;
}

// The [[channel]] tables, at least one.
std::vector<ChannelSpec> ReadChannels(const TomlTable& top, const fs::path& dir) {
  const toml::node* list = top.Get("channel");
  if (list == nullptr || !list->is_array_of_tables()) {
    throw InputError({.file = top.file(), .field = "channel"},
                     "expected at least one [[channel]] table");
  }
  std::vector<ChannelSpec> channels;
  for (const toml::node& node : *list->as_array()) {
    if (!node.is_table())
      throw InputError({.file = top.file(), .field = "channel"}, "expected [[channel]] tables");
    channels.push_back(ReadChannel(*node.as_table(), top.file(), dir, channels));
  }
  return channels;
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
  Survey survey = LocateManifest(path);
  const std::string& file = survey.manifest_display;
  const toml::table root = ParseTomlFile(survey.manifest, file);
  const TomlTable top(root, file, "", kManifestTables);
  const toml::node* survey_node = top.Get("survey");
  if (survey_node == nullptr || !survey_node->is_table()) {
    throw InputError({.file = file, .field = "survey"}, "expected a [survey] table");
  }
  survey.info = ReadSurvey(*survey_node->as_table(), file, DateForm::kTomlDate);
  survey.channels = ReadChannels(top, survey.dir);
  ReadSections(top, survey.info.sections);
  return survey;
}

}  // namespace trackride::ingest
