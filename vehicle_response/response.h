// Frequency response, response spectra, band rms, wheel-rail forces, modes, critical speed,
// flange contact by describing function, and step response of a LinearSystem (vehicle.h).
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/physical_ranges.h"
#include "vehicle_response/spectra.h"
#include "vehicle_response/vehicle.h"

namespace trackride::vehicle_response {

using Complex = std::complex<double>;

// Errors of this library name the quantity, as the field or argument it was given in
// ("speed_mps", "f_max_hz"; the track input spectrum as "input"), and the value (ValueError);
// a command names its own options instead (WithOptionNames).

// ValueError naming `quantity` unless `speed_mps` is in the models' speed range (kModelSpeed_mph).
void CheckModelSpeed(const std::string& quantity, double speed_mps);

// The frequency grid of transfer functions and spectra: f_min, f_min + step, ... <= f_max [Hz].
struct FrequencyGridOptions {
  double f_min_hz = 0.1;
  double f_max_hz = 20.0;
  double step_hz = 0.1;
  void Validate() const;  // 0 < f_min < f_max <= 1000, 0 < step, at most 1e6 points; ValueError
  std::vector<double> Frequencies() const;
};

// The reciprocal condition number in the 1-norm, 1 / (||A||_1 ||A^-1||_1), of a matrix A from
// its LU factors, with ||A^-1||_1 estimated by Hager's method as refined by Higham (N. J. Higham,
// "FORTRAN codes for estimating the one-norm of a real or complex matrix", ACM TOMS 14, 1988,
// algorithms 4.1 and 5.1). It takes the steps of Eigen's PartialPivLU::rcond(), so it gives
// the same numbers, but keeps its vectors between calls: the sweeps estimate it for a matrix
// per frequency and speed, and the temporaries of rcond() cost about as much as its solves.
class RcondEstimate {
 public:
  explicit RcondEstimate(long n) : v_(n), w_(n), sign_(n) {}
  // `lu` holds the factors of `a` (square; of another size than n, the vectors are resized).
  double operator()(const Eigen::MatrixXcd& a, const Eigen::PartialPivLU<Eigen::MatrixXcd>& lu);

 private:
  Eigen::VectorXcd v_, w_, sign_;
};

// A(omega) = K - M omega^2 + j omega L factored once per frequency (eq 2.36-2.38), kept as
// X_D = A^-1 D and X_C = A^-1 C, so that for any speed V
//   H(f, V) = (X_D + j omega X_C) T(f, V),  T_i = exp(-j omega l_i / V),
// costs a matrix-vector product instead of a factorisation. In the vertical models A does not
// depend on V; a model with creep (L1 != 0) is factored for one speed only (creep_speed_mps).
class ResponseCache {
 public:
  // Throws InputError (field "vehicle") if A(omega) is singular at a grid frequency.
  ResponseCache(const LinearSystem& s, std::vector<double> freq_hz,
                std::optional<double> creep_speed_mps = std::nullopt,
                const Eigen::MatrixXd* extra_k = nullptr, const Eigen::MatrixXd* extra_d = nullptr);

  // Transfer functions from u at the leading input: DOFs (n x nf) and outputs (n_out x nf).
  Eigen::MatrixXcd Dofs(double speed_mps) const;
  Eigen::MatrixXcd Outputs(double speed_mps) const;
  const std::vector<double>& freq_hz() const { return freq_hz_; }
  const LinearSystem& system() const { return *s_; }
  // Smallest reciprocal condition estimate of A over the grid (quality of the solves).
  double min_rcond() const { return min_rcond_; }

 private:
  const LinearSystem* s_;
  std::vector<double> freq_hz_;
  std::optional<double> creep_speed_;
  // Per frequency k, columns [k p, (k+1) p): X_D + j omega X_C (n x p) and G X + G_u (n_out x p),
  // stored contiguously so that the per-speed loop streams through memory.
  Eigen::MatrixXcd x_, out_x_;
  void Combine(const Eigen::MatrixXcd& x, double v, Eigen::MatrixXcd& h) const;
  double min_rcond_ = 1;
};

// Reference path for the benchmark and tests: builds and solves the full system A q = B u at
// one frequency and speed (eq 2.38) without any reuse. Returns the DOF transfer functions (n).
Eigen::VectorXcd SolveDirect(const LinearSystem& s, double freq_hz, double speed_mps);

struct ModesResult;

// Band-integration nodes: each band [lower, upper] split into `points_per_band` equal
// intervals (composite Simpson), nodes stored band after band.
struct BandOptions {
  double lo_hz = 1.0;   // nominal centre of the first band
  double hi_hz = 20.0;  // nominal centre of the last band
  int points_per_band = 64;  // even, >= 8
  void Validate() const;
};
struct BandGrid {
  std::vector<Band> bands;
  std::vector<int> intervals;       // per band: an even number of Simpson intervals
  std::vector<std::size_t> first;   // per band: the index of its first node in freq_hz
  std::vector<double> freq_hz;      // band after band, intervals[b] + 1 nodes each
};
// points_per_band intervals in every band.
BandGrid MakeBandGrid(const BandOptions& o);
// A grid that resolves what |H|^2 does inside each band at speed V, with at least
// o.points_per_band intervals per band: the ripple of the wheel delays, whose period in f is
// V / (spread of the inputs' positions), gets 12 nodes a period; a mode of damping ratio z at
// f_n, whose |H|^2 peak is about z f_n wide either side, gets nodes z f_n / 4 apart over
// f_n +- 20 z f_n. At most 16384 intervals a band. `modes`: the system's modes at V.
BandGrid MakeResolvingBandGrid(const LinearSystem& s, const BandOptions& o, double speed_mps, const ModesResult& modes);

struct OutputBands {
  std::string name;
  std::string unit;             // of the rms acceleration: "m/s2" or "rad/s2"
  std::vector<double> rms;      // per band: sqrt(integral of S_qdd over the band edges) (eq 4.1)
  std::vector<bool> covered;    // false where the input spectrum does not cover the band
  double total_rms = 0;         // over all bands together (NaN if any band is not covered)
  // Derailment forces (eq 4.24-4.25, 4.29): sqrt(2) m a_rms over all bands, and / P.
  std::optional<double> force_n, force_ratio;
};
struct BandRmsResult {
  double speed_mps = 0;
  std::vector<Band> bands;
  std::vector<OutputBands> outputs;
  // Flange contact (lateral models with flange): per band node, worst residual and iterations.
  std::optional<double> df_max_residual;
  int df_max_iterations = 0;
};

// Band rms of every output's acceleration (S_qdd = omega^4 |H|^2 S_u, eq 2.63) at one speed.
// `h` are the output transfer functions at grid.freq_hz (n_out x nodes).
BandRmsResult BandRms(const LinearSystem& s, const BandGrid& grid, const Eigen::MatrixXcd& h,
                      const InputSpectrum& input, double speed_mps);
// The same from |H|^2 (h_norm = Norms(h)): the same bits, half the memory of h to keep.
BandRmsResult BandRmsOfNorms(const LinearSystem& s, const BandGrid& grid, const Eigen::MatrixXd& h_norm,
                             const InputSpectrum& input, double speed_mps);
// |H|^2 element by element as BandRms takes it (std::norm).
Eigen::MatrixXd Norms(const Eigen::MatrixXcd& h);

// ---- flange contact (eq 5.5-5.15 with erratum 8; eq 5.24-5.27) ----
// N(B) = K_gt for gamma = delta/B >= 1, else K_gt + (K_gf - K_gt)[1 - (2/pi)(asin g + g sqrt(1-g^2))].
double DescribingFunction(double b_m, double kg_tread, double kg_flange, double clearance_m);

struct FlangeSolveOptions {
  int max_iterations = 200;
  double tolerance = 1e-12;  // relative, on B
  void Validate() const;
};
struct FlangePoint {
  double freq_hz = 0;
  double input_amplitude_m = 0;  // B_a = sqrt(2 * integral_{f/V}^inf S dOmega) (eq 5.22-5.24)
  double amplitude_m = 0;        // B solving B = |T_i - h_w(B)| B_a (eq 5.27)
  double stiffness_n_per_m = 0;  // N(B)
  double residual_m = 0;         // |B - |T_i - h_w| B_a|
  int iterations = 0;
  bool contact = false;          // B > delta
};
struct FlangeResponse {
  std::vector<FlangePoint> points;
  Eigen::MatrixXcd dofs, outputs;  // transfer functions with N(B) at each frequency
  double max_residual_m = 0;
  int max_iterations = 0;
};
// The part of the describing-function solve that does not depend on the input (eq 5.24-5.27
// with the tread only): per frequency node the delays t, x0 = A0^-1 B0 t, y = A0^-1 g and the
// scalars the root solve reads, so that a speed's nodes are factored once for every input.
struct FlangeFactors {
  double speed_mps = 0;
  std::vector<double> freq_hz;
  Eigen::MatrixXcd t;   // p x nodes: T_i = exp(-j omega l_i / V)
  Eigen::MatrixXcd x0;  // n x nodes
  Eigen::MatrixXcd y;   // n x nodes
  // The outputs are linear in the DOFs: with q(dn) = x0 + c y, outputs = out0 + c out_y, where
  // out0 = G x0 + G_u t and out_y = G y (m x nodes), so that an input costs m products a node.
  Eigen::MatrixXcd out0, out_y;
  std::vector<Complex> rel0, gy;  // per node: t_in - g.x0 and g.y
  std::vector<double> rel0_abs;   // |rel0|
  // Per node: A0 singular to working precision there (its LU's rcond); the solve throws on
  // reaching that node, so an input's error is the one the node-by-node solve gives.
  std::vector<char> singular;
  std::size_t bytes() const;  // heap held, for the model store's bound
};
// Throws InputError (field "vehicle ...") unless the model has exactly one flange-contact wheelset.
FlangeFactors FactorFlangeContact(const LinearSystem& s, const std::vector<double>& freq_hz, double speed_mps);

// Solves the describing function together with the response at each frequency for a model
// with exactly one flange-contact wheelset: where the tread-only amplitude stays within the
// clearance it is the root, exactly; otherwise the root above the clearance is bracketed and
// refined by Newton's method inside the bracket.
// Throws InputError (field "input") if a root cannot be bracketed or met within tolerance.
FlangeResponse SolveFlangeContact(const LinearSystem& s, const std::vector<double>& freq_hz,
                                  double speed_mps, const InputSpectrum& alignment,
                                  const FlangeSolveOptions& o = {});
// The same on factors of `s` (FactorFlangeContact): the same arithmetic, the same bits.
FlangeResponse SolveFlangeContact(const LinearSystem& s, const FlangeFactors& factors,
                                  const InputSpectrum& alignment, const FlangeSolveOptions& o = {});

// ---- modes (eq 5.40-5.46) ----
struct Mode {
  Complex eigenvalue;
  bool oscillatory = false;     // complex pair (reported once, Im > 0)
  double undamped_hz = 0;       // |lambda| / 2 pi
  double damped_hz = 0;         // Im(lambda) / 2 pi (0 if not oscillatory)
  double damping_ratio = 0;     // -Re(lambda) / |lambda|
  std::string dominant_dof;     // DOF with the largest share of the mode's kinetic energy
  double dominant_share = 0;    // that share (0..1)
  std::vector<double> shares;   // per DOF
};
struct ModesResult {
  std::vector<Mode> modes;      // oscillatory first by frequency, then real ones
  std::optional<double> speed_mps;  // for models with creep
  double max_residual = 0;      // max ||(l^2 M + l L + K) phi|| / (||K|| ||phi||)
};
// Eigenvalues of [[0, I], [-M^-1 K, -M^-1 L]]. Models with creep need speed_mps.
ModesResult ComputeModes(const LinearSystem& s, std::optional<double> speed_mps = std::nullopt);

// The frequency [Hz] of a mode that grows (Re lambda > 0: the model is unstable, e.g. a wheelset
// hunting above its critical speed, §5.4), the lowest if several; nullopt if none grows.
std::optional<double> GrowingModeHz(const ModesResult& m);

struct CriticalSpeedOptions {
  double v_min_mps = 0.5;
  double v_max_mps = MphToMps(kCriticalSpeedScanTop_mph);
  int scan_points = 400;       // geometric scan before bisection
  double tolerance_mps = 1e-6;
  void Validate() const;
};
struct CriticalSpeedResult {
  bool found = false;           // false: stable over the whole scan (speed is then v_max)
  double speed_mps = 0;
  double freq_hz = 0;           // of the mode that goes unstable
  double bracket_mps = 0;       // final bracket width
  int iterations = 0;
  double v_max_mps = 0;
};
CriticalSpeedResult CriticalSpeed(const LinearSystem& s, const CriticalSpeedOptions& o = {});

// ---- step response (thesis §8.3-8.4; RK4 on the state space) ----
struct StepOptions {
  double height_m = 0.006;    // of the vertical-profile input u (a step h in one rail gives h/2)
  double speed_mps = 5.8;
  double duration_s = 3.0;
  double dt_s = 1e-4;
  void Validate() const;
};
struct StepResponse {
  std::vector<double> t_s;
  Eigen::MatrixXd outputs, output_velocity, output_acceleration;  // n_out x nt
  Eigen::VectorXd q_final, q_static;  // last state and K^-1 D u_final
  int steps = 0;
};
// Integrates M q'' + L q' + K q = E u'' + C u' + D u with u_i(t) = h H(t - l_i/V) by classical
// RK4 on x = (z, w), z = q - M^-1 E u, w = z' - M^-1 C' u (C' = C - L M^-1 E), which carries the
// inertance and damper impulses of the step exactly; the grid is split at every wheel's step
// time so no RK4 stage straddles a discontinuity.
StepResponse ComputeStepResponse(const LinearSystem& s, const StepOptions& o);

}  // namespace trackride::vehicle_response
