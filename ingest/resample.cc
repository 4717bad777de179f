#include "ingest/resample.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
// clang-format off
// Boost 1.74 pchip.hpp calls isnan unqualified; fpclassify.hpp declares boost::math::isnan.
#include <boost/math/special_functions/fpclassify.hpp>
#include <boost/math/interpolators/pchip.hpp>
// clang-format on
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/huge_pages.h"
#include "core/units.h"

namespace trackride::ingest {

namespace {

// Grid samples x.front() + k * spacing up to x.back(). The small allowance keeps the last grid
// point when the span is a whole number of steps up to rounding of the inputs (92.16 / 0.36).
std::size_t GridSize(const Points& p, double spacing) {
  return static_cast<std::size_t>(std::floor((p.x.back() - p.x.front()) / spacing * (1 + 1e-12) + 1e-9)) + 1;
}

}  // namespace

std::int64_t SortAndMerge(Points& p) {
  const std::size_t n = p.x.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return p.x[a] < p.x[b]; });
  Points out;
  out.x.reserve(n);
  out.y.reserve(n);
  std::int64_t merged = 0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    double sum = 0;
    while (j < n && p.x[order[j]] == p.x[order[i]]) sum += p.y[order[j++]];
    out.x.push_back(p.x[order[i]]);
    out.y.push_back(sum / static_cast<double>(j - i));
    merged += static_cast<std::int64_t>(j - i - 1);
    i = j;
  }
  p = std::move(out);
  return merged;
}

namespace {

// The k-th smallest (0-based) of the `count` positive doubles value(0) .. value(count - 1),
// without a copy of them: positive doubles order as their bit patterns, so four passes of a
// 16-bit histogram fix the pattern 16 bits at a time (a radix select). A copy for
// std::nth_element would be as large as a record's x column.
template <typename Value>
double KthSmallestPositive(std::size_t count, const Value& value, std::size_t k) {
  std::vector<std::size_t> histogram(std::size_t{1} << 16);
  std::uint64_t prefix = 0;  // the high bits fixed so far
  for (int shift = 48; shift >= 0; shift -= 16) {
    std::fill(histogram.begin(), histogram.end(), 0);
    const std::uint64_t fixed = shift == 48 ? 0 : ~std::uint64_t{0} << (shift + 16);
    for (std::size_t i = 0; i < count; ++i) {
      const auto bits = std::bit_cast<std::uint64_t>(value(i));
      if ((bits & fixed) == prefix) ++histogram[(bits >> shift) & 0xffff];
    }
    std::size_t bucket = 0;
    while (k >= histogram[bucket]) k -= histogram[bucket++];
    prefix |= static_cast<std::uint64_t>(bucket) << shift;
  }
  return std::bit_cast<double>(prefix);
}

}  // namespace

double MedianSpacing(const std::vector<double>& sorted_x) {
  if (sorted_x.size() < 2) return 0;
  const std::size_t count = sorted_x.size() - 1;
  const auto step = [&](std::size_t i) { return sorted_x[i + 1] - sorted_x[i]; };
  const std::size_t mid = count / 2;
  const double upper = KthSmallestPositive(count, step, mid);
  if (count % 2 == 1) return upper;
  return 0.5 * (upper + KthSmallestPositive(count, step, mid - 1));
}

namespace {

// Calls fn(k, j, t) for each grid sample x_k = x.front() + k * spacing of ResampleUniform,
// with p.x[j] <= x_k <= p.x[j+1] and t = (x_k - p.x[j]) / (p.x[j+1] - p.x[j]).
template <typename Fn>
void ForEachGridSample(const Points& p, double spacing, Fn fn) {
  const double x0 = p.x.front();
  const std::size_t n = GridSize(p, spacing);
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double xk = std::min(x0 + static_cast<double>(k) * spacing, p.x.back());
    while (j + 2 < p.x.size() && p.x[j + 1] <= xk) ++j;
    fn(k, j, (xk - p.x[j]) / (p.x[j + 1] - p.x[j]));
  }
}

}  // namespace

std::vector<double> ResampleUniform(const Points& p, double spacing, bool pchip) {
  if (p.x.size() < (pchip ? 4u : 2u) || !(spacing > 0)) {
    throw std::logic_error("ResampleUniform: needs sorted points and a positive spacing");
  }
  const double x0 = p.x.front();
  const std::size_t n = GridSize(p, spacing);
  std::vector<double> out(n);
  if (pchip) {
    std::vector<double> x = p.x, y = p.y;
    const double x_last = x.back();
    auto spline = boost::math::interpolators::pchip<std::vector<double>>(std::move(x), std::move(y));
    for (std::size_t k = 0; k < n; ++k) {
      out[k] = spline(std::min(x0 + static_cast<double>(k) * spacing, x_last));
    }
    return out;
  }
  ForEachGridSample(p, spacing, [&](std::size_t k, std::size_t j, double t) {
    out[k] = p.y[j] + t * (p.y[j + 1] - p.y[j]);
  });
  return out;
}

void LinearResamplingGain::Add(const Points& p, double spacing) {
  std::size_t last_gap = p.x.size();
  ForEachGridSample(p, spacing, [&](std::size_t, std::size_t j, double t) {
    ++samples_;
    if (t <= 0 || t >= 1) return;  // on a point: passed exactly
    if (j != last_gap) {
      gap_m_.push_back(p.x[j + 1] - p.x[j]);
      tt_sum_.push_back(0);
      last_gap = j;
    }
    tt_sum_.back() += t * (1 - t);
  });
}

std::vector<double> LinearResamplingGain::At(const std::vector<double>& freq_cpm) const {
  std::vector<double> gain(freq_cpm.size(), 1.0);
  if (samples_ == 0) return gain;
  const double n = static_cast<double>(samples_);
  double w_total = 0;
  for (double w : tt_sum_) w_total += w / n;
  for (std::size_t i = 0; i < freq_cpm.size(); ++i) {
    double c = 0;
    for (std::size_t g = 0; g < gap_m_.size(); ++g) c += tt_sum_[g] / n * std::cos(2 * kPi * freq_cpm[i] * gap_m_[g]);
    gain[i] = 1 - 2 * w_total + 2 * c;
  }
  return gain;
}

double CompensationSize(const std::vector<double>& gain) {
  if (gain.empty()) return 0;
  double sum = 0;
  for (double g : gain) sum += 1 / g - 1;
  return sum / static_cast<double>(gain.size());
}

double OvershootShare(double ratio) {
  // (point spacing / grid step, overshoot / compensation) from docs/spectral.md's study: the
  // compensated A's excess (0.3 % or less up to 0.6 steps, within its standard error of 0;
  // +2.6 %, +5.3 %, +14 %) over the mean of 1/G - 1 of such layouts (0.392, 0.499, 0.670).
  constexpr std::array<std::array<double, 2>, 4> kStudy{
      {{0.6, 0.0}, {0.7, 0.026 / 0.392}, {0.8, 0.053 / 0.499}, {1.0, 0.14 / 0.670}}};
  if (!(ratio > kStudy.front()[0])) return 0;
  for (std::size_t i = 1; i < kStudy.size(); ++i) {
    if (ratio <= kStudy[i][0]) {
      const double u = (ratio - kStudy[i - 1][0]) / (kStudy[i][0] - kStudy[i - 1][0]);
      return kStudy[i - 1][1] + u * (kStudy[i][1] - kStudy[i - 1][1]);
    }
  }
  return kStudy.back()[1];
}

double DefaultChartSpacing(const Points& p) {
  const double median = MedianSpacing(p.x);
  if (p.x.size() < 2 || !(median > 0)) return median;
  LinearResamplingGain gain;
  gain.Add(p, median);
  std::vector<double> f;
  constexpr int kTable = 256;
  for (int i = 0; i <= kTable; ++i) f.push_back(0.5 / median * i / kTable);
  return CompensationSize(gain.At(f)) < 0.01 ? median : 2 * median;
}

std::vector<std::pair<std::size_t, std::size_t>> SplitAtHoles(const std::vector<double>& x,
                                                              double max_hole) {
  std::vector<std::pair<std::size_t, std::size_t>> pieces;
  std::size_t begin = 0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (x[i] - x[i - 1] > max_hole) {
      pieces.emplace_back(begin, i);
      begin = i;
    }
  }
  if (!x.empty()) pieces.emplace_back(begin, x.size());
  return pieces;
}

FilledSeries FillAndSplit(std::span<const double> values, double x0, double step, int max_gap,
                          std::vector<Gap>& gaps) {
  FilledSeries out;
  const std::size_t n = values.size();
  std::size_t first = 0, last = n;
  while (first < n && std::isnan(values[first])) ++first;
  while (last > first && std::isnan(values[last - 1])) --last;
  out.trimmed = static_cast<std::int64_t>(n - (last - first));
  if (first == last) return out;

  auto x_of = [&](std::size_t i) { return x0 + static_cast<double>(i) * step; };
  // A segment's values are reserved at once, to its end (the next run of more than max_gap
  // missing samples): growing them would hold up to twice a record's size.
  const auto start_segment = [&](std::size_t i) {
    Segment s{x_of(i), {}};
    std::size_t end = i, run = 0;
    for (; end < last; ++end) {
      run = std::isnan(values[end]) ? run + 1 : 0;
      if (run > static_cast<std::size_t>(max_gap)) break;
    }
    s.values.reserve(end - i);
    AdviseHugePages(s.values);
    return s;
  };
  Segment current = start_segment(first);
  for (std::size_t i = first; i < last;) {
    if (!std::isnan(values[i])) {
      current.values.push_back(values[i++]);
      continue;
    }
    std::size_t j = i;
    while (std::isnan(values[j])) ++j;  // values[last - 1] is not NaN, so j < last
    const auto run = static_cast<std::int64_t>(j - i);
    gaps.push_back({x_of(i), x_of(j - 1), run, run <= max_gap});
    if (run <= max_gap) {
      const double before = values[i - 1], after = values[j];
      for (std::size_t k = i; k < j; ++k) {
        const double t = static_cast<double>(k - i + 1) / static_cast<double>(run + 1);
        current.values.push_back(before + t * (after - before));
      }
      out.interpolated += run;
    } else {
      out.segments.push_back(std::move(current));
      current = start_segment(j);
    }
    i = j;
  }
  out.segments.push_back(std::move(current));
  return out;
}

}  // namespace trackride::ingest
