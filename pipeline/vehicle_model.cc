#include "pipeline/vehicle_model.h"

#include <cmath>

#include "core/error.h"

namespace trackride::pipeline {

namespace vr = vehicle_response;

// A(omega) this close to singular (LU's reciprocal condition estimate) gives transfer functions
// with no correct digits; such a model is refused rather than its numbers printed.
constexpr double kMinRcond = 1e-13;

vr::InputSpectrum ToInputSpectrum(const speeds::TrackInput& t) {
  const std::string q(QuantityName(t.quantity));
  if (t.law == RoughnessLaw::kBroken) return vr::InputSpectrum::Broken(q, t.a, t.break_cpm.value_or(0));
  return vr::InputSpectrum::PowerLaw(q, t.a, t.n);
}

VehicleResponseModel::VehicleResponseModel(vr::Vehicle v, const vr::BandOptions& bands, double min_speed_mps,
                                           std::size_t memo_budget_bytes)
    : vehicle_(std::move(v)), system_(vr::Assemble(vehicle_)), band_options_(bands),
      matrix_budget_{.limit = memo_budget_bytes - memo_budget_bytes / 4}, rms_budget_{.limit = memo_budget_bytes / 4} {
  const auto q = ParseQuantity(vehicle_.input_quantity);
  if (!q) throw InputError({.file = vehicle_.file, .field = "input_quantity"}, "unknown quantity");
  quantity_ = *q;
  for (const vr::Band& b : vr::MakeBandGrid(bands).bands) {
    bands_.push_back({.nominal_hz = b.nominal_hz, .centre_hz = b.centre_hz});
  }
  for (const vr::OutputRow& o : system_.outputs) names_.push_back(o.name);
  if (system_.SpeedDependent()) return;  // grids per speed
  const vr::ModesResult modes = vr::ComputeModes(system_);
  if (const auto f = vr::GrowingModeHz(modes)) {
    throw InputError({.file = vehicle_.file, .field = "vehicle"},
                     "the model is unstable at every speed (a mode at " + FormatDouble(*f) + " Hz grows)");
  }
  // The slowest speed searched has the densest ripple of the wheel delays.
  fixed_ = std::make_shared<const SpeedGrid>(
      SpeedGrid{vr::MakeResolvingBandGrid(system_, bands, min_speed_mps, modes), std::nullopt});
  if (system_.flanges.empty()) {
    cache_.emplace(system_, fixed_->grid.freq_hz);
    if (!(cache_->min_rcond() > kMinRcond)) {
      throw InputError({.file = vehicle_.file, .field = "vehicle"},
                       "the model's dynamic matrix is singular to working precision at a band frequency (rcond " +
                           FormatDouble(cache_->min_rcond()) + "): its response cannot be trusted");
    }
  }
}

namespace {

// The heap a memo's value holds, for its budget.
std::size_t BytesOf(const Eigen::MatrixXd& m) { return static_cast<std::size_t>(m.size()) * sizeof(double); }
template <class T>
auto BytesOf(const T& x) -> decltype(x.bytes()) { return x.bytes(); }
std::size_t BytesOf(const speeds::ModelResponse& r) {
  std::size_t n = r.outputs.size() * sizeof(speeds::OutputRms);
  for (const speeds::OutputRms& o : r.outputs) n += o.band_rms.size() * sizeof(double);
  return n;
}

// Band rms as the search reads it, not yet checked.
speeds::ModelResponse SearchView(const vr::BandRmsResult& r) {
  speeds::ModelResponse out;
  out.outputs.reserve(r.outputs.size());
  for (const vr::OutputBands& o : r.outputs) out.outputs.push_back({.band_rms = o.rms, .total_rms = o.total_rms});
  return out;
}

}  // namespace

std::size_t VehicleResponseModel::memo_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return matrix_budget_.used + rms_budget_.used;
}

template <class K, class T, class Compute>
std::shared_ptr<const T> VehicleResponseModel::Memo(KeyedMemo<K, T>& memo, Budget& budget, const K& v,
                                                    const Compute& compute) const {
  std::promise<std::shared_ptr<const T>> promise;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto it = memo.find(v);
    if (it != memo.end()) {
      const std::shared_future<std::shared_ptr<const T>> value = it->second.value;
      lock.unlock();
      return value.get();  // kept, or being computed by another thread: waits for it
    }
    memo.emplace(v, MemoEntry<T>{.value = promise.get_future().share(), .bytes = 0});
  }
  std::shared_ptr<const T> x;
  try {
    x = compute();
  } catch (...) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      memo.erase(v);
    }
    promise.set_exception(std::current_exception());
    throw;
  }
  promise.set_value(x);
  const std::size_t bytes = BytesOf(*x);
  std::lock_guard<std::mutex> lock(mutex_);
  if (budget.used + bytes > budget.limit) {
    memo.erase(v);  // full: computed, not kept (the same bits either way)
  } else {
    budget.used += bytes;
    memo.at(v).bytes = bytes;
  }
  return x;
}

std::shared_ptr<const VehicleResponseModel::SpeedGrid> VehicleResponseModel::GridAt(double v) const {
  if (fixed_) return fixed_;
  return Memo(grids_, matrix_budget_, v, [&] {
    const vr::ModesResult modes = vr::ComputeModes(system_, v);
    return std::make_shared<const SpeedGrid>(
        SpeedGrid{vr::MakeResolvingBandGrid(system_, band_options_, v, modes), vr::GrowingModeHz(modes)});
  });
}

std::shared_ptr<const Eigen::MatrixXd> VehicleResponseModel::TransferAt(double v, const vr::BandGrid& grid) const {
  return Memo(transfer_, matrix_budget_, v, [&] {
    if (cache_) return std::make_shared<const Eigen::MatrixXd>(vr::Norms(cache_->Outputs(v)));
    // A model with creep: A(omega) depends on V, factored at this speed for every input.
    const vr::ResponseCache at_speed(system_, grid.freq_hz, v);
    if (!(at_speed.min_rcond() > kMinRcond)) {
      throw InputError({.file = vehicle_.file, .field = "vehicle"},
                       "the model's dynamic matrix is singular to working precision at " + FormatDouble(v) +
                           " m/s: its response cannot be trusted");
    }
    return std::make_shared<const Eigen::MatrixXd>(vr::Norms(at_speed.Outputs(v)));
  });
}

std::shared_ptr<const vr::FlangeFactors> VehicleResponseModel::FlangeAt(double v, const vr::BandGrid& grid) const {
  return Memo(flange_, matrix_budget_, v, [&] {
    return std::make_shared<const vr::FlangeFactors>(vr::FactorFlangeContact(system_, grid.freq_hz, v));
  });
}

speeds::ModelResponse VehicleResponseModel::Evaluate(double v, const speeds::TrackInput& t) const {
  if (t.quantity != quantity_) throw std::logic_error("vehicle " + vehicle_.name + " driven by the wrong quantity");
  const std::shared_ptr<const SpeedGrid> g = GridAt(v);
  if (g->unstable_hz) return {.outputs = {}, .unstable_hz = g->unstable_hz};
  const vr::InputSpectrum input = ToInputSpectrum(t);
  if (!system_.flanges.empty()) {
    // The factors are the tread-only part; the describing function is solved for this input.
    const vr::FlangeResponse fr = vr::SolveFlangeContact(system_, *FlangeAt(v, g->grid), input);
    return Rms(v, input, g->grid, fr.outputs);
  }
  // A linear model: sqrt(A) times the band rms of this shape at A = 1 (ShapeKey).
  const ShapeKey shape{.speed_mps = v, .law = t.law, .n = t.n, .break_cpm = t.break_cpm.value_or(0)};
  const std::shared_ptr<const speeds::ModelResponse> unit = Memo(unit_rms_, rms_budget_, shape, [&] {
    speeds::TrackInput one = t;
    one.a = 1;
    return std::make_shared<const speeds::ModelResponse>(
        SearchView(vr::BandRmsOfNorms(system_, g->grid, *TransferAt(v, g->grid), ToInputSpectrum(one), v)));
  });
  const double scale = std::sqrt(t.a);
  speeds::ModelResponse out = *unit;
  for (speeds::OutputRms& o : out.outputs) {
    for (double& b : o.band_rms) b *= scale;
    o.total_rms *= scale;
  }
  RequireFinite(v, input, out);
  return out;
}

speeds::ModelResponse VehicleResponseModel::Rms(double v, const vr::InputSpectrum& input, const vr::BandGrid& grid,
                                                const Eigen::MatrixXcd& h) const {
  return Checked(v, input, vr::BandRms(system_, grid, h, input, v));
}

speeds::ModelResponse VehicleResponseModel::Checked(double v, const vr::InputSpectrum& input,
                                                    const vr::BandRmsResult& r) const {
  speeds::ModelResponse out = SearchView(r);
  RequireFinite(v, input, out);
  return out;
}

void VehicleResponseModel::RequireFinite(double v, const vr::InputSpectrum& input, const speeds::ModelResponse& r) const {
  for (std::size_t i = 0; i < r.outputs.size(); ++i) {
    for (double b : r.outputs[i].band_rms) {
      if (!std::isfinite(b)) {
        throw InputError({.file = vehicle_.file, .field = "input", .quantity = true},
                         "the response of \"" + names_[i] + "\" to " + input.Describe() + " at " + FormatDouble(v) +
                             " m/s is not a finite number");
      }
    }
  }
}

speeds::ModelResponse DirectResponseModel::Evaluate(double v, const speeds::TrackInput& t) const {
  if (!linear()) return VehicleResponseModel::Evaluate(v, t);
  const std::shared_ptr<const SpeedGrid> g = GridAt(v);
  if (g->unstable_hz) return {.outputs = {}, .unstable_hz = g->unstable_hz};
  const vr::InputSpectrum input = ToInputSpectrum(t);
  const vr::LinearSystem& s = system();
  const std::vector<double>& f = g->grid.freq_hz;
  Eigen::MatrixXcd h(static_cast<long>(s.outputs.size()), static_cast<long>(f.size()));
  for (std::size_t k = 0; k < f.size(); ++k) {
    const Eigen::VectorXcd q = vr::SolveDirect(s, f[k], v);
    const double w = 2 * kPi * f[k];
    for (std::size_t o = 0; o < s.outputs.size(); ++o) {
      // The output row (vehicle.h): q coefficients on the DOFs, u on the delayed inputs.
      std::complex<double> x = 0;
      for (int i = 0; i < s.n(); ++i) x += s.outputs[o].q(i) * q(i);
      for (int i = 0; i < s.p(); ++i) {
        x += s.outputs[o].u(i) * std::exp(std::complex<double>(0, -w * s.input_distance_m[static_cast<std::size_t>(i)] / v));
      }
      h(static_cast<long>(o), static_cast<long>(k)) = x;
    }
  }
  return Rms(v, input, g->grid, h);
}

}  // namespace trackride::pipeline
