// The fit's judgement on whole survey runs (synth -> ingest -> psd -> invert -> fit with the
// stages' defaults; tests/inversion/fit_chain.h): the default band stops where a band-limited
// record's content ends, a fit that the law does not describe is rejected with its causes
// named, the noise floor is used only where significant, and a unit slip is caught by the
// magnitude check. docs/fit.md gives the method; every tolerance is derived where it is used.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/inversion/fit_chain.h"

namespace trackride {
namespace {

namespace fs = std::filesystem;
using testing::FitChannels;

const SurveyInfo kSurvey{"Test", "road", "1983-10-04", 0.762, ""};

// A Gaussian track (random amplitudes) of A / Omega^n with content from 0.01 cycles/m to
// omega_max, read through `instrument` and logged every dx_m metres over length_m.
Channel LoggedChannel(Instrument instrument, Quantity q, double a, double n, double omega_max, double length_m,
                      double dx_m, std::uint64_t seed) {
  synth::IrregularityOptions io;
  io.law = {a, n};
  io.period_m = length_m;
  io.omega_min_cpm = 0.01;
  io.omega_max_cpm = omega_max;
  io.seed = seed;
  io.random_amplitudes = true;
  const synth::Irregularity track(io);
  synth::InstrumentGeometry g;
  g.instrument = instrument;
  g.half_base_m = 1.25;
  g.gauge_m = kSurvey.gauge_m;
  g.speed_mps = 9.39;
  Channel ch;
  ch.name = std::string(InstrumentName(instrument));
  ch.quantity = q;
  ch.instrument = instrument;
  ch.format = ChannelFormat::kLogged;
  ch.source_axis = SourceAxis::kDistance;
  ch.spacing_m = dx_m;
  if (NeedsHalfBase(instrument)) ch.half_base_m = 1.25;
  if (instrument == Instrument::kAxleAccelerometer) ch.speed_mps = g.speed_mps;
  const auto samples = static_cast<std::size_t>(std::llround(length_m / dx_m));
  ch.segments.push_back({0.0, track.MeasureOnGrid(g, dx_m, samples)});
  return ch;
}

bool Contains(const std::vector<std::string>& lines, const std::string& what) {
  for (const std::string& l : lines) {
    if (l.find(what) != std::string::npos) return true;
  }
  return false;
}

// Records whose track has content only up to 30, 60 and 95 % of the Nyquist frequency (5
// cycles/m: 0.1 m samples), 2 km long (Welch, 19 segments of 100 m, 497 bins of nu ~ 36):
// the default band stops where the content ends and the fit is within 5 % of the truth, or the
// fit says it is not good. One record of each instrument and fraction; A's standard error is
// about 2 % at 30 % (150 bins of nu 36 / 1.944: sqrt(2 / 2800)) and 1 % at 95 %, so 5 % is
// 2.5 to 5 of them. The same records fitted to the Nyquist frequency (an explicit band) come
// out low by about the missing fraction and are rejected, naming a band beyond the content.
TEST(DefaultBand, StopsWhereABandLimitedRecordsContentEnds) {
  struct Case {
    Instrument instrument;
    Quantity quantity;
    double a, n;
  };
  const Case cases[] = {{Instrument::kGradient, Quantity::kVerticalProfile, 5e-8, 4},
                        {Instrument::kAxleAccelerometer, Quantity::kVerticalProfile, 5e-8, 4},
                        {Instrument::kTilt, Quantity::kCrossLevel, 1e-7, 2}};
  for (const Case& c : cases) {
    for (double fraction : {0.3, 0.6, 0.95}) {
      const double edge = fraction * 5.0;
      const Channel ch = LoggedChannel(c.instrument, c.quantity, c.a, c.n, edge, 2000, 0.1, 7);
      fit::StageOptions o;
      o.estimate_lateral = false;
      const RoughnessFit f = FitChannels({ch}, kSurvey, o).fits[0];
      const std::string what = ch.name + " at " + std::to_string(fraction) + " of Nyquist";
      EXPECT_TRUE(std::abs(f.a / c.a - 1) < 0.05 || f.quality != FitQuality::kGood) << what << ": A / A_true " << f.a / c.a;
      EXPECT_EQ(f.quality, FitQuality::kGood) << what;
      ASSERT_TRUE(f.content_edge && f.content_edge->applied) << what;
      // The band stops within the window's main lobe (two 0.01 cycles/m bins) below the edge.
      EXPECT_LE(f.band_cpm[1], edge) << what;
      EXPECT_GE(f.band_cpm[1], edge - 0.025) << what;
      EXPECT_TRUE(Contains(f.notes, "the default band stops at")) << what;

      o.base.band_cpm = std::array<double, 2>{0.03, 5.0};
      const FitsArtefact full = FitChannels({ch}, kSurvey, o);
      EXPECT_EQ(full.fits[0].quality, FitQuality::kRejected) << what << " to the Nyquist frequency";
      EXPECT_LT(full.fits[0].a / c.a, fraction + 0.05) << what << " to the Nyquist frequency";
      EXPECT_TRUE(Contains(full.warnings, "POOR FIT, rejected")) << what;
      EXPECT_TRUE(Contains(full.warnings, "the band runs beyond the data's content")) << what;
    }
  }
}

// The study docs/fit.md records: three seeds of each instrument and fraction.
TEST(DefaultBandStudy, DISABLED_ThreeSeedsOfEach) {
  for (Instrument inst : {Instrument::kGradient, Instrument::kAxleAccelerometer, Instrument::kTilt}) {
    const bool tilt = inst == Instrument::kTilt;
    for (double fraction : {0.3, 0.6, 0.95}) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const double a = tilt ? 1e-7 : 5e-8;
        const Channel ch = LoggedChannel(inst, tilt ? Quantity::kCrossLevel : Quantity::kVerticalProfile, a,
                                         tilt ? 2 : 4, fraction * 5.0, 2000, 0.1, seed);
        fit::StageOptions o;
        o.estimate_lateral = false;
        const RoughnessFit f = FitChannels({ch}, kSurvey, o).fits[0];
        o.base.band_cpm = std::array<double, 2>{0.03, 5.0};
        const RoughnessFit g = FitChannels({ch}, kSurvey, o).fits[0];
        std::printf("%s, content to %.2f of Nyquist, seed %d: default band to %.4g cycles/m, A / A_true %.4f (%s); "
                    "to the Nyquist frequency %.4f (%s, p %.3g)\n",
                    ch.name.c_str(), fraction, static_cast<int>(seed), f.band_cpm[1], f.a / a,
                    std::string(FitQualityName(f.quality)).c_str(), g.a / a,
                    std::string(FitQualityName(g.quality)).c_str(), g.goodness.verdict_p_value);
      }
    }
  }
}

// A tilt record whose manifest gives the wrong half base (1.0 m where the vehicle's is 1.25 m):
// the instrument's zeros are masked in the wrong places and the bins near the true zeros are
// divided by the wrong |H|^2. The fit is rejected and the reasons name half_base_m.
TEST(Verdict, RejectsATiltRecordInvertedWithTheWrongHalfBase) {
  Channel ch = LoggedChannel(Instrument::kTilt, Quantity::kCrossLevel, 1e-7, 2, 5.0, 1000, 0.1, 3);
  fit::StageOptions o;
  o.estimate_lateral = false;
  EXPECT_EQ(FitChannels({ch}, kSurvey, o).fits[0].quality, FitQuality::kGood);
  ch.half_base_m = 1.0;
  const FitsArtefact a = FitChannels({ch}, kSurvey, o);
  EXPECT_EQ(a.fits[0].quality, FitQuality::kRejected);
  EXPECT_TRUE(Contains(a.fits[0].quality_reasons, "half_base_m")) << a.fits[0].quality_reasons.front();
  EXPECT_TRUE(Contains(a.warnings, "residuals.csv"));
  std::printf("half base 1.0 m for 1.25 m: A / A_true %.3f, normal-score dispersion %.3g per bin, slope score %.3g\n",
              a.fits[0].a / 1e-7, a.fits[0].goodness.normal_score_dispersion, a.fits[0].goodness.shape_score);
}

}  // namespace
}  // namespace trackride

namespace trackride {
namespace {

// A thesis-size chart (eq 3.34: 92.16 m on a 0.36 m grid, digitised at a mean 0.18 m with
// +-50 % jitter and rounded as samples/) of a Gaussian track, with reading noise `noise_deg`.
synth::ChannelSpec Chart(const std::string& name, Quantity q, Instrument inst, double a, double n, double noise_deg) {
  synth::ChannelSpec c;
  c.name = name;
  c.quantity = q;
  c.instrument = inst;
  c.law = {a, n};
  c.half_base_m = 1.25;
  c.x_units = "m";
  c.y_units = "deg";
  c.x_resolution = 0.001;
  c.y_resolution = 0.0001;
  c.reading_noise = noise_deg;
  c.random_amplitudes = true;
  return c;
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("trackride_fit_chain_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

struct ChartRun {
  std::vector<double> ratio, ratio_without, ratio_with;
  int covered = 0, floor_used = 0, good = 0, lowered = 0;  // lowered: the floor's fit 0.1 % or more below the plain one
  double Mean(const std::vector<double>& x) const {
    double m = 0;
    for (double v : x) m += v / static_cast<double>(x.size());
    return m;
  }
  double Se(const std::vector<double>& x) const {
    const double m = Mean(x);
    double ss = 0;
    for (double v : x) ss += (v - m) * (v - m);
    return std::sqrt(ss / static_cast<double>(x.size() - 1) / static_cast<double>(x.size()));
  }
};

// `seeds` survey runs of one chart each, fitted with the defaults (--noise-floor auto).
ChartRun RunCharts(const synth::ChannelSpec& chart, int first_seed, int seeds) {
  ChartRun run;
  for (int seed = first_seed; seed < first_seed + seeds; ++seed) {
    synth::SurveySpec spec;
    spec.survey = kSurvey;
    spec.seed = static_cast<std::uint64_t>(seed);
    spec.channels = {chart};
    const fs::path dir = TempDir("charts");
    fit::StageOptions o;
    o.estimate_lateral = false;
    const RoughnessFit f = FitChannels(testing::IngestedChannels(spec, dir), kSurvey, o).fits[0];
    fs::remove_all(dir);
    const double truth = chart.law.a;
    run.ratio.push_back(f.a / truth);
    run.ratio_without.push_back(f.noise_floor->a_without / truth);
    run.ratio_with.push_back(f.noise_floor->a_with / truth);
    run.lowered += f.noise_floor->a_with < f.noise_floor->a_without * (1 - 1e-3);
    run.covered += f.a_ci95[0] <= truth && truth <= f.a_ci95[1];
    run.floor_used += f.noise_floor->used;
    run.good += f.quality == FitQuality::kGood;
  }
  return run;
}

// Noise-free charts (docs/fit.md, "Reading noise on charts"): the floor is tried and used only
// where its likelihood ratio is significant at 1 %, so in about 1 chart in 100, and A is the
// law's own fit: unbiased, with the chi2 interval of the Hann-correlated bins. One chart's A
// scatters by 0.13 (sqrt(2 / (232 / 1.944))), so the mean of 60 has a standard error of about
// 0.017 and the required +-3 % is 1.7 of them: met by these seeds (docs/fit.md records 60 more).
// Coverage is Binomial(60, 0.95), 57 +- 1.7: 53 or more unless the interval is wrong
// (P(<= 52) = 0.003 for a right one).
TEST(NoiseFloor, OnNoiseFreeChartsTheDefaultFitIsUnbiasedAndCoversAtTheNominalRate) {
  const ChartRun r = RunCharts(Chart("cross-level", Quantity::kCrossLevel, Instrument::kTilt, 3e-8, 2, 0), 1, 60);
  std::printf("60 noise-free cross-level charts: mean A / A_true %.4f +- %.4f, covered %d, floor used in %d\n",
              r.Mean(r.ratio), r.Se(r.ratio), r.covered, r.floor_used);
  EXPECT_NEAR(r.Mean(r.ratio), 1.0, 0.03);
  EXPECT_GE(r.covered, 53);
  // The floor by chance in about 1 % of them: Binomial(60, 0.01), 0.6 +- 0.8; more than 4 has
  // probability 3e-4.
  EXPECT_LE(r.floor_used, 4);
  EXPECT_GE(r.good, 58);  // doubtful with probability 1 %: 0.6 of 60
}

// Gradient charts with the samples' reading noise (0.005 deg, samples/ellington-main-arterial):
// divided by |H|^2 = sin^2(2 pi Omega b) / b^2 and the resampling gain, the floor dominates the
// top of the band of an n = 4 law. It is found (significant at 1 % in 56 of 60 charts of
// the study in docs/fit.md: Binomial(30, 0.93), 28 +- 1.4, so 24 or more) and A stays unbiased:
// the mean of 30 charts within 4 of its standard errors (estimated from the charts; a chance
// failure of an unbiased mean, t with 29 dof, has probability 4e-4); without the floor A is
// half as high again.
TEST(NoiseFloor, OnChartsWithReadingNoiseTheFloorIsFoundAndAStaysUnbiased) {
  const ChartRun r =
      RunCharts(Chart("gradient", Quantity::kVerticalProfile, Instrument::kGradient, 5e-8, 4, 0.005), 1, 30);
  std::printf("30 gradient charts at 0.005 deg: mean A / A_true %.4f +- %.4f (without the floor %.4f +- %.4f), "
              "covered %d, floor used in %d\n",
              r.Mean(r.ratio), r.Se(r.ratio), r.Mean(r.ratio_without), r.Se(r.ratio_without), r.covered, r.floor_used);
  EXPECT_GE(r.floor_used, 24);
  EXPECT_NEAR(r.Mean(r.ratio), 1.0, 4 * r.Se(r.ratio));
  EXPECT_GT(r.Mean(r.ratio_without), 1.0 + 4 * r.Se(r.ratio_without));
}

// The usual unit slip: a cross-level chart digitised in degrees, declared as mrad in
// survey.toml. Every reading is taken 17.45 times too small, A 304.6 times: the fit is
// implausibly smooth, and says which slip explains it (docs/fit.md, "Plausibility").
TEST(Plausibility, ATiltChartInDegreesDeclaredAsMradIsCaught) {
  synth::SurveySpec spec;
  spec.survey = kSurvey;
  spec.seed = 11;
  spec.channels = {Chart("cross-level", Quantity::kCrossLevel, Instrument::kTilt, 1e-7, 2, 0)};
  const fs::path dir = TempDir("units");
  synth::WriteSurvey(spec, dir);
  std::stringstream manifest;
  manifest << std::ifstream(dir / "survey.toml").rdbuf();
  std::string text = manifest.str();
  const auto at = text.find("units = \"deg\"");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 13, "units = \"mrad\"");
  std::ofstream(dir / "survey.toml") << text;
  std::vector<Channel> channels;
  for (const ingest::IngestedChannel& c : ingest::IngestSurvey(dir, {}).channels) channels.push_back(c.channel);
  fs::remove_all(dir);
  fit::StageOptions o;
  o.estimate_lateral = false;
  const FitsArtefact a = FitChannels(channels, kSurvey, o);
  const RoughnessFit& f = a.fits[0];
  // One chart's A scatters by 13 % (sqrt(2 / 119)): within a factor 1.5 of 1e-7 / 304.6.
  EXPECT_NEAR(f.a / (1e-7 / 304.6), 1.0, 0.5);
  EXPECT_FALSE(f.plausible);
  EXPECT_EQ(f.quality, FitQuality::kGood);  // the shape is right; only the magnitude is not
  EXPECT_TRUE(Contains(a.warnings, "IMPLAUSIBLE magnitude"));
  EXPECT_TRUE(Contains(a.warnings, "readings in deg declared as mrad (A 304.6 x too small)"));
  EXPECT_NE(f.BriefReport().find("IMPLAUSIBLE"), std::string::npos);
  std::printf("%s\n", f.BriefReport().c_str());
  for (const std::string& w : a.warnings) std::printf("warning: %s\n", w.c_str());
}

// The longer study docs/fit.md records: 60 charts of each kind, noise-free and at the samples'
// reading noise (0.002 deg cross-level, 0.005 deg gradient).
TEST(NoiseFloorStudy, DISABLED_SixtyChartsOfEachKind) {
  for (double noise : {0.0, 1.0}) {
    for (int kind = 0; kind < 2; ++kind) {
      const synth::ChannelSpec c =
          kind == 0 ? Chart("cross-level", Quantity::kCrossLevel, Instrument::kTilt, 3e-8, 2, 0.002 * noise)
                    : Chart("gradient", Quantity::kVerticalProfile, Instrument::kGradient, 5e-8, 4, 0.005 * noise);
      const ChartRun r = RunCharts(c, 1001, 60);
      std::printf("%s, reading noise %s: mean A / A_true %.4f +- %.4f (without the floor %.4f +- %.4f, always with it "
                  "%.4f +- %.4f, below the plain fit in %d), covered %d of 60, floor used in %d, good %d\n",
                  c.name.c_str(), noise > 0 ? "as the samples" : "none", r.Mean(r.ratio), r.Se(r.ratio),
                  r.Mean(r.ratio_without), r.Se(r.ratio_without), r.Mean(r.ratio_with), r.Se(r.ratio_with), r.lowered,
                  r.covered, r.floor_used, r.good);
    }
  }
}

}  // namespace
}  // namespace trackride
