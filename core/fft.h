// The one wrapper of FFTW3 in trackride (GNU Radio gr-fft style): a non-copyable plan that
// owns aligned buffers, planned once per length with FFTW_ESTIMATE under a global mutex, so
// results are identical run to run (no measured plans, no wisdom).
#pragma once

#include <complex>
#include <cstddef>
#include <span>

namespace trackride {

// Real-input DFT of any length n >= 1 (not only powers of 2), unnormalised:
//   Forward:  X_k = sum_{j<n} x_j exp(-2 pi i j k / n),  k = 0 .. n/2
//   Inverse:  x_j = sum over the full Hermitian spectrum,  so Inverse(Forward(x)) = n x.
// Not thread-safe: use one object per thread (ForLength keeps one per thread and length).
class RealFft {
 public:
  explicit RealFft(std::size_t n);
  ~RealFft();
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  std::size_t size() const { return n_; }
  std::size_t bins() const { return n_ / 2 + 1; }

  // in: size() reals; out: bins() complex values.
  void Forward(std::span<const double> in, std::span<std::complex<double>> out);
  // in: bins() complex values (imaginary parts of bin 0 and, for even n, bin n/2 ignored);
  // out: size() reals.
  void Inverse(std::span<const std::complex<double>> in, std::span<double> out);

  // Direct access to the aligned buffers, to transform without copying:
  // fill real_buffer(), call ExecuteForward(), read complex_buffer() (and the reverse).
  double* real_buffer() { return real_; }
  std::complex<double>* complex_buffer() { return reinterpret_cast<std::complex<double>*>(complex_); }
  void ExecuteForward();
  void ExecuteInverse();  // overwrites complex_buffer()

  // A plan of length n kept for the calling thread, made on first use.
  static RealFft& ForLength(std::size_t n);

 private:
  void Release();

  std::size_t n_;
  double* real_;
  void* complex_;  // fftw_complex*
  void* forward_;  // fftw_plan
  void* inverse_;  // fftw_plan
};

// The smallest n' >= n whose only prime factors are 2, 3 and 5 (n >= 1): a length FFTW
// transforms with its fast codelets. A length with a large prime factor takes its slow path
// (2130 = 2·3·5·71 takes about six times as long as 2160 = 2^4·3^3·5).
std::size_t NextFastLength(std::size_t n);

}  // namespace trackride
