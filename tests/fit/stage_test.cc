// The fit stage's reading of a spectrum artefact's estimation window, and its note when the
// window is not stated or not known; the exponent and noise-floor rules by name, as the options
// and the provenance give them.
#include "fit/stage.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/common/trackride_run.h"
#include "tests/fit/synthetic.h"

namespace trackride::fit {
namespace {

SpectrumArtefact WithEstimation(Json estimation) {
  SpectrumArtefact a;
  a.spectrum = testing::EmptySpectrum(Quantity::kCrossLevel);
  a.channel.format = ChannelFormat::kLogged;
  a.estimation = std::move(estimation);
  return a;
}

TEST(FitStageInput, ReadsTheWindowPsdAndInvertState) {
  // psd names it in its estimation; invert keeps psd's estimation under "psd".
  const InputSpectrum psd = InputSpectrumFromArtefact("a.psd.json", WithEstimation({{"window", "hamming"}}));
  EXPECT_EQ(psd.window, Window::kHamming);
  EXPECT_EQ(psd.window_name, "hamming");
  const InputSpectrum inverted = InputSpectrumFromArtefact(
      "b.psd.json", WithEstimation({{"inversion", {{"method", "eq 3.7"}}}, {"psd", {{"window", "hann"}}}}));
  EXPECT_EQ(inverted.window, Window::kHann);
  EXPECT_EQ(inverted.window_name, "hann");
}

TEST(FitStageInput, AnUnknownOrAbsentWindowIsNoneWithItsNameKept) {
  const InputSpectrum unknown = InputSpectrumFromArtefact("a.psd.json", WithEstimation({{"window", "kaiser"}}));
  EXPECT_FALSE(unknown.window.has_value());
  EXPECT_EQ(unknown.window_name, "kaiser");
  for (const Json& e : {Json::object(), Json({{"window", 3}}), Json({{"psd", {{"method", "welch"}}}})}) {
    const InputSpectrum none = InputSpectrumFromArtefact("a.psd.json", WithEstimation(e));
    EXPECT_FALSE(none.window.has_value()) << e.dump();
    EXPECT_EQ(none.window_name, "") << e.dump();
  }
}

// A periodogram of a cross-level record A / Omega^2 (the thesis chart's sampling).
InputSpectrum CrossLevelInput(const std::optional<Window>& window, const std::string& name) {
  const auto s = [](double om) { return 3e-8 / (om * om); };
  InputSpectrum in;
  in.source = "x.psd.json";
  in.spectrum = testing::Periodogram(testing::GaussianRecord(s, 1024, 0.36, 7), 0.36, Quantity::kCrossLevel);
  in.window = window;
  in.window_name = name;
  return in;
}

std::string InflationNote(const InputSpectrum& in) {
  StageOptions o;
  o.estimate_lateral = false;
  const FitsArtefact out = FitStage({in}, o, ReferenceSet{}, SurveyInfo{});
  for (const std::string& n : out.fits.at(0).notes) {
    if (n.rfind("estimation window", 0) == 0) return n;
  }
  return "";
}

TEST(FitStage, NotesAWindowNotStatedOrUnknownByItsName) {
  EXPECT_EQ(InflationNote(CrossLevelInput(std::nullopt, "")),
            "estimation window not stated: bins taken as independent (bin_variance_inflation 1)");
  EXPECT_EQ(InflationNote(CrossLevelInput(std::nullopt, "kaiser")),
            "estimation window \"kaiser\" unknown: bins taken as independent (bin_variance_inflation 1)");
  EXPECT_EQ(InflationNote(CrossLevelInput(Window::kRectangular, "rectangular")), "");
}

TEST(FitStageRules, ReadBackByTheirNamesInTheProvenance) {
  StageOptions o;
  EXPECT_EQ(o.ToJson()["n"], "thesis");
  EXPECT_EQ(o.ToJson()["noise_floor"], "auto");
  for (const auto& e : kExponentRuleNames) {
    o.n_rule = e.value;
    EXPECT_EQ(o.ToJson()["n"], std::string(e.name));
  }
  for (const auto& e : kNoiseFloorRuleNames) {
    o.noise_floor = e.value;
    EXPECT_EQ(o.ToJson()["noise_floor"], std::string(e.name));
  }
  EXPECT_EQ(kExponentRuleNames.Alternatives(), "2 | 3 | 4 | free | select | thesis");
  EXPECT_EQ(kNoiseFloorRuleNames.Alternatives(), "auto | on | off");
}

TEST(FitStageRules, TheThesisRuleFixesNPerQuantityAndSelectsForGauge) {
  StageOptions o;
  EXPECT_EQ(OptionsFor(Quantity::kCrossLevel, o).n, 2);        // eq 3.35
  EXPECT_EQ(OptionsFor(Quantity::kVerticalProfile, o).n, 4);   // eq 3.36
  EXPECT_EQ(OptionsFor(Quantity::kLateralAlignment, o).n, 2);  // section 3.3.6
  EXPECT_EQ(OptionsFor(Quantity::kCrossLevel, o).exponent_mode, ExponentMode::kFixed);
  EXPECT_EQ(OptionsFor(Quantity::kGauge, o).exponent_mode, ExponentMode::kSelected);
  o.n_rule = ExponentRule::kThree;
  EXPECT_EQ(OptionsFor(Quantity::kGauge, o).n, 3);
  EXPECT_EQ(OptionsFor(Quantity::kGauge, o).exponent_mode, ExponentMode::kFixed);
  o.n_rule = ExponentRule::kFree;
  EXPECT_EQ(OptionsFor(Quantity::kCrossLevel, o).exponent_mode, ExponentMode::kFree);
}

TEST(FitStageRules, AnUnknownRuleIsRefusedNamingItsOption) {
  const auto err = [](const std::string& options) {
    return trackride::testing::Trackride("fit no-such-folder --out no-such-out " + options).out;
  };
  EXPECT_NE(err("--n 5").find("--n: expected 2, 3, 4, free, select or thesis; got \"5\""), std::string::npos)
      << err("--n 5");
  EXPECT_NE(err("--noise-floor always").find("--noise-floor: expected auto, on or off; got \"always\""),
            std::string::npos)
      << err("--noise-floor always");
}

}  // namespace
}  // namespace trackride::fit
