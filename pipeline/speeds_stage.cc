#include "pipeline/speeds_stage.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <map>
#include <memory>
#include <set>

#include "core/data_dir.h"
#include "pipeline/model_store.h"
#include "pipeline/run_threads.h"
#include "pipeline/vehicle_model.h"
#include "speeds/criteria.h"
#include "speeds/kinematic.h"
#include "speeds/vehicle_class.h"
#include "vehicle_response/catalogue.h"

namespace trackride::pipeline {
namespace {

namespace fs = std::filesystem;

// A class file's model: a catalogue name, or a vehicle file (relative to the class file's
// folder when the class is a user's file).
std::string ResolveModel(const std::string& model, const speeds::VehicleClass& c, bool user_file) {
  if (vehicle_response::IsCatalogueName(model) || !user_file) return model;
  const fs::path beside = fs::path(c.path).parent_path() / model;
  std::error_code ec;
  return fs::is_regular_file(beside, ec) ? beside.string() : model;
}

// The roads' inputs: each fit of the survey, then the design study's power laws.
void GatherInputs(const SpeedsStageInput& in, speeds::SpeedsArtefact& a) {
  if (in.fits) {
    a.survey = in.fits->survey;
    for (const RoughnessFit& f : in.fits->fits) a.inputs.push_back(speeds::RoughnessFromFit(f, in.fits_file));
  }
  for (const speeds::TrackInput& t : in.design) a.inputs.push_back(speeds::RoughnessFromDesign(t, in.design_source));
  if (a.inputs.empty()) {
    if (in.fits) throw InputError({.file = in.fits_file, .field = "fits"}, "expected at least one roughness");
    throw ValueError("design", "expected at least one roughness (a fit, or a design power law quantity:A:n)");
  }
}

// Which classes run on the road: the survey's list, else --class, else every manriding class.
std::vector<speeds::VehicleClass> ChooseClasses(const SpeedsStageOptions& o,
                                                const speeds::CriteriaSet& criteria,
                                                speeds::SpeedsArtefact& a) {
  std::vector<std::string> names;
  std::string option = "classes";
  if (a.survey && !a.survey->vehicles.empty()) {
    names = a.survey->vehicles;
    option = "survey.vehicles";
    if (!o.classes.empty() && o.classes != names) {
      a.warnings.push_back("the survey names the vehicles that run on this road (survey.vehicles); --class is not used");
    }
  } else if (!o.classes.empty()) {
    names = o.classes;
  }
  const fs::path class_dir = DataPath(DataKind::kClasses);
  std::vector<speeds::VehicleClass> classes;
  if (names.empty()) {
    for (const std::string& n : speeds::ClassNames(class_dir)) {
      speeds::VehicleClass c = speeds::LoadClass(n, class_dir, criteria.ride);
      if (c.manriding) classes.push_back(std::move(c));
    }
  } else {
    std::set<std::string> seen;
    for (const std::string& n : names) {
      if (!seen.insert(n).second) continue;
      classes.push_back(speeds::LoadClass(n, class_dir, criteria.ride, option));
    }
  }
  return classes;
}

// This call's models by path, each read once from its file and taken from `store`; every file
// read is added to `data_files` for provenance.
class ClassModelSource {
 public:
  ClassModelSource(ModelStore& store, const vehicle_response::BandOptions& bands,
                   std::vector<InputFile>& data_files)
      : store_(store), bands_(bands), data_files_(data_files) {}

  // The model a class names for `key` ("vertical", "lateral"); null when it names none.
  const speeds::ResponseModel* Get(const std::string& name, const speeds::VehicleClass& c,
                                   const std::string& key) {
    if (name.empty()) return nullptr;
    const std::string path = ResolveModel(name, c, !c.shipped);
    auto it = models_.find(path);
    if (it == models_.end()) {
      const std::string where = c.file + ": class." + key;
      // The model is built from the bytes provenance hashes: an edited file is a new model.
      vehicle_response::VehicleSource source = vehicle_response::ReadVehicleSource(path, where);
      it = models_.emplace(path, store_.Get(source, bands_)).first;
      data_files_.push_back(std::move(source.file));
    }
    return it->second.get();
  }

 private:
  ModelStore& store_;
  const vehicle_response::BandOptions& bands_;
  std::vector<InputFile>& data_files_;
  std::map<std::string, std::shared_ptr<const VehicleResponseModel>> models_;
};

// The class's twist and change-of-gradient scans of the survey record, where its geometry has
// the dimensions they need.
std::vector<speeds::KinematicResult> KinematicScans(const speeds::VehicleClass& c,
                                                    const std::vector<ChannelArtefact>& channels,
                                                    const SurveyInfo& survey,
                                                    const speeds::CriteriaSet& criteria) {
  std::vector<speeds::KinematicResult> kinematic;
  const speeds::ClassGeometry& g = c.geometry;
  for (const ChannelArtefact& ch : channels) {
    if (g.wheelbase_m && ch.channel.quantity == Quantity::kCrossLevel) {
      kinematic.push_back(speeds::ScanTwist(
          ch.channel, survey.gauge_m, *g.wheelbase_m,
          speeds::TwistLimit_rad_per_m(*g.flange_depth_m, survey.gauge_m, *g.wheelbase_m,
                                       criteria.kinematic.twist_margin)));
    }
    if (g.overhang_m && ch.channel.quantity == Quantity::kVerticalProfile) {
      kinematic.push_back(speeds::ScanGradientChange(
          ch.channel, *g.overhang_m,
          speeds::GradientChangeLimit_rad_per_m(*g.overhang_clearance_m, *g.overhang_m,
                                                criteria.kinematic.gradient_change_margin)));
    }
  }
  return kinematic;
}

// search(i) for i in [0, count), one thread each up to the machine's cores; the results in
// index order, or the first index's error, as a serial run gives it.
template <typename Search>
std::vector<speeds::ClassResult> SearchEach(std::size_t count, const Search& search) {
  std::vector<std::optional<speeds::ClassResult>> results(count);
  std::vector<std::exception_ptr> failures(count);
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        results[i] = search(i);
      } catch (...) {
        failures[i] = std::current_exception();
      }
    }
  };
  const std::size_t threads = std::min<std::size_t>(count, StageThreads());
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  std::vector<speeds::ClassResult> out;
  for (std::size_t i = 0; i < count; ++i) {
    if (failures[i]) std::rethrow_exception(failures[i]);
    out.push_back(std::move(*results[i]));
  }
  return out;
}

// Data files in a stable order, each once.
void SortUnique(std::vector<InputFile>& files) {
  std::sort(files.begin(), files.end(),
            [](const InputFile& x, const InputFile& y) { return x.path < y.path; });
  files.erase(std::unique(files.begin(), files.end(),
                          [](const InputFile& x, const InputFile& y) { return x.path == y.path; }),
              files.end());
}

}  // namespace

void SpeedsStageOptions::Validate() const {
  search.Validate();
  if (!(band_lo_hz >= 1 && band_lo_hz < band_hi_hz && band_hi_hz <= 80)) {
    throw ValueError("bands_hz", "expected 1 <= LOW < HIGH <= 80 Hz (the ride boundary's range), got " +
                                     FormatDouble(band_lo_hz) + " to " + FormatDouble(band_hi_hz) + " Hz");
  }
  if (points_per_band < 8 || points_per_band % 2 != 0 || points_per_band > 1024) {
    throw ValueError("points_per_band", "expected an even number in [8, 1024], got " + std::to_string(points_per_band));
  }
}

Json SpeedsStageOptions::ToJson() const {
  return {{"search", search.ToJson()},
          {"bands_hz", {band_lo_hz, band_hi_hz}},
          {"points_per_band", points_per_band},
          {"classes", classes}};
}

SpeedsStageResult SpeedsStage(const SpeedsStageInput& in, const SpeedsStageOptions& o) {
  o.Validate();
  SpeedsStageResult result;
  speeds::SpeedsArtefact& a = result.artefact;
  const speeds::CriteriaSet criteria = speeds::LoadCriteria(DataPath(DataKind::kCriteria));
  result.data_files = criteria.files;
  a.criteria = criteria.ToJson();
  a.options = o.search;
  a.bands = "one-third-octave bands with nominal centres " + FormatDouble(o.band_lo_hz) + " to " +
            FormatDouble(o.band_hi_hz) + " Hz";
  GatherInputs(in, a);
  const std::vector<speeds::VehicleClass> classes = ChooseClasses(o, criteria, a);

  const vehicle_response::BandOptions bands{
      .lo_hz = o.band_lo_hz, .hi_hz = o.band_hi_hz, .points_per_band = o.points_per_band};
  // This call's models by path, from the caller's store (shared by the survey runs of a
  // process) or from one of its own. One survey run revisits few speeds beyond what the search
  // itself keeps: 4 MiB of memos a model measured as fast as 24 MiB (0.51 CPU-s a sample run)
  // at 53 MB peak instead of 90 MB, and 5 % faster than none (22 MB).
  ModelStore own_store(16, std::size_t{4} << 20);
  ClassModelSource models(o.models != nullptr ? *o.models : own_store, bands, result.data_files);

  // The models first (reading files, in order), then the classes' searches, one thread each up
  // to the machine's cores: they share nothing but the read-only criteria and the models, whose
  // memos are guarded. Results keep the classes' order, so the output does not depend on timing.
  std::vector<speeds::ClassModels> class_models;
  for (const speeds::VehicleClass& c : classes) {
    result.data_files.push_back({c.file, Sha256File(c.path)});
    class_models.push_back({.vertical = models.Get(c.vertical_model, c, "vertical"),
                            .lateral = models.Get(c.lateral_model, c, "lateral")});
  }
  std::vector<speeds::SectionSpeeds> sections = in.sections.list;
  for (speeds::SectionSpeeds& s : sections) s.classes.resize(s.gap.empty() ? classes.size() : 0);
  const std::vector<speeds::Roughness> median = speeds::MedianRoughness(sections);
  std::vector<std::optional<double>> median_mph(classes.size());
  const auto search = [&](std::size_t i) {
    const speeds::VehicleClass& c = classes[i];
    speeds::ClassResult r = speeds::SearchClass(c, class_models[i], a.inputs, criteria, o.search);
    std::vector<speeds::KinematicResult> kinematic;
    if (in.channels_given && a.survey)
      kinematic = KinematicScans(c, in.channels, *a.survey, criteria);
    speeds::ApplyKinematic(r, std::move(kinematic));
    // The sections, at their own roughness; their kinematic exceedances are the whole road's,
    // located by chainage in the profile.
    for (speeds::SectionSpeeds& s : sections) {
      if (s.gap.empty()) s.classes[i] = speeds::SearchClass(c, class_models[i], s.inputs, criteria, o.search);
    }
    if (!median.empty()) {
      median_mph[i] = speeds::SearchClass(c, class_models[i], median, criteria, o.search).permissible_mph.value_or(0.0);
    }
    return r;
  };
  a.classes = SearchEach(classes.size(), search);
  if (!sections.empty()) {
    for (std::size_t i = 0; i < classes.size(); ++i) {
      a.profiles.push_back(speeds::BuildProfile(i, a.classes[i], sections, median_mph[i], in.sections.train_m));
    }
    a.sections = std::move(sections);
    a.section_options = in.sections.options;
  }
  if (a.survey && !in.channels_given) {
    a.warnings.push_back("kinematic limits (twist, change of gradient) not checked: no survey record was given "
                         "(trackride speeds --ingest DIR)");
  }
  SortUnique(result.data_files);
  return result;
}

}  // namespace trackride::pipeline
