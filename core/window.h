// Data windows (tapers) for spectral estimation, and their figures of merit: the window psd
// applies and names in its estimation record, and the fit reads back to know how the
// estimate's neighbouring bins are correlated.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/enum_names.h"

namespace trackride {

enum class Window { kRectangular, kHann, kHamming };

inline constexpr auto kWindowNames = MakeEnumNames<Window>({{Window::kRectangular, "rectangular"},
                                                            {Window::kHann, "hann"},
                                                            {Window::kHamming, "hamming"}});
inline std::string_view WindowName(Window w) { return kWindowNames.Name(w); }
inline std::optional<Window> ParseWindow(std::string_view s) { return kWindowNames.Parse(s); }
inline std::string AllWindowNames() { return kWindowNames.Alternatives(); }

// The coefficients of a two-term cosine-sum window w_j = a0 - a1 cos(2 pi j / n) (Harris 1978):
// the one definition of each window, for MakeWindow and for what follows from its DFT (the
// fit's bin correlation). Hamming's a1 is 1 - a0, as scipy.signal's general_hamming forms it.
struct CosineSum {
  double a0 = 1;
  double a1 = 0;
};
constexpr CosineSum CosineSumOf(Window w) {
  switch (w) {
    case Window::kRectangular: return {1.0, 0.0};
    case Window::kHann: return {0.5, 1.0 - 0.5};
    case Window::kHamming: return {0.54, 1.0 - 0.54};
  }
  return {};
}

// The periodic ("DFT-even") window of length n >= 1, w_j for j < n (as scipy.signal.get_window
// with fftbins=True, the form Welch's method uses; Harris 1978), from CosineSumOf:
//   rectangular  w_j = 1
//   hann         w_j = 0.5 - 0.5 cos(2 pi j / n)
//   hamming      w_j = 0.54 - 0.46 cos(2 pi j / n)
std::vector<double> MakeWindow(Window w, std::size_t n);

// Figures of merit of a window of length n (Harris 1978, Table 1).
struct WindowMerit {
  double sum = 0;            // S1 = sum w_j
  double sum_sq = 0;         // S2 = sum w_j^2
  double coherent_gain = 0;  // S1 / n
  double noise_gain = 0;     // S2 / n (the density is divided by it: the noise-bandwidth correction)
  double enbw_bins = 0;      // equivalent noise bandwidth n S2 / S1^2, in bins (hann: 1.5)
};
WindowMerit MeritOf(const std::vector<double>& w);

// Overlap correlation of a window with itself shifted by `shift` samples (Harris 1978 eq 16):
//   c(shift) = sum_j w_j w_{j+shift} / sum_j w_j^2   (hann at 50 % overlap: 1/6).
double OverlapCorrelation(const std::vector<double>& w, std::size_t shift);

}  // namespace trackride
