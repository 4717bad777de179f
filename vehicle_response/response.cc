// The Eigen-heavy part of the stage, kept in one translation unit.
#include "vehicle_response/response.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <boost/math/tools/roots.hpp>

#include "core/artefact.h"
#include "core/error.h"
#include "core/physical_ranges.h"
#include "core/units.h"

namespace trackride::vehicle_response {
namespace {

constexpr double kSingularRcond = 1e-14;

Eigen::MatrixXd DampingAt(const LinearSystem& s, std::optional<double> v) {
  if (!s.SpeedDependent()) return s.L0;
  if (!v || !(*v > 0)) throw std::logic_error("a model with creep needs a speed > 0");
  return s.L0 + s.L1 / *v;
}

// The inputs' phasors exp(-j omega d_i / V) (eq 2.36), into t (sized s.p()).
void DelaysInto(const LinearSystem& s, double omega, double v, Eigen::VectorXcd& t) {
  for (int i = 0; i < s.p(); ++i) t(i) = std::polar(1.0, -omega * s.input_distance_m[i] / v);
}

Eigen::VectorXcd Delays(const LinearSystem& s, double omega, double v) {
  Eigen::VectorXcd t(s.p());
  DelaysInto(s, omega, v, t);
  return t;
}

void OutputMatrices(const LinearSystem& s, Eigen::MatrixXd& g, Eigen::MatrixXd& gu) {
  const int m = static_cast<int>(s.outputs.size());
  g.resize(m, s.n());
  gu.resize(m, s.p());
  for (int o = 0; o < m; ++o) {
    g.row(o) = s.outputs[o].q;
    gu.row(o) = s.outputs[o].u;
  }
}

[[noreturn]] void Singular(const LinearSystem& s, double f) {
  throw InputError(InputLocation{.field = "vehicle " + s.vehicle},
                   "the system matrix A(omega) = K - M omega^2 + j omega L is singular at " +
                       std::to_string(f) + " Hz: check that every body is held by springs");
}

}  // namespace

void CheckModelSpeed(const std::string& quantity, double speed_mps) {
  if (!(speed_mps > 0 && speed_mps <= kMaxModelSpeed_mps)) {
    throw ValueError(quantity, "expected a speed in (0, " + RoundForPeople(kMaxModelSpeed_mps, 6) +
                                   "] m/s (" + kModelSpeed_mph.Text() + " mph), got " +
                                   FormatDouble(speed_mps) + " m/s");
  }
}

void FrequencyGridOptions::Validate() const {
  if (!(f_min_hz > 0))
    throw ValueError("f_min_hz", "expected a frequency > 0 Hz, got " + FormatDouble(f_min_hz));
  if (!(f_max_hz > f_min_hz) || f_max_hz > 1000) {
    throw ValueError("f_max_hz", "expected a frequency above the first (" + FormatDouble(f_min_hz) +
                                     " Hz) and at most 1000 Hz, got " + FormatDouble(f_max_hz));
  }
  if (!(step_hz > 0))
    throw ValueError("step_hz", "expected a step > 0 Hz, got " + FormatDouble(step_hz));
  if ((f_max_hz - f_min_hz) / step_hz > 1e6) {
    throw ValueError("step_hz", "expected at most 1e6 frequencies from " + FormatDouble(f_min_hz) +
                                    " to " + FormatDouble(f_max_hz) + " Hz, got a step of " +
                                    FormatDouble(step_hz) + " Hz");
  }
}

std::vector<double> FrequencyGridOptions::Frequencies() const {
  std::vector<double> f;
  const auto count = static_cast<long>(std::floor((f_max_hz - f_min_hz) / step_hz + 1e-9));
  for (long k = 0; k <= count; ++k) f.push_back(f_min_hz + static_cast<double>(k) * step_hz);
  return f;
}

double RcondEstimate::operator()(const Eigen::MatrixXcd& a, const Eigen::PartialPivLU<Eigen::MatrixXcd>& lu) {
  const long n = a.rows();
  if (v_.size() != n) {  // made for another size
    v_.resize(n);
    w_.resize(n);
    sign_.resize(n);
  }
  if (n == 0) return std::numeric_limits<double>::infinity();
  const double a_norm = a.cwiseAbs().colwise().sum().maxCoeff();  // ||A||_1
  if (a_norm == 0) return 0;
  if (n == 1) return 1;
  // Algorithm 4.1: from x = (1/n, ..., 1/n), ascend ||A^-1 x||_1 over the unit vectors, along
  // the sign of A^-1 x mapped back by A^-H, for at most 4 steps while the bound grows.
  w_ = Eigen::VectorXcd::Ones(n) / Complex(static_cast<double>(n));
  v_ = lu.solve(w_);
  double bound = v_.lpNorm<1>(), last_bound = bound;
  Eigen::Index j = -1, last_j = -1;
  for (int step = 0; step < 4; ++step) {
    for (long i = 0; i < n; ++i) {
      const double m = std::abs(v_(i));
      sign_(i) = m == 0 ? Complex(1) : v_(i) / m;
    }
    w_ = lu.adjoint().solve(sign_);
    w_.real().cwiseAbs().maxCoeff(&j);
    if (j == last_j) break;
    w_.setZero();
    w_(j) = 1;
    v_ = lu.solve(w_);
    bound = v_.lpNorm<1>();
    if (bound <= last_bound) break;
    last_j = j;
    last_bound = bound;
  }
  // Algorithm 5.1: a second bound from x_i = (-1)^i (1 + i / (n - 1)), which large entries
  // cannot escape by cancellation along the path above.
  Complex sign(1);
  for (long i = 0; i < n; ++i) {
    w_(i) = sign * (1.0 + static_cast<double>(i) / static_cast<double>(n - 1));
    sign = -sign;
  }
  v_ = lu.solve(w_);
  const double inverse_norm = std::max(bound, 2 * v_.lpNorm<1>() / (3 * static_cast<double>(n)));
  return inverse_norm == 0 ? 0 : 1 / inverse_norm / a_norm;
}

ResponseCache::ResponseCache(const LinearSystem& s, std::vector<double> freq_hz,
                             std::optional<double> creep_speed, const Eigen::MatrixXd* extra_k,
                             const Eigen::MatrixXd* extra_d)
    : s_(&s), freq_hz_(std::move(freq_hz)), creep_speed_(creep_speed) {
  const Eigen::MatrixXd l = DampingAt(s, creep_speed);
  const Eigen::MatrixXd k = extra_k ? Eigen::MatrixXd(s.K + *extra_k) : s.K;
  const Eigen::MatrixXd d = extra_d ? Eigen::MatrixXd(s.D + *extra_d) : s.D;
  Eigen::MatrixXd g, gu;
  OutputMatrices(s, g, gu);
  const long p = s.p();
  x_.resize(s.n(), p * static_cast<long>(freq_hz_.size()));
  out_x_.resize(static_cast<long>(s.outputs.size()), p * static_cast<long>(freq_hz_.size()));
  Eigen::MatrixXcd a(s.n(), s.n()), b(s.n(), s.p());
  Eigen::PartialPivLU<Eigen::MatrixXcd> lu(s.n());
  RcondEstimate rcond(s.n());
  long col = 0;
  for (double f : freq_hz_) {
    const double w = kTwoPi * f;
    a.real() = k - s.M * (w * w);
    a.imag() = l * w;
    b.real() = d - s.E * (w * w);  // (E s^2 + C s + D) at s = j omega
    b.imag() = s.C * w;
    lu.compute(a);
    const double rc = rcond(a, lu);
    if (!(rc > kSingularRcond)) Singular(s, f);
    min_rcond_ = std::min(min_rcond_, rc);
    x_.middleCols(col, p) = lu.solve(b);
    out_x_.middleCols(col, p) = g.cast<Complex>() * x_.middleCols(col, p) + gu.cast<Complex>();
    col += p;
  }
}

void ResponseCache::Combine(const Eigen::MatrixXcd& x, double v, Eigen::MatrixXcd& h) const {
  if (s_->SpeedDependent() && std::abs(v - *creep_speed_) > 1e-9 * v) {
    throw std::logic_error("ResponseCache of a creep model used at another speed");
  }
  const long p = s_->p();
  h.resize(x.rows(), static_cast<long>(freq_hz_.size()));
  Eigen::VectorXcd t(p);
  Eigen::VectorXd lag(p);
  for (long i = 0; i < p; ++i) lag(i) = -kTwoPi * s_->input_distance_m[static_cast<std::size_t>(i)] / v;
  for (std::size_t k = 0; k < freq_hz_.size(); ++k) {
    const double f = freq_hz_[k];
    for (long i = 0; i < p; ++i) t(i) = std::polar(1.0, lag(i) * f);  // T_i = exp(-j omega l_i / V)
    h.col(static_cast<long>(k)).noalias() = x.middleCols(static_cast<long>(k) * p, p) * t;
  }
}

Eigen::MatrixXcd ResponseCache::Dofs(double v) const {
  Eigen::MatrixXcd h;
  Combine(x_, v, h);
  return h;
}

Eigen::MatrixXcd ResponseCache::Outputs(double v) const {
  Eigen::MatrixXcd h;
  Combine(out_x_, v, h);
  return h;
}

Eigen::VectorXcd SolveDirect(const LinearSystem& s, double f, double v) {
  const double w = kTwoPi * f;
  const Eigen::MatrixXd l = DampingAt(s, v);
  Eigen::MatrixXcd a(s.n(), s.n());
  a.real() = s.K - s.M * (w * w);
  a.imag() = l * w;
  Eigen::MatrixXcd b(s.n(), s.p());
  b.real() = s.D - s.E * (w * w);
  b.imag() = s.C * w;
  const Eigen::VectorXcd rhs = b * Delays(s, w, v);
  return a.partialPivLu().solve(rhs);
}

void BandOptions::Validate() const {
  if (!(lo_hz > 0 && lo_hz <= 1000)) {
    throw ValueError("lo_hz", "expected a band centre in (0, 1000] Hz, got " + FormatDouble(lo_hz));
  }
  if (!(hi_hz >= lo_hz && hi_hz <= 1000)) {
    throw ValueError("hi_hz", "expected a band centre from the first (" + FormatDouble(lo_hz) +
                                  " Hz) to 1000 Hz, got " + FormatDouble(hi_hz));
  }
  if (points_per_band < 8 || points_per_band % 2 != 0 || points_per_band > 4096) {
    throw ValueError("points_per_band", "expected an even number in [8, 4096], got " +
                                            std::to_string(points_per_band));
  }
}

namespace {
BandGrid GridWith(std::vector<Band> bands, const std::vector<int>& intervals) {
  BandGrid g;
  g.bands = std::move(bands);
  g.intervals = intervals;
  for (std::size_t b = 0; b < g.bands.size(); ++b) {
    const Band& band = g.bands[b];
    const double h = (band.upper_hz - band.lower_hz) / intervals[b];
    g.first.push_back(g.freq_hz.size());
    for (int i = 0; i <= intervals[b]; ++i) g.freq_hz.push_back(band.lower_hz + i * h);
  }
  return g;
}
}  // namespace

BandGrid MakeBandGrid(const BandOptions& o) {
  o.Validate();
  std::vector<Band> bands = ThirdOctaveBands(o.lo_hz, o.hi_hz);
  if (bands.empty()) {
    throw ValueError("hi_hz",
                     "expected a range holding the nominal centre of a third-octave band, got " +
                         FormatDouble(o.lo_hz) + " to " + FormatDouble(o.hi_hz) + " Hz");
  }
  const std::vector<int> intervals(bands.size(), o.points_per_band);
  return GridWith(std::move(bands), intervals);
}

BandGrid MakeResolvingBandGrid(const LinearSystem& s, const BandOptions& o, double v, const ModesResult& modes) {
  BandGrid uniform = MakeBandGrid(o);
  constexpr int kMaxIntervals = 16384;
  const auto [lo, hi] = std::minmax_element(s.input_distance_m.begin(), s.input_distance_m.end());
  const double spread = s.input_distance_m.empty() ? 0.0 : *hi - *lo;
  std::vector<int> intervals;
  for (const Band& b : uniform.bands) {
    const double width = b.upper_hz - b.lower_hz;
    double step = width / o.points_per_band;
    if (spread > 0) step = std::min(step, v / spread / 12);  // 12 nodes a period of the delays' ripple
    for (const Mode& m : modes.modes) {
      if (!m.oscillatory || !(m.damping_ratio > 0)) continue;
      const double half = m.damping_ratio * m.undamped_hz;  // the peak's half-width at half height
      if (b.upper_hz < m.undamped_hz - 20 * half || b.lower_hz > m.undamped_hz + 20 * half) continue;
      step = std::min(step, half / 4);
    }
    const double n = std::ceil(width / step);
    int k = n >= kMaxIntervals ? kMaxIntervals : static_cast<int>(n);
    k += k % 2;  // Simpson needs an even number
    intervals.push_back(std::max(k, o.points_per_band));
  }
  return GridWith(std::move(uniform.bands), intervals);
}

namespace {

// BandRms on |H|^2 as `norm(o, j)` gives it, for `rows` outputs.
template <class Norm>
BandRmsResult BandRmsWith(const LinearSystem& s, const BandGrid& grid, long rows, const Norm& norm,
                          const InputSpectrum& input, double v) {
  BandRmsResult r;
  r.speed_mps = v;
  r.bands = grid.bands;
  // Per node, shared by every output: (2 pi f)^4 S_u(f) times its composite-Simpson weight
  // (eq 2.63), so that an output costs one |H|^2 per node.
  std::vector<double> weighted(grid.freq_hz.size(), 0.0);
  std::vector<bool> band_covered(grid.bands.size(), true);
  for (std::size_t b = 0; b < grid.bands.size(); ++b) {
    const int p = grid.intervals[b];
    for (int i = 0; i <= p; ++i) {
      const std::size_t j = grid.first[b] + static_cast<std::size_t>(i);
      const double f = grid.freq_hz[j];
      const auto su = input.Temporal(f, v);
      if (!su) {
        band_covered[b] = false;
        break;
      }
      const double w2 = (kTwoPi * f) * (kTwoPi * f);
      const double weight = (i == 0 || i == p) ? 1 : (i % 2 ? 4 : 2);  // Simpson
      weighted[j] = weight * w2 * w2 * *su;
    }
  }
  for (int o = 0; o < rows; ++o) {
    OutputBands ob;
    ob.name = s.outputs[o].name;
    ob.unit = s.outputs[o].unit == "rad" ? "rad/s2" : "m/s2";
    double total = 0;
    bool all = true;
    for (std::size_t b = 0; b < grid.bands.size(); ++b) {
      const Band& band = grid.bands[b];
      const int p = grid.intervals[b];
      const double step = (band.upper_hz - band.lower_hz) / p;
      double sum = 0;
      if (band_covered[b]) {
        for (int i = 0; i <= p; ++i) {
          const std::size_t j = grid.first[b] + static_cast<std::size_t>(i);
          sum += norm(o, static_cast<long>(j)) * weighted[j];
        }
      }
      const double integral = sum * step / 3;
      ob.covered.push_back(band_covered[b]);
      ob.rms.push_back(band_covered[b] ? std::sqrt(integral) : std::nan(""));
      if (band_covered[b]) total += integral; else all = false;
    }
    ob.total_rms = all ? std::sqrt(total) : std::nan("");
    if (s.outputs[o].force_mass_kg > 0 && all) {
      ob.force_n = std::sqrt(2.0) * s.outputs[o].force_mass_kg * ob.total_rms;  // eq 4.24-4.25, 4.29
      if (s.outputs[o].wheel_load_n > 0) ob.force_ratio = *ob.force_n / s.outputs[o].wheel_load_n;
    }
    r.outputs.push_back(std::move(ob));
  }
  return r;
}

}  // namespace

BandRmsResult BandRms(const LinearSystem& s, const BandGrid& grid, const Eigen::MatrixXcd& h,
                      const InputSpectrum& input, double v) {
  return BandRmsWith(s, grid, h.rows(), [&](int o, long j) { return std::norm(h(o, j)); }, input, v);
}

BandRmsResult BandRmsOfNorms(const LinearSystem& s, const BandGrid& grid, const Eigen::MatrixXd& h_norm,
                             const InputSpectrum& input, double v) {
  return BandRmsWith(s, grid, h_norm.rows(), [&](int o, long j) { return h_norm(o, j); }, input, v);
}

Eigen::MatrixXd Norms(const Eigen::MatrixXcd& h) {
  Eigen::MatrixXd n(h.rows(), h.cols());
  for (long j = 0; j < h.cols(); ++j) {
    for (long o = 0; o < h.rows(); ++o) n(o, j) = std::norm(h(o, j));
  }
  return n;
}

namespace {

// N(B) and, above the clearance, g = delta / B and sqrt(1 - g^2), which its derivative (eq 5.14
// differentiated) uses again: one square root and one arcsine a trial B.
struct DescribingValue {
  double n = 0;            // N(B) [N/m]
  double g = 0, root = 0;  // 0 within the clearance
};
DescribingValue Describing(double b, double kgt, double kgf, double delta) {
  if (!(b > delta)) return {kgt, 0, 0};  // gamma >= 1: tread only (eq 5.13)
  const double g = delta / b;
  const double root = std::sqrt(1 - g * g);
  // eq 5.12 / 5.14 with erratum 8 (the tread stiffness kept).
  return {kgt + (kgf - kgt) * (1 - (2 / kPi) * (std::asin(g) + g * root)), g, root};
}

}  // namespace

double DescribingFunction(double b, double kgt, double kgf, double delta) {
  return Describing(b, kgt, kgf, delta).n;
}

void FlangeSolveOptions::Validate() const {
  if (max_iterations < 10 || max_iterations > 10000) {
    throw ValueError("max_iterations",
                     "expected [10, 10000] iterations, got " + std::to_string(max_iterations));
  }
  if (!(tolerance > 0 && tolerance < 1e-3)) {
    throw ValueError("tolerance",
                     "expected a relative tolerance in (0, 1e-3), got " + FormatDouble(tolerance));
  }
}

std::size_t FlangeFactors::bytes() const {
  const auto cells = static_cast<std::size_t>(t.size() + x0.size() + y.size() + out0.size() + out_y.size());
  return cells * sizeof(Complex) + freq_hz.size() * (sizeof(double) * 2 + sizeof(Complex) * 2 + sizeof(char));
}

namespace {

const FlangeContact& TheFlange(const LinearSystem& s) {
  if (s.flanges.size() != 1) {
    throw InputError(InputLocation{.field = "vehicle " + s.vehicle},
                     "the describing-function solve needs exactly one wheelset with flange contact");
  }
  return s.flanges[0];
}

}  // namespace

FlangeFactors FactorFlangeContact(const LinearSystem& s, const std::vector<double>& freqs, double v) {
  const FlangeContact& fc = TheFlange(s);
  const Eigen::MatrixXd l = DampingAt(s, v);
  const long nf = static_cast<long>(freqs.size());
  FlangeFactors r;
  r.speed_mps = v;
  r.freq_hz = freqs;
  r.t.resize(s.p(), nf);
  r.x0.resize(s.n(), nf);
  r.y.resize(s.n(), nf);
  Eigen::MatrixXd g, gu;
  OutputMatrices(s, g, gu);
  const Eigen::MatrixXcd gq = g.cast<Complex>(), gt = gu.cast<Complex>();
  r.out0.resize(gq.rows(), nf);
  r.out_y.resize(gq.rows(), nf);
  r.rel0.resize(freqs.size());
  r.gy.resize(freqs.size());
  r.rel0_abs.resize(freqs.size());
  r.singular.assign(freqs.size(), 0);
  const Eigen::VectorXcd gc = fc.g.cast<Complex>();
  Eigen::MatrixXcd a0(s.n(), s.n()), b0(s.n(), s.p());
  Eigen::PartialPivLU<Eigen::MatrixXcd> lu(s.n());
  RcondEstimate rcond(s.n());
  Eigen::VectorXcd t(s.p()), bt(s.n()), x0(s.n()), y(s.n());
  for (std::size_t k = 0; k < freqs.size(); ++k) {
    const double f = freqs[k], w = kTwoPi * f;
    const long col = static_cast<long>(k);
    DelaysInto(s, w, v, t);
    r.t.col(col) = t;
    // The flange adds dn = N(B) - K_gt on one wheelset: dn g g^T to A and dn g to the input's
    // column of B, a rank-one change. With A0 the tread-only matrix, x0 = A0^-1 B0 t and
    // y = A0^-1 g, Sherman-Morrison gives exactly
    //   q(dn) = x0 + dn y (t_in - g.x0) / (1 + dn g.y),   t_in - g.q(dn) = (t_in - g.x0) / (1 + dn g.y),
    // so each trial B costs a few complex operations instead of a factorisation, and A0's
    // factorisation serves every input at this speed.
    a0.real() = s.K - s.M * (w * w);
    a0.imag() = l * w;
    b0.real() = s.D - s.E * (w * w);
    b0.imag() = s.C * w;
    lu.compute(a0);
    if (!(rcond(a0, lu) > kSingularRcond)) {
      r.singular[k] = 1;
      continue;
    }
    bt.noalias() = b0 * t;
    x0 = lu.solve(bt);
    y = lu.solve(gc);
    r.x0.col(col) = x0;
    r.y.col(col) = y;
    r.out0.col(col).noalias() = gq * x0;
    r.out0.col(col).noalias() += gt * t;
    r.out_y.col(col).noalias() = gq * y;
    const Complex t_in = t(fc.input);
    r.rel0[k] = t_in - gc.dot(x0);  // dot conjugates its first: g is real
    r.gy[k] = gc.dot(y);
    r.rel0_abs[k] = std::abs(r.rel0[k]);
  }
  return r;
}

namespace {

// B at one node (eq 5.27): B = |T_i - g.H(B)| B_a: in closed form without contact, else
// bracketed from B = 0 and refined by Newton's method within the bracket.
// Fills pt's amplitude, stiffness, residual and iterations; returns dn = N(B) - K_gt.
double SolveFlangeNode(const LinearSystem& s, const FlangeContact& fc, const FlangeSolveOptions& o, double f,
                       Complex gy, double rel0_abs, FlangePoint& pt) {
  auto describing = [&](double b) {
    return Describing(b, fc.kg_tread, fc.kg_flange, fc.clearance_m);
  };
  // 1 + dn g.y, whose modulus divides |T_i - g.x0| (Sherman-Morrison), in real arithmetic: this
  // runs at every trial B. A(B) is singular where it vanishes: the response is unbounded there.
  struct Denominator {
    double re, im, abs;
  };
  auto denominator = [&](double dn) {
    const double re = 1 + dn * gy.real(), im = dn * gy.imag();
    const Denominator d{re, im, std::sqrt(re * re + im * im)};
    if (!(d.abs > 1e-12)) Singular(s, f);
    return d;
  };
  const double ba = pt.input_amplitude_m;
  // eq 5.27: B - |T_i - g.H(B)| B_a, from N(B) at that B.
  auto residual_from = [&](double b, double n) {
    return b - ba * (rel0_abs / denominator(n - fc.kg_tread).abs);
  };
  // Up to the clearance N(B) is the tread's stiffness (eq 5.13): dn = 0 and eq 5.27 is linear,
  // B = |T_i - g.x0| B_a. Where that B stays within the clearance it is the smallest root,
  // exactly, with no iteration.
  if (const double b_tread = ba * rel0_abs; b_tread <= fc.clearance_m) {
    pt.amplitude_m = b_tread;
    pt.stiffness_n_per_m = fc.kg_tread;
    pt.residual_m = std::abs(residual_from(b_tread, fc.kg_tread));
    pt.iterations = 0;
    return 0;
  }
  double lo = 0, hi = ba * (1 + rel0_abs / denominator(0).abs);
  double fhi = residual_from(hi, describing(hi).n);
  int grow = 0;
  while (fhi <= 0 && grow < 60) {
    lo = hi;
    hi *= 2;
    fhi = residual_from(hi, describing(hi).n);
    ++grow;
  }
  if (fhi <= 0) {
    throw ValueError(
        "input",
        "flange contact at " + std::to_string(f) +
            " Hz: no amplitude B satisfies B = |1 - h(B)| B_a (could not bracket the root)");
  }
  // Newton's method on the residual, kept inside the bracket [max(lo, clearance), hi] (the
  // residual is negative at the clearance: b_tread lies above it), from b_tread. Above the
  // clearance, with g = clearance / B,
  //   dn'(B) = (K_gf - K_gt) (4 / pi) g sqrt(1 - g^2) / B                  (eq 5.14 differentiated)
  //   d residual / dB = 1 + B_a |rel0| (re g.y_re + im g.y_im) dn'(B) / |1 + dn g.y|^3.
  const double kgd = fc.kg_flange - fc.kg_tread;
  auto residual_and_slope = [&](double x) {
    const DescribingValue dv = describing(x);
    const Denominator d = denominator(dv.n - fc.kg_tread);
    double slope = 1;
    if (x > fc.clearance_m) {
      const double dn_db = kgd * (4 / kPi) * dv.g * dv.root / x;
      slope += ba * rel0_abs * (d.re * gy.real() + d.im * gy.imag()) * dn_db / (d.abs * d.abs * d.abs);
    }
    return std::make_pair(x - ba * rel0_abs / d.abs, slope);
  };
  const double from = std::max(lo, fc.clearance_m);
  const int digits = static_cast<int>(std::ceil(-std::log2(o.tolerance))) + 1;
  boost::uintmax_t iters = static_cast<boost::uintmax_t>(o.max_iterations);
  double b = 0;
  try {
    b = boost::math::tools::newton_raphson_iterate(residual_and_slope, std::clamp(ba * rel0_abs, from, hi), from, hi,
                                                   digits, iters);
  } catch (const boost::math::evaluation_error& e) {  // the bracket lost its change of sign
    throw ValueError("input", "flange contact at " + std::to_string(f) +
                                  " Hz: the describing-function solve failed (" + e.what() + ")");
  }
  if (static_cast<int>(iters) >= o.max_iterations) {
    throw ValueError("input", "flange contact at " + std::to_string(f) +
                                  " Hz: the describing-function solve did not converge in " +
                                  std::to_string(o.max_iterations) + " iterations");
  }
  const double n = describing(b).n;
  pt.iterations = static_cast<int>(iters) + grow;
  pt.amplitude_m = b;
  pt.stiffness_n_per_m = n;
  pt.residual_m = std::abs(residual_from(b, n));
  return n - fc.kg_tread;
}

}  // namespace

FlangeResponse SolveFlangeContact(const LinearSystem& s, const FlangeFactors& fa, const InputSpectrum& alignment,
                                  const FlangeSolveOptions& o) {
  o.Validate();
  const FlangeContact& fc = TheFlange(s);
  const std::vector<double>& freqs = fa.freq_hz;
  const double v = fa.speed_mps;
  FlangeResponse r;
  r.dofs.resize(s.n(), static_cast<long>(freqs.size()));
  r.outputs.resize(static_cast<long>(s.outputs.size()), static_cast<long>(freqs.size()));
  r.points.reserve(freqs.size());
  for (std::size_t k = 0; k < freqs.size(); ++k) {
    const double f = freqs[k];
    const long col = static_cast<long>(k);
    FlangePoint pt;
    pt.freq_hz = f;
    pt.input_amplitude_m = std::sqrt(2 * alignment.TailVariance(f / v));  // eq 5.22-5.24
    if (fa.singular[k]) Singular(s, f);
    const double dn = SolveFlangeNode(s, fc, o, f, fa.gy[k], fa.rel0_abs[k], pt);
    const Complex c =
        dn * fa.rel0[k] / (1.0 + dn * fa.gy[k]);  // q(dn) = x0 + c y (Sherman-Morrison)
    pt.contact = pt.amplitude_m > fc.clearance_m;
    if (!(pt.residual_m <= 1e-6 * std::max(pt.input_amplitude_m, 1e-12))) {
      throw ValueError("input", "flange contact at " + std::to_string(f) + " Hz: residual " +
                                    std::to_string(pt.residual_m) + " m is above the tolerance");
    }
    r.dofs.col(col) = fa.x0.col(col) + c * fa.y.col(col);
    r.outputs.col(col) = fa.out0.col(col) + c * fa.out_y.col(col);
    r.max_residual_m = std::max(r.max_residual_m, pt.residual_m);
    r.max_iterations = std::max(r.max_iterations, pt.iterations);
    r.points.push_back(pt);
  }
  return r;
}

FlangeResponse SolveFlangeContact(const LinearSystem& s, const std::vector<double>& freqs, double v,
                                  const InputSpectrum& alignment, const FlangeSolveOptions& o) {
  o.Validate();
  return SolveFlangeContact(s, FactorFlangeContact(s, freqs, v), alignment, o);
}

namespace {
Eigen::MatrixXd StateMatrix(const LinearSystem& s, const Eigen::MatrixXd& l) {
  const int n = s.n();
  // M is diagonal unless an inertance couples DOFs; it is symmetric positive definite.
  const Eigen::MatrixXd minv = s.M.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -minv * s.K;
  a.bottomRightCorner(n, n) = -minv * l;
  return a;
}
}  // namespace

std::optional<double> GrowingModeHz(const ModesResult& m) {
  const Mode* lowest = nullptr;
  for (const Mode& x : m.modes) {
    // A growth rate above round-off of the eigenvalue's size.
    if (x.eigenvalue.real() > 1e-9 * std::abs(x.eigenvalue) && (lowest == nullptr || x.undamped_hz < lowest->undamped_hz)) {
      lowest = &x;
    }
  }
  if (lowest == nullptr) return std::nullopt;
  return lowest->oscillatory ? lowest->damped_hz : 0.0;
}

ModesResult ComputeModes(const LinearSystem& s, std::optional<double> v) {
  const int n = s.n();
  const Eigen::MatrixXd l = DampingAt(s, v);
  Eigen::EigenSolver<Eigen::MatrixXd> es(StateMatrix(s, l));
  if (es.info() != Eigen::Success) {
    throw InputError(InputLocation{.field = "vehicle " + s.vehicle},
                     "the eigenvalue solver did not converge on this model: its masses, stiffnesses or "
                     "dampings span too many orders of magnitude to trust its modes");
  }
  ModesResult r;
  if (s.SpeedDependent()) r.speed_mps = v;
  const double knorm = std::max(s.K.norm(), 1e-300);
  const double mnorm = s.M.norm(), lnorm = l.norm();
  double max_backward_error = 0;
  std::vector<Mode> real_modes;
  for (int i = 0; i < 2 * n; ++i) {
    const Complex lam = es.eigenvalues()(i);
    const Eigen::VectorXcd phi = es.eigenvectors().col(i).head(n);
    const Eigen::MatrixXcd q = lam * lam * s.M.cast<Complex>() + lam * l.cast<Complex>() + s.K.cast<Complex>();
    r.max_residual = std::max(r.max_residual, (q * phi).norm() / (knorm * phi.norm()));
    // The backward error of the pair (Tisseur, "Backward error and condition of polynomial
    // eigenvalue problems", 2000): the relative change of M, L, K that makes it exact.
    const double scale = std::norm(lam) * mnorm + std::abs(lam) * lnorm + s.K.norm();
    max_backward_error = std::max(max_backward_error, (q * phi).norm() / (scale * phi.norm()));
    const bool osc = std::abs(lam.imag()) > 1e-9 * std::abs(lam);
    if (osc && lam.imag() < 0) continue;
    Mode m;
    m.eigenvalue = lam;
    m.oscillatory = osc;
    m.undamped_hz = std::abs(lam) / kTwoPi;
    m.damped_hz = osc ? lam.imag() / kTwoPi : 0;
    m.damping_ratio = std::abs(lam) > 0 ? -lam.real() / std::abs(lam) : 0;
    double total = 0;
    for (int d = 0; d < n; ++d) total += s.M(d, d) * std::norm(phi(d));
    for (int d = 0; d < n; ++d) {
      m.shares.push_back(total > 0 ? s.M(d, d) * std::norm(phi(d)) / total : 0);
      if (m.shares.back() > m.dominant_share) {
        m.dominant_share = m.shares.back();
        m.dominant_dof = s.dofs[d].name;
      }
    }
    (osc ? r.modes : real_modes).push_back(m);
  }
  // A backward error far above round-off (1e-16 here) means the eigenvectors solve no model
  // near this one: a number from them cannot be trusted, so none is given.
  constexpr double kMaxBackwardError = 1e-6;
  if (!(max_backward_error <= kMaxBackwardError)) {
    throw InputError(InputLocation{.field = "vehicle " + s.vehicle},
                     "the modes of this model cannot be trusted: the relative residual (backward error) of its "
                     "eigen-solution is " + FormatDouble(max_backward_error) + ", expected at most " +
                         FormatDouble(kMaxBackwardError) +
                         "; its masses, stiffnesses and dampings span too many orders of magnitude");
  }
  std::sort(r.modes.begin(), r.modes.end(), [](const Mode& a, const Mode& b) { return a.damped_hz < b.damped_hz; });
  // Overdamped: pair the two real roots dominated by the same DOF into one mode with
  // omega_n = sqrt(l1 l2), zeta = -(l1 + l2) / (2 omega_n) >= 1.
  std::map<std::string, std::vector<Mode>> by_dof;
  for (const Mode& m : real_modes) by_dof[m.dominant_dof].push_back(m);
  std::vector<Mode> paired;
  for (auto& [dof, ms] : by_dof) {
    if (ms.size() == 2 && ms[0].eigenvalue.real() < 0 && ms[1].eigenvalue.real() < 0) {
      Mode m = ms[0];
      const double l1 = ms[0].eigenvalue.real(), l2 = ms[1].eigenvalue.real();
      const double wn = std::sqrt(l1 * l2);
      m.undamped_hz = wn / kTwoPi;
      m.damping_ratio = -(l1 + l2) / (2 * wn);
      for (std::size_t d = 0; d < m.shares.size(); ++d) m.shares[d] = 0.5 * (ms[0].shares[d] + ms[1].shares[d]);
      paired.push_back(m);
    } else {
      for (const Mode& m : ms) paired.push_back(m);
    }
  }
  std::sort(paired.begin(), paired.end(), [](const Mode& a, const Mode& b) { return a.undamped_hz < b.undamped_hz; });
  r.modes.insert(r.modes.end(), paired.begin(), paired.end());
  return r;
}

void CriticalSpeedOptions::Validate() const {
  if (!(v_min_mps > 0))
    throw ValueError("v_min_mps", "expected a speed > 0 m/s, got " + FormatDouble(v_min_mps));
  if (!(v_max_mps > v_min_mps)) {
    throw ValueError("v_max_mps", "expected a speed above the start of the scan (" +
                                      FormatDouble(v_min_mps) + " m/s), got " +
                                      FormatDouble(v_max_mps) + " m/s");
  }
  if (scan_points < 10)
    throw ValueError("scan_points",
                     "expected at least 10 points, got " + std::to_string(scan_points));
  if (!(tolerance_mps > 0)) {
    throw ValueError("tolerance_mps",
                     "expected a tolerance > 0 m/s, got " + FormatDouble(tolerance_mps));
  }
}

CriticalSpeedResult CriticalSpeed(const LinearSystem& s, const CriticalSpeedOptions& o) {
  o.Validate();
  auto worst = [&](double v, double* freq) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(StateMatrix(s, DampingAt(s, v)), false);
    double best = -1e300;
    for (int i = 0; i < es.eigenvalues().size(); ++i) {
      const Complex lam = es.eigenvalues()(i);
      if (lam.real() > best) {
        best = lam.real();
        if (freq) *freq = std::abs(lam.imag()) / kTwoPi;
      }
    }
    return best;
  };
  CriticalSpeedResult r;
  r.v_max_mps = o.v_max_mps;
  if (worst(o.v_min_mps, nullptr) > 0) {
    throw InputError(InputLocation{.field = "vehicle " + s.vehicle},
                     "unstable already at the lowest speed scanned (" + std::to_string(o.v_min_mps) + " m/s)");
  }
  const double ratio = std::pow(o.v_max_mps / o.v_min_mps, 1.0 / (o.scan_points - 1));
  double prev = o.v_min_mps;
  for (int i = 1; i < o.scan_points; ++i) {
    const double v = o.v_min_mps * std::pow(ratio, i);
    if (worst(v, nullptr) > 0) {
      double lo = prev, hi = v;
      while (hi - lo > o.tolerance_mps && r.iterations < 200) {
        const double mid = 0.5 * (lo + hi);
        (worst(mid, nullptr) > 0 ? hi : lo) = mid;
        ++r.iterations;
      }
      r.found = true;
      r.speed_mps = 0.5 * (lo + hi);
      r.bracket_mps = hi - lo;
      worst(hi, &r.freq_hz);
      return r;
    }
    prev = v;
  }
  r.speed_mps = o.v_max_mps;
  return r;
}

void StepOptions::Validate() const {
  // A step of 1000 mm in one rail is a vertical-profile step of 0.5 m (eq 2.1).
  if (!(std::abs(height_m) > 0) || std::abs(height_m) > 0.5) {
    throw ValueError("height_m", "expected a step up (> 0) or down (< 0) of at most 0.5 m, got " +
                                     FormatDouble(height_m) + " m");
  }
  CheckModelSpeed("speed_mps", speed_mps);
  if (!(duration_s > 0) || duration_s > 600) {
    throw ValueError("duration_s",
                     "expected a duration in (0, 600] s, got " + FormatDouble(duration_s));
  }
  if (!(dt_s > 0) || duration_s / dt_s > 1e7) {
    throw ValueError("dt_s", "expected a step > 0 s with at most 1e7 steps in " +
                                 FormatDouble(duration_s) + " s, got " + FormatDouble(dt_s));
  }
}

StepResponse ComputeStepResponse(const LinearSystem& s, const StepOptions& o) {
  o.Validate();
  const int n = s.n(), p = s.p();
  const Eigen::MatrixXd l = DampingAt(s, o.speed_mps);
  // M is diagonal unless an inertance couples DOFs; it is symmetric positive definite.
  const Eigen::MatrixXd minv = s.M.ldlt().solve(Eigen::MatrixXd::Identity(n, n));
  // An inertance on an input (E) makes the step's acceleration a doublet: integrate
  // z = q - P u with P = M^-1 E instead, for which M z'' + L z' + K z = C' u' + D' u with
  // C' = C - L P and D' = D - K P (no s^2 term); q = z + P u jumps with the step.
  const Eigen::MatrixXd pe = minv * s.E;
  const Eigen::MatrixXd cz = s.C - l * pe, dz = s.D - s.K * pe;
  const Eigen::MatrixXd mc = minv * cz;
  Eigen::MatrixXd g, gu;
  OutputMatrices(s, g, gu);
  std::vector<double> events;
  for (int i = 0; i < p; ++i) {
    const double te = s.input_distance_m[i] / o.speed_mps;
    if (te < o.duration_s) events.push_back(te);
  }
  events.push_back(o.duration_s);
  std::sort(events.begin(), events.end());
  auto u_at = [&](double t) {  // right-continuous: the value just after t
    Eigen::VectorXd u(p);
    for (int i = 0; i < p; ++i) u(i) = t >= s.input_distance_m[i] / o.speed_mps - 1e-15 ? o.height_m : 0.0;
    return u;
  };
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n), w = Eigen::VectorXd::Zero(n);
  StepResponse r;
  std::vector<Eigen::VectorXd> ys, vs, as;
  auto record = [&](double t, const Eigen::VectorXd& u) {
    const Eigen::VectorXd qd = w + mc * u;  // z' = q' between the steps
    const Eigen::VectorXd qdd = minv * (-(l * qd) - s.K * q + dz * u);
    r.t_s.push_back(t);
    ys.push_back(g * (q + pe * u) + gu * u);
    vs.push_back(g * qd);
    as.push_back(g * qdd);
  };
  double t = 0;
  record(0, u_at(0));
  for (double te : events) {
    if (te <= t) continue;
    const Eigen::VectorXd u = u_at(t);  // constant on (t, te)
    const Eigen::VectorXd cu = mc * u, du = dz * u;
    auto rhs = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& ww, Eigen::VectorXd& dq, Eigen::VectorXd& dw) {
      dq = ww + cu;
      dw = minv * (-(l * dq) - s.K * qq + du);
    };
    const long steps = std::max<long>(1, static_cast<long>(std::ceil((te - t) / o.dt_s - 1e-9)));
    const double h = (te - t) / static_cast<double>(steps);
    Eigen::VectorXd k1q, k1w, k2q, k2w, k3q, k3w, k4q, k4w;
    const double t0 = t;
    for (long k = 0; k < steps; ++k) {
      rhs(q, w, k1q, k1w);
      rhs(q + 0.5 * h * k1q, w + 0.5 * h * k1w, k2q, k2w);
      rhs(q + 0.5 * h * k2q, w + 0.5 * h * k2w, k3q, k3w);
      rhs(q + h * k3q, w + h * k3w, k4q, k4w);
      q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
      w += h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
      ++r.steps;
      const double tk = (k + 1 == steps) ? te : t0 + static_cast<double>(k + 1) * h;
      record(tk, k + 1 == steps ? u_at(tk) : u);
    }
    t = te;
  }
  const long nt = static_cast<long>(r.t_s.size());
  const long m = static_cast<long>(s.outputs.size());
  r.outputs.resize(m, nt);
  r.output_velocity.resize(m, nt);
  r.output_acceleration.resize(m, nt);
  for (long k = 0; k < nt; ++k) {
    r.outputs.col(k) = ys[k];
    r.output_velocity.col(k) = vs[k];
    r.output_acceleration.col(k) = as[k];
  }
  r.q_final = q + pe * u_at(o.duration_s);
  r.q_static = s.K.fullPivLu().solve(s.D * Eigen::VectorXd::Constant(p, o.height_m));
  return r;
}

}  // namespace trackride::vehicle_response
