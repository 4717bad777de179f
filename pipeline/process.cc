#include "pipeline/process.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "reports/html_report.h"

namespace trackride::pipeline {
namespace {

namespace fs = std::filesystem;

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A folder-to-folder stage's items must all succeed in a run: the others' errors first, then
// the first one thrown.
void RequireAll(const BatchOutcome& r, std::vector<InputError>* errors_before) {
  if (r.errors.empty()) return;
  if (errors_before != nullptr) errors_before->insert(errors_before->end(), r.errors.begin() + 1, r.errors.end());
  throw r.errors.front();
}

// `names` with each option spelled as process spells it: "--segment-m" as "--psd.segment-m".
OptionNames Prefixed(const OptionNames& names, const std::string& prefix) {
  OptionNames out = names;
  for (OptionName& n : out) n.option = "--" + prefix + n.option.substr(2);
  return out;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

Json ProcessOptions::ToJson() const {
  return Json{{"ingest", ingest.ToJson()}, {"psd", psd.ToJson()}, {"invert", invert.ToJson()},
              {"fit", fit.ToJson()},       {"speeds", speeds.ToJson()}};
}

ProcessResult ProcessSurvey(const fs::path& survey, const ProcessOptions& o, FolderWriter& out,
                            const StageProgress& progress, std::vector<InputError>* errors_before) {
  ProcessResult r;
  const fs::path& dir = out.staging();
  const auto stage = [&](int k, const char* name, const std::function<void(SubFolder&)>& run) {
    const auto t0 = std::chrono::steady_clock::now();
    if (progress) progress(name, -1);
    SubFolder sub(dir / kProcessStageFolders[k]);
    const std::string prefix = std::string(name) + ".";
    const std::size_t before = errors_before != nullptr ? errors_before->size() : 0;
    // A quantity's error names its option with the prefix, whichever file the stage adds to it.
    const OptionNames names = Prefixed(o.option_names.Of(name), prefix);
    try {
      WithOptionNames(names, [&] { WithOptionPrefix(prefix, [&] { run(sub); }); });
    } catch (const ForeignFileError&) {
      throw;
    } catch (const InputError& e) {
      if (errors_before != nullptr) {
        for (std::size_t i = before; i < errors_before->size(); ++i) {
          (*errors_before)[i] = WithinFolder(NamedByOption((*errors_before)[i], names), dir);
        }
      }
      throw WithinFolder(e, dir);
    }
    sub.Finish();
    if (progress) progress(name, Since(t0));
    return sub.write_id();
  };
  std::vector<std::pair<std::string, std::string>> ids;  // stage folder, write id

  ids.emplace_back(kProcessStageFolders[0], stage(0, "ingest", [&](SubFolder& f) { r.ingest = IngestStage(survey, o.ingest, f); }));
  // The run's own write: its options and the survey's files, as ingest read them.
  std::vector<std::string> section_warnings;
  const std::vector<NamedSection> planned = PlanSections(r.ingest, o.sections, section_warnings);
  Provenance basis{.command = "process", .options = o.ToJson(), .inputs = {{"survey.toml", r.ingest.manifest_sha256}}};
  if (!planned.empty()) basis.options["sections"] = o.sections.ToJson();
  for (const auto& ch : r.ingest.channels) basis.inputs.push_back(ch.input);
  out.SetWriteBasis(basis);
  for (const auto& ch : r.ingest.channels) {
    if (ch.channel.resampling && !ch.channel.resampling->note.empty()) {
      r.warnings.push_back("ingest: " + ch.channel.name + ": " + ch.channel.resampling->note);
    }
  }
  const auto folder = [&](int k) { return dir / kProcessStageFolders[k]; };
  ids.emplace_back(kProcessStageFolders[1], stage(1, "psd", [&](SubFolder& f) {
                     RequireAll(PsdStage(folder(0), o.psd, f, nullptr), errors_before);
                   }));
  ids.emplace_back(kProcessStageFolders[2], stage(2, "invert", [&](SubFolder& f) {
                     std::ostringstream warnings;
                     RequireAll(InvertStage(folder(1), o.invert, f, nullptr, &warnings), errors_before);
                     std::istringstream lines(warnings.str());
                     for (std::string line; std::getline(lines, line);) r.warnings.push_back("invert: " + line);
                   }));
  ids.emplace_back(kProcessStageFolders[3], stage(3, "fit", [&](SubFolder& f) {
                     r.fits = FitFolderStage(folder(2), o.fit, o.references, f);
                   }));
  for (const std::string& w : r.fits.warnings) r.warnings.push_back("fit: " + w);
  SectionsInput sections{.list = {}, .train_m = o.sections.train_m, .options = basis.options.value("sections", Json())};
  if (!planned.empty()) {
    // Each section through psd, invert and fit on its cut of the channels.
    const auto t0 = std::chrono::steady_clock::now();
    if (progress) progress("sections", -1);
    for (const std::string& w : section_warnings) r.warnings.push_back("sections: " + w);
    for (std::size_t i = 0; i < planned.size(); ++i) {
      char num[24];  // room for any size_t, so that no compiler sees a truncation
      std::snprintf(num, sizeof num, "%02zu-", i + 1);
      const fs::path sdir = dir / kSectionsFolder / (num + SectionFolderName(planned[i].name));
      SectionFit f = FitSection(r.ingest, planned[i], o.ingest, o.psd, o.invert, o.fit, o.references, sdir, o.option_names);
      speeds::SectionSpeeds s{.section = f.section, .fits_file = "", .inputs = {}, .gap = f.gap, .classes = {}};
      if (f.fits) {
        s.fits_file = f.folder + "/4-fit/" + kFitsFileName;
        for (const RoughnessFit& fit : f.fits->fits) s.inputs.push_back(speeds::RoughnessFromFit(fit, s.fits_file));
      } else {
        r.warnings.push_back("sections: " + f.section.name + ": " + f.gap);
      }
      sections.list.push_back(std::move(s));
      r.sections.push_back(std::move(f));
    }
    if (progress) progress("sections", Since(t0));
  }
  ids.emplace_back(kProcessStageFolders[4], stage(4, "speeds", [&](SubFolder& f) {
                     r.speeds = SpeedsFolderStage(folder(3), folder(0), o.speeds, f, sections);
                   }));
  for (const std::string& w : r.speeds.warnings) r.warnings.push_back("speeds: " + w);

  // The speed table at the top, the same bytes as the speeds stage's.
  for (const char* name : {speeds::kSpeedsCsvName, speeds::kSpeedsJsonName, speeds::kSpeedsMarkdownName}) {
    WriteFile(dir / name, Slurp(folder(4) / name));
  }
  {
    // The page an engineer signs, from the stage folders just written (reports/).
    const auto t0 = std::chrono::steady_clock::now();
    if (progress) progress("report", -1);
    WriteFile(dir / kReportFileName, reports::HtmlReport(reports::ProcessLayout(dir)));
    if (progress) progress("report", Since(t0));
  }
  Json stages = Json::array();
  for (const auto& [name, id] : ids) stages.push_back({{"folder", name}, {"write_id", id}});
  const Json j{{"artefact", "trackride.process"},
               {"format_version", 1},
               {"write_id", out.write_id()},
               {"survey", ToJson(r.ingest.survey.info)},
               {"stages", stages},
               {"warnings", r.warnings},
               {"provenance", ToJson(basis)}};
  WriteFile(dir / kProcessFileName, j.dump(2) + "\n");
  return r;
}

}  // namespace trackride::pipeline
