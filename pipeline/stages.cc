#include "pipeline/stages.h"

#include <functional>

#include "core/error.h"
#include "core/spectrum_columns.h"
#include "core/spectrum_io.h"
#include "fit/references.h"
#include "inversion/response.h"

namespace trackride::pipeline {
namespace {

namespace fs = std::filesystem;

// One item of a folder-to-folder stage: read it, compute, write its artefact into `out`, return
// the artefact's file name.
using ItemFunction = std::function<std::string(const std::string& item, const std::vector<InputFile>& inputs)>;

// Reads `in`/index.json (of stage `input_stage`), checks that every item is of the index's write
// before anything is computed (a mix is refused as a whole), sets the write id from `all` with
// every item's files, runs `one` on every item, and writes `out`'s index.json with the items
// written. A bad item is kept as an error and skipped; with none written no index is written.
BatchOutcome RunItems(const std::string& stage, const std::string& noun, const fs::path& in,
                      const std::string& input_stage, Provenance all, FolderWriter& out, const ItemFunction& one,
                      StageIndex& index) {
  index = ReadStageIndex(in, input_stage);
  if (index.items.empty()) {
    throw InputError({.file = (in / "index.json").string(), .field = "items"},
                     "expected at least one " + noun + " artefact");
  }
  const std::size_t n = index.items.size();
  std::vector<std::vector<InputFile>> files(n);
  std::vector<std::optional<InputError>> failed(n);
  Provenance basis = all;
  for (std::size_t i = 0; i < n; ++i) {
    try {
      files[i] = ArtefactFiles(in, index, index.items[i]);
      basis.inputs.insert(basis.inputs.end(), files[i].begin(), files[i].end());
    } catch (const ForeignFileError&) {
      throw;
    } catch (const InputError& e) {
      failed[i] = e;
    }
  }
  out.SetWriteBasis(basis);
  BatchOutcome r;
  r.items = n;
  for (std::size_t i = 0; i < n; ++i) {
    try {
      if (failed[i]) throw *failed[i];
      r.written.push_back(one(index.items[i], files[i]));
      all.inputs.insert(all.inputs.end(), files[i].begin(), files[i].end());
    } catch (const ForeignFileError&) {
      throw;  // the folder changed while it was read: nothing of it is trusted
    } catch (const InputError& e) {
      r.errors.push_back(e);
    }
  }
  if (r.written.empty()) return r;  // nothing to index: the caller reports the errors
  WriteStageIndex(out.staging(), {.stage = stage, .survey = index.survey, .items = r.written,
                                  .provenance = ToJson(all), .write_id = out.write_id()});
  return r;
}

}  // namespace

const OptionNames& StageOptionNames::Of(std::string_view stage) const {
  static const OptionNames kNone;
  const auto it = by_stage.find(stage);
  return it == by_stage.end() ? kNone : it->second;
}

InputError WithinFolder(const InputError& e, const fs::path& folder) {
  const std::string root = folder.string() + "/";
  const auto strip = [&](std::string text) {
    for (std::size_t at; (at = text.find(root)) != std::string::npos;) text.erase(at, root.size());
    return text;
  };
  InputLocation where = e.where();
  where.file = strip(where.file);
  return InputError(where, strip(e.problem()));
}

std::vector<InputFile> ArtefactFiles(const fs::path& dir, const StageIndex& index, const std::string& item) {
  const fs::path path = FileInFolder(dir, item, (dir / "index.json").string(), "items");
  const std::string file = path.string();
  std::vector<InputFile> files{{item, Sha256File(path)}};
  const Json j = ReadJsonFile(path);
  if (!j.is_object()) throw InputError({.file = file}, "expected a JSON object (an artefact)");
  // Without a write id it is no file of this write either.
  CheckSameWrite(index, j.contains("write_id") && j["write_id"].is_string() ? j["write_id"].get<std::string>() : "none",
                 file);
  // The data file the item's reader reads (DataFileOf: a JSON naming both fails here).
  if (j.contains("hdf5") || j.contains("csv")) {
    const DataFileName data = DataFileOf(j, file);
    const fs::path data_path = FileInFolder(dir, data.name, file, data.name_field);
    const auto stated = j.find(data.hash_field);
    const bool has_hash = stated != j.end() && stated->is_string();
    if (fs::exists(data_path))
      files.push_back({data.name, has_hash ? stated->get<std::string>() : ""});
  }
  return files;
}

ingest::IngestResult IngestStage(const fs::path& survey, const ingest::IngestOptions& o, FolderWriter& out) {
  ingest::IngestResult result = ingest::IngestSurvey(survey, o);
  Provenance basis{"ingest", o.ToJson(), {{"survey.toml", result.manifest_sha256}}};
  for (const auto& ch : result.channels) basis.inputs.push_back(ch.input);
  out.SetWriteBasis(basis);
  ingest::WriteIngestOutput(result, o, out.staging(), out.write_id());
  return result;
}

BatchOutcome PsdStage(const fs::path& in, const spectral::PsdOptions& o, FolderWriter& out, std::ostream* log) {
  o.Validate();
  StageIndex index;
  const ItemFunction one = [&](const std::string& item, const std::vector<InputFile>& inputs) {
    ChannelArtefact ch = ReadChannelItem(in, index, item);
    const std::string file = (in / item).string();
    if (!InstrumentMeasures(ch.channel.instrument, ch.channel.quantity)) {
      throw InputError({.file = file, .field = "channel.instrument"},
                       "instrument " + std::string(InstrumentName(ch.channel.instrument)) + " cannot measure " +
                           std::string(QuantityName(ch.channel.quantity)) + "; it measures " +
                           QuantitiesMeasuredBy(ch.channel.instrument));
    }
    spectral::PsdResult r;
    try {
      r = spectral::EstimatePsd(ch.channel, o);
    } catch (const InputError& e) {  // name the channel's file too
      if (!e.where().file.empty()) throw;
      InputLocation where = e.where();
      where.file = file;
      throw InputError(where, e.problem());
    }
    SpectrumArtefact a;
    a.survey = ch.survey;
    a.channel = std::move(ch.channel);  // its values too: a copy would be as large as the record
    a.spectrum = r.spectrum;
    a.estimation = r.estimation;
    a.provenance = ToJson(Provenance{.command = "psd", .options = o.ToJson(), .inputs = inputs});
    a.write_id = out.write_id();
    const std::string name = WriteSpectrumArtefact(out.staging(), a, o.data_format);
    if (log != nullptr) {
      *log << "psd: " << a.channel.name << ": " << r.averages << " segment(s) of " << r.segment_samples
           << " samples, nu = " << RoundForPeople(r.dof) << (r.note.empty() ? "" : " (" + r.note + ")") << '\n';
    }
    return name;
  };
  return RunItems("psd", "channel", in, "ingest", {.command = "psd", .options = o.ToJson(), .inputs = {}}, out, one,
                  index);
}

BatchOutcome InvertStage(const fs::path& in, const inversion::InversionOptions& o, FolderWriter& out,
                         std::ostream* log, std::ostream* warnings) {
  o.Validate();
  StageIndex index;
  const ItemFunction one = [&](const std::string& item, const std::vector<InputFile>& inputs) {
    const fs::path path = in / item;
    const SpectrumArtefact m = ReadSpectrumItem(in, index, item);
    if (m.channel.format == ChannelFormat::kChart && !m.channel.resampling && warnings != nullptr) {
      *warnings << "warning: " << item << ": a chart without its resampling response (ingested by an older "
                << "trackride): its interpolation's attenuation is not compensated; ingest it again\n";
    }
    const auto response = inversion::MakeResponse(m.channel, m.survey, o.axle_correction, path.string());
    const inversion::InversionResult r = inversion::Invert(m.spectrum, *response, o, m.channel.speed_mps,
                                                           m.channel.resampling);
    SpectrumArtefact a;
    a.survey = m.survey;
    a.channel = m.channel;
    a.segment_samples = m.segment_samples;
    a.spectrum = r.track;
    a.estimation = {{"psd", m.estimation}, {"inversion", r.report}};
    a.provenance = ToJson(Provenance{.command = "invert", .options = o.ToJson(), .inputs = inputs});
    a.write_id = out.write_id();
    // The diagnostic columns the fit reads (fit::InputSpectrumFromArtefact) and a user checks.
    std::vector<double> reason(r.reason.begin(), r.reason.end());
    a.extra_columns = {
        {kMeasuredDensityColumn, DensityUnitName(m.spectrum.value_unit, FrequencyUnit::kCyclesPerMetre), r.measured},
        {kResponseSqColumn, response->SquaredUnit(), r.response_sq},
        {kMaskReasonColumn, kMaskReasonUnit, reason}};
    if (!r.resampling_gain.empty()) {
      a.extra_columns.push_back({kResamplingGainColumn, "1", r.resampling_gain});
    }
    const std::string name = WriteSpectrumArtefact(out.staging(), a, o.data_format);
    if (log != nullptr) {
      *log << "invert: " << m.spectrum.name << " (" << response->Name() << "): " << r.bins_used << " bins used, "
           << r.bins_masked << " masked, surviving nu = " << RoundForPeople(r.dof_surviving)
           << (r.resampling_gain.empty() ? "" : ", chart resampling gain divided out") << '\n';
    }
    return name;
  };
  return RunItems("invert", "spectrum", in, "psd", {.command = "invert", .options = o.ToJson(), .inputs = {}}, out,
                  one, index);
}

FitsArtefact FitFolderStage(const fs::path& in, const fit::StageOptions& o, const fs::path& references,
                            FolderWriter& out) {
  o.Validate();
  const ReferenceSet refs = LoadReferences(references);
  const StageIndex index = ReadStageIndex(in, "invert");
  Provenance prov{.command = "fit", .options = o.ToJson(), .inputs = {}};
  std::vector<fit::InputSpectrum> inputs;
  for (const std::string& item : index.items) {
    for (InputFile& f : ArtefactFiles(in, index, item)) prov.inputs.push_back(std::move(f));
    inputs.push_back(fit::InputSpectrumFromArtefact(item, ReadSpectrumItem(in, index, item)));
  }
  if (inputs.empty()) {
    throw InputError({.file = (in / "index.json").string(), .field = "items"}, "expected at least one spectrum");
  }
  for (const InputFile& f : refs.files) prov.inputs.push_back({"references/" + f.path, f.sha256});
  FitsArtefact fits = fit::FitStage(inputs, o, refs, index.survey);
  fits.provenance = ToJson(prov);
  out.SetWriteBasis(prov);
  fits.write_id = out.write_id();
  const std::string name = WriteFitsArtefact(out.staging(), fits);
  WriteStageIndex(out.staging(), {.stage = "fit", .survey = index.survey, .items = {name},
                                  .provenance = fits.provenance, .write_id = out.write_id()});
  return fits;
}

namespace {

// The speeds stage's result with its provenance; written into `out` if given.
speeds::SpeedsArtefact Speeds(const SpeedsStageInput& in, const SpeedsStageOptions& o, Provenance prov,
                              FolderWriter* out) {
  SpeedsStageResult r = SpeedsStage(in, o);
  for (const InputFile& f : r.data_files) prov.inputs.push_back(f);
  r.artefact.provenance = ToJson(prov);
  if (out == nullptr) return r.artefact;
  out->SetWriteBasis(prov);
  r.artefact.write_id = out->write_id();
  const speeds::SpeedsArtefact& a = r.artefact;
  const fs::path& dir = out->staging();
  WriteFile(dir / speeds::kSpeedsJsonName, speeds::SpeedsJson(a));
  WriteFile(dir / speeds::kSpeedsCsvName, speeds::SpeedsCsv(a));
  WriteFile(dir / speeds::kSpeedsMarkdownName, speeds::SpeedsMarkdown(a));
  WriteFile(dir / speeds::kAmaxCsvName, speeds::AmaxCsv(a));
  WriteStageIndex(dir, {.stage = "speeds", .survey = a.survey.value_or(SurveyInfo{}),
                        .items = {speeds::kSpeedsJsonName}, .provenance = a.provenance, .write_id = a.write_id});
  return r.artefact;
}

}  // namespace

speeds::SpeedsArtefact SpeedsFolderStage(const fs::path& fit_dir, const std::optional<fs::path>& ingest_dir,
                                         const SpeedsStageOptions& o, FolderWriter& out,
                                         const SectionsInput& sections) {
  o.Validate();
  SpeedsStageInput in;
  in.sections = sections;
  Provenance prov{.command = "speeds", .options = o.ToJson(), .inputs = {}};
  prov.options["design_inputs"] = nullptr;
  for (const speeds::SectionSpeeds& s : sections.list) {
    if (s.gap.empty()) prov.inputs.push_back({s.fits_file, Sha256File(fit_dir.parent_path() / s.fits_file)});
  }
  const StageIndex index = ReadStageIndex(fit_dir, "fit");
  if (index.items.size() != 1) {
    throw InputError({.file = (fit_dir / "index.json").string(), .field = "items"}, "expected one fits.json");
  }
  const fs::path fits = FileInFolder(fit_dir, index.items.front(), (fit_dir / "index.json").string(), "items");
  in.fits = ReadFitsArtefact(fits);
  CheckSameWrite(index, in.fits->write_id, fits.string());
  in.fits_file = index.items.front();  // rows name the file within its folder, never a user's path
  prov.inputs.push_back({"fit/" + index.items.front(), Sha256File(fits)});
  if (ingest_dir) {
    const StageIndex ii = ReadStageIndex(*ingest_dir, "ingest");
    const SurveyInfo& s = in.fits->survey;
    if (ii.survey.colliery != s.colliery || ii.survey.road != s.road || ii.survey.date != s.date) {
      throw InputError({.file = (*ingest_dir / "index.json").string(), .field = "survey"},
                       "is the survey of " + ii.survey.colliery + ", " + ii.survey.road + " on " + ii.survey.date +
                           ", not that of the fits (" + s.colliery + ", " + s.road + " on " + s.date + ")");
    }
    for (const std::string& item : ii.items) {
      in.channels.push_back(ReadChannelItem(*ingest_dir, ii, item));
      for (InputFile& f : ArtefactFiles(*ingest_dir, ii, item)) {
        f.path = "ingest/" + f.path;
        prov.inputs.push_back(std::move(f));
      }
    }
    in.channels_given = true;
  }
  return Speeds(in, o, prov, &out);
}

speeds::SpeedsArtefact SpeedsDesignStage(const std::vector<speeds::TrackInput>& inputs, const std::string& source,
                                         const SpeedsStageOptions& o, const Json& options_for_provenance,
                                         FolderWriter* out) {
  o.Validate();
  SpeedsStageInput in;
  in.design = inputs;
  in.design_source = source;
  return Speeds(in, o, {.command = "speeds", .options = options_for_provenance, .inputs = {}}, out);
}

}  // namespace trackride::pipeline
