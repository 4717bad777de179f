#include "core/fft.h"

#include <fftw3.h>

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>

namespace trackride {
namespace {

std::mutex& PlannerMutex() {  // FFTW's planner is not thread-safe; execution is.
  static std::mutex m;
  return m;
}

}  // namespace

RealFft::RealFft(std::size_t n) : n_(n) {
  if (n == 0) throw std::invalid_argument("RealFft: length must be >= 1");
  real_ = fftw_alloc_real(n);
  complex_ = fftw_alloc_complex(n / 2 + 1);
  if (real_ == nullptr || complex_ == nullptr) {
    fftw_free(real_);
    fftw_free(complex_);
    throw std::bad_alloc();
  }
  const int len = static_cast<int>(n);
  auto* c = static_cast<fftw_complex*>(complex_);
  {
    std::lock_guard<std::mutex> lock(PlannerMutex());
    forward_ = fftw_plan_dft_r2c_1d(len, real_, c, FFTW_ESTIMATE);
    inverse_ = fftw_plan_dft_c2r_1d(len, c, real_, FFTW_ESTIMATE);
  }
  if (forward_ == nullptr || inverse_ == nullptr) {
    Release();
    throw std::runtime_error("FFTW could not plan a transform of length " + std::to_string(n));
  }
}

RealFft::~RealFft() { Release(); }

void RealFft::Release() {
  std::lock_guard<std::mutex> lock(PlannerMutex());
  if (forward_) fftw_destroy_plan(static_cast<fftw_plan>(forward_));
  if (inverse_) fftw_destroy_plan(static_cast<fftw_plan>(inverse_));
  forward_ = inverse_ = nullptr;
  fftw_free(real_);
  fftw_free(complex_);
  real_ = nullptr;
  complex_ = nullptr;
}

void RealFft::ExecuteForward() { fftw_execute(static_cast<fftw_plan>(forward_)); }
void RealFft::ExecuteInverse() { fftw_execute(static_cast<fftw_plan>(inverse_)); }

void RealFft::Forward(std::span<const double> in, std::span<std::complex<double>> out) {
  if (in.size() != n_ || out.size() != bins()) throw std::invalid_argument("RealFft::Forward: sizes");
  std::copy(in.begin(), in.end(), real_);
  ExecuteForward();
  std::copy(complex_buffer(), complex_buffer() + bins(), out.begin());
}

void RealFft::Inverse(std::span<const std::complex<double>> in, std::span<double> out) {
  if (in.size() != bins() || out.size() != n_) throw std::invalid_argument("RealFft::Inverse: sizes");
  std::copy(in.begin(), in.end(), complex_buffer());
  ExecuteInverse();
  std::copy(real_, real_ + n_, out.begin());
}

std::size_t NextFastLength(std::size_t n) {
  if (n == 0) throw std::invalid_argument("NextFastLength: n >= 1");
  for (std::size_t m = n;; ++m) {
    std::size_t r = m;
    for (const std::size_t p : {2, 3, 5}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
}

RealFft& RealFft::ForLength(std::size_t n) {
  thread_local std::map<std::size_t, std::unique_ptr<RealFft>> plans;
  auto& slot = plans[n];
  if (!slot) slot = std::make_unique<RealFft>(n);
  return *slot;
}

}  // namespace trackride
