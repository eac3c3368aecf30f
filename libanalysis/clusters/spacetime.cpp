#include "libanalysis/clusters/spacetime.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fftw3.h>
#include <gsl/gsl_fit.h>

#include "libanalysis/clusters/density.hpp"
#include "libanalysis/spectra/fft.hpp"
#include "libanalysis/spectra/window.hpp"

namespace granflow::analysis {

void add_frame(DensityField& f, std::span<const double> x) {
  if (f.bins == 0 || !(f.L > 0.0)) throw std::invalid_argument("add_frame: the field needs bins > 0 and L > 0");
  const std::size_t first = f.counts.size();
  f.counts.resize(first + f.bins, 0.0);
  for (double xi : x) f.counts[first + density_bin(xi, f.L, f.bins)] += 1.0;
  f.particles = x.size();
}

namespace {

// FFTW's own buffers and plan for one 2D r2c transform, freed on every path.
struct Plan2d {
  double* in = nullptr;
  fftw_complex* out = nullptr;
  fftw_plan plan = nullptr;
  Plan2d(std::size_t rows, std::size_t cols) {
    in = static_cast<double*>(fftw_malloc(sizeof(double) * rows * cols));
    out = static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * rows * (cols / 2 + 1)));
    if (!in || !out) {
      fftw_free(in);
      fftw_free(out);
      throw std::bad_alloc();
    }
    std::lock_guard lock(fftw_planner_mutex());
    plan = fftw_plan_dft_r2c_2d(static_cast<int>(rows), static_cast<int>(cols), in, out, FFTW_ESTIMATE);
  }
  ~Plan2d() {
    std::lock_guard lock(fftw_planner_mutex());
    fftw_destroy_plan(plan);
    fftw_free(in);
    fftw_free(out);
  }
  Plan2d(const Plan2d&) = delete;
  Plan2d& operator=(const Plan2d&) = delete;
};

}  // namespace

SpaceTime space_time(const DensityField& field, double u, const SpaceTimeOptions& o) {
  const std::size_t F = field.frames(), B = field.bins;
  if (B < 4) throw std::invalid_argument("space_time: " + std::to_string(B) + " bins, need >= 4");
  if (F < 8) throw std::invalid_argument("space_time: " + std::to_string(F) + " frames, need >= 8");
  if (!(field.dt > 0.0)) throw std::invalid_argument("space_time: frame spacing must be positive");
  SpaceTime st;
  st.L = field.L;
  st.t0 = field.t0;
  st.dt = field.dt;
  st.frames = F;
  st.bins = B;
  st.mean_speed = u;
  const double n = static_cast<double>(std::max<std::size_t>(field.particles, 1));
  const std::size_t M = std::min(o.max_mode > 0 ? o.max_mode : B / 4, B / 2);
  if (M == 0) throw std::invalid_argument("space_time: no spatial mode to analyse");

  // Spatial modes per frame: the amplitudes behind power and sigma(k).
  std::vector<std::vector<double>> amp2(M + 1, std::vector<double>(F));
  {
    RealFft fft(B);
    for (std::size_t t = 0; t < F; ++t) {
      std::copy_n(field.counts.begin() + static_cast<std::ptrdiff_t>(t * B), B, fft.real().begin());
      fft.forward();
      const auto X = fft.spectrum();
      for (std::size_t m = 1; m <= M; ++m) amp2[m][t] = std::norm(X[m]) / n;
    }
  }

  // The 2D spectrum of the Hann-tapered (in time) field, each bin's time
  // mean removed: a standing pattern stays (it is the m, f = 0 ordinate of a
  // travelling one's frame of rest), the uniform background goes.
  Plan2d p(F, B);
  const std::vector<double> w = window_weights(Window::hann, F);
  double w2 = 0.0;
  for (double v : w) w2 += v * v;
  for (std::size_t x = 0; x < B; ++x) {
    double mean = 0.0;
    for (std::size_t t = 0; t < F; ++t) mean += field.counts[t * B + x];
    mean /= static_cast<double>(F);
    for (std::size_t t = 0; t < F; ++t) p.in[t * B + x] = w[t] * (field.counts[t * B + x] - mean);
  }
  fftw_execute(p.plan);
  const std::size_t Bc = B / 2 + 1;
  // Signed temporal frequency, ascending. A wave cos(k x - omega t) is
  // picked at spatial +m with time dependence e^{-i omega t}, which FFTW's
  // kernel e^{-2 pi i i t / F} picks at i = -omega F dt / 2 pi (mod F): so
  // f = omega / 2 pi > 0 (down-slope) sits at i = (F - g) mod F for g = f F dt.
  st.frequency.resize(F);
  std::vector<std::size_t> order(F);
  const auto Fi = static_cast<long long>(F);
  for (std::size_t j = 0; j < F; ++j) {
    const long long g = static_cast<long long>(j) - Fi / 2;
    order[j] = static_cast<std::size_t>(((-g) % Fi + Fi) % Fi);
    st.frequency[j] = static_cast<double>(g) / (static_cast<double>(F) * field.dt);
  }
  st.power.assign(M * F, 0.0);
  for (std::size_t m = 1; m <= M; ++m)
    for (std::size_t j = 0; j < F; ++j) {
      const fftw_complex& c = p.out[order[j] * Bc + m];
      st.power[(m - 1) * F + j] = (c[0] * c[0] + c[1] * c[1]) / (n * w2);
    }

  st.modes.resize(M);
  double best = -1.0;
  st.dominant = M;
  for (std::size_t m = 1; m <= M; ++m) {
    ModeSummary& md = st.modes[m - 1];
    md.m = m;
    md.k = 2.0 * std::numbers::pi * static_cast<double>(m) / field.L;
    double s = 0.0;
    for (double v : amp2[m]) s += v;
    md.power = s / static_cast<double>(F);
    md.nyquist_speed = field.L / (2.0 * static_cast<double>(m) * field.dt);
    md.resolved = std::isfinite(u) && md.nyquist_speed >= o.speed_margin * std::fabs(u);
    const double* row = &st.power[(m - 1) * F];
    std::size_t jmax = 0;
    double total = 0.0;
    for (std::size_t j = 0; j < F; ++j) {
      total += row[j];
      if (row[j] > row[jmax]) jmax = j;
    }
    double near = 0.0;
    for (std::size_t j = jmax >= 2 ? jmax - 2 : 0; j <= std::min(F - 1, jmax + 2); ++j) near += row[j];
    md.line_fraction = total > 0.0 ? near / total : ModeSummary::nan;
    double f = st.frequency[jmax];
    if (jmax > 0 && jmax + 1 < F && row[jmax - 1] > 0.0 && row[jmax + 1] > 0.0 && row[jmax] > 0.0) {
      // Parabola through the log power: exact for the Gaussian-like Hann lobe.
      const double a = std::log(row[jmax - 1]), b = std::log(row[jmax]), c = std::log(row[jmax + 1]);
      const double den = a - 2.0 * b + c;
      if (den < 0.0) f += 0.5 * (a - c) / den / (static_cast<double>(F) * field.dt);
    }
    md.frequency = f;
    md.phase_speed = f * field.L / static_cast<double>(m);
    if (md.resolved && md.power > best) {
      best = md.power;
      st.dominant = m - 1;
    }
  }

  // sigma(k): ln of block means of |n_m|^2 against time, over the blocks up
  // to the one where the dominant mode is largest (the growth out of the
  // uniform state, not the saturated cluster after it); at least 4 blocks.
  const std::size_t nb = std::min(o.growth_blocks, F / 2);
  if (nb >= 4) {
    const std::size_t per = F / nb;
    std::vector<std::vector<double>> bm(M + 1, std::vector<double>(nb));
    std::vector<double> bt(nb);
    for (std::size_t b = 0; b < nb; ++b) {
      bt[b] = field.t0 + field.dt * (static_cast<double>(b * per) + 0.5 * static_cast<double>(per - 1));
      for (std::size_t m = 1; m <= M; ++m) {
        double s = 0.0;
        for (std::size_t t = b * per; t < (b + 1) * per; ++t) s += amp2[m][t];
        bm[m][b] = s / static_cast<double>(per);
      }
    }
    std::size_t last = nb - 1;
    if (st.dominant < M) {
      const auto& d = bm[st.dominant + 1];
      last = static_cast<std::size_t>(std::max_element(d.begin(), d.end()) - d.begin());
      last = std::max<std::size_t>(last, 3);
    }
    st.growth_begin = field.t0;
    st.growth_end = field.t0 + field.dt * static_cast<double>((last + 1) * per);
    std::vector<double> y(last + 1);
    for (std::size_t m = 1; m <= M; ++m) {
      bool ok = true;
      for (std::size_t b = 0; b <= last; ++b) {
        if (!(bm[m][b] > 0.0)) ok = false;
        y[b] = ok ? std::log(bm[m][b]) : 0.0;
      }
      if (!ok) continue;
      double c0, c1, cov00, cov01, cov11, sumsq;
      gsl_fit_linear(bt.data(), 1, y.data(), 1, last + 1, &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
      // |n_m|^2 grows at 2 sigma.
      st.modes[m - 1].growth_rate = 0.5 * c1;
      st.modes[m - 1].growth_error = 0.5 * std::sqrt(cov11);
    }
  }
  return st;
}

}  // namespace granflow::analysis
