#include "pipeline/sections.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "pipeline/stages.h"

namespace trackride::pipeline {
namespace {

namespace fs = std::filesystem;

// Chainages closer than this are the same point (rounding of a grid's start and step).
constexpr double kChainageTolM = 1e-6;

}  // namespace

std::string SectionFolderName(const std::string& name) {
  std::string s;
  for (char c : name) s += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '-';
  return s.empty() ? "section" : s;
}

void SectionOptions::Validate() const {
  if (!(length_m >= 0 && std::isfinite(length_m))) {
    throw ValueError("length_m", "expected a length >= 0 m (0: none), got " + FormatDouble(length_m) + " m");
  }
  if (!(overlap_m >= 0 && (length_m == 0 ? overlap_m == 0 : overlap_m < length_m))) {
    throw ValueError("overlap_m", "expected 0 <= overlap < the section length " + FormatDouble(length_m) +
                                      " m (and a section length with it), got " + FormatDouble(overlap_m) + " m");
  }
  if (!(train_m > 0 && std::isfinite(train_m))) {
    throw ValueError("train_m", "expected a train length > 0 m, got " + FormatDouble(train_m) + " m");
  }
}

Json SectionOptions::ToJson() const {
  return {{"section_m", length_m}, {"section_overlap_m", overlap_m}, {"section_train_m", train_m}};
}

std::array<double, 2> RecordExtent(const std::vector<ingest::IngestedChannel>& channels) {
  std::array<double, 2> e{INFINITY, -INFINITY};
  for (const ingest::IngestedChannel& ch : channels) {
    for (const Segment& s : ch.channel.segments) {
      if (s.values.empty()) continue;
      e[0] = std::min(e[0], s.start_m);
      e[1] = std::max(e[1], s.start_m + static_cast<double>(s.values.size()) * ch.channel.spacing_m);
    }
  }
  return e;
}

std::vector<NamedSection> PlanSections(const ingest::IngestResult& road, const SectionOptions& o,
                                       std::vector<std::string>& warnings) {
  o.Validate();
  const auto [x0, x1] = RecordExtent(road.channels);
  const std::vector<NamedSection>& named = road.survey.info.sections;
  std::vector<NamedSection> out;
  if (o.length_m > 0) {
    if (!named.empty()) {
      warnings.push_back("--section-m is given: the manifest's [[section]] tables are not used");
    }
    const double step = o.length_m - o.overlap_m;
    for (int k = 0;; ++k) {
      const double from = x0 + k * step;
      if (from >= x1 - kChainageTolM) break;
      char name[32];
      std::snprintf(name, sizeof name, "S%03d", k + 1);
      out.push_back({.name = name, .from_m = from, .to_m = std::min(from + o.length_m, x1)});
      if (from + o.length_m >= x1 - kChainageTolM) break;
    }
    return out;
  }
  for (const NamedSection& s : named) {
    if (s.from_m < x0 - kChainageTolM || s.to_m > x1 + kChainageTolM) {
      throw InputError({.file = road.survey.manifest_display, .line = s.manifest_line, .field = "section.from_m"},
                       "section \"" + s.name + "\" (" + FormatDouble(s.from_m) + " to " + FormatDouble(s.to_m) +
                           " m) lies outside the record (" + FormatDouble(x0) + " to " + FormatDouble(x1) + " m)");
    }
    out.push_back(s);
  }
  return out;
}

ingest::IngestResult CutToSection(const ingest::IngestResult& road, const NamedSection& s, int min_points) {
  ingest::IngestResult cut;
  cut.survey = road.survey;
  cut.manifest_sha256 = road.manifest_sha256;
  for (const ingest::IngestedChannel& ch : road.channels) {
    ingest::IngestedChannel c = ch;
    c.channel.segments.clear();
    c.report.short_segments.clear();
    const double dx = ch.channel.spacing_m;
    for (const Segment& seg : ch.channel.segments) {
      // Samples i with s.from <= start + i dx < s.to.
      const double first = std::ceil((s.from_m - seg.start_m) / dx - 1e-9);
      const double end = std::ceil((s.to_m - seg.start_m) / dx - 1e-9);
      const auto i0 = static_cast<std::ptrdiff_t>(std::max(0.0, first));
      const auto i1 = static_cast<std::ptrdiff_t>(std::min(static_cast<double>(seg.values.size()), end));
      if (i1 <= i0) continue;
      Segment part{.start_m = seg.start_m + static_cast<double>(i0) * dx,
                   .values = {seg.values.begin() + i0, seg.values.begin() + i1}};
      if (static_cast<int>(part.values.size()) < min_points) c.report.short_segments.push_back(c.channel.segments.size());
      c.channel.segments.push_back(std::move(part));
    }
    if (c.channel.segments.empty()) continue;
    c.channel.gaps.clear();
    for (const Gap& g : ch.channel.gaps) {
      if (g.start_m < s.to_m && g.end_m >= s.from_m) c.channel.gaps.push_back(g);
    }
    cut.channels.push_back(std::move(c));
  }
  return cut;
}

SectionFit FitSection(const ingest::IngestResult& road, const NamedSection& s, const ingest::IngestOptions& ingest,
                      const spectral::PsdOptions& psd, const inversion::InversionOptions& invert,
                      const fit::StageOptions& fit, const fs::path& references, const fs::path& dir,
                      const StageOptionNames& option_names) {
  SectionFit r{.section = s};
  r.folder = dir.parent_path().filename().string() + "/" + dir.filename().string();
  const ingest::IngestResult cut = CutToSection(road, s, ingest.min_points);
  if (cut.channels.empty()) {
    r.gap = "no channel has a sample in it";
    return r;
  }
  fs::create_directories(dir);
  const auto stage = [&](const char* folder, const char* name, const std::function<void(SubFolder&)>& run) {
    SubFolder sub(dir / folder);
    WithOptionNames(option_names.Of(name), [&] { run(sub); });
    sub.Finish();
  };
  const auto all = [](const BatchOutcome& b) {
    if (!b.errors.empty()) throw b.errors.front();
  };
  try {
    stage("1-ingest", "ingest", [&](SubFolder& f) {
      Json opts = ingest.ToJson();
      opts["section"] = {{"name", s.name}, {"from_m", s.from_m}, {"to_m", s.to_m}};
      Provenance basis{"ingest", opts, {{"survey.toml", cut.manifest_sha256}}};
      for (const auto& ch : cut.channels) basis.inputs.push_back(ch.input);
      f.SetWriteBasis(basis);
      ingest::WriteIngestOutput(cut, ingest, f.staging(), f.write_id());
    });
    stage("2-psd", "psd", [&](SubFolder& f) { all(PsdStage(dir / "1-ingest", psd, f, nullptr)); });
    stage("3-invert", "invert", [&](SubFolder& f) { all(InvertStage(dir / "2-psd", invert, f, nullptr, nullptr)); });
    stage("4-fit", "fit", [&](SubFolder& f) { r.fits = FitFolderStage(dir / "3-invert", fit, references, f); });
  } catch (const InputError& e) {
    fs::remove_all(dir);
    r.fits.reset();
    // The message names the section's own folder, not the run's staging folder.
    r.gap = "not fitted: " + std::string(WithinFolder(e, dir.parent_path().parent_path()).what());
  }
  return r;
}

}  // namespace trackride::pipeline
