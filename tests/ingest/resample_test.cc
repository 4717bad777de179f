#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <random>
#include <vector>

#include "core/artefact.h"
#include "core/units.h"
#include "ingest/ingest.h"
#include "ingest/resample.h"
#include "survey_fixture.h"

namespace trackride::ingest {
namespace {

TEST(SortAndMerge, SortsAndAveragesPointsAtTheSameDistance) {
  Points p{{2.0, 0.0, 1.0, 1.0, 3.0, 1.0}, {20, 0, 10, 12, 30, 14}};
  EXPECT_EQ(SortAndMerge(p), 2);
  EXPECT_EQ(p.x, (std::vector<double>{0, 1, 2, 3}));
  EXPECT_EQ(p.y, (std::vector<double>{0, 12, 20, 30}));  // (10 + 12 + 14) / 3 = 12
}

TEST(MedianSpacing, IsTheMiddleDifference) {
  EXPECT_DOUBLE_EQ(MedianSpacing({0, 0.3, 0.7, 1.0, 2.0}), 0.35);  // 0.3 0.4 0.3 1.0
  EXPECT_DOUBLE_EQ(MedianSpacing({0, 0.5, 0.7}), 0.35);
}

// The median by sorting a copy of the differences, as the definition reads, against
// MedianSpacing (which selects without a copy) on sorted x of every kind: spacings spread over
// many binades, many equal spacings (a logger's uniform steps), odd and even counts.
TEST(MedianSpacing, EqualsTheSortedCopysMiddleOnEveryKindOfRecord) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 2 + trial % 37 + (trial % 5 == 0 ? 5000 : 0);
    std::vector<double> x{std::uniform_real_distribution<double>(-1e3, 1e3)(rng)};
    for (std::size_t i = 1; i < n; ++i) {
      double step = 0;
      switch (trial % 4) {
        case 0: step = std::exp2(std::uniform_real_distribution<double>(-30, 10)(rng)); break;
        case 1: step = 0.005 * static_cast<double>(1 + (rng() % 4 == 0 ? rng() % 3 : 0)); break;
        case 2: step = std::uniform_real_distribution<double>(0.1, 0.2)(rng); break;
        default: step = 0.36; break;
      }
      x.push_back(x.back() + step);
    }
    std::vector<double> d;
    for (std::size_t i = 1; i < n; ++i) d.push_back(x[i] - x[i - 1]);
    std::sort(d.begin(), d.end());
    const std::size_t m = d.size() / 2;
    const double expected = d.size() % 2 == 1 ? d[m] : 0.5 * (d[m] + d[m - 1]);
    ASSERT_EQ(MedianSpacing(x), expected) << "trial " << trial << ", " << n << " points";
  }
  EXPECT_EQ(MedianSpacing({1.0}), 0);
}

// Both methods reproduce a straight line exactly, whatever the point spacing.
TEST(ResampleUniform, IsExactOnLinearData) {
  Points p;
  double x = 0.37;
  for (int i = 0; i < 40; ++i) {
    p.x.push_back(x);
    p.y.push_back(0.004 - 0.0025 * x);
    x += 0.1 + 0.3 * ((i * 7) % 5) / 4.0;
  }
  for (bool pchip : {false, true}) {
    const auto g = ResampleUniform(p, 0.36, pchip);
    const double span = p.x.back() - p.x.front();
    EXPECT_EQ(g.size(), static_cast<std::size_t>(std::floor(span / 0.36)) + 1);  // trimmed to cover
    for (std::size_t k = 0; k < g.size(); ++k) {
      const double xk = p.x.front() + static_cast<double>(k) * 0.36;
      EXPECT_NEAR(g[k], 0.004 - 0.0025 * xk, 1e-17) << "k=" << k << " pchip=" << pchip;
    }
  }
}

TEST(ResampleUniform, KeepsTheLastPointOfAWholeNumberOfSteps) {
  Points p{{0, 92.16}, {0, 1}};
  EXPECT_EQ(ResampleUniform(p, 0.36, false).size(), 257u);  // 92.16 / 0.36 = 256 steps
}

TEST(SplitAtHoles, SplitsWhereTheStepExceedsTheLimit) {
  const auto pieces = SplitAtHoles({0, 1, 2, 10, 11, 30}, 5);
  ASSERT_EQ(pieces.size(), 3u);
  EXPECT_EQ(pieces[0], (std::pair<std::size_t, std::size_t>{0, 3}));
  EXPECT_EQ(pieces[1], (std::pair<std::size_t, std::size_t>{3, 5}));
  EXPECT_EQ(pieces[2], (std::pair<std::size_t, std::size_t>{5, 6}));
}

TEST(FillAndSplit, InterpolatesShortRunsAndSplitsLongOnes) {
  const double m = std::nan("");
  //                          0  1  2  3  4  5  6  7  8  9 10 11 12 13
  const std::vector<double> v{m, 1, 2, m, m, 5, 6, m, m, m, m, 11, 12, m};
  std::vector<Gap> gaps;
  const FilledSeries f = FillAndSplit(v, 10.0, 0.5, 3, gaps);
  ASSERT_EQ(f.segments.size(), 2u);
  EXPECT_EQ(f.segments[0].start_m, 10.5);
  EXPECT_EQ(f.segments[0].values, (std::vector<double>{1, 2, 3, 4, 5, 6}));  // exact on a line
  EXPECT_EQ(f.segments[1].start_m, 15.5);
  EXPECT_EQ(f.segments[1].values, (std::vector<double>{11, 12}));
  EXPECT_EQ(f.interpolated, 2);
  EXPECT_EQ(f.trimmed, 2);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_TRUE(gaps[0].interpolated);
  EXPECT_EQ(gaps[0].samples, 2);
  EXPECT_EQ(gaps[0].start_m, 11.5);
  EXPECT_FALSE(gaps[1].interpolated);
  EXPECT_EQ(gaps[1].samples, 4);
  EXPECT_EQ(gaps[1].end_m, 15.0);
}

TEST(LinearResamplingGain, IsOneWhereTheGridFallsOnThePoints) {
  Points p;
  for (int i = 0; i < 50; ++i) {
    p.x.push_back(0.36 * i);
    p.y.push_back(std::sin(i));
  }
  LinearResamplingGain g;
  g.Add(p, 0.36);
  for (double v : g.At({0.0, 0.4, 1.0, 1.3888})) EXPECT_NEAR(v, 1.0, 1e-15);
}

TEST(LinearResamplingGain, HalfwaySamplesGiveTheClosedForm) {
  // Points 1 m apart, grid 0.5 m: P points give 2P - 1 samples, P - 1 of them at t = 1/2, so
  // G(f) = 1 - 2w + 2w cos(2 pi f), w = (P - 1) / (4 (2P - 1)).
  const int pts = 41;
  Points p;
  for (int i = 0; i < pts; ++i) {
    p.x.push_back(i);
    p.y.push_back(0);
  }
  LinearResamplingGain g;
  g.Add(p, 0.5);
  const double w = (pts - 1) / (4.0 * (2 * pts - 1));
  const std::vector<double> f{0.0, 0.25, 0.5, 0.9, 1.0};
  const std::vector<double> got = g.At(f);
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_NEAR(got[i], 1 - 2 * w + 2 * w * std::cos(2 * kPi * f[i]), 1e-14) << f[i];
  }
}

TEST(LinearResamplingGain, IsThePowerThatResamplingLeavesOfAComplexExponential) {
  // For cos and sin of one frequency through the same interpolation, y_c^2 + y_s^2 at a sample
  // is |(1-t) e^{i a} + t e^{i b}|^2 = (1-t)^2 + t^2 + 2t(1-t)cos(b - a): the mean over the grid
  // of what ResampleUniform actually computes must equal the gain, for any point layout.
  std::uint64_t state = 12345;
  auto uniform = [&] {  // deterministic LCG in [0, 1)
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (double f : {0.1, 0.7, 1.2, 1.3888}) {
    Points pc, ps;
    double x = 0;
    for (int i = 0; i < 600; ++i) {
      pc.x.push_back(x);
      ps.x.push_back(x);
      pc.y.push_back(std::cos(2 * kPi * f * x));
      ps.y.push_back(std::sin(2 * kPi * f * x));
      x += 0.18 * (0.5 + uniform());  // jittered digitisation, as synth writes charts
    }
    const std::vector<double> yc = ResampleUniform(pc, 0.36, false), ys = ResampleUniform(ps, 0.36, false);
    double power = 0;
    for (std::size_t k = 0; k < yc.size(); ++k) power += yc[k] * yc[k] + ys[k] * ys[k];
    power /= static_cast<double>(yc.size());
    LinearResamplingGain g;
    g.Add(pc, 0.36);
    EXPECT_NEAR(g.At({f})[0], power, 1e-12) << f;
    EXPECT_LT(power, 1.0);
  }
}

// Jittered digitisation as synth writes charts: mean spacing `mean_m`, each step +-50 %.
Points Jittered(double mean_m, int count) {
  std::uint64_t state = 777;
  Points p;
  double x = 0;
  for (int i = 0; i < count; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    p.x.push_back(x);
    p.y.push_back(0);
    x += mean_m * (0.5 + static_cast<double>(state >> 11) * 0x1.0p-53);
  }
  return p;
}

TEST(CompensationSize, IsZeroWhereTheGridFallsOnThePointsAndTheOvershootShareFollowsTheStudy) {
  EXPECT_EQ(CompensationSize(std::vector<double>(257, 1.0)), 0.0);
  EXPECT_NEAR(CompensationSize({1.0, 0.5}), 0.5, 1e-15);  // (0 + 1) / 2
  // docs/spectral.md's study: the compensated A's excess over the mean of 1/G - 1 of jittered
  // layouts at that spacing (0.392, 0.499, 0.670 over 20 layouts of Jittered's kind).
  EXPECT_EQ(OvershootShare(0.5), 0.0);
  EXPECT_EQ(OvershootShare(0.6), 0.0);
  EXPECT_NEAR(OvershootShare(0.7), 0.026 / 0.392, 0.001);
  EXPECT_NEAR(OvershootShare(0.8), 0.053 / 0.499, 0.001);
  EXPECT_NEAR(OvershootShare(1.0), 0.14 / 0.670, 0.001);
  EXPECT_NEAR(OvershootShare(0.9), (0.053 / 0.499 + 0.14 / 0.670) / 2, 0.001);  // linear between
  EXPECT_EQ(OvershootShare(1.5), OvershootShare(1.0));
}

TEST(DefaultChartSpacing, IsTheMedianWherePointsLieOnItsGridAndTwiceItElse) {
  Points grid;
  for (int i = 0; i < 256; ++i) {
    grid.x.push_back(0.36 * i);
    grid.y.push_back(0);
  }
  EXPECT_NEAR(DefaultChartSpacing(grid), 0.36, 1e-12);
  const Points jittered = Jittered(0.18, 512);
  EXPECT_DOUBLE_EQ(DefaultChartSpacing(jittered), 2 * MedianSpacing(jittered.x));
}

const char* kTiltChart = R"([[channel]]
name = "cross-level"
file = "cl.csv"
quantity = "cross_level"
instrument = "tilt"
format = "chart"
x = { column = "distance", units = "m" }
y = { column = "roll", units = "deg" }
half_base_m = 1.25
)";

std::string Csv(const Points& p) {
  std::string csv = "distance,roll\n";
  for (std::size_t i = 0; i < p.x.size(); ++i) csv += FormatDouble(p.x[i]) + "," + FormatDouble(0.1 * std::sin(0.7 * p.x[i])) + "\n";
  return csv;
}

// A false alarm no more: points exactly on the default grid (the median spacing) are passed
// exactly (G = 1), so nothing is compensated and nothing can overshoot: no note. Jittered
// points with the default grid: twice the median spacing, where compensation is exact, so no
// note either; the same points on a grid of their own spacing do overshoot, and the note says
// by how much (a fifth of a compensation of about two thirds: +14 %, docs/spectral.md).
TEST(ChartResamplingNote, AppearsOnlyWhereTheCompensationOvershootsWithItsSize) {
  Points on_grid;
  for (int i = 0; i < 256; ++i) {
    on_grid.x.push_back(0.36 * i);
    on_grid.y.push_back(0);
  }
  const Channel a = IngestSurvey(testing::MakeSurvey("note_on_grid", kTiltChart, {{"cl.csv", Csv(on_grid)}}), {})
                        .channels[0].channel;
  EXPECT_NEAR(a.spacing_m, 0.36, 1e-12);
  ASSERT_TRUE(a.resampling.has_value());
  EXPECT_TRUE(a.resampling->note.empty()) << a.resampling->note;
  for (double g : a.resampling->power_gain) EXPECT_NEAR(g, 1.0, 1e-12);

  const Points jittered = Jittered(0.18, 512);
  const Channel b = IngestSurvey(testing::MakeSurvey("note_jittered", kTiltChart, {{"cl.csv", Csv(jittered)}}), {})
                        .channels[0].channel;
  EXPECT_NEAR(b.spacing_m, 2 * b.resampling->median_point_spacing_m, 1e-12);
  EXPECT_TRUE(b.resampling->note.empty()) << b.resampling->note;

  const std::string own = std::string(kTiltChart) + "spacing_m = " + FormatDouble(MedianSpacing(jittered.x)) + "\n";
  const Channel c = IngestSurvey(testing::MakeSurvey("note_sparse", own, {{"cl.csv", Csv(jittered)}}), {})
                        .channels[0].channel;
  const double size = CompensationSize(c.resampling->power_gain);
  EXPECT_GT(size, 0.3);
  EXPECT_NE(c.resampling->note.find("raises a fitted A by about " + std::to_string(std::lround(100 * size)) + " %"),
            std::string::npos)
      << c.resampling->note;
  EXPECT_NE(c.resampling->note.find("of which about " + std::to_string(std::lround(100 * size * OvershootShare(1.0))) +
                                    " % overshoots"),
            std::string::npos)
      << c.resampling->note;
  std::printf("%s\n", c.resampling->note.c_str());
}

}  // namespace
}  // namespace trackride::ingest
