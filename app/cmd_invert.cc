// trackride invert: track spectra from measured ones through each instrument's response.
#include <filesystem>
#include <iostream>
#include <optional>

#include "app/batch.h"
#include "app/cli.h"
#include "core/artefact.h"
#include "core/channel_io.h"
#include "core/error.h"
#include "core/spectrum_io.h"
#include "inversion/invert.h"
#include "inversion/response.h"

namespace trackride::app {
namespace {

namespace fs = std::filesystem;

inversion::InversionOptions OptionsFrom(const po::variables_map& v) {
  inversion::InversionOptions o;
  o.water_level = v["water-level"].as<double>();
  const long long g = v["guard-bins"].as<long long>();
  if (g < 0 || g > 50) throw OptionError("--guard-bins", "expected 0 to 50 bins");
  o.guard_bins = static_cast<std::size_t>(g);
  o.compensate_resampling = v.count("no-resampling-compensation") == 0;
  if (v.count("axle-correction")) {
    inversion::AxleModel m;
    m.wheel_mass_kg = v["axle-wheel-mass-kg"].as<double>();
    m.half_body_mass_kg = v["axle-half-body-mass-kg"].as<double>();
    m.suspension_npm = v["axle-suspension-npm"].as<double>();
    m.track_npm = v["axle-track-npm"].as<double>();
    o.axle_correction = m;
  }
  o.Validate();
  return o;
}

int RunInvert(const std::vector<std::string>& args) {
  return RunGuarded("invert", [&] {
    CommandLine cl("invert", "PSD_DIR --out DIR [options]",
                   "The track's own spectrum S_track = S_measured / |H|^2 (eq 3.7) of every spectrum of a\n"
                   "psd output folder, through its instrument's response (mid-chord, tilt, gradient, axle\n"
                   "accelerometer, direct). Bins at or near a zero of H are masked, never divided. Output\n"
                   "in m^2/(cycles/m), with the measured density, |H|^2 and the mask beside it.");
    cl.options.add_options()
        ("input", po::value<std::string>()->required(), "folder written by trackride psd")
        ("out", po::value<std::string>()->required(), "output folder: created, or replaced as a whole if trackride wrote it "
         "(docs/output-folders.md)")
        ("water-level", po::value<double>()->default_value(0.1, "0.1"),
         "mask bins where |H| / nominal gain < this (or > its inverse), [0, 1)")
        ("guard-bins", po::value<long long>()->default_value(1), "mask this many bins either side of a zero of H")
        ("no-resampling-compensation", "do not divide out a chart's resampling gain (the attenuation of ingest's "
                                       "linear interpolation, docs/spectral.md); the thesis did not")
        ("axle-correction", "axle accelerometer: correct by the vehicle's axle response H_vp (eq 3.21-3.23); "
                            "off by default (the axle is assumed to follow the rail)")
        ("axle-wheel-mass-kg", po::value<double>()->default_value(150), "m, mass of the pair of wheels [kg]")
        ("axle-half-body-mass-kg", po::value<double>()->default_value(1000), "m_b, half the car body [kg]")
        ("axle-suspension-npm", po::value<double>()->default_value(2e6, "2e6"), "k, primary suspension [N/m]")
        ("axle-track-npm", po::value<double>()->default_value(5e6, "5e6"), "k_t, track stiffness [N/m]");
    cl.positional.add("input", 1);
    if (!cl.Parse(args)) return 0;
    const inversion::InversionOptions options = OptionsFrom(cl.values);
    const fs::path in = cl.values["input"].as<std::string>();
    const fs::path out = cl.values["out"].as<std::string>();
    ItemBatch batch{.command = "invert", .noun = "spectrum", .nouns = "spectra", .one = {}};
    batch.one = [&](const BatchItem& item) {
      const fs::path path = in / item.name;
      const SpectrumArtefact m = ReadSpectrumItem(item.dir, item.index, item.name);
      if (m.channel.format == "chart" && !m.channel.resampling) {
        std::cerr << "trackride invert: warning: " << item.name << ": a chart without its resampling response (ingested "
                  << "by an older trackride): its interpolation's attenuation is not compensated; ingest it again\n";
      }
      const auto response = inversion::MakeResponse(m.channel, m.survey, options.axle_correction, path.string());
      const inversion::InversionResult r =
          inversion::Invert(m.spectrum, *response, options, m.channel.speed_mps, m.channel.resampling);
      SpectrumArtefact a;
      a.survey = m.survey;
      a.channel = m.channel;
      a.segment_samples = m.segment_samples;
      a.spectrum = r.track;
      a.estimation = {{"psd", m.estimation}, {"inversion", r.report}};
      a.provenance = ToJson(Provenance{.command = "invert", .options = options.ToJson(), .inputs = item.inputs});
      a.write_id = item.out.write_id();
      std::vector<double> reason(r.reason.begin(), r.reason.end());
      a.extra_columns = {
          {"measured_density", DensityUnitName(m.spectrum.value_unit, FrequencyUnit::kCyclesPerMetre), r.measured},
          {"response_sq", response->SquaredUnit(), r.response_sq},
          {"mask_reason", "bits: 1 measured, 2 near a zero, 4 water level, 8 resampling gain", reason}};
      if (!r.resampling_gain.empty()) a.extra_columns.push_back({"resampling_gain", "1", r.resampling_gain});
      const std::string name = WriteSpectrumArtefact(item.out.staging(), a);
      std::cout << "invert: " << m.spectrum.name << " (" << response->Name() << "): " << r.bins_used
                << " bins used, " << r.bins_masked << " masked, surviving nu = " << FormatDouble(r.dof_surviving)
                << (r.resampling_gain.empty() ? "" : ", chart resampling gain divided out") << '\n';
      return name;
    };
    return RunItemBatch(batch, in, "psd", out,
                        Provenance{.command = "invert", .options = options.ToJson(), .inputs = {}});
  });
}

const bool kRegistered =
    RegisterCommand({"invert", "track spectra from measured ones through the instrument response", 30, RunInvert});

}  // namespace
}  // namespace trackride::app
