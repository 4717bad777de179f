// The fit stage as a whole: every track spectrum of a road fitted, lateral alignment estimated
// where it was not measured, each fit compared with the reference tracks. `trackride fit` and
// the end-to-end commands call this in-process.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/enum_names.h"
#include "core/roughness.h"
#include "core/spectrum.h"
#include "core/spectrum_io.h"
#include "core/window.h"
#include "fit/fit.h"
#include "fit/references.h"

namespace trackride::fit {

// The exponent rule of the stage: "2" | "3" | "4" (fixed for every quantity), "free", "select"
// (the most likely of 2, 3, 4), or "thesis": cross-level 2 (eq 3.35), vertical profile 4
// (eq 3.36), lateral alignment 2 (section 3.3.6), gauge "select" (the thesis gives no exponent
// for gauge). OptionsFor turns it into each quantity's ExponentMode and n.
enum class ExponentRule { kTwo, kThree, kFour, kFree, kSelect, kThesis };
inline constexpr auto kExponentRuleNames =
    MakeEnumNames<ExponentRule>({{ExponentRule::kTwo, "2"},
                                 {ExponentRule::kThree, "3"},
                                 {ExponentRule::kFour, "4"},
                                 {ExponentRule::kFree, "free"},
                                 {ExponentRule::kSelect, "select"},
                                 {ExponentRule::kThesis, "thesis"}});

// The stage's reading-noise floor rule, from which FitStage sets each spectrum's NoiseFloorMode:
// kOn is kAlways for every spectrum; kAuto is kIfSignificant for a chart fitted with a power law
// of fixed or selected n, kOff otherwise; kOff is kOff.
enum class NoiseFloorRule { kAuto, kOn, kOff };
inline constexpr auto kNoiseFloorRuleNames = MakeEnumNames<NoiseFloorRule>(
    {{NoiseFloorRule::kAuto, "auto"}, {NoiseFloorRule::kOn, "on"}, {NoiseFloorRule::kOff, "off"}});

struct StageOptions {
  FitOptions base;  // law, band, break, min_bins, n range, bin-variance inflation
  ExponentRule n_rule = ExponentRule::kThesis;
  bool estimate_lateral = true;              // when no lateral-alignment spectrum is given
  double lateral_factor = kThesisLateralFactor;  // A multiplier (section 3.4)
  double comparison_spread = 2;  // see CompareWithReferences
  // true: each spectrum's bin_variance_inflation follows from its estimation window
  // (WindowBinVarianceInflation); an unknown window leaves base.bin_variance_inflation, with a
  // note. false: base.bin_variance_inflation for every spectrum.
  bool inflation_from_window = true;
  // Reading-noise floor (FitOptions::noise_floor): "auto" (chart channels, whose reading noise
  // is divided by |H|^2 and the resampling gain: fitted with and without the floor, A from the
  // floor's fit only where its likelihood ratio is significant at 1 %; not with a free n or the
  // broken law), "on" (every spectrum, A always from the floor's fit), "off".
  NoiseFloorRule noise_floor = NoiseFloorRule::kAuto;

  // Throws ValueError naming the quantity: lateral_factor, comparison_spread, and those of
  // FitOptions::Validate.
  void Validate() const;
  // Every option that affects the result, for provenance.
  Json ToJson() const;
};

// The FitOptions for one quantity under the stage's n rule.
FitOptions OptionsFor(Quantity q, const StageOptions& o);

struct InputSpectrum {
  std::string source;  // artefact file name, relative to the input folder
  Spectrum spectrum;
  std::optional<Window> window;  // estimation window the artefact names; nullopt: none, unknown
  std::string window_name;       // as the artefact names it ("" if not), for the note
  bool chart = false;  // the channel was a digitised chart
  // Per bin: 1 / (|H|^2 G), the track-domain shape of a white measured-domain floor (empty:
  // unknown, no noise floor can be fitted), and the measured density unit (e.g. "rad2/cpm").
  std::vector<double> noise_shape;
  std::string noise_unit;
};

// The fit's input from a spectrum artefact (from trackride invert): its spectrum, estimation
// window, whether it was a chart, and the noise floor's shape 1 / (|H|^2 G) from the diagnostic
// columns response_sq and resampling_gain (1 for a measured spectrum of the direct instrument;
// empty where the columns are missing).
InputSpectrum InputSpectrumFromArtefact(std::string source, SpectrumArtefact a);

// The estimation window's name in a spectrum artefact's `estimation` block: its "window" string
// (trackride psd), else that of the psd estimation an inverted spectrum carries in its "psd"
// member (trackride invert). Empty if neither states one.
std::string EstimationWindowName(const Json& estimation);

// Fits each spectrum (in the given order), then the lateral estimates; compares each with the
// references and checks its magnitude against them (AssessPlausibility). A fit that is not
// good, or not plausible, adds a warning with its reasons.
// Any spectrum that cannot be fitted makes it throw (ValueError / InputError naming the band,
// quantity and spectrum): a road's table is not produced from part of its spectra.
FitsArtefact FitStage(const std::vector<InputSpectrum>& inputs, const StageOptions& options,
                      const ReferenceSet& references, const SurveyInfo& survey);

}  // namespace trackride::fit
