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

}  // namespace

void SpeedsStageOptions::Validate() const {
  search.Validate();
  if (!(band_lo_hz >= 1 && band_lo_hz < band_hi_hz && band_hi_hz <= 80)) {
    throw OptionError("--bands-hz", "expected 1 <= LOW < HIGH <= 80 Hz (the ride boundary's range)");
  }
  if (points_per_band < 8 || points_per_band % 2 != 0 || points_per_band > 1024) {
    throw OptionError("--points-per-band", "expected an even number in [8, 1024]");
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

  // The roads' inputs.
  if (in.fits) {
    a.survey = in.fits->survey;
    for (const RoughnessFit& f : in.fits->fits) a.inputs.push_back(speeds::RoughnessFromFit(f, in.fits_file));
  }
  for (const speeds::TrackInput& t : in.design) a.inputs.push_back(speeds::RoughnessFromDesign(t));
  if (a.inputs.empty()) {
    throw InputError(InputLocation{.file = in.fits ? in.fits_file : "", .field = in.fits ? "fits" : "--input"},
                     "expected at least one roughness (a fit, or --input quantity:A:n)");
  }

  // Which classes run on the road.
  std::vector<std::string> names;
  std::string option = "--class";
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

  const vehicle_response::BandOptions bands{.lo_hz = o.band_lo_hz, .hi_hz = o.band_hi_hz,
                                            .points_per_band = o.points_per_band};
  // This call's models by path, from the caller's store (shared by the survey runs of a
  // process) or from one of its own. One survey run revisits few speeds beyond what the search
  // itself keeps: 4 MiB of memos a model measured as fast as 24 MiB (0.51 CPU-s a sample run)
  // at 53 MB peak instead of 90 MB, and 5 % faster than none (22 MB).
  ModelStore own_store(16, std::size_t{4} << 20);
  ModelStore& store = o.models != nullptr ? *o.models : own_store;
  std::map<std::string, std::shared_ptr<const VehicleResponseModel>> models;
  const auto model = [&](const std::string& name, const speeds::VehicleClass& c,
                         const std::string& key) -> const speeds::ResponseModel* {
    if (name.empty()) return nullptr;
    const std::string path = ResolveModel(name, c, !c.shipped);
    auto it = models.find(path);
    if (it == models.end()) {
      const std::string where = c.file + ": class." + key;
      // The model is built from the bytes provenance hashes: an edited file is a new model.
      vehicle_response::VehicleSource source = vehicle_response::ReadVehicleSource(path, where);
      it = models.emplace(path, store.Get(source, bands)).first;
      result.data_files.push_back(std::move(source.file));
    }
    return it->second.get();
  };

  // The models first (reading files, in order), then the classes' searches, one thread each up
  // to the machine's cores: they share nothing but the read-only criteria and the models, whose
  // memos are guarded. Results keep the classes' order, so the output does not depend on timing.
  std::vector<speeds::ClassModels> class_models;
  for (const speeds::VehicleClass& c : classes) {
    result.data_files.push_back({c.file, Sha256File(c.path)});
    class_models.push_back({.vertical = model(c.vertical_model, c, "vertical"),
                            .lateral = model(c.lateral_model, c, "lateral")});
  }
  std::vector<speeds::SectionSpeeds> sections = in.sections.list;
  for (speeds::SectionSpeeds& s : sections) s.classes.resize(s.gap.empty() ? classes.size() : 0);
  const std::vector<speeds::Roughness> median = speeds::MedianRoughness(sections);
  std::vector<std::optional<double>> median_mph(classes.size());
  const auto search = [&](std::size_t i) {
    const speeds::VehicleClass& c = classes[i];
    speeds::ClassResult r = speeds::SearchClass(c, class_models[i], a.inputs, criteria, o.search);
    std::vector<speeds::KinematicResult> kinematic;
    if (in.channels_given && a.survey) {
      const speeds::ClassGeometry& g = c.geometry;
      for (const ChannelArtefact& ch : in.channels) {
        if (g.wheelbase_m && ch.channel.quantity == Quantity::kCrossLevel) {
          kinematic.push_back(speeds::ScanTwist(
              ch.channel, a.survey->gauge_m, *g.wheelbase_m,
              speeds::TwistLimit_rad_per_m(*g.flange_depth_m, a.survey->gauge_m, *g.wheelbase_m,
                                           criteria.kinematic.twist_margin)));
        }
        if (g.overhang_m && ch.channel.quantity == Quantity::kVerticalProfile) {
          kinematic.push_back(speeds::ScanGradientChange(
              ch.channel, *g.overhang_m,
              speeds::GradientChangeLimit_rad_per_m(*g.overhang_clearance_m, *g.overhang_m,
                                                    criteria.kinematic.gradient_change_margin)));
        }
      }
    }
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
  std::vector<std::optional<speeds::ClassResult>> results(classes.size());
  std::vector<std::exception_ptr> failures(classes.size());
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < classes.size(); i = next++) {
      try {
        results[i] = search(i);
      } catch (...) {
        failures[i] = std::current_exception();
      }
    }
  };
  const std::size_t threads = std::min<std::size_t>(classes.size(), StageThreads());
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (std::size_t i = 0; i < classes.size(); ++i) {
    if (failures[i]) std::rethrow_exception(failures[i]);  // the first class's error, as a serial run gives it
    a.classes.push_back(std::move(*results[i]));
  }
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
  // Data files in a stable order, each once.
  std::sort(result.data_files.begin(), result.data_files.end(),
            [](const InputFile& x, const InputFile& y) { return x.path < y.path; });
  result.data_files.erase(std::unique(result.data_files.begin(), result.data_files.end(),
                                      [](const InputFile& x, const InputFile& y) { return x.path == y.path; }),
                          result.data_files.end());
  return result;
}

}  // namespace trackride::pipeline
