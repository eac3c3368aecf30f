#include "libanalysis/spectra/fft.hpp"

#include <mutex>
#include <new>
#include <stdexcept>

#include <fftw3.h>

namespace granflow::analysis {

std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

RealFft::RealFft(std::size_t n) : n_(n) {
  if (n == 0) throw std::invalid_argument("RealFft: length must be positive");
  const std::size_t nc = n / 2 + 1;
  // fftw_malloc gives SIMD alignment, which FFTW_ESTIMATE then always sees
  // the same way: the plan, hence the rounding, does not depend on where
  // the allocator happened to put the buffers.
  real_ = static_cast<double*>(fftw_malloc(sizeof(double) * n));
  complex_ = fftw_malloc(sizeof(fftw_complex) * nc);
  if (!real_ || !complex_) {
    fftw_free(real_);
    fftw_free(complex_);
    throw std::bad_alloc();
  }
  auto* c = static_cast<fftw_complex*>(complex_);
  const int ni = static_cast<int>(n);
  std::lock_guard lock(fftw_planner_mutex());
  forward_ = fftw_plan_dft_r2c_1d(ni, real_, c, FFTW_ESTIMATE);
  backward_ = fftw_plan_dft_c2r_1d(ni, c, real_, FFTW_ESTIMATE);
}

RealFft::~RealFft() {
  std::lock_guard lock(fftw_planner_mutex());
  fftw_destroy_plan(static_cast<fftw_plan>(forward_));
  fftw_destroy_plan(static_cast<fftw_plan>(backward_));
  fftw_free(real_);
  fftw_free(complex_);
}

std::span<std::complex<double>> RealFft::spectrum() {
  // std::complex<double> is layout-compatible with double[2] ([complex.numbers.general]/4).
  return {reinterpret_cast<std::complex<double>*>(complex_), n_ / 2 + 1};
}

void RealFft::forward() { fftw_execute(static_cast<fftw_plan>(forward_)); }

void RealFft::backward() { fftw_execute(static_cast<fftw_plan>(backward_)); }

}  // namespace granflow::analysis
