#include "app/stage_options.h"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>

#include "core/data_dir.h"
#include "core/physical_ranges.h"
#include "core/spectrum_io.h"
#include "core/track.h"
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

}  // namespace

void AddDataFormatOption(po::options_description& d) {
  d.add_options()(
      "csv",
      "write each channel's and spectrum's per-row data as CSV (<stem>.csv, <stem>.psd.csv), for "
      "people and spreadsheets, instead of HDF5 (<stem>.h5, <stem>.psd.h5); the same numbers "
      "(docs/formats.md)");
}

DataFormat DataFormatFrom(const po::variables_map& v) {
  return v.count("csv") != 0 ? DataFormat::kCsv : DataFormat::kHdf5;
}

void AddIngestOptions(po::options_description& d, const std::string& prefix) {
  const Names n{prefix};
  const ingest::IngestOptions o;
  d.add_options()
      (n("resample").c_str(),
       po::value<std::string>()->default_value(std::string(kResampleMethodNames.Name(o.resample))),
       ("how charts are resampled onto the grid: " + kResampleMethodNames.Alternatives() +
        " (monotone cubic)").c_str())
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
  const auto method = kResampleMethodNames.Parse(resample);
  if (!method) {
    throw OptionError(
        n.Flag("resample"),
        "expected " + kResampleMethodNames.Alternatives() + ", got \"" + resample + "\"");
  }
  o.resample = *method;
  o.max_gap_samples = v[n("max-gap-samples")].as<int>();
  o.min_points = v[n("min-points")].as<int>();
  o.check_magnitudes = v.count(n("no-magnitude-check")) == 0;
  WithOptionPrefix(prefix, [&] { WithOptionNames(IngestOptionNames(), [&] { o.Validate(); }); });
  return o;
}

OptionNames IngestOptionNames() {
  return {{"max_gap_samples", "--max-gap-samples"}, {"min_points", "--min-points"}};
}

void AddPsdOptions(po::options_description& d, const std::string& prefix) {
  const Names n{prefix};
  const spectral::PsdOptions o;
  d.add_options()
      (n("method").c_str(), po::value<std::string>()->default_value(std::string(spectral::MethodName(o.method))),
       "welch | periodogram")
      (n("segment-m").c_str(), po::value<double>(),
       ("Welch segment length [m of track] (default " + Text(spectral::kDefaultSegment_m) +
        " m, rounded up to a fast FFT length; a shorter record is one tapered segment)").c_str())
      (n("segment-samples").c_str(), po::value<long long>(), "Welch segment length [samples], instead of --segment-m")
      (n("overlap").c_str(), po::value<double>()->default_value(o.overlap, Text(o.overlap)),
       "fraction of a segment overlapping the next, [0, 1)")
      (n("window").c_str(), po::value<std::string>()->default_value(std::string(WindowName(o.window))),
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
  const auto window = ParseWindow(v[n("window")].as<std::string>());
  if (!window) throw OptionError(n.Flag("window"), "expected " + AllWindowNames());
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
  WithOptionPrefix(prefix, [&] { WithOptionNames(PsdOptionNames(), [&] { o.Validate(); }); });
  return o;
}

OptionNames PsdOptionNames() {
  return {{"segment_m", "--segment-m"},
          {"segment_samples", "--segment-samples"},
          {"overlap", "--overlap"},
          {"confidence_level", "--confidence"}};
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
  WithOptionPrefix(prefix, [&] { WithOptionNames(InvertOptionNames(), [&] { o.Validate(); }); });
  return o;
}

OptionNames InvertOptionNames() {
  return {{"water_level", "--water-level"},
          {"guard_bins", "--guard-bins"},
          {"axle.wheel_mass_kg", "--axle-wheel-mass-kg"},
          {"axle.half_body_mass_kg", "--axle-half-body-mass-kg"},
          {"axle.suspension_npm", "--axle-suspension-npm"},
          {"axle.track_npm", "--axle-track-npm"}};
}

void AddFitOptions(po::options_description& d, const std::string& prefix) {
  const Names n{prefix};
  const fit::StageOptions o;
  d.add_options()
      (n("band-cpm").c_str(), po::value<std::string>(),
       "fit band LOW,HIGH [cycles/m]; default: from the spectrum's third bin (a tapered estimate) to where the "
       "data's content ends (docs/fit.md); must lie within the spectrum")
      (n("n").c_str(), po::value<std::string>()->default_value(std::string(fit::kExponentRuleNames.Name(o.n_rule))),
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
      (n("noise-floor").c_str(),
       po::value<std::string>()->default_value(std::string(fit::kNoiseFloorRuleNames.Name(o.noise_floor))),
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
  // The rules' names are checked here, where they are read, before the checks of Validate.
  const std::string n_rule = v[n("n")].as<std::string>();
  const auto rule = fit::kExponentRuleNames.Parse(n_rule);
  if (!rule) throw OptionError(n.Flag("n"), "expected 2, 3, 4, free, select or thesis; got \"" + n_rule + "\"");
  o.n_rule = *rule;
  const std::string noise_floor = v[n("noise-floor")].as<std::string>();
  const auto floor = fit::kNoiseFloorRuleNames.Parse(noise_floor);
  if (!floor) throw OptionError(n.Flag("noise-floor"), "expected auto, on or off; got \"" + noise_floor + "\"");
  o.noise_floor = *floor;
  WithOptionPrefix(prefix, [&] { WithOptionNames(FitOptionNames(), [&] { o.Validate(); }); });
  return o;
}

OptionNames FitOptionNames() {
  return {{"n", "--n"},
          {"n_range", "--n-range"},
          {"break_cpm", "--break-cpm"},
          {"band_cpm", "--band-cpm"},
          {"min_bins", "--min-bins"},
          {"noise_floor", "--noise-floor"},
          {"bin_variance_inflation", "--bin-variance-inflation"},
          {"lateral_factor", "--lateral-factor"},
          {"comparison_spread", "--comparison-spread"},
          {"references", "--references"}};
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
       "`vehicles`, else every manriding class");
  AddSpeedOption(d, n("max-speed"), "end of the speed scan", o.search.max_speed_mph);
  AddSpeedOption(d, n("min-speed"), "walking pace, where the scan starts (km/h: to the nearest --refine-mph)",
                 o.search.min_speed_mph);
  // The scan's grid is in mph (docs/speeds.md): its steps are mph only.
  d.add_options()
      (n("step-mph").c_str(), po::value<double>()->default_value(o.search.step_mph, Text(o.search.step_mph)),
       "grid of the scan [mph]")
      (n("refine-mph").c_str(), po::value<double>()->default_value(o.search.refine_mph, Text(o.search.refine_mph)),
       "resolution of the first failure [mph], dividing 1 mph")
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
  o.search.step_mph = v[n("step-mph")].as<double>();
  o.search.refine_mph = v[n("refine-mph")].as<double>();
  o.search.amax_step_mph = v[n("amax-step-mph")].as<double>();
  if (const auto s = SpeedMphFrom(v, n("max-speed"), kMaxMineVehicleSpeed_mph))
    o.search.max_speed_mph = *s;
  if (const auto s = SpeedMphFrom(v, n("min-speed"))) {
    // The scan starts on its grid: a walking pace in km/h goes to the nearest refinement.
    o.search.min_speed_mph = v.count(n("min-speed-kmh")) ? std::round(*s / o.search.refine_mph) * o.search.refine_mph : *s;
  }
  if (v.count(n("bands-hz"))) {
    const auto pair = ParseNumberPair(n.Flag("bands-hz"), v[n("bands-hz")].as<std::string>());
    o.band_lo_hz = pair[0];
    o.band_hi_hz = pair[1];
  }
  if (v.count(n("class"))) o.classes = v[n("class")].as<std::vector<std::string>>();
  WithOptionPrefix(prefix, [&] {
    WithOptionNames(SpeedsOptionNames(v, prefix), [&] {
      o.Validate();
      // The bands hold a third-octave centre: refused here, before any survey run, by the check
      // of the library that builds them.
      vehicle_response::MakeBandGrid(
          {.lo_hz = o.band_lo_hz, .hi_hz = o.band_hi_hz, .points_per_band = o.points_per_band});
    });
  });
  return o;
}

OptionNames SpeedsOptionNames(const po::variables_map& v, const std::string& prefix) {
  const Names n{prefix};
  // The walking pace's checks are stated in mph (0.5 mph, a multiple of the refinement), so they
  // name its mph option whichever unit was typed.
  return {{"min_speed_mph", "--min-speed-mph"},
          {"max_speed_mph", std::string("--max-speed-") + (v.count(n("max-speed-kmh")) ? "kmh" : "mph")},
          {"step_mph", "--step-mph"},
          {"refine_mph", "--refine-mph"},
          {"amax_step_mph", "--amax-step-mph"},
          {"lo_hz", "--bands-hz"},
          {"hi_hz", "--bands-hz"},
          {"bands_hz", "--bands-hz"},
          {"points_per_band", "--points-per-band"},
          {"classes", "--class"}};
}

void AddDataDirOption(po::options_description& d, const std::string& what) {
  d.add_options()("data-dir", po::value<std::string>(),
                  ("folder holding " + what + " (default: the installed data, or $TRACKRIDE_DATA)").c_str());
}

void UseDataDirFrom(const po::variables_map& v) {
  if (v.count("data-dir")) SetDataDir(v["data-dir"].as<std::string>());
}

std::vector<std::filesystem::path> DataInputsFrom(const po::variables_map& v, const std::vector<std::string>& classes) {
  std::vector<std::filesystem::path> inputs;
  if (v.count("data-dir")) inputs.emplace_back(v["data-dir"].as<std::string>());
  for (const std::string& c : classes) {
    if (std::error_code ec; std::filesystem::exists(c, ec)) inputs.emplace_back(c);
  }
  return inputs;
}

std::vector<speeds::TrackInput> DesignInputsFrom(const po::variables_map& v) {
  std::vector<speeds::TrackInput> design;
  for (const std::string& text : v["input"].as<std::vector<std::string>>()) {
    const vehicle_response::InputSpectrum s = vehicle_response::ParsePowerLawOption(text, "--input");
    design.push_back({.quantity = *ParseQuantity(s.quantity()), .a = s.a(), .n = s.n()});
  }
  return design;
}

void AddProcessOptions(po::options_description& d) {
  po::options_description ingest("ingest options", 100), psd("psd options", 100), invert("invert options", 100),
      fit("fit options", 100), speeds("speeds options", 100);
  AddIngestOptions(ingest, "ingest.");
  AddPsdOptions(psd, "psd.");
  AddInvertOptions(invert, "invert.");
  AddFitOptions(fit, "fit.");
  AddSpeedsOptions(speeds, "speeds.");
  po::options_description sections("section options (docs/speeds.md, \"Sections\")", 100);
  const pipeline::SectionOptions so;
  sections.add_options()
      ("section-m", po::value<double>()->default_value(so.length_m, Text(so.length_m)),
       "fixed-length sections of this length [m] along the record, each fitted and searched on its own "
       "(0: the manifest's [[section]] tables, if any)")
      ("section-overlap-m", po::value<double>()->default_value(so.overlap_m, Text(so.overlap_m)),
       "with --section-m: each section overlaps the last by this much [m]")
      ("section-train-m", po::value<double>()->default_value(so.train_m, Text(so.train_m)),
       "train length [m] of the line-speed rule: no stretch this long lies below the line speed");
  po::options_description files("output files", 100);
  AddDataFormatOption(files);
  d.add(files).add(ingest).add(psd).add(invert).add(fit).add(speeds).add(sections);
}

pipeline::ProcessOptions ProcessOptionsFrom(const po::variables_map& v) {
  pipeline::ProcessOptions o;
  o.ingest = IngestOptionsFrom(v, "ingest.");
  o.psd = PsdOptionsFrom(v, "psd.");
  o.invert = InvertOptionsFrom(v, "invert.");
  o.fit = FitOptionsFrom(v, "fit.");
  o.references = ReferencesFrom(v, "fit.");
  o.speeds = SpeedsOptionsFrom(v, "speeds.");
  o.ingest.data_format = o.psd.data_format = o.invert.data_format = DataFormatFrom(v);
  // The section options, where the command offers them (AddProcessOptions).
  if (v.count("section-m")) o.sections.length_m = v["section-m"].as<double>();
  if (v.count("section-overlap-m")) o.sections.overlap_m = v["section-overlap-m"].as<double>();
  if (v.count("section-train-m")) o.sections.train_m = v["section-train-m"].as<double>();
  WithOptionNames({{"length_m", "--section-m"}, {"overlap_m", "--section-overlap-m"}, {"train_m", "--section-train-m"}},
                  [&] { o.sections.Validate(); });
  o.option_names.by_stage = {
      {"ingest", IngestOptionNames()},
      {"psd", PsdOptionNames()},
      {"invert", InvertOptionNames()},
      {"fit", FitOptionNames()},
      {"speeds", SpeedsOptionNames(v, "speeds.")}};
  return o;
}

namespace {
// "I/N" with 1 <= I <= N.
std::pair<int, int> ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash != std::string::npos) {
    int i = 0, n = 0;
    const char* end = text.data() + text.size();
    const auto a = std::from_chars(text.data(), text.data() + slash, i);
    const auto b = std::from_chars(text.data() + slash + 1, end, n);
    if (a.ec == std::errc() && a.ptr == text.data() + slash && b.ec == std::errc() && b.ptr == end && n >= 1 &&
        i >= 1 && i <= n) {
      return {i, n};
    }
  }
  throw OptionError("--shard", "expected I/N with 1 <= I <= N (\"2/3\"), got \"" + text + "\"");
}

std::string JoinMph(const std::vector<double>& mph) {
  std::string s;
  for (double x : mph) s += (s.empty() ? "" : ",") + Text(x);
  return s;
}

std::vector<double> ParseMphList(const std::string& text) {
  std::vector<double> out;
  std::size_t from = 0;
  while (from <= text.size()) {
    const std::size_t comma = std::min(text.find(',', from), text.size());
    const std::string item = text.substr(from, comma - from);
    double mph = 0;
    const auto r = std::from_chars(item.data(), item.data() + item.size(), mph);
    if (item.empty() || r.ec != std::errc() || r.ptr != item.data() + item.size()) {
      throw OptionError("--trend.limits-mph", "expected speeds in mph separated by commas, got \"" + text + "\"");
    }
    out.push_back(mph);
    from = comma + 1;
  }
  return out;
}
}  // namespace

void AddRunOptions(po::options_description& d) {
  const pipeline::RunOptions o;
  d.add_options()
      ("jobs", po::value<unsigned>()->default_value(o.jobs), "survey runs processed at once (0: the machine's cores)")
      ("force", po::bool_switch(), "process every run again, changed or not")
      ("shard", po::value<std::string>(), "I/N: process only the runs of shard I of N (by id hash)")
      ("merge", po::value<std::vector<std::string>>()->multitoken(),
       "build DIR's tables from the shard folders given (each written with --shard)")
      ("wait", po::bool_switch(),
       "if another trackride run holds DIR, wait for it (up to TRACKRIDE_LOCK_WAIT_S, default 3600 s) "
       "instead of exiting 2 at once")
      ("trend.limits-mph", po::value<std::string>()->default_value(JoinMph(o.posted_limits_mph)),
       "the posted speed limits [mph], comma-separated, for the trend's next lower limit");
}

pipeline::RunOptions RunOptionsFrom(const po::variables_map& v) {
  pipeline::RunOptions o;
  o.process = ProcessOptionsFrom(v);
  o.jobs = v["jobs"].as<unsigned>();
  o.force = v["force"].as<bool>();
  if (v.count("shard")) std::tie(o.shard_index, o.shard_count) = ParseShard(v["shard"].as<std::string>());
  o.posted_limits_mph = ParseMphList(v["trend.limits-mph"].as<std::string>());
  // DIR's lock: at once (exit 2 naming the holder), or with --wait up to TRACKRIDE_LOCK_WAIT_S
  // if set, else an hour.
  if (v["wait"].as<bool>()) {
    o.lock_wait = std::getenv("TRACKRIDE_LOCK_WAIT_S") != nullptr ? LockWait::FromEnvironment()
                                                                  : LockWait{std::chrono::hours(1), ""};
    o.lock_wait.set_by = "--wait, TRACKRIDE_LOCK_WAIT_S, default 3600";
  }
  WithOptionNames({{"jobs", "--jobs"}, {"shard", "--shard"}, {"posted_limits_mph", "--trend.limits-mph"}},
                  [&] { o.Validate(); });
  return o;
}

void AddRespondOptions(po::options_description& d) {
  const vehicle_response::BandOptions b;
  const vehicle_response::FrequencyGridOptions g;
  const vehicle_response::StepTableOptions st;
  d.add_options()("vehicle", po::value<std::string>()->required(), "catalogue name or vehicle TOML file");
  AddSpeedOption(d, "speed", "speed (one of the two is required)");
  d.add_options()
      ("input", po::value<std::string>(), "power law quantity:A:n, S = A/Omega^n, Omega in cycles/m (e.g. vertical_profile:5e-8:4)")
      ("spectrum", po::value<std::string>(), "tabulated track spectrum: a .psd.json artefact of domain \"track\"")
      ("bands", po::value<std::string>()->default_value(Text(b.lo_hz) + ":" + Text(b.hi_hz)),
       "nominal centres of the first and last third-octave band [Hz], lo:hi")
      ("points-per-band", po::value<int>()->default_value(b.points_per_band), "Simpson intervals per band (even)")
      ("linear", po::bool_switch(), "ignore flange contact (tread stiffness only)")
      ("transfer", po::bool_switch(), "print the transfer functions H(f) of every output instead of band rms")
      ("step-rail-mm", po::value<double>(),
       "time response to a step of this height in one rail [mm] (vertical profile h/2, eq 2.1), RK4 (§8.3-8.4)")
      ("duration-s", po::value<double>()->default_value(st.duration_s), "with --step-rail-mm: simulated time [s]")
      ("dt-s", po::value<double>()->default_value(st.dt_s, Text(st.dt_s)), "with --step-rail-mm: RK4 step [s]")
      ("sample-s", po::value<double>()->default_value(st.sample_s, Text(st.sample_s)), "with --step-rail-mm: printing interval [s]")
      ("f-min-hz", po::value<double>()->default_value(g.f_min_hz, Text(g.f_min_hz)), "with --transfer: first frequency [Hz]")
      ("f-max-hz", po::value<double>()->default_value(g.f_max_hz, Text(g.f_max_hz)), "with --transfer: last frequency [Hz]")
      ("step-hz", po::value<double>()->default_value(g.step_hz, Text(g.step_hz)), "with --transfer: frequency step [Hz]")
      ("json", po::bool_switch(), "print JSON (full precision, with provenance)");
}

RespondRequest RespondRequestFrom(const po::variables_map& v) {
  RespondRequest r;
  const std::optional<double> mph = SpeedMphFrom(v, "speed", kModelSpeed_mph.max);
  if (!mph) throw UsageError("the speed is missing: give --speed-mph or --speed-kmh");
  r.speed_mph = *mph;
  const auto number = [&](const char* key) { return v[key].as<double>(); };
  const bool linear = v["linear"].as<bool>();
  r.provenance_options = {{"vehicle", v["vehicle"].as<std::string>()}, {"speed_mph", r.speed_mph}};
  if (v.count("input")) {
    r.input = vehicle_response::ParsePowerLawOption(v["input"].as<std::string>(), "--input");
    r.provenance_options["input"] = v["input"].as<std::string>();
  }
  if (v.count("step-rail-mm")) {
    r.kind = RespondRequest::Kind::kStep;
    r.step = {.rail_step_mm = number("step-rail-mm"), .speed_mps = MphToMps(r.speed_mph),
              .duration_s = number("duration-s"), .dt_s = number("dt-s"), .sample_s = number("sample-s")};
    r.provenance_options.update({{"step_rail_mm", r.step.rail_step_mm}, {"duration_s", r.step.duration_s},
                                 {"dt_s", r.step.dt_s}, {"sample_s", r.step.sample_s}});
  } else if (v["transfer"].as<bool>()) {
    r.kind = RespondRequest::Kind::kTransfer;
    r.grid = {.f_min_hz = number("f-min-hz"), .f_max_hz = number("f-max-hz"), .step_hz = number("step-hz")};
    if (linear) r.input.reset();  // the tread-only response: no describing function
    r.provenance_options.update({{"transfer", true}, {"f_min_hz", r.grid.f_min_hz}, {"f_max_hz", r.grid.f_max_hz},
                                 {"step_hz", r.grid.step_hz}, {"linear", linear}});
  } else {
    if (v.count("input") == v.count("spectrum")) throw UsageError("give exactly one of --input quantity:A:n or --spectrum FILE");
    if (v.count("spectrum")) {
      const std::string path = v["spectrum"].as<std::string>();
      r.input = vehicle_response::InputSpectrum::Table(ReadSpectrumArtefact(path).spectrum, path);
      r.inputs.push_back({path, Sha256File(path)});
    }
    const std::string bands = v["bands"].as<std::string>();
    const auto colon = bands.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("bands");
      r.bands.bands = {.lo_hz = std::stod(bands.substr(0, colon)), .hi_hz = std::stod(bands.substr(colon + 1)),
                       .points_per_band = v["points-per-band"].as<int>()};
    } catch (const std::exception&) {
      throw OptionError("--bands", "expected lo:hi in Hz, e.g. 1:20");
    }
    r.bands.speed_mps = MphToMps(r.speed_mph);
    r.bands.linear_only = linear;
    r.provenance_options.update({{"bands", bands}, {"points_per_band", r.bands.bands.points_per_band}, {"linear", linear}});
  }
  // The step's height_m is half --step-rail-mm in m, checked as typed first (StepTableOptions);
  // the describing function's settings have no option.
  const bool tabulated = r.kind == RespondRequest::Kind::kBands && v.count("spectrum");
  r.option_names = {{"speed_mps", SpeedOptionFrom(v, "speed")},
                    {"input", tabulated ? "--spectrum" : "--input"},
                    {"lo_hz", "--bands"},
                    {"hi_hz", "--bands"},
                    {"points_per_band", "--points-per-band"},
                    {"f_min_hz", "--f-min-hz"},
                    {"f_max_hz", "--f-max-hz"},
                    {"step_hz", "--step-hz"},
                    {"duration_s", "--duration-s"},
                    {"dt_s", "--dt-s"},
                    {"rail_step_mm", "--step-rail-mm"},
                    {"sample_s", "--sample-s"}};
  return r;
}

}  // namespace trackride::app
