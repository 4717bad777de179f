// The numerical steps of ingest, as pure functions on plain arrays (tested exactly).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/channel.h"

namespace trackride::ingest {

struct Points {
  std::vector<double> x;
  std::vector<double> y;
};

// Sorts points by x (stable) and replaces each set of points with equal x by one point
// whose y is their mean. Returns how many points were merged away.
std::int64_t SortAndMerge(Points& p);

// Median of the positive differences of sorted, distinct x (the mean of the middle two for an
// even count), found without a copy of them.
double MedianSpacing(const std::vector<double>& sorted_x);

// Resamples sorted, distinct points onto x_k = x.front() + k * spacing, k = 0 .. floor(
// (x.back() - x.front()) / spacing), by piecewise-linear (pchip = false) or monotone cubic
// Hermite (pchip = true) interpolation. Requires at least 2 points (pchip: 4).
std::vector<double> ResampleUniform(const Points& p, double spacing, bool pchip);

// The expected power gain of ResampleUniform's linear interpolation (docs/spectral.md,
// "Chart resampling"). A grid sample at position t in the gap of length L between two points
// passes a component cos(2 pi f x + phase) of random phase with power gain
// (1-t)^2 + t^2 + 2t(1-t) cos(2 pi f L); its mean over the grid samples of every piece added is
// 1 - 2 W + 2 sum_j w_j cos(2 pi f L_j), w_j = (sum of t(1-t) over the samples in gap j) / N,
// W = sum_j w_j.
class LinearResamplingGain {
 public:
  // The grid samples of ResampleUniform(p, spacing, false).
  void Add(const Points& p, double spacing);
  // The mean power gain at each frequency [cycles/m]; 1 before any sample was added.
  std::vector<double> At(const std::vector<double>& freq_cpm) const;

 private:
  std::vector<double> gap_m_, tt_sum_;  // per gap holding a sample off the points
  std::size_t samples_ = 0;
};

// What dividing by the gain adds to a fitted A: the mean of 1/G - 1 over a gain table (a
// fixed-n fit of a spectrum that follows the law weighs every bin alike). 0 where the grid
// falls on the points (G = 1).
double CompensationSize(const std::vector<double>& gain);

// The share of the compensation that overshoots where the points are sparse against the grid
// (docs/spectral.md, "Chart resampling"): the interpolation error folded into the band is then
// as large as the attenuation. From the Monte Carlo study there (jittered points, noise-free
// charts, the compensated A against the same track logged on the grid): the compensated A's
// excess over CompensationSize of such layouts, 0 up to 0.6 grid steps (within its standard
// error), 0.026 / 0.392 = 0.066 at 0.7, 0.053 / 0.499 = 0.106 at 0.8 and 0.14 / 0.670 = 0.209
// at 1; linear between, and at 1 beyond.
double OvershootShare(double point_spacing_per_grid_step);

// The default grid step of a chart (manifest spacing_m unset): the median spacing of the sorted,
// distinct points where the points lie on that grid (its compensation below 1 %: nothing is
// interpolated off them), else twice it, where the points lie half a step apart on average and
// the compensation is exact to 0.3 % (the thesis's charts: points about 0.18 m apart on a
// 0.36 m grid).
double DefaultChartSpacing(const Points& sorted_points);

// Splits sorted points at holes longer than max_hole: returns the index ranges
// [begin, end) of the pieces.
std::vector<std::pair<std::size_t, std::size_t>> SplitAtHoles(const std::vector<double>& x,
                                                              double max_hole);

// A uniform series with missing samples (NaN): fills runs of at most max_gap missing samples
// by linear interpolation between their neighbours, splits at longer runs and drops missing
// samples at the ends. Sample i lies at x0 + i * step. Gaps found are appended to `gaps`.
struct FilledSeries {
  std::vector<Segment> segments;
  std::int64_t interpolated = 0;
  std::int64_t trimmed = 0;
};
FilledSeries FillAndSplit(std::span<const double> values, double x0, double step, int max_gap,
                          std::vector<Gap>& gaps);

}  // namespace trackride::ingest
