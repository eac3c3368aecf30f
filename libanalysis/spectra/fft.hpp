#pragma once
// A real-to-complex FFT of one fixed length, owning its FFTW plans and
// buffers. Plans are made with FFTW_ESTIMATE (no timing measurements), so the
// same length always gets the same algorithm and the same bits.

#include <complex>
#include <cstddef>
#include <mutex>
#include <span>

namespace granflow::analysis {

/// FFTW's planner is not thread-safe: every plan in libanalysis is made and
/// destroyed under this one mutex.
[[nodiscard]] std::mutex& fftw_planner_mutex();

class RealFft {
public:
  /// n >= 1. Plan creation and destruction are serialised by a mutex (the
  /// FFTW planner is not thread-safe); executing plans is.
  explicit RealFft(std::size_t n);
  ~RealFft();
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  [[nodiscard]] std::size_t size() const { return n_; }
  /// The n real samples (input of forward, output of backward).
  [[nodiscard]] std::span<double> real() { return {real_, n_}; }
  /// The n/2 + 1 complex coefficients X_k = sum_j x_j exp(-2 pi i j k / n).
  [[nodiscard]] std::span<std::complex<double>> spectrum();

  void forward();   ///< real() -> spectrum()
  void backward();  ///< spectrum() -> real(), unnormalised (n times the inverse); overwrites spectrum()

private:
  std::size_t n_;
  double* real_ = nullptr;
  void* complex_ = nullptr;  // fftw_complex[n/2 + 1]
  void* forward_ = nullptr;  // fftw_plan
  void* backward_ = nullptr;
};

}  // namespace granflow::analysis
