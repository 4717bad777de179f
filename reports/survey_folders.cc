#include "reports/survey_folders.h"

#include <initializer_list>
#include <map>
#include <set>

#include "core/data_dir.h"

namespace trackride::reports {
namespace fs = std::filesystem;

namespace {

constexpr char kSpeedsFile[] = "5-speeds/speeds.json";

std::string SurveyText(const SurveyInfo& s) { return s.colliery + ", " + s.road + " on " + s.date; }

bool Listed(const StageFolder& f, const std::string& name) {
  for (const InputFile& have : f.files) {
    if (have.path == name) return true;
  }
  return false;
}

void Hash(StageFolder& f, const std::string& name) {
  const fs::path p = f.dir / name;
  if (!Listed(f, name) && fs::is_regular_file(p)) f.files.push_back({name, Sha256File(p)});
}

// An artefact's data file, with the hash its reader checked against the bytes.
void AddDataFile(StageFolder& f, const InputFile& data) {
  if (!Listed(f, data.path)) f.files.push_back(data);
}

StageFolder OpenStage(const fs::path& dir, const std::string& stage, const SurveyInfo* survey) {
  StageFolder f;
  f.stage = stage;
  f.dir = dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError({.file = dir.string()}, "expected the folder written by trackride " + stage);
  }
  f.index = ReadStageIndex(dir, stage);
  Hash(f, "index.json");
  if (survey != nullptr) {
    const SurveyInfo& s = f.index.survey;
    if (s.colliery != survey->colliery || s.road != survey->road || s.date != survey->date ||
        s.gauge_m != survey->gauge_m) {
      throw InputError({.file = (dir / "index.json").string(), .field = "survey"},
                       "is the survey of " + SurveyText(s) + ", not that of the ingest folder (" +
                           SurveyText(*survey) + ")");
    }
  }
  return f;
}

// Checks that the files a stage recorded as its inputs are the files now in `from`:
// `prefix` is how the stage names that folder in its provenance ("" or "fit/").
void CheckInputs(const Json& provenance, const std::string& stage, const std::string& prefix,
                 StageFolder& from, std::vector<Finding>& findings) {
  if (!provenance.contains("inputs") || !provenance["inputs"].is_array()) return;
  for (const Json& in : provenance["inputs"]) {
    if (!in.contains("path") || !in.contains("sha256")) continue;
    const std::string path = in["path"].get<std::string>();
    if (!prefix.empty() && path.rfind(prefix, 0) != 0) continue;
    if (prefix.empty() && path.find('/') != std::string::npos) continue;  // another kind of input
    const std::string name = path.substr(prefix.size());
    Hash(from, name);
    std::string now;
    for (const InputFile& f : from.files) {
      if (f.path == name) now = f.sha256;
    }
    if (now == in["sha256"].get<std::string>()) continue;
    findings.push_back({Finding::Level::kStop, stage,
                        now.empty()
                            ? "the " + stage + " stage read " + from.stage + "/" + name +
                                  ", which is not in the " + from.stage + " folder now"
                            : "the " + stage + " stage was made from another " + from.stage + "/" +
                                  name + " than the one in the " + from.stage +
                                  " folder now (SHA-256 differs): run the stages after " +
                                  from.stage + " again"});
  }
}

std::string Version(const Json& provenance) {
  return provenance.contains("trackride_version") && provenance["trackride_version"].is_string()
             ? provenance["trackride_version"].get<std::string>()
             : "";
}

enum class Kind { kObject, kArray, kString, kNumber, kBool, kAny };

// The members the report reads of an object of speeds.json, each of the kind given (or null
// where `nullable`); InputError naming the field's path otherwise.
void Need(const Json& j, const std::string& path,
          std::initializer_list<std::pair<const char*, Kind>> members, bool nullable = false) {
  for (const auto& [key, kind] : members) {
    const Json& m = Member(j, key, path);
    const bool ok =
        kind == Kind::kAny || (nullable && m.is_null()) ||
        (kind == Kind::kObject && m.is_object()) || (kind == Kind::kArray && m.is_array()) ||
        (kind == Kind::kString && m.is_string()) || (kind == Kind::kNumber && m.is_number()) ||
        (kind == Kind::kBool && m.is_boolean());
    if (!ok) throw InputError({.file = kSpeedsFile, .field = path + key}, "has the wrong type");
  }
}

void NeedLimit(const Json& l, const std::string& path) {
  Need(l, path,
       {{"below_min_speed", Kind::kBool},
        {"at_max_speed", Kind::kBool},
        {"faster_passing_windows_mph", Kind::kArray},
        {"at_limit", Kind::kObject}});
  Need(l, path, {{"speed", Kind::kObject}, {"at_first_failure", Kind::kObject}}, true);
}

// The layout of speeds.json (docs/formats.md) as far as the report reads it, so that a
// truncated or hand-edited file is bad input with its field named, never a crash.
void CheckSpeedsLayout(const Json& s) {
  Need(s, "",
       {{"inputs", Kind::kArray},
        {"search", Kind::kObject},
        {"criteria", Kind::kObject},
        {"classes", Kind::kArray},
        {"warnings", Kind::kArray},
        {"provenance", Kind::kObject}});
  const Json& ride = Member(s["criteria"], "ride", "criteria.");
  Need(ride, "criteria.ride.",
       {{"exposures", Kind::kArray}, {"z", Kind::kObject}, {"xy", Kind::kObject}});
  for (const char* axis : {"z", "xy"}) {
    const std::string at = std::string("criteria.ride.") + axis + ".";
    Need(ride[axis], at, {{"reference_mps2", Kind::kArray}, {"shape", Kind::kArray}});
    if (ride[axis]["reference_mps2"].size() != ride["exposures"].size()) {
      throw InputError({.file = kSpeedsFile, .field = at + "reference_mps2"},
                       "expected one level per exposure");
    }
  }
  Need(s["criteria"], "criteria.",
       {{"wheel_climb", Kind::kObject},
        {"wheel_lift", Kind::kObject},
        {"kinematic", Kind::kObject}});
  for (std::size_t i = 0; i < s["inputs"].size(); ++i) {
    Need(s["inputs"][i], "inputs[" + std::to_string(i) + "].",
         {{"quantity", Kind::kString},
          {"A", Kind::kNumber},
          {"n", Kind::kNumber},
          {"conservative_inputs", Kind::kArray}});
  }
  for (std::size_t i = 0; i < s["classes"].size(); ++i) {
    const Json& c = s["classes"][i];
    const std::string at = "classes[" + std::to_string(i) + "].";
    Need(c, at,
         {{"class", Kind::kObject},
          {"flags", Kind::kArray},
          {"kinematic", Kind::kArray},
          {"checks", Kind::kArray},
          {"at_max_speed", Kind::kBool}});
    Need(c, at,
         {{"permissible", Kind::kObject},
          {"at_fitted_A", Kind::kObject},
          {"gap", Kind::kString},
          {"governing", Kind::kString}},
         true);
    Need(c["class"], at + "class.", {{"name", Kind::kString}});
    for (std::size_t k = 0; k < c["checks"].size(); ++k) {
      const Json& check = c["checks"][k];
      const std::string ck = at + "checks[" + std::to_string(k) + "].";
      Need(check, ck,
           {{"name", Kind::kString},
            {"criterion", Kind::kString},
            {"input", Kind::kString},
            {"permissible", Kind::kObject},
            {"at_fitted_A", Kind::kObject},
            {"flags", Kind::kArray}});
      NeedLimit(check["permissible"], ck + "permissible.");
      NeedLimit(check["at_fitted_A"], ck + "at_fitted_A.");
      if (check.contains("A_max")) Need(check["A_max"], ck + "A_max.", {{"rows", Kind::kArray}});
    }
    for (std::size_t k = 0; k < c["kinematic"].size(); ++k) {
      Need(c["kinematic"][k], at + "kinematic[" + std::to_string(k) + "].",
           {{"criterion", Kind::kString}, {"channel", Kind::kString}, {"checked", Kind::kBool}});
    }
  }
}

}  // namespace

const Json& Member(const Json& j, const std::string& key, const std::string& path) {
  if (!j.is_object() || !j.contains(key)) {
    throw InputError({.file = kSpeedsFile, .field = path + key}, "expected this member");
  }
  return j.at(key);
}

namespace {

// Each item a psd or invert folder lists, read and hashed.
void ReadSpectra(StageFolder& f, std::vector<SpectrumArtefact>& out,
                 std::vector<std::string>& items) {
  for (const std::string& item : f.index.items) {
    out.push_back(ReadSpectrumItem(f.dir, f.index, item));
    items.push_back(item);
    Hash(f, item);
    AddDataFile(f, out.back().data_file);
  }
}

void ReadChannelsAndSpectra(const ReportInput& in, ProcessedSurvey& p) {
  for (const std::string& item : p.stage.ingest.index.items) {
    p.channels.push_back(ReadChannelItem(in.ingest, p.stage.ingest.index, item));
    p.channel_items.push_back(item);
    Hash(p.stage.ingest, item);
    AddDataFile(p.stage.ingest, p.channels.back().data_file);
  }
  ReadSpectra(p.stage.psd, p.measured, p.measured_items);
  ReadSpectra(p.stage.invert, p.track, p.track_items);
}

// The fit folder's one fits.json, of the same write as its index.
void ReadFits(const fs::path& dir, ProcessedSurvey& p) {
  if (p.stage.fit.index.items.size() != 1) {
    throw InputError({.file = (dir / "index.json").string(), .field = "items"},
                     "expected one fits.json");
  }
  const std::string fits_item = p.stage.fit.index.items.front();
  const fs::path fits = FileInFolder(dir, fits_item, (dir / "index.json").string(), "items");
  p.fits = ReadFitsArtefact(fits);
  CheckSameWrite(p.stage.fit.index, p.fits.write_id, fits.string());
  Hash(p.stage.fit, fits_item);
  Hash(p.stage.fit, kResidualsFileName);
}

// speeds.json: trackride's, of the same write as its index, of the ingest folder's survey, and
// laid out as the report reads it.
void ReadSpeeds(const fs::path& dir, ProcessedSurvey& p) {
  const fs::path speeds_json = dir / "speeds.json";
  p.speeds = ReadJsonFile(speeds_json);
  Hash(p.stage.speeds, "speeds.json");
  Hash(p.stage.speeds, "speeds.csv");
  Hash(p.stage.speeds, "amax.csv");
  Hash(p.stage.speeds, "speeds.md");
  if (!p.speeds.is_object() || p.speeds.value("artefact", "") != "trackride.speeds") {
    throw InputError({.file = speeds_json.string(), .field = "artefact"},
                     "expected \"trackride.speeds\"");
  }
  if (p.speeds.value("format_version", 0) != 1) {
    throw InputError({.file = speeds_json.string(), .field = "format_version"}, "expected 1");
  }
  const Json& write_id = Member(p.speeds, "write_id", "");
  CheckSameWrite(p.stage.speeds.index, write_id.is_string() ? write_id.get<std::string>() : "",
                 speeds_json.string());
  if (Member(p.speeds, "survey", "").is_null()) {
    throw InputError({.file = speeds_json.string(), .field = "survey"},
                     "is null (a design study): the report is of a surveyed road");
  }
  const SurveyInfo s = SurveyInfoFromJson(p.speeds["survey"], speeds_json.string());
  if (s.colliery != p.survey.colliery || s.road != p.survey.road || s.date != p.survey.date) {
    throw InputError({.file = speeds_json.string(), .field = "survey"},
                     "is the survey of " + SurveyText(s) + ", not that of the ingest folder (" +
                         SurveyText(p.survey) + ")");
  }
  CheckSpeedsLayout(p.speeds);
}

// Each stage against the files now beside it, and what the speeds stage could not check.
void CheckStagesAgree(ProcessedSurvey& p) {
  CheckInputs(p.stage.psd.index.provenance, "psd", "", p.stage.ingest, p.findings);
  CheckInputs(p.stage.invert.index.provenance, "invert", "", p.stage.psd, p.findings);
  CheckInputs(p.fits.provenance, "fit", "", p.stage.invert, p.findings);
  const Json& speeds_prov = Member(p.speeds, "provenance", "");
  CheckInputs(speeds_prov, "speeds", "fit/", p.stage.fit, p.findings);
  CheckInputs(speeds_prov, "speeds", "ingest/", p.stage.ingest, p.findings);
  bool speeds_read_ingest = false;
  for (const Json& i : speeds_prov.value("inputs", Json::array())) {
    if (i.value("path", "").rfind("ingest/", 0) == 0) speeds_read_ingest = true;
  }
  if (!speeds_read_ingest) {
    p.findings.push_back(
        {Finding::Level::kCaution, "speeds",
         "the speeds stage was run without the survey record (--ingest): twist and change of "
         "gradient were not checked"});
  }
  for (const ChannelArtefact& c : p.channels) {
    bool has = false;
    for (const SpectrumArtefact& t : p.track) has = has || t.channel.name == c.channel.name;
    if (!has) {
      p.findings.push_back(
          {Finding::Level::kCaution, "psd",
           "channel " + c.channel.name + " has no track spectrum (psd or invert did not take it)"});
    }
  }
}

// The reference spectra the fit compared with, as the data folder holds them now.
void LoadFitReferences(ProcessedSurvey& p) {
  std::vector<std::pair<std::string, std::string>> wanted;
  std::set<std::string> seen;
  for (const RoughnessFit& f : p.fits.fits) {
    for (const ReferenceComparison& c : f.comparisons) {
      if (seen.insert(c.file + "\n" + c.id).second) wanted.push_back({c.file, c.id});
    }
  }
  std::vector<std::string> missing;
  if (!wanted.empty())
    p.references = LoadReferenceCurves(DataPath(DataKind::kReferences), wanted, missing);
  for (const std::string& m : missing) {
    p.findings.push_back(
        {Finding::Level::kCaution, "report",
         "reference spectrum " + m + " named by the fit is not in the data folder: not drawn"});
  }
  std::map<std::string, std::string> used;  // as the fit read them
  for (const Json& i : p.fits.provenance.value("inputs", Json::array())) {
    const std::string path = i.value("path", "");
    if (path.rfind("references/", 0) == 0) used[path] = i.value("sha256", "");
  }
  for (const InputFile& f : p.references.files) {
    if (used.count(f.path) && used[f.path] != f.sha256) {
      p.findings.push_back(
          {Finding::Level::kCaution, "report",
           f.path + " has changed since the fit compared with it: the curves drawn are the file's "
                    "values now, the ratios in the tables are the fit's"});
    }
  }
}

// One trackride made every stage, and the report is of the same version.
void CheckOneVersion(ProcessedSurvey& p) {
  std::set<std::string> versions{
      Version(p.stage.ingest.index.provenance), Version(p.stage.psd.index.provenance),
      Version(p.stage.invert.index.provenance), Version(p.fits.provenance),
      Version(Member(p.speeds, "provenance", ""))};
  versions.insert(std::string(TrackrideVersion()));
  versions.erase("");
  if (versions.size() > 1) {
    std::string list;
    for (const std::string& v : versions) list += (list.empty() ? "" : ", ") + v;
    p.findings.push_back(
        {Finding::Level::kCaution, "report",
         "the stages and this report were made by different trackride versions (" + list + ")"});
  }
}

}  // namespace

ProcessedSurvey ReadProcessedSurvey(const ReportInput& in) {
  ProcessedSurvey p;
  p.stage.ingest = OpenStage(in.ingest, "ingest", nullptr);
  p.survey = p.stage.ingest.index.survey;
  p.stage.psd = OpenStage(in.psd, "psd", &p.survey);
  p.stage.invert = OpenStage(in.invert, "invert", &p.survey);
  p.stage.fit = OpenStage(in.fit, "fit", &p.survey);
  p.stage.speeds = OpenStage(in.speeds, "speeds", &p.survey);
  ReadChannelsAndSpectra(in, p);
  ReadFits(in.fit, p);
  ReadSpeeds(in.speeds, p);
  CheckStagesAgree(p);
  LoadFitReferences(p);
  CheckOneVersion(p);
  return p;
}

}  // namespace trackride::reports
