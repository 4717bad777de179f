// Welch's averaged periodogram (Welch 1967) of uniformly sampled records: the fast core of
// `trackride psd`. One FFT plan per segment length, reused for every segment; detrend and
// window applied in one pass while the segment is copied into the FFT buffer; the records
// are read in place (no copy), so the extra memory is a few segment lengths.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/enum_names.h"
#include "core/window.h"

namespace trackride {
class RealFft;
}

namespace trackride::spectral {

enum class Detrend { kNone, kMean, kLinear };
inline constexpr auto kDetrendNames = MakeEnumNames<Detrend>(
    {{Detrend::kNone, "none"}, {Detrend::kMean, "mean"}, {Detrend::kLinear, "linear"}});
inline std::string_view DetrendName(Detrend d) { return kDetrendNames.Name(d); }
inline std::optional<Detrend> ParseDetrend(std::string_view s) { return kDetrendNames.Parse(s); }
inline std::string AllDetrendNames() { return kDetrendNames.Alternatives(); }

// Accumulates |X_k|^2 of windowed, detrended segments of length n taken every `step`
// samples from one or more records (stretches of a channel between gaps), then gives the
// one-sided density (scipy.signal.welch scaling="density", average="mean"):
//   X_k = sum_{j<n} w_j (x_j - trend_j) exp(-2 pi i j k / n),  k = 0 .. n/2
//   S_k = c_k * d / (sum_j w_j^2) * (1/K) sum_segments |X_k|^2,  c_k = 2 except c_0 = 1 and,
//   for even n, c_{n/2} = 1 (one-sided: sum_k S_k / (n d) = mean of sum_j (w_j r_j)^2 / sum w^2,
//   Parseval; the thesis's eq 3.30 omits c_k = 2, erratum 4).
// d is the sample interval (m, or s for a density in Hz); the bin frequencies are k / (n d).
// Linear detrend: least-squares line over the segment, in closed form with the centred
// abscissa t_j = j - (n-1)/2 (sum t = 0): a = mean x, slope = sum t_j x_j / sum t_j^2,
// sum t_j^2 = n (n^2 - 1) / 12.
// Uses the calling thread's plan (RealFft::ForLength): use an accumulator on the thread that
// made it.
class WelchAccumulator {
 public:
  // n >= 2, 1 <= step; throws std::invalid_argument otherwise (callers validate options).
  WelchAccumulator(std::size_t n, std::size_t step, Window window, Detrend detrend);
  ~WelchAccumulator();
  WelchAccumulator(const WelchAccumulator&) = delete;
  WelchAccumulator& operator=(const WelchAccumulator&) = delete;

  // Adds every whole segment of `record` (starts 0, step, 2 step, ... while start + n <= size;
  // trailing samples that do not fill a segment are left out, as scipy does). Returns the
  // number of segments added (0 if the record is shorter than n).
  std::size_t Add(std::span<const double> record);

  std::size_t segment_samples() const { return n_; }
  std::size_t step_samples() const { return step_; }
  std::size_t bins() const { return n_ / 2 + 1; }
  std::size_t segments() const { return segments_; }
  const std::vector<double>& window() const { return window_; }

  // One-sided density for sample interval d (> 0); requires segments() > 0.
  std::vector<double> Density(double d) const;

  // Equivalent degrees of freedom of an interior bin for a process smooth over the window's
  // bandwidth (Welch 1967; Percival & Walden 1993 eq 292b), summed over the records added:
  //   nu = 2 K^2 / sum_records [ K_r + 2 sum_{m=1}^{K_r-1} (K_r - m) c(m step)^2 ],
  // K = total segments, K_r of record r, c the window's overlap correlation. Segments of
  // different records are independent. Hann at 50 %, one record: 36 K^2 / (19 K - 1).
  // Bins 0 and n/2 (real ordinates, chi-square with 1 dof per segment) have nu / 2.
  double EquivalentDof() const;

 private:
  std::size_t n_, step_;
  Detrend detrend_;
  std::vector<double> window_;
  std::vector<double> t_;       // centred abscissa j - (n-1)/2
  double sum_t2_ = 0;
  double sum_w2_ = 0;
  std::vector<double> power_;   // sum over segments of |X_k|^2
  std::size_t segments_ = 0;
  double dof_denominator_ = 0;  // sum over records of the bracket in EquivalentDof
  std::vector<double> overlap_c2_;  // c(m step)^2 for m = 1, 2, ... while m step < n
  RealFft* fft_;                // the plan for n kept for this thread (RealFft::ForLength)
};

// Confidence limits of a density estimate with nu degrees of freedom (chi-square; Bendat &
// Piersol eq 8.159): the true density lies in [S nu / chi2_{nu}(1 - alpha/2),
// S nu / chi2_{nu}(alpha/2)] with probability level = 1 - alpha. Returns the two factors
// that multiply S: {lower, upper}. level in (0, 1), nu > 0.
struct ConfidenceFactors {
  double lower = 0;
  double upper = 0;
};
ConfidenceFactors ChiSquareLimits(double nu, double level);

}  // namespace trackride::spectral
