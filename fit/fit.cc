#include "fit/fit.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "core/error.h"
#include "fit/quality.h"

namespace trackride::fit {
namespace {

constexpr double kLevel = 0.95;
// chi2_1 quantile at 0.95: a profile-likelihood 95 % interval is {2 (l_max - l) <= kLrq}.
const double kLrq = boost::math::quantile(boost::math::chi_squared_distribution<double>(1), kLevel);

std::string Num(double v) { return FormatDouble(v); }

// The bins of the band, with the likelihood's dof (nu_k / inflation); the model and the shape
// test's directions are filled in once fitted.
struct Bins : JudgedBins {
  std::vector<double> h;  // noise-floor shape (1 / (|H|^2 G)), with a noise floor only
  double nu_total = 0;  // sum of nu (effective)
  // The window's main lobe (FitOptions::window_neighbour_weight): bin k's expectation is
  // c0 g(Omega_k) + w_lo g(lo_k) + w_hi g(hi_k), the neighbours' weights carried through
  // h_k / h_neighbour from the measured domain; a weight is 0 where the neighbour is bin 0 or
  // a zero of the instrument.
  double c0 = 1;
  std::vector<double> lo, hi, w_lo, w_hi;
  // 1/2 at the Nyquist bin (the spectrum's last, with half its neighbour's dof): a real DFT bin,
  // given without the one-sided factor 2 (Parseval; docs/spectral.md), so half the density of a
  // continuous spectrum there; 1 elsewhere. h carries it too.
  std::vector<double> edge;
};

using Shape = std::function<double(double theta, double omega)>;

// The law's shape as the estimate sees it at bin k (docs/fit.md, "The window's main lobe").
double Smoothed(const Bins& b, const Shape& g, double theta, std::size_t k) {
  double v = b.c0 * g(theta, b.omega[k]);
  if (b.w_lo[k] > 0) v += b.w_lo[k] * g(theta, b.lo[k]);
  if (b.w_hi[k] > 0) v += b.w_hi[k] * g(theta, b.hi[k]);
  return b.edge[k] * v;
}

double AHat(const Bins& b, const Shape& g, double theta) {
  double num = 0;
  for (std::size_t k = 0; k < b.s.size(); ++k) num += b.nu[k] * b.s[k] / Smoothed(b, g, theta, k);
  return num / b.nu_total;
}

// Whittle (Gamma) log-likelihood, without its constant:
// l(A, theta) = sum nu_k / 2 [-ln(A g_k) - S_k / (A g_k)].
double FullLogLik(const Bins& b, const Shape& g, double a, double theta) {
  double l = 0;
  for (std::size_t k = 0; k < b.s.size(); ++k) {
    const double m = a * Smoothed(b, g, theta, k);
    l += 0.5 * b.nu[k] * (-std::log(m) - b.s[k] / m);
  }
  return l;
}

// Profile over A: l_p(theta) = l(A_hat(theta), theta).
double ProfileLogLik(const Bins& b, const Shape& g, double theta) {
  return FullLogLik(b, g, AHat(b, g, theta), theta);
}

// Maximises f over [lo, hi]: a grid of `grid` points (log-spaced if `log_grid`), then Brent
// between the best point's neighbours. Robust to the kinks of the broken law's profile.
std::pair<double, double> Maximise(const std::function<double(double)>& f, double lo, double hi,
                                   int grid, bool log_grid) {
  std::vector<double> t(grid);
  for (int i = 0; i < grid; ++i) {
    const double u = static_cast<double>(i) / (grid - 1);
    t[i] = log_grid ? lo * std::pow(hi / lo, u) : lo + (hi - lo) * u;
  }
  int best = 0;
  double best_f = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < grid; ++i) {
    const double v = f(t[i]);
    if (v > best_f) best_f = v, best = i;
  }
  const double a = t[std::max(best - 1, 0)], c = t[std::min(best + 1, grid - 1)];
  const auto r = boost::math::tools::brent_find_minima([&](double x) { return -f(x); }, a, c, 30);
  if (-r.second >= best_f) return {r.first, -r.second};
  return {t[best], best_f};
}

// Where the profile f drops by kLrq / 2 below its maximum f_max at x_hat, searching from
// x_hat towards `edge`. Returns nullopt if it does not drop that far before the edge.
std::optional<double> LrCrossing(const std::function<double(double)>& f, double x_hat, double f_max,
                                 double edge, int steps) {
  const auto excess = [&](double x) { return f_max - f(x) - 0.5 * kLrq; };
  double prev = x_hat;
  for (int i = 1; i <= steps; ++i) {
    const double x = x_hat + (edge - x_hat) * static_cast<double>(i) / steps;
    if (excess(x) > 0) {
      std::uintmax_t iters = 100;
      const double a = std::min(prev, x), b = std::max(prev, x);
      const auto r = boost::math::tools::toms748_solve(
          excess, a, b, excess(a), excess(b), boost::math::tools::eps_tolerance<double>(40), iters);
      return 0.5 * (r.first + r.second);
    }
    prev = x;
  }
  return std::nullopt;
}

using LogLik = std::function<double(double a, double theta)>;

// Profile-likelihood interval of ln A when theta is also estimated: l*(a) = max_theta l(e^a, theta).
std::array<double, 2> ProfileIntervalOfA(const Bins& b, const LogLik& loglik, double a_hat, double l_max,
                                         double theta_lo, double theta_hi, int grid, bool log_grid) {
  const auto profile = [&](double ln_a) {
    const double a = std::exp(ln_a);
    return Maximise([&](double th) { return loglik(a, th); }, theta_lo, theta_hi, grid, log_grid).second;
  };
  const double la = std::log(a_hat);
  std::array<double, 2> out{};
  for (int side = 0; side < 2; ++side) {
    const double dir = side == 0 ? -1.0 : 1.0;
    // Expand the bracket until the profile has dropped past the threshold.
    double step = 4.0 / std::sqrt(b.nu_total), inner = la, outer = la + dir * step;
    int guard = 0;
    while (l_max - profile(outer) < 0.5 * kLrq) {
      inner = outer;
      step *= 2;
      outer = la + dir * step;
      if (++guard > 40) throw std::logic_error("fit: interval of A did not close");
    }
    const auto excess = [&](double x) { return l_max - profile(x) - 0.5 * kLrq; };
    std::uintmax_t iters = 100;
    const auto r = boost::math::tools::toms748_solve(
        excess, std::min(inner, outer), std::max(inner, outer), boost::math::tools::eps_tolerance<double>(30), iters);
    out[side] = std::exp(0.5 * (r.first + r.second));
  }
  return out;
}

// Exact interval for fixed shape: nu_tot A_hat / A ~ chi2_nu_tot.
std::array<double, 2> PivotIntervalOfA(double a_hat, double nu_total) {
  const boost::math::chi_squared_distribution<double> chi2(nu_total);
  return {nu_total * a_hat / boost::math::quantile(chi2, 0.5 + kLevel / 2),
          nu_total * a_hat / boost::math::quantile(chi2, 0.5 - kLevel / 2)};
}

void CheckSpectrum(const Spectrum& sp) {
  const std::string field = "spectrum " + sp.name;
  if (sp.frequency_unit != FrequencyUnit::kCyclesPerMetre) {
    throw InputError({.field = field}, "expected spatial frequency in cycles/m (a track spectrum), not Hz");
  }
  if (sp.domain != SpectrumDomain::kTrack &&
      !(sp.domain == SpectrumDomain::kMeasured && sp.instrument == Instrument::kDirect)) {
    throw InputError({.field = field},
                     "expected a track-domain spectrum (domain \"track\", from trackride invert), found \"" +
                         std::string(kSpectrumDomainNames.Name(sp.domain)) + "\"");
  }
  if (sp.value_unit != "m") {
    throw InputError({.field = field}, "expected a track quantity in m (value_unit \"m\"), found \"" +
                                           sp.value_unit + "\"");
  }
  const std::size_t n = sp.frequency.size();
  if (n == 0 || sp.density.size() != n || sp.dof.size() != n || sp.masked.size() != n) {
    throw InputError({.field = field}, "expected frequency, density, dof and masked of equal, non-zero length");
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(sp.frequency[k]) || (k > 0 && !(sp.frequency[k] > sp.frequency[k - 1]))) {
      throw InputError({.field = field + " bin " + std::to_string(k)}, "expected finite, ascending frequencies");
    }
    if (!sp.masked[k] && (!std::isfinite(sp.density[k]) || sp.density[k] < 0 || !std::isfinite(sp.dof[k]) ||
                          sp.dof[k] < 0)) {
      throw InputError({.field = field + " bin " + std::to_string(k)},
                       "expected a finite density >= 0 and dof >= 0 in an unmasked bin");
    }
  }
}

std::array<double, 2> BandOf(const Spectrum& sp, const FitOptions& o) {
  if (o.band_cpm) return *o.band_cpm;
  // A tapered window's main lobe spans two bins either side: bins 1 and 2 then hold power from
  // below bin 1, which the record does not resolve and its detrend partly removes; the
  // default band starts at bin 3 (docs/fit.md, "Default band").
  const double low = o.window_neighbour_weight > 0 ? 2.5 * sp.bin_width : 0.0;
  const auto first = std::upper_bound(sp.frequency.begin(), sp.frequency.end(), low);
  if (first == sp.frequency.end()) {
    throw InputError({.field = "spectrum " + sp.name}, "expected bins above 0 cycles/m");
  }
  return {*first, sp.frequency.back()};
}

// The bins idx of the spectrum. shape (1 / (|H|^2 G) per bin, or empty for 1) carries the window's
// neighbour weight into the track domain; the floor's h is kept only with a floor.
Bins Gather(const Spectrum& sp, const std::vector<std::size_t>& idx, const FitOptions& o,
            std::span<const double> shape, bool floor) {
  Bins b;
  const double w = o.window_neighbour_weight, d = sp.bin_width;
  b.c0 = 1 - 2 * w;
  const auto h_at = [&shape](std::size_t k) { return shape.empty() ? 1.0 : shape[k]; };
  const std::size_t last = sp.frequency.size() - 1;
  for (std::size_t k : idx) {
    const bool nyquist = k == last && k > 0 && sp.dof[k] < 0.75 * sp.dof[k - 1];
    b.edge.push_back(nyquist ? 0.5 : 1.0);
    if (floor) b.h.push_back(b.edge.back() * shape[k]);
    b.omega.push_back(sp.frequency[k]);
    b.s.push_back(sp.density[k]);
    b.nu_raw.push_back(sp.dof[k]);
    b.nu.push_back(sp.dof[k] / o.bin_variance_inflation);
    b.nu_total += sp.dof[k] / o.bin_variance_inflation;
    // Bin 0 holds only what the detrend left: no power of the law. Above the last bin (the
    // Nyquist frequency of a real record) the DFT mirrors the bin below it.
    const bool has_lo = k > 0 && sp.frequency[k] - d > 0.5 * d;
    const std::size_t up = k + 1 < sp.frequency.size() ? k + 1 : k - 1;
    b.lo.push_back(sp.frequency[k] - d);
    b.hi.push_back(sp.frequency[up]);
    b.w_lo.push_back(w > 0 && has_lo ? w * h_at(k) / h_at(k - 1) : 0.0);
    b.w_hi.push_back(w > 0 && k > 0 ? w * h_at(k) / h_at(up) : 0.0);
  }
  return b;
}

// The power law with a white reading-noise floor, E S_k = A (p_k + theta h_k) with p_k =
// Omega_k^-n and theta = N / A: for each theta the likelihood's A is the closed form of a fixed
// shape, so theta is profiled like n or the break: a log grid from a floor 1e-6 of the law at
// every bin (no noise) to 1e3 times it at every bin (all noise), then Brent. The interval of A is
// the profile likelihood over theta; n fixed or the most likely of 2, 3, 4.
struct FloorFit {
  double n = 0, theta = 0, a = 0, l = -std::numeric_limits<double>::infinity();
  double theta_lo = 0, theta_hi = 0;
  std::array<double, 2> a_ci95{0, 0};
  std::vector<std::pair<int, double>> candidates;
  std::vector<double> p;  // Omega_k^-n of the selected n
};

double FloorAHat(const Bins& b, const std::vector<double>& p, double theta) {
  double num = 0;
  for (std::size_t k = 0; k < b.s.size(); ++k) num += b.nu[k] * b.s[k] / (p[k] + theta * b.h[k]);
  return num / b.nu_total;
}

double FloorLogLik(const Bins& b, const std::vector<double>& p, double theta, double a) {
  double l = 0;
  for (std::size_t k = 0; k < b.s.size(); ++k) {
    const double m = a * (p[k] + theta * b.h[k]);
    l += 0.5 * b.nu[k] * (-std::log(m) - b.s[k] / m);
  }
  return l;
}

FloorFit FitFloor(const Bins& b, const FitOptions& o) {
  FloorFit best;
  std::vector<double> candidates{o.n};
  if (o.exponent_mode == ExponentMode::kSelected) candidates = {2, 3, 4};
  for (double n : candidates) {
    std::vector<double> p(b.s.size());
    double rmin = std::numeric_limits<double>::infinity(), rmax = 0;
    for (std::size_t k = 0; k < b.s.size(); ++k) {
      p[k] = Smoothed(b, [](double nn, double om) { return std::pow(om, -nn); }, n, k);
      rmin = std::min(rmin, p[k] / b.h[k]);
      rmax = std::max(rmax, p[k] / b.h[k]);
    }
    const double lo = 1e-6 * rmin, hi = 1e3 * rmax;
    const auto [theta, l] = Maximise([&](double t) { return FloorLogLik(b, p, t, FloorAHat(b, p, t)); }, lo, hi, 121, true);
    if (o.exponent_mode == ExponentMode::kSelected) best.candidates.emplace_back(static_cast<int>(n), l);
    if (l > best.l) {
      best.n = n, best.theta = theta, best.l = l, best.theta_lo = lo, best.theta_hi = hi;
      best.p = std::move(p);
    }
  }
  best.a = FloorAHat(b, best.p, best.theta);
  best.a_ci95 = ProfileIntervalOfA(
      b, [&](double a, double t) { return FloorLogLik(b, best.p, t, a); }, best.a, best.l, best.theta_lo,
      best.theta_hi, 121, true);
  return best;
}

// The law alone (power with n fixed, free or selected; broken with the break fixed or fitted).
void FitLaw(const Bins& b, const FitOptions& o, RoughnessFit& f, Identification& id) {
  const bool exact = o.bin_variance_inflation == 1;
  const std::string pivot_method = exact ? "exact_chi2_pooled_dof" : "chi2_pooled_dof_over_inflation";
  const std::string tag = exact ? "" : " (dof divided by the bin-variance inflation)";
  if (o.law == RoughnessLaw::kPower) {
    const Shape g = [](double n, double om) { return std::pow(om, -n); };
    if (o.exponent_mode == ExponentMode::kFree) {
      // l_p(n) is concave (minus a log-sum-exp plus a linear term): one maximum.
      const auto lp = [&](double n) { return ProfileLogLik(b, g, n); };
      const auto [n_hat, l_max] = Maximise(lp, o.n_min, o.n_max, 61, false);
      f.exponent_mode = ExponentMode::kFree;
      f.method = "whittle_ml_free_n";
      f.n = n_hat;
      f.a = AHat(b, g, n_hat);
      f.log_likelihood = l_max;
      const auto lo = LrCrossing(lp, n_hat, l_max, o.n_min, 200);
      const auto hi = LrCrossing(lp, n_hat, l_max, o.n_max, 200);
      f.n_ci95 = std::array<double, 2>{lo.value_or(o.n_min), hi.value_or(o.n_max)};
      if (!lo || !hi) f.notes.push_back("the 95 % interval of n reaches the search range (--n-range)");
      id.n_at_range_edge = n_hat - o.n_min < 1e-3 || o.n_max - n_hat < 1e-3;
      f.a_ci95 = ProfileIntervalOfA(
          b, [&](double a, double n) { return FullLogLik(b, g, a, n); }, f.a, l_max, o.n_min, o.n_max, 61, false);
      f.a_ci_method = "profile_likelihood_n_free" + tag;
      f.notes.push_back("with n free, A is the density at 1 cycle/m and is correlated with n");
      return;
    }
    double n = o.n;
    if (o.exponent_mode == ExponentMode::kSelected) {
      // Same number of parameters for each candidate: the largest likelihood wins.
      double best = -std::numeric_limits<double>::infinity();
      for (int c : {2, 3, 4}) {
        const double l = ProfileLogLik(b, g, c);
        f.candidate_log_likelihood.emplace_back(c, l);
        if (l > best) best = l, n = c;
      }
      f.notes.push_back("n selected from {2, 3, 4} by likelihood; the interval of A is conditional on it");
    }
    f.exponent_mode = o.exponent_mode;
    f.method = o.exponent_mode == ExponentMode::kSelected ? "whittle_ml_n_selected" : "whittle_ml_fixed_n";
    f.n = n;
    f.a = AHat(b, g, n);
    f.log_likelihood = ProfileLogLik(b, g, n);
    f.a_ci95 = PivotIntervalOfA(f.a, b.nu_total);
    f.a_ci_method = pivot_method;
    return;
  }
  const Shape g = [](double wc, double om) { return RoughnessShape(RoughnessLaw::kBroken, 2, wc, om); };
  f.n = 2;
  f.exponent_mode = ExponentMode::kFixed;
  if (o.fit_break) {
    // Omega_c must have bins on both sides to be identified.
    const double lo = b.omega.front(), hi = b.omega.back();
    const auto lp = [&](double wc) { return ProfileLogLik(b, g, wc); };
    const auto [wc_hat, l_max] = Maximise(lp, lo, hi, 401, true);
    f.method = "whittle_ml_broken_law_fitted_break";
    f.break_cpm = wc_hat;
    f.break_fitted = true;
    f.a = AHat(b, g, wc_hat);
    f.log_likelihood = l_max;
    const auto c_lo = LrCrossing(lp, wc_hat, l_max, lo, 400);
    const auto c_hi = LrCrossing(lp, wc_hat, l_max, hi, 400);
    f.break_ci95 = std::array<double, 2>{c_lo.value_or(lo), c_hi.value_or(hi)};
    if (!c_lo || !c_hi) f.notes.push_back("the 95 % interval of the break reaches the band's edge");
    id.break_at_band_edge = (wc_hat - lo) / lo < 1e-3 || (hi - wc_hat) / hi < 1e-3;
    f.a_ci95 = ProfileIntervalOfA(
        b, [&](double a, double wc) { return FullLogLik(b, g, a, wc); }, f.a, l_max, lo, hi, 201, true);
    f.a_ci_method = "profile_likelihood_break_free" + tag;
    return;
  }
  f.method = "whittle_ml_broken_law_fixed_break";
  f.break_cpm = o.break_cpm;
  if (!(o.break_cpm > b.omega.front() && o.break_cpm < b.omega.back())) {
    throw ValueError("break_cpm", "expected the break " + Num(o.break_cpm) + " cycles/m inside the bins used, " +
                                         Num(b.omega.front()) + " .. " + Num(b.omega.back()) + " cycles/m");
  }
  f.a = AHat(b, g, o.break_cpm);
  f.log_likelihood = ProfileLogLik(b, g, o.break_cpm);
  f.a_ci95 = PivotIntervalOfA(f.a, b.nu_total);
  f.a_ci_method = pivot_method;
}

struct Fitted {
  RoughnessFit f;
  Identification id;
};

// The fit over the bins idx: the law, with the floor where asked and (kIfSignificant) where its
// likelihood ratio is significant, the other fit beside it; the model, residuals and goodness.
Fitted FitBins(const Spectrum& sp, const std::vector<std::size_t>& idx, const FitOptions& o,
               std::span<const double> noise_shape) {
  const bool floor = o.noise_floor != NoiseFloorMode::kOff;
  const Bins b = Gather(sp, idx, o, noise_shape, floor);
  double s_sum = 0;
  for (double s : b.s) s_sum += s;
  if (!(s_sum > 0)) {
    throw InputError({.field = "spectrum " + sp.name}, "expected some density > 0 in the band");
  }
  Fitted out;
  RoughnessFit& f = out.f;
  f.quantity = sp.quantity;
  f.channel = sp.name;
  f.law = o.law;
  f.band_cpm = BandOf(sp, o);
  f.bins_cpm = {b.omega.front(), b.omega.back()};
  f.bins = static_cast<std::int64_t>(b.s.size());
  for (double nu : b.nu_raw) f.dof += nu;
  f.bin_variance_inflation = o.bin_variance_inflation;
  FitLaw(b, o, f, out.id);

  double theta = 0;  // N / A of the model A is from
  if (floor) {
    const FloorFit ff = FitFloor(b, o);
    NoiseFloorTest t;
    t.rule = o.noise_floor == NoiseFloorMode::kAlways ? NoiseFloorTestRule::kOn : NoiseFloorTestRule::kAuto;
    const Shape plain = [](double n, double om) { return std::pow(om, -n); };
    t.likelihood_ratio = std::max(0.0, 2 * (ff.l - ProfileLogLik(b, plain, ff.n)));
    t.threshold = kNoiseFloorThreshold;
    t.used = o.noise_floor == NoiseFloorMode::kAlways || t.likelihood_ratio >= kNoiseFloorThreshold;
    t.density = ff.theta * ff.a;
    t.share_top = ff.theta * b.h.back() / (ff.p.back() + ff.theta * b.h.back());
    t.n_with = ff.n, t.a_with = ff.a, t.a_ci95_with = ff.a_ci95;
    t.n_without = f.n, t.a_without = f.a, t.a_ci95_without = f.a_ci95;
    if (t.used) {
      f.n = ff.n;
      f.a = ff.a;
      f.a_ci95 = ff.a_ci95;
      f.log_likelihood = ff.l;
      f.candidate_log_likelihood = ff.candidates;
      f.method = o.exponent_mode == ExponentMode::kSelected ? "whittle_ml_n_selected_with_noise_floor"
                                                            : "whittle_ml_fixed_n_with_noise_floor";
      f.a_ci_method = std::string("profile_likelihood_noise_floor_free") +
                      (o.bin_variance_inflation == 1 ? "" : " (dof divided by the bin-variance inflation)");
      theta = ff.theta;
      out.id.floor_dominates = ff.theta_hi - ff.theta < 1e-3 * ff.theta_hi;
    }
    f.noise_floor = t;
  }

  JudgedBins jb = b;  // the bins, without the floor's shape
  jb.inflation = o.bin_variance_inflation;
  const std::size_t k_bins = b.s.size();
  std::vector<double> law(k_bins), noise(k_bins, 0.0), ones(k_bins, 1.0), ln_omega(k_bins);
  const Shape law_shape = [&f](double, double om) { return RoughnessShape(f.law, f.n, f.break_cpm.value_or(0), om); };
  jb.model.resize(k_bins);
  for (std::size_t k = 0; k < k_bins; ++k) {
    law[k] = f.a * Smoothed(b, law_shape, 0, k);
    if (theta > 0) noise[k] = theta * f.a * b.h[k];
    jb.model[k] = law[k] + noise[k];
    ln_omega[k] = std::log(b.omega[k]);
  }
  jb.nuisance.push_back(ones);  // ln A
  if (f.law == RoughnessLaw::kPower && f.exponent_mode == ExponentMode::kFree) {
    // n is fitted: the test looks for curvature in log-log, d ln model / d (ln Omega)^2.
    jb.nuisance.push_back(ln_omega);
    jb.shape_test = ShapeTest::kCurvature;
    for (double x : ln_omega) jb.shape_direction.push_back(x * x);
  } else {
    // A change of the law's exponent: d ln model / d(-n) = (law / model) ln Omega.
    jb.shape_test = ShapeTest::kSlope;
    std::vector<double> share(k_bins);
    for (std::size_t k = 0; k < k_bins; ++k) {
      jb.shape_direction.push_back(law[k] / jb.model[k] * ln_omega[k]);
      share[k] = noise[k] / jb.model[k];
    }
    if (theta > 0) jb.nuisance.push_back(share);  // d ln model / d ln N
    if (f.break_fitted) {
      std::vector<double> above(k_bins);
      for (std::size_t k = 0; k < k_bins; ++k) above[k] = b.omega[k] > *f.break_cpm ? 2.0 : 0.0;
      jb.nuisance.push_back(above);  // d ln model / d ln Omega_c
    }
  }
  std::vector<double> z;
  f.goodness = Goodness(jb, &z);
  f.residuals.resize(k_bins);
  for (std::size_t k = 0; k < k_bins; ++k) {
    f.residuals[k] = {.omega_cpm = b.omega[k], .density = b.s[k], .dof = b.nu_raw[k], .model = jb.model[k],
                      .law = law[k], .floor = noise[k], .ratio = b.s[k] / jb.model[k], .normal_score = z[k]};
  }
  // 2 / sqrt(K) is about twice the standard error of a lag-1 correlation of K white residuals.
  if (o.bin_variance_inflation == 1 && f.goodness.residual_lag1_correlation > 2 / std::sqrt(static_cast<double>(f.bins))) {
    f.notes.push_back("adjacent bins are correlated (lag-1 " + RoundForPeople(f.goodness.residual_lag1_correlation) +
                      "): the intervals assume independent bins and are too narrow; set "
                      "--bin-variance-inflation (docs/fit.md)");
  }
  return out;
}

}  // namespace

void FitOptions::Validate() const {
  if (law == RoughnessLaw::kPower && exponent_mode == ExponentMode::kFixed && n != 2 && n != 3 && n != 4) {
    throw ValueError("n", "expected 2, 3 or 4 (the thesis's integer exponents), free or select; got " + Num(n));
  }
  if (!(n_min > 0) || !(n_max > n_min) || !(n_max <= 10) || !(n_min <= 2) || !(n_max >= 4)) {
    throw ValueError("n_range", "expected 0 < min <= 2 and 4 <= max <= 10; got " + Num(n_min) + " .. " + Num(n_max));
  }
  if (law == RoughnessLaw::kBroken && !fit_break && !(break_cpm > 0 && std::isfinite(break_cpm))) {
    throw ValueError("break_cpm", "expected a break frequency > 0 cycles/m; got " + Num(break_cpm));
  }
  if (band_cpm) {
    const auto [lo, hi] = *band_cpm;
    if (!(lo >= 0) || !(hi > lo) || !std::isfinite(hi)) {
      throw ValueError("band_cpm", "expected 0 <= low < high cycles/m; got " + Num(lo) + " .. " + Num(hi));
    }
    if (law == RoughnessLaw::kBroken && !fit_break && !(break_cpm > lo && break_cpm < hi)) {
      // A fixed break outside the band makes the broken law a plain power law: say so.
      throw ValueError("break_cpm", "expected the break " + Num(break_cpm) + " cycles/m inside the band " +
                                           Num(lo) + " .. " + Num(hi) + " cycles/m");
    }
  }
  if (min_bins < 3) throw ValueError("min_bins", "expected at least 3; got " + std::to_string(min_bins));
  if (noise_floor != NoiseFloorMode::kOff && (law != RoughnessLaw::kPower || exponent_mode == ExponentMode::kFree)) {
    throw ValueError("noise_floor", "is fitted with a power law of fixed or selected n only");
  }
  if (!(window_neighbour_weight >= 0) || !(window_neighbour_weight < 0.5)) {
    throw std::logic_error("FitOptions: window_neighbour_weight must lie in [0, 0.5)");
  }
  if (!(bin_variance_inflation >= 1) || !(bin_variance_inflation <= 10)) {
    throw ValueError("bin_variance_inflation", "expected 1 .. 10; got " + Num(bin_variance_inflation));
  }
}

std::vector<std::size_t> SelectBins(const Spectrum& sp, const FitOptions& o) {
  CheckSpectrum(sp);
  const auto [lo, hi] = BandOf(sp, o);
  const double half = sp.bin_width > 0 ? sp.bin_width / 2 : 0;
  const std::string range = Num(sp.frequency.front()) + " .. " + Num(sp.frequency.back()) + " cycles/m";
  if (lo < sp.frequency.front() - half || hi > sp.frequency.back() + half) {
    throw ValueError("band_cpm", "band " + Num(lo) + " .. " + Num(hi) + " cycles/m lies outside the bins of " +
                                        sp.name + " (" + range + ")");
  }
  std::vector<std::size_t> idx;
  for (std::size_t k = 0; k < sp.frequency.size(); ++k) {
    const double f = sp.frequency[k];
    if (f > 0 && f >= lo && f <= hi && !sp.masked[k] && sp.dof[k] > 0) idx.push_back(k);
  }
  if (static_cast<int>(idx.size()) < o.min_bins) {
    throw ValueError("band_cpm", "band " + Num(lo) + " .. " + Num(hi) + " cycles/m holds " +
                                        std::to_string(idx.size()) + " unmasked bins of " + sp.name +
                                        "; expected at least " + std::to_string(o.min_bins) + ", the fewest a band may hold");
  }
  return idx;
}

RoughnessFit FitRoughness(const Spectrum& sp, const FitOptions& o, std::span<const double> noise_shape) {
  o.Validate();
  const std::vector<std::size_t> idx = SelectBins(sp, o);
  if (o.noise_floor != NoiseFloorMode::kOff || !noise_shape.empty()) {
    bool ok = noise_shape.size() == sp.frequency.size();
    for (std::size_t k : idx) ok = ok && std::isfinite(noise_shape[k]) && noise_shape[k] > 0;
    if (!ok) {
      throw InputError({.field = "spectrum " + sp.name},
                       "expected the noise floor's shape 1 / (|H|^2 G) > 0 at every bin (columns response_sq "
                       "and resampling_gain of trackride invert)");
    }
  }
  Fitted fit = FitBins(sp, idx, o, noise_shape);
  // Where the spectrum falls below the law at the top (docs/fit.md, "Default band"), for the
  // shape of the model fitted over the whole band.
  std::vector<double> omega, s, nu, nu_raw, g;
  for (const FitBin& r : fit.f.residuals) {
    omega.push_back(r.omega_cpm);
    s.push_back(r.density);
    nu.push_back(r.dof / o.bin_variance_inflation);
    nu_raw.push_back(r.dof);
    g.push_back(r.model / fit.f.a);
  }
  std::optional<ContentEdge> edge = FindContentEdge(omega, s, nu, nu_raw, g, o.min_bins);
  if (edge && edge->p_value < kContentEdgeLevel && edge->tail_ratio < kContentEdgeRatio) {
    if (!o.band_cpm && o.stop_at_content_edge) {
      std::vector<std::size_t> kept;
      for (std::size_t k : idx) {
        if (sp.frequency[k] <= edge->top_cpm) kept.push_back(k);
      }
      const double last = sp.frequency[idx.back()];
      fit = FitBins(sp, kept, o, noise_shape);
      edge->applied = true;
      fit.f.band_cpm[1] = edge->top_cpm;
      fit.f.notes.push_back("the default band stops at " + RoundForPeople(edge->top_cpm) + " cycles/m, below the last bin (" +
                            RoundForPeople(last) + " cycles/m): above it the spectrum is " +
                            RoundForPeople(edge->tail_ratio) + " x the law fitted below (p = " +
                            RoundForPeople(edge->p_value) +
                            "), so the record holds no roughness there (a band-limited or filtered record); "
                            "--band-cpm sets the band");
    }
    fit.f.content_edge = edge;
  }
  Judge(fit.f, fit.id);
  return fit.f;
}

namespace {

// The DFT coefficients (-a1/2, a0, -a1/2) of a periodic cosine-sum window a0 - a1 cos(2 pi j / n).
std::array<double, 3> CosineSumDft(Window window) {
  const auto [a0, a1] = CosineSumOf(window);
  return {-a1 / 2, a0, -a1 / 2};
}

}  // namespace

double WindowBinVarianceInflation(Window window) {
  const auto [w0, w1, w2] = CosineSumDft(window);
  const double r0 = w0 * w0 + w1 * w1 + w2 * w2;
  const double r1 = (w0 * w1 + w1 * w2) / r0, r2 = w0 * w2 / r0;
  return 1 + 2 * (r1 * r1 + r2 * r2);
}

double WindowNeighbourWeight(Window window) {
  const auto [w0, w1, w2] = CosineSumDft(window);
  return w0 * w0 / (w0 * w0 + w1 * w1 + w2 * w2);
}

RoughnessFit EstimateLateralFromCrossLevel(const RoughnessFit& cl, double factor) {
  if (!(factor > 0) || !std::isfinite(factor)) {
    throw ValueError("lateral_factor", "expected a factor > 0 (the thesis uses 100); got " + Num(factor));
  }
  if (cl.quantity != Quantity::kCrossLevel || cl.estimated) {
    throw std::logic_error("EstimateLateralFromCrossLevel: expected a measured cross-level fit");
  }
  RoughnessFit f = cl;
  f.quantity = Quantity::kLateralAlignment;
  f.estimated = true;
  f.estimated_from = std::string(QuantityName(Quantity::kCrossLevel));
  f.estimate_factor = factor;
  f.method = "estimated_from_cross_level x factor (" + cl.method + ")";
  f.a = cl.a * factor;
  f.a_ci95 = {cl.a_ci95[0] * factor, cl.a_ci95[1] * factor};
  f.a_ci_method = cl.a_ci_method + ", times the factor (conditional on it)";
  f.comparisons.clear();
  // The floor belongs to the cross-level chart's reading, not to the estimated quantity; the
  // bins are the cross-level's (in its residuals).
  f.noise_floor.reset();
  f.residuals.clear();
  f.plausible = true;
  f.plausibility_note.clear();
  f.reference_band_ratios.clear();
  f.plausibility_factor = 0;
  f.notes.push_back("ESTIMATE: no lateral-alignment measurement; A = " + Num(factor) +
                    " x cross-level A with the same n (thesis section 3.4: lateral irregularities taken as "
                    "ten times the cross-level ones, a judgement the thesis calls arbitrary)");
  f.notes.push_back("bins, dof, goodness_of_fit and the verdict are those of the cross-level fit");
  return f;
}

}  // namespace trackride::fit
