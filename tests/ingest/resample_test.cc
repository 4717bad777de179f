#include <gtest/gtest.h>

#include <cmath>

#include "ingest/resample.h"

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

}  // namespace
}  // namespace trackride::ingest
