#include "fit/stage.h"

#include <cmath>

#include "core/error.h"
#include "core/spectrum_columns.h"

namespace trackride::fit {
namespace {

// The fitted bins' frequencies and dof, for the comparisons and the magnitude check.
struct FittedBins {
  std::vector<double> omega, weights;
};

FittedBins BinsOf(const RoughnessFit& f) {
  FittedBins b;
  for (const FitBin& r : f.residuals) {
    b.omega.push_back(r.omega_cpm);
    b.weights.push_back(r.dof);
  }
  return b;
}

std::string Label(const RoughnessFit& f) {
  return std::string(QuantityName(f.quantity)) + " [" + f.channel + "]";
}

// The verdict and the magnitude check as warnings, in the words fits.json carries.
void Warn(const RoughnessFit& f, std::vector<std::string>& warnings) {
  if (f.quality != FitQuality::kGood) {
    std::string w = Label(f) + ": " + (f.quality == FitQuality::kRejected ? "POOR FIT, rejected" : "DOUBTFUL FIT") +
                    (f.estimated ? " (the verdict of the cross-level fit it is estimated from)" : "") + ": ";
    for (std::size_t i = 0; i < f.quality_reasons.size(); ++i) w += (i ? "; " : "") + f.quality_reasons[i];
    warnings.push_back(w);
  }
  if (!f.plausible) warnings.push_back(Label(f) + ": IMPLAUSIBLE magnitude: " + f.plausibility_note);
}

}  // namespace

void StageOptions::Validate() const {
  if (!(lateral_factor > 0) || !std::isfinite(lateral_factor)) {
    throw ValueError("lateral_factor", "expected a factor > 0 (the thesis uses 100); got " +
                                              FormatDouble(lateral_factor));
  }
  if (!(comparison_spread > 1) || !std::isfinite(comparison_spread)) {
    throw ValueError("comparison_spread", "expected a factor > 1; got " + FormatDouble(comparison_spread));
  }
  for (const auto& q : kQuantityNames) OptionsFor(q.value, *this).Validate();
}

FitOptions OptionsFor(Quantity q, const StageOptions& o) {
  FitOptions f = o.base;
  ExponentRule rule = o.n_rule;
  if (rule == ExponentRule::kThesis) {
    switch (q) {
      case Quantity::kCrossLevel: rule = ExponentRule::kTwo; break;        // eq 3.35
      case Quantity::kVerticalProfile: rule = ExponentRule::kFour; break;  // eq 3.36
      case Quantity::kLateralAlignment: rule = ExponentRule::kTwo; break;  // section 3.3.6
      case Quantity::kGauge: rule = ExponentRule::kSelect; break;          // not given in the thesis
    }
  }
  if (rule == ExponentRule::kFree) {
    f.exponent_mode = ExponentMode::kFree;
  } else if (rule == ExponentRule::kSelect) {
    f.exponent_mode = ExponentMode::kSelected;
  } else {
    f.exponent_mode = ExponentMode::kFixed;
    f.n = rule == ExponentRule::kTwo ? 2 : rule == ExponentRule::kThree ? 3 : 4;
  }
  return f;
}

Json StageOptions::ToJson() const {
  Json j{{"law", std::string(RoughnessLawName(base.law))},
         {"n", std::string(kExponentRuleNames.Name(n_rule))},
         {"n_range", Json::array({base.n_min, base.n_max})},
         {"band_cpm", base.band_cpm ? Json::array({(*base.band_cpm)[0], (*base.band_cpm)[1]})
                                    : Json(base.stop_at_content_edge
                                               ? "every bin above 0, the top stopping where the spectrum falls below the law"
                                               : "every bin above 0")},
         {"min_bins", base.min_bins},
         {"bin_variance_inflation", inflation_from_window ? Json("from the estimation window") : Json(base.bin_variance_inflation)},
         {"estimate_lateral", estimate_lateral},
         {"lateral_factor", lateral_factor},
         {"comparison_spread", comparison_spread},
         {"noise_floor", std::string(kNoiseFloorRuleNames.Name(noise_floor))}};
  if (base.law == RoughnessLaw::kBroken) {
    j["break_cpm"] = base.fit_break ? Json("fit") : Json(base.break_cpm);
  }
  return j;
}

std::string EstimationWindowName(const Json& e) {
  if (!e.is_object()) return {};
  if (e.contains("window") && e["window"].is_string()) return e["window"].get<std::string>();
  const auto psd = e.find("psd");
  if (psd != e.end() && psd->is_object() && psd->contains("window") &&
      (*psd)["window"].is_string()) {
    return (*psd)["window"].get<std::string>();
  }
  return {};
}

InputSpectrum InputSpectrumFromArtefact(std::string source, SpectrumArtefact a) {
  InputSpectrum in{std::move(source), std::move(a.spectrum)};
  in.window_name = EstimationWindowName(a.estimation);
  in.window = ParseWindow(in.window_name);
  in.chart = a.channel.format == ChannelFormat::kChart;
  const std::size_t n = in.spectrum.frequency.size();
  const SpectrumColumn* response = nullptr;
  const SpectrumColumn* gain = nullptr;
  const SpectrumColumn* measured = nullptr;
  for (const SpectrumColumn& c : a.extra_columns) {
    if (c.name == kResponseSqColumn) response = &c;
    if (c.name == kResamplingGainColumn) gain = &c;
    if (c.name == kMeasuredDensityColumn) measured = &c;
  }
  if (response == nullptr) {
    if (in.spectrum.domain == SpectrumDomain::kMeasured) {
      in.noise_shape.assign(n, 1.0);
      in.noise_unit = DensityUnitName(in.spectrum.value_unit, FrequencyUnit::kCyclesPerMetre);
    }
    return in;
  }
  in.noise_shape.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    in.noise_shape[k] = 1.0 / (response->values[k] * (gain != nullptr ? gain->values[k] : 1.0));
  }
  if (measured != nullptr) in.noise_unit = measured->unit;
  return in;
}

FitsArtefact FitStage(const std::vector<InputSpectrum>& inputs, const StageOptions& options,
                      const ReferenceSet& references, const SurveyInfo& survey) {
  options.Validate();
  FitsArtefact out;
  out.survey = survey;
  bool lateral_measured = false;
  std::vector<Instrument> instruments;  // of each measured fit
  for (const InputSpectrum& in : inputs) {
    FitOptions fo = OptionsFor(in.spectrum.quantity, options);
    std::string inflation_note;
    if (options.inflation_from_window) {
      if (in.window) {
        fo.bin_variance_inflation = WindowBinVarianceInflation(*in.window);
      } else {
        inflation_note = "estimation window " +
                         (in.window_name.empty() ? std::string("not stated") : "\"" + in.window_name + "\" unknown") +
                         ": bins taken as independent (bin_variance_inflation " +
                         FormatDouble(fo.bin_variance_inflation) + ")";
      }
    }
    fo.window_neighbour_weight = in.window ? WindowNeighbourWeight(*in.window) : 0.0;
    const bool law_allows = fo.law == RoughnessLaw::kPower && fo.exponent_mode != ExponentMode::kFree;
    const bool on = options.noise_floor == NoiseFloorRule::kOn;
    const bool automatic = options.noise_floor == NoiseFloorRule::kAuto;
    fo.noise_floor = on                                    ? NoiseFloorMode::kAlways
                     : automatic && in.chart && law_allows ? NoiseFloorMode::kIfSignificant
                                                           : NoiseFloorMode::kOff;
    std::string noise_note;
    if (fo.noise_floor != NoiseFloorMode::kOff && in.noise_shape.empty()) {
      if (on) {
        throw InputError({.file = in.source, .field = "columns"},
                         "expected the response_sq column of trackride invert, which fitting a noise floor needs "
                         "(the noise floor is on)");
      }
      fo.noise_floor = NoiseFloorMode::kOff;
      noise_note = "no instrument response in the spectrum: the reading-noise floor is not fitted";
    }
    if (automatic && in.chart && !law_allows) {
      noise_note = "a chart's reading-noise floor is fitted only with a power law of fixed or selected n";
    }
    RoughnessFit f = FitRoughness(in.spectrum, fo, in.noise_shape);
    if (f.noise_floor) f.noise_floor->unit = in.noise_unit;
    if (!noise_note.empty()) f.notes.push_back(noise_note);
    if (!inflation_note.empty()) f.notes.push_back(inflation_note);
    f.source = in.source;
    const FittedBins d = BinsOf(f);
    f.comparisons = CompareWithReferences(f, d.omega, d.weights, references, options.comparison_spread);
    AssessPlausibility(f, d.omega, references, in.spectrum.instrument);
    if (f.quantity == Quantity::kLateralAlignment) lateral_measured = true;
    Warn(f, out.warnings);
    for (const std::string& note : f.notes) out.warnings.push_back(Label(f) + ": " + note);
    out.fits.push_back(std::move(f));
    instruments.push_back(in.spectrum.instrument);
  }
  if (!lateral_measured && options.estimate_lateral) {
    const std::size_t measured = out.fits.size();
    for (std::size_t i = 0; i < measured; ++i) {
      if (out.fits[i].quantity != Quantity::kCrossLevel) continue;
      const FittedBins d = BinsOf(out.fits[i]);
      RoughnessFit lat = EstimateLateralFromCrossLevel(out.fits[i], options.lateral_factor);
      lat.comparisons = CompareWithReferences(lat, d.omega, d.weights, references, options.comparison_spread);
      AssessPlausibility(lat, d.omega, references, instruments[i]);
      out.warnings.push_back("lateral_alignment [" + lat.channel + "]: ESTIMATED from cross-level x " +
                             FormatDouble(options.lateral_factor) + " (no lateral-alignment measurement)");
      Warn(lat, out.warnings);
      out.fits.push_back(std::move(lat));
    }
  }
  for (const RoughnessFit& f : out.fits) {
    for (const ReferenceComparison& c : f.comparisons) {
      if (c.comparable && !c.confirmed) {
        out.warnings.push_back(std::string(QuantityName(f.quantity)) + " [" + f.channel + "]: comparison with " +
                               c.id + " uses an UNCONFIRMED reference value");
      }
    }
  }
  return out;
}

}  // namespace trackride::fit
