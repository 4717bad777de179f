#include "app/stage_options.h"

#include <charconv>

#include "core/data_dir.h"
#include "core/units.h"
#include "fit/references.h"

namespace trackride::app {
namespace {

// Option names: "overlap" with prefix "psd." is --psd.overlap.
struct Names {
  std::string prefix;
  std::string operator()(const char* name) const { return prefix + name; }
  std::string Flag(const char* name) const { return "--" + prefix + name; }
};

// Boost's default text for a double without trailing digits ("0.1", not "0.100000").
std::string Text(double v) { return FormatDouble(v); }

// A speed option given in mph or km/h (at most one of the two); returns mph.
std::optional<double> SpeedOption(const po::variables_map& v, const Names& n, const char* name) {
  const std::string mph = n(name) + std::string("-mph"), kmh = n(name) + std::string("-kmh");
  if (v.count(mph) && v.count(kmh)) throw OptionError("--" + mph, "give the speed in mph or in km/h, not both");
  if (v.count(mph)) return v[mph].as<double>();
  if (v.count(kmh)) return MpsToMph(v[kmh].as<double>() / 3.6);
  return std::nullopt;
}

}  // namespace

void AddIngestOptions(po::options_description& d, const std::string& prefix) {
  const Names n{prefix};
  const ingest::IngestOptions o;
  d.add_options()
      (n("resample").c_str(), po::value<std::string>()->default_value(std::string(ingest::ResampleMethodName(o.resample))),
       "how charts are resampled onto the grid: linear | pchip (monotone cubic)")
      (n("max-gap-samples").c_str(), po::value<int>()->default_value(o.max_gap_samples),
       "longest run of missing samples (grid steps) filled by linear interpolation; a longer "
       "one splits the record into segments [samples]")
      (n("min-points").c_str(), po::value<int>()->default_value(o.min_points),
       "fewest samples a segment needs for a spectrum; shorter segments are kept and flagged, "
       "a channel with none this long is an error [samples]")
      (n("no-magnitude-check").c_str(), "accept values beyond the plausibility limits of docs/formats.md");
}

ingest::IngestOptions IngestOptionsFrom(const po::variables_map& v, const std::string& prefix) {
  const Names n{prefix};
  ingest::IngestOptions o;
  const std::string resample = v[n("resample")].as<std::string>();
  if (resample == "linear") {
    o.resample = ingest::ResampleMethod::kLinear;
  } else if (resample == "pchip") {
    o.resample = ingest::ResampleMethod::kPchip;
  } else {
    throw OptionError(n.Flag("resample"), "expected linear | pchip, got \"" + resample + "\"");
  }
  o.max_gap_samples = v[n("max-gap-samples")].as<int>();
  o.min_points = v[n("min-points")].as<int>();
  o.check_magnitudes = v.count(n("no-magnitude-check")) == 0;
  WithOptionPrefix(prefix, [&] { o.Validate(); });
  return o;
}

void AddPsdOptions(po::options_description& d, const std::string& prefix) {
  const Names n{prefix};
  const spectral::PsdOptions o;
  d.add_options()
      (n("method").c_str(), po::value<std::string>()->default_value(std::string(spectral::MethodName(o.method))),
       "welch | periodogram")
      (n("segment-m").c_str(), po::value<double>(),
       ("Welch segment length [m of track] (default " + Text(spectral::kDefaultSegment_m) +
        " m; a shorter record is one tapered segment)").c_str())
      (n("segment-samples").c_str(), po::value<long long>(), "Welch segment length [samples], instead of --segment-m")
      (n("overlap").c_str(), po::value<double>()->default_value(o.overlap, Text(o.overlap)),
       "fraction of a segment overlapping the next, [0, 1)")
      (n("window").c_str(), po::value<std::string>()->default_value(std::string(spectral::WindowName(o.window))),
       "rectangular | hann | hamming")
      (n("detrend").c_str(), po::value<std::string>()->default_value(std::string(spectral::DetrendName(o.detrend))),
       "per segment: none | mean | linear")
      (n("frequency").c_str(),
       po::value<std::string>()->default_value(std::string(spectral::FrequencyAxisName(o.frequency))),
       "auto (Hz for a record logged by time, else cycles/m) | cpm | hz")
      (n("confidence").c_str(), po::value<double>()->default_value(o.confidence_level, Text(o.confidence_level)),
       "level of the chi-square limits, (0, 1)");
}

spectral::PsdOptions PsdOptionsFrom(const po::variables_map& v, const std::string& prefix) {
  const Names n{prefix};
  spectral::PsdOptions o;
  const auto method = spectral::ParseMethod(v[n("method")].as<std::string>());
  if (!method) throw OptionError(n.Flag("method"), "expected welch | periodogram");
  o.method = *method;
  const auto window = spectral::ParseWindow(v[n("window")].as<std::string>());
  if (!window) throw OptionError(n.Flag("window"), "expected " + spectral::AllWindowNames());
  o.window = *window;
  const auto detrend = spectral::ParseDetrend(v[n("detrend")].as<std::string>());
  if (!detrend) throw OptionError(n.Flag("detrend"), "expected " + spectral::AllDetrendNames());
  o.detrend = *detrend;
  const auto axis = spectral::ParseFrequencyAxis(v[n("frequency")].as<std::string>());
  if (!axis) throw OptionError(n.Flag("frequency"), "expected auto | cpm | hz");
  o.frequency = *axis;
  if (v.count(n("segment-m"))) o.segment_m = v[n("segment-m")].as<double>();
  if (v.count(n("segment-samples"))) {
    const long long s = v[n("segment-samples")].as<long long>();
    if (s < 0) throw OptionError(n.Flag("segment-samples"), "expected a positive number of samples");
    o.segment_samples = static_cast<std::size_t>(s);
  }
  o.overlap = v[n("overlap")].as<double>();
  o.confidence_level = v[n("confidence")].as<double>();
  WithOptionPrefix(prefix, [&] { o.Validate(); });
  return o;
}

void AddInvertOptions(po::options_description& d, const std::string& prefix) {
  const Names n{prefix};
  const inversion::InversionOptions o;
  const inversion::AxleModel m;
  d.add_options()
      (n("water-level").c_str(), po::value<double>()->default_value(o.water_level, Text(o.water_level)),
       "mask bins where |H| / nominal gain < this (or > its inverse), [0, 1)")
      (n("guard-bins").c_str(), po::value<long long>()->default_value(static_cast<long long>(o.guard_bins)),
       "mask this many bins either side of a zero of H")
      (n("no-resampling-compensation").c_str(),
       "do not divide out a chart's resampling gain (the attenuation of ingest's linear interpolation, "
       "docs/spectral.md); the thesis did not")
      (n("axle-correction").c_str(),
       "axle accelerometer: correct by the vehicle's axle response H_vp (eq 3.21-3.23); off by default (the axle "
       "is assumed to follow the rail)")
      (n("axle-wheel-mass-kg").c_str(), po::value<double>()->default_value(m.wheel_mass_kg, Text(m.wheel_mass_kg)),
       "m, mass of the pair of wheels [kg]")
      (n("axle-half-body-mass-kg").c_str(),
       po::value<double>()->default_value(m.half_body_mass_kg, Text(m.half_body_mass_kg)), "m_b, half the car body [kg]")
      (n("axle-suspension-npm").c_str(), po::value<double>()->default_value(m.suspension_npm, Text(m.suspension_npm)),
       "k, primary suspension [N/m]")
      (n("axle-track-npm").c_str(), po::value<double>()->default_value(m.track_npm, Text(m.track_npm)),
       "k_t, track stiffness [N/m]");
}

inversion::InversionOptions InvertOptionsFrom(const po::variables_map& v, const std::string& prefix) {
  const Names n{prefix};
  inversion::InversionOptions o;
  o.water_level = v[n("water-level")].as<double>();
  const long long g = v[n("guard-bins")].as<long long>();
  if (g < 0 || g > 50) throw OptionError(n.Flag("guard-bins"), "expected 0 to 50 bins");
  o.guard_bins = static_cast<std::size_t>(g);
  o.compensate_resampling = v.count(n("no-resampling-compensation")) == 0;
  if (v.count(n("axle-correction"))) {
    inversion::AxleModel m;
    m.wheel_mass_kg = v[n("axle-wheel-mass-kg")].as<double>();
    m.half_body_mass_kg = v[n("axle-half-body-mass-kg")].as<double>();
    m.suspension_npm = v[n("axle-suspension-npm")].as<double>();
    m.track_npm = v[n("axle-track-npm")].as<double>();
    o.axle_correction = m;
  }
  WithOptionPrefix(prefix, [&] { o.Validate(); });
  return o;
}

void AddFitOptions(po::options_description& d, const std::string& prefix) {
  const Names n{prefix};
  const fit::StageOptions o;
  d.add_options()
      (n("band-cpm").c_str(), po::value<std::string>(),
       "fit band LOW,HIGH [cycles/m]; default: from the spectrum's third bin (a tapered estimate) to where the "
       "data's content ends (docs/fit.md); must lie within the spectrum")
      (n("n").c_str(), po::value<std::string>()->default_value(o.n_rule),
       "exponent: 2 | 3 | 4 (fixed), free (continuous ML), select (most likely of 2, 3, 4), or "
       "thesis (cross-level 2, vertical 4, lateral 2, gauge select)")
      (n("n-range").c_str(), po::value<std::string>()->default_value(Text(o.base.n_min) + "," + Text(o.base.n_max)),
       "search range of a free n, MIN,MAX")
      (n("law").c_str(), po::value<std::string>()->default_value(std::string(RoughnessLawName(o.base.law))),
       "power (eq 3.32) | broken (eq 3.33: A/Omega^2 below the break, A Omega_c^2/Omega^4 above)")
      (n("break-cpm").c_str(), po::value<std::string>()->default_value(Text(o.base.break_cpm)),
       "broken law's break Omega_c [cycles/m], or \"fit\" to estimate it inside the band")
      (n("min-bins").c_str(), po::value<int>()->default_value(o.base.min_bins), "fewest unmasked bins a band may hold")
      (n("bin-variance-inflation").c_str(), po::value<std::string>()->default_value("auto"),
       "variance of summed adjacent bins relative to independent ones, 1 .. 10 (docs/fit.md); "
       "auto: from the window named in each spectrum's estimation (rectangular 1, hann 1.944, "
       "hamming 1.817; 1 with a note if unknown)")
      (n("lateral-factor").c_str(), po::value<double>()->default_value(o.lateral_factor),
       "lateral alignment A estimated as this x the cross-level A, same n (thesis section 3.4)")
      (n("no-lateral-estimate").c_str(), "do not estimate lateral alignment from cross-level")
      (n("references").c_str(), po::value<std::string>(),
       "folder of reference spectra (*.toml); default: the data's references/ (docs/formats.md)")
      (n("noise-floor").c_str(), po::value<std::string>()->default_value(o.noise_floor),
       "a white reading-noise floor with the law: auto (chart channels, power law of fixed or selected n: "
       "used where significant at 1 %, the other fit reported beside), on (always used), off (docs/fit.md)")
      (n("comparison-spread").c_str(), po::value<double>()->default_value(o.comparison_spread),
       "a reference is compared only if it departs from the fitted law by at most this factor "
       "(max/min over the bins)");
}

fit::StageOptions FitOptionsFrom(const po::variables_map& v, const std::string& prefix) {
  const Names n{prefix};
  fit::StageOptions o;
  if (v.count(n("band-cpm"))) o.base.band_cpm = ParseNumberPair(n.Flag("band-cpm"), v[n("band-cpm")].as<std::string>());
  o.n_rule = v[n("n")].as<std::string>();
  const auto range = ParseNumberPair(n.Flag("n-range"), v[n("n-range")].as<std::string>());
  o.base.n_min = range[0];
  o.base.n_max = range[1];
  const std::string law = v[n("law")].as<std::string>();
  if (law == "power") o.base.law = RoughnessLaw::kPower;
  else if (law == "broken") o.base.law = RoughnessLaw::kBroken;
  else throw OptionError(n.Flag("law"), "expected power | broken; got \"" + law + "\"");
  const std::string brk = v[n("break-cpm")].as<std::string>();
  if (brk == "fit") {
    o.base.fit_break = true;
  } else {
    const auto [end, ec] = std::from_chars(brk.data(), brk.data() + brk.size(), o.base.break_cpm);
    if (ec != std::errc() || end != brk.data() + brk.size()) {
      throw OptionError(n.Flag("break-cpm"), "expected a frequency in cycles/m or \"fit\"; got \"" + brk + "\"");
    }
  }
  o.base.min_bins = v[n("min-bins")].as<int>();
  const std::string inflation = v[n("bin-variance-inflation")].as<std::string>();
  if (inflation == "auto") {
    o.inflation_from_window = true;
  } else {
    o.inflation_from_window = false;
    const auto [end, ec] = std::from_chars(inflation.data(), inflation.data() + inflation.size(),
                                           o.base.bin_variance_inflation);
    if (ec != std::errc() || end != inflation.data() + inflation.size()) {
      throw OptionError(n.Flag("bin-variance-inflation"), "expected a number 1 .. 10 or auto; got \"" + inflation + "\"");
    }
  }
  o.lateral_factor = v[n("lateral-factor")].as<double>();
  o.estimate_lateral = v.count(n("no-lateral-estimate")) == 0;
  o.comparison_spread = v[n("comparison-spread")].as<double>();
  o.noise_floor = v[n("noise-floor")].as<std::string>();
  WithOptionPrefix(prefix, [&] { o.Validate(); });
  return o;
}

std::filesystem::path ReferencesFrom(const po::variables_map& v, const std::string& prefix) {
  const Names n{prefix};
  if (v.count(n("references"))) return v[n("references")].as<std::string>();
  return DataPath(DataKind::kReferences);
}

void AddSpeedsOptions(po::options_description& d, const std::string& prefix) {
  const Names n{prefix};
  const pipeline::SpeedsStageOptions o;
  d.add_options()
      (n("class").c_str(), po::value<std::vector<std::string>>()->composing(),
       "vehicle class (a name from the data's classes/ or a class file); repeatable. Default: the survey's "
       "`vehicles`, else every manriding class")
      (n("max-speed-mph").c_str(), po::value<double>(),
       ("end of the speed scan [mph] (default " + Text(o.search.max_speed_mph) + ")").c_str())
      (n("max-speed-kmh").c_str(), po::value<double>(), "end of the speed scan [km/h] (instead of --max-speed-mph)")
      (n("min-speed-mph").c_str(), po::value<double>(),
       ("walking pace, where the scan starts [mph] (default " + Text(o.search.min_speed_mph) + ")").c_str())
      (n("min-speed-kmh").c_str(), po::value<double>(), "where the scan starts [km/h] (instead of --min-speed-mph)")
      (n("step-mph").c_str(), po::value<double>()->default_value(o.search.step_mph, Text(o.search.step_mph)),
       "grid of the scan [mph]")
      (n("refine-mph").c_str(), po::value<double>()->default_value(o.search.refine_mph, Text(o.search.refine_mph)),
       "resolution of the first failure [mph]")
      (n("amax-step-mph").c_str(),
       po::value<double>()->default_value(o.search.amax_step_mph, Text(o.search.amax_step_mph)),
       "speed step of the A_max(V) table [mph]")
      (n("bands-hz").c_str(), po::value<std::string>(),
       ("one-third-octave bands LOW,HIGH [Hz, nominal centres] (default " + Text(o.band_lo_hz) + "," +
        Text(o.band_hi_hz) + ", the thesis's range)").c_str());
}

pipeline::SpeedsStageOptions SpeedsOptionsFrom(const po::variables_map& v, const std::string& prefix) {
  const Names n{prefix};
  pipeline::SpeedsStageOptions o;
  if (const auto s = SpeedOption(v, n, "max-speed")) o.search.max_speed_mph = *s;
  if (const auto s = SpeedOption(v, n, "min-speed")) o.search.min_speed_mph = *s;
  o.search.step_mph = v[n("step-mph")].as<double>();
  o.search.refine_mph = v[n("refine-mph")].as<double>();
  o.search.amax_step_mph = v[n("amax-step-mph")].as<double>();
  if (v.count(n("bands-hz"))) {
    const auto pair = ParseNumberPair(n.Flag("bands-hz"), v[n("bands-hz")].as<std::string>());
    o.band_lo_hz = pair[0];
    o.band_hi_hz = pair[1];
  }
  if (v.count(n("class"))) o.classes = v[n("class")].as<std::vector<std::string>>();
  WithOptionPrefix(prefix, [&] { o.Validate(); });
  return o;
}

void AddProcessOptions(po::options_description& d) {
  po::options_description ingest("ingest options", 100), psd("psd options", 100), invert("invert options", 100),
      fit("fit options", 100), speeds("speeds options", 100);
  AddIngestOptions(ingest, "ingest.");
  AddPsdOptions(psd, "psd.");
  AddInvertOptions(invert, "invert.");
  AddFitOptions(fit, "fit.");
  AddSpeedsOptions(speeds, "speeds.");
  d.add(ingest).add(psd).add(invert).add(fit).add(speeds);
}

pipeline::ProcessOptions ProcessOptionsFrom(const po::variables_map& v) {
  pipeline::ProcessOptions o;
  o.ingest = IngestOptionsFrom(v, "ingest.");
  o.psd = PsdOptionsFrom(v, "psd.");
  o.invert = InvertOptionsFrom(v, "invert.");
  o.fit = FitOptionsFrom(v, "fit.");
  o.references = ReferencesFrom(v, "fit.");
  o.speeds = SpeedsOptionsFrom(v, "speeds.");
  return o;
}

}  // namespace trackride::app
