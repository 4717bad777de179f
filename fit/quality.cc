#include "fit/quality.h"

#include <algorithm>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <limits>

#include "fit/fit.h"

namespace trackride::fit {
namespace {

std::string P(double v) { return RoundForPeople(v); }

// "p = 0.003", "p < 1e-300".
std::string PText(double p) { return p < 1e-300 ? "p < 1e-300" : "p = " + P(p); }

// Kolmogorov's asymptotic tail Q(lambda) = 2 sum (-1)^(j-1) exp(-2 j^2 lambda^2), with
// Stephens' small-sample argument lambda = (sqrt K + 0.12 + 0.11 / sqrt K) D.
double KsPValue(double d, std::size_t k) {
  const double rk = std::sqrt(static_cast<double>(k));
  const double lambda = (rk + 0.12 + 0.11 / rk) * d;
  if (lambda < 0.3) return 1.0;
  double sum = 0;
  for (int j = 1; j <= 100; ++j) {
    const double term = std::exp(-2.0 * j * j * lambda * lambda);
    sum += (j % 2 == 1 ? 1.0 : -1.0) * term;
    if (term < 1e-16) break;
  }
  return std::clamp(2.0 * sum, 0.0, 1.0);
}

// Phi^-1 of the chi2_nu CDF at nu r, from whichever tail is small (so that neither rounds to
// 0 or 1); clamped at +-37.5 (a tail of 1e-300).
double NormalScore(double nu, double r) {
  static const boost::math::normal_distribution<double> normal;
  constexpr double kTiny = 1e-300;
  const double lower = boost::math::gamma_p(nu / 2, nu * r / 2);
  if (lower <= 0.5) return boost::math::quantile(normal, std::max(lower, kTiny));
  const double upper = boost::math::gamma_q(nu / 2, nu * r / 2);
  return -boost::math::quantile(normal, std::max(upper, kTiny));
}

// x minus its projection on the span of `basis` in the inner product sum w_k a_k b_k
// (Gram-Schmidt; directions of negligible norm, e.g. a floor fitted at zero, are skipped).
std::vector<double> Project(std::vector<double> x, const std::vector<std::vector<double>>& basis,
                            const std::vector<double>& w) {
  const auto dot = [&w](const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (std::size_t k = 0; k < w.size(); ++k) s += w[k] * a[k] * b[k];
    return s;
  };
  std::vector<std::vector<double>> ortho;
  for (std::vector<double> v : basis) {
    const double norm0 = dot(v, v);
    for (const auto& e : ortho) {
      const double c = dot(v, e);
      for (std::size_t k = 0; k < v.size(); ++k) v[k] -= c * e[k];
    }
    const double norm = dot(v, v);
    if (!(norm > 1e-12 * norm0) || !(norm > 0)) continue;
    for (double& e : v) e /= std::sqrt(norm);
    ortho.push_back(std::move(v));
  }
  for (const auto& e : ortho) {
    const double c = dot(x, e);
    for (std::size_t k = 0; k < x.size(); ++k) x[k] -= c * e[k];
  }
  return x;
}

}  // namespace

GoodnessOfFit Goodness(const JudgedBins& b, std::vector<double>* normal_scores) {
  GoodnessOfFit g;
  const std::size_t k = b.s.size();
  std::vector<double> u(k), e(k), z(k);
  double disp = 0, outside = 0, z2 = 0, worst = -1;
  for (std::size_t i = 0; i < k; ++i) {
    const double nu = b.nu_raw[i], r = b.s[i] / b.model[i];
    e[i] = r - 1;
    disp += nu * e[i] * e[i] / 2;
    // chi2_nu CDF at nu r is the regularised gamma P(nu/2, nu r/2).
    u[i] = boost::math::gamma_p(nu / 2, nu * r / 2);
    if (u[i] < 0.05 || u[i] > 0.95) outside += 1;
    z[i] = NormalScore(nu, r);
    z2 += z[i] * z[i];
    if (std::abs(z[i]) > worst) {
      worst = std::abs(z[i]);
      g.largest_departure_cpm = b.omega[i];
      g.largest_departure_ratio = r;
    }
  }
  const double kd = static_cast<double>(k);
  g.dispersion_index = disp / kd;
  g.fraction_outside_90 = outside / kd;
  std::sort(u.begin(), u.end());
  double d = 0;
  for (std::size_t i = 0; i < k; ++i) {
    d = std::max({d, static_cast<double>(i + 1) / kd - u[i], u[i] - static_cast<double>(i) / kd});
  }
  g.ks_statistic = d;
  g.ks_p_value = KsPValue(d, k);
  double num = 0, den = 0;
  for (std::size_t i = 0; i < k; ++i) {
    den += e[i] * e[i];
    if (i + 1 < k) num += e[i] * e[i + 1];
  }
  g.residual_lag1_correlation = den > 0 ? num / den : 0;

  const double c = 1 + (b.inflation - 1) * (b.inflation - 1) / 2;
  g.normal_score_dispersion = z2 / kd;
  g.dispersion_correlation_factor = c;
  // Z / c ~ chi2_(K/c): P(chi2_m <= x) = P(m/2, x/2).
  g.dispersion_p_above = boost::math::gamma_q(kd / c / 2, z2 / c / 2);
  g.dispersion_p_below = boost::math::gamma_p(kd / c / 2, z2 / c / 2);

  g.shape_test = b.shape_test;
  std::vector<double> w(k);
  for (std::size_t i = 0; i < k; ++i) w[i] = b.nu[i] / 2;
  const std::vector<double> x = Project(b.shape_direction, b.nuisance, w);
  double score = 0, info = 0;
  for (std::size_t i = 0; i < k; ++i) {
    score += w[i] * e[i] * x[i];
    info += w[i] * x[i] * x[i];
  }
  double scale = 0;  // the direction's own size, to tell a degenerate test
  for (std::size_t i = 0; i < k; ++i) scale += w[i] * b.shape_direction[i] * b.shape_direction[i];
  if (info > 1e-10 * scale && info > 0) {
    g.shape_score = score / std::sqrt(info);
    g.shape_p_value = std::erfc(std::abs(g.shape_score) / std::sqrt(2.0));
  } else {
    g.shape_score = 0;
    g.shape_p_value = 1;
  }
  g.verdict_p_value = std::min(1.0, 2 * std::min(g.dispersion_p_above, g.shape_p_value));
  if (normal_scores != nullptr) *normal_scores = std::move(z);
  return g;
}

void Judge(RoughnessFit& f, const Identification& id) {
  const GoodnessOfFit& g = f.goodness;
  // A content edge found inside an explicit band is a third test of the family.
  const bool edge = f.content_edge && !f.content_edge->applied;  // (only kept where below kContentEdgeRatio)
  const double tests = edge ? 3 : 2;
  double p = std::min(1.0, tests * std::min(g.dispersion_p_above, g.shape_p_value));
  if (edge) p = std::min(p, tests * f.content_edge->p_value);
  f.quality = p < kRejectedLevel ? FitQuality::kRejected : p < kDoubtfulLevel ? FitQuality::kDoubtful : FitQuality::kGood;
  f.quality_reasons.clear();
  const std::string where = "largest departure at " + P(g.largest_departure_cpm) + " cycles/m, where S is " +
                            P(g.largest_departure_ratio) + " x the fitted model; the ratio and normal_score columns of " +
                            kResidualsFileName + " show every bin";
  const double flag = kDoubtfulLevel / tests;  // a test that alone makes the fit doubtful
  if (g.dispersion_p_above < flag) {
    f.quality_reasons.push_back(
        "the bins scatter about the law more than their dof allow (normal-score dispersion " +
        P(g.normal_score_dispersion) + " per bin, 1 expected, " + PText(g.dispersion_p_above) +
        "): structure the law does not have, such as peaks (rail joints, sleeper spacing); an instrument "
        "geometry that does not match the record (half_base_m or gauge_m in survey.toml, or the distance "
        "unit, which put the instrument's zeros in the wrong place); or a band beyond the data's content");
  }
  if (g.shape_p_value < flag) {
    const std::string stat = ShapeTestName(g.shape_test) + " score " + P(g.shape_score) + ", " + PText(g.shape_p_value);
    if (g.shape_test == ShapeTest::kCurvature) {
      f.quality_reasons.push_back(
          g.shape_score > 0
              ? "the spectrum bends upwards against the fitted law (" + stat +
                    "): a reading-noise floor at the top of the band (--noise-floor on, with n fixed) or extra long "
                    "waves at its bottom; no single exponent describes the band"
              : "the spectrum bends downwards against the fitted law (" + stat +
                    "): the band runs beyond the data's content at its top (--band-cpm), or the track follows a "
                    "broken law (--law broken)");
    } else {
      f.quality_reasons.push_back(
          g.shape_score < 0
              ? "the spectrum falls below the law towards the top of the band (" + stat +
                    "): the band runs beyond the data's content (a band-limited, filtered or smoothed record: "
                    "fit a lower band with --band-cpm), or the exponent is not the law's (--n free shows the slope)"
              : "the spectrum rises above the law towards the top of the band (" + stat +
                    "): a reading-noise floor (--noise-floor on), quantisation of the readings, or an exponent "
                    "that is not the law's (--n free shows the slope)");
    }
  }
  if (edge && f.content_edge->p_value < flag) {
    f.quality_reasons.push_back("above " + P(f.content_edge->top_cpm) + " cycles/m the spectrum is " +
                                P(f.content_edge->tail_ratio) + " x the law fitted below it (" +
                                PText(f.content_edge->p_value) +
                                "): the data hold no roughness there (a band-limited or filtered record); "
                                "the default band would stop at " + P(f.content_edge->top_cpm) + " cycles/m");
  }
  if (!f.quality_reasons.empty()) f.quality_reasons.push_back(where);
  const auto at_least = [&f](FitQuality q) {
    if (static_cast<int>(f.quality) < static_cast<int>(q)) f.quality = q;
  };
  if (id.floor_dominates) {
    at_least(FitQuality::kRejected);
    f.quality_reasons.push_back("the reading-noise floor dominates every bin: A is not identified in this band");
  }
  if (id.n_at_range_edge) {
    at_least(FitQuality::kDoubtful);
    f.quality_reasons.push_back("n is at the edge of its search range (--n-range): a bound, not an estimate");
  }
  if (id.break_at_band_edge) {
    at_least(FitQuality::kDoubtful);
    f.quality_reasons.push_back("the break is at the band's edge: not identified in this band");
  }

  // Not reasons to doubt A, but the statistics a reader sees deserve a word.
  if (g.dispersion_p_below < kDoubtfulLevel / 2) {
    f.notes.push_back("the bins scatter less than their dof say (normal-score dispersion " +
                      P(g.normal_score_dispersion) + " per bin, " + PText(g.dispersion_p_below) +
                      "): the ordinates are smoother than a Gaussian process's (a record synthesised with exact "
                      "amplitudes, or dof understated); A is not affected and its interval is conservative" +
                      (g.ks_p_value < 0.05 ? "; it is also what makes the Kolmogorov-Smirnov p small (" + P(g.ks_p_value) + ")"
                                                     : std::string()));
  } else if (g.ks_p_value < kDoubtfulLevel && f.quality == FitQuality::kGood) {
    f.notes.push_back("the distribution of the bins about the law departs from chi2 (Kolmogorov-Smirnov p = " +
                      P(g.ks_p_value) + ") while their dispersion and the spectrum's shape, which A depends on, "
                      "agree with the law");
  }
}

std::optional<ContentEdge> FindContentEdge(std::span<const double> omega, std::span<const double> s,
                                           std::span<const double> nu, std::span<const double> nu_raw,
                                           std::span<const double> g, int min_bins) {
  const std::size_t k = s.size();
  const auto first = static_cast<std::size_t>(std::max(min_bins, 1));
  if (k <= first) return std::nullopt;
  std::vector<double> n_head(k + 1, 0), y_head(k + 1, 0);
  for (std::size_t i = 0; i < k; ++i) {
    n_head[i + 1] = n_head[i] + nu[i];
    y_head[i + 1] = y_head[i] + nu[i] * s[i] / g[i];
  }
  const double n_all = n_head[k], y_all = y_head[k];
  if (!(y_all > 0)) return std::nullopt;
  // 2 (l_two - l_one) for a fixed shape: sum nu ln A_all - sum_below nu ln A_below - sum_above nu ln A_above.
  double best_lr = 0;
  std::size_t best = 0;
  for (std::size_t j = first; j < k; ++j) {
    const double nh = n_head[j], nt = n_all - nh;
    const double ah = y_head[j] / nh;
    const double at = std::max((y_all - y_head[j]) / nt, 1e-300 * ah);
    if (!(ah > 0) || !(at < ah)) continue;
    const double lr = n_all * std::log(y_all / n_all) - nh * std::log(ah) - nt * std::log(at);
    if (lr > best_lr) best_lr = lr, best = j;
  }
  if (best == 0) return std::nullopt;
  const double nh = n_head[best], nt = n_all - nh;
  const double ratio = std::max((y_all - y_head[best]) / nt, 0.0) / (y_head[best] / nh);
  const boost::math::fisher_f_distribution<double> fisher(nt, nh);
  const double p = ratio > 0 ? boost::math::cdf(fisher, ratio) : 0.0;
  // The step model's likelihood prefers a tail of the lowest bins, and leaves in the head the
  // bins just above the content that the window's leakage holds at a fraction of the law. So
  // the top is lowered past every bin that is itself below the law of the bins under it at 1 %
  // (its chi2 of its own dof), re-estimating that law as it goes.
  std::size_t top = best;
  double y = y_head[top], n = n_head[top];
  while (top > first) {
    const std::size_t i = top - 1;
    const double r = s[i] / (y / n * g[i]);
    if (!(boost::math::gamma_p(nu_raw[i] / 2, nu_raw[i] * r / 2) < 0.01)) break;
    y -= nu[i] * s[i] / g[i];
    n -= nu[i];
    top = i;
  }
  ContentEdge e;
  e.top_cpm = omega[top - 1];
  e.next_cpm = omega[top];
  e.tail_ratio = std::max((y_all - y_head[top]) / (n_all - n_head[top]), 0.0) / (y_head[top] / n_head[top]);
  e.p_value = std::min(1.0, static_cast<double>(k - first) * p);
  return e;
}

}  // namespace trackride::fit
