#pragma once
// Synthetic inputs for the analysis tests, all drawn from the project's
// fixed-sequence generator so every run of the suite sees the same data.

#include <cmath>
#include <algorithm>
#include <cstdint>
#include <functional>
#include <numbers>
#include <numeric>
#include <vector>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>

#include "libanalysis/common/rng.hpp"

namespace granflow::analysis::test {

/// A table of crossings as a run file would hold it.
struct Crossings {
  std::vector<double> time;
  std::vector<int> particle;
  std::vector<int> direction;
};

/// Down-slope crossings: Poisson process of rate rate * (1 + a sin(2 pi t / T));
/// up-slope ones: homogeneous Poisson of rate up_rate. Events come
/// interleaved in time. Inhomogeneous part by thinning (Lewis & Shedler).
inline Crossings poisson_crossings(Rng& rng, double t0, double t1, double rate, double a, double T,
                                   double up_rate, int particles = 1000) {
  Crossings c;
  const double rmax = rate * (1.0 + std::fabs(a)) + up_rate;
  double t = t0;
  const double phase = 2.0 * std::numbers::pi * rng.uniform();
  while (true) {
    t += gsl_ran_exponential(rng.gsl(), 1.0 / rmax);
    if (t >= t1) break;
    const double down = rate * (1.0 + (T > 0 ? a * std::sin(2.0 * std::numbers::pi * t / T + phase) : 0.0));
    const double u = rng.uniform() * rmax;
    int dir = 0;
    if (u < down) dir = 1;
    else if (u < down + up_rate) dir = -1;
    if (dir == 0) continue;
    c.time.push_back(t);
    c.particle.push_back(static_cast<int>(rng.next() % static_cast<std::uint64_t>(particles)));
    c.direction.push_back(dir);
  }
  return c;
}

/// Renewal crossings (all down-slope) with Gamma(shape) intervals of mean
/// 1 / rate: not Poisson (shape > 1: more regular, a broad spectral bump at
/// the rate), yet no line.
inline Crossings renewal_crossings(Rng& rng, double t0, double t1, double rate, double shape, int particles = 1000) {
  Crossings c;
  double t = t0 + gsl_ran_gamma(rng.gsl(), shape, 1.0 / (shape * rate)) * rng.uniform();
  while (t < t1) {
    c.time.push_back(t);
    c.particle.push_back(static_cast<int>(rng.next() % static_cast<std::uint64_t>(particles)));
    c.direction.push_back(1);
    t += gsl_ran_gamma(rng.gsl(), shape, 1.0 / (shape * rate));
  }
  return c;
}

/// Disks on a ring of length L, moved by Euler steps of h with a velocity
/// field v(i, X_i, t) (X_i unwrapped) and diffusion D, from x0. Crossings of
/// x = L/2 are recorded (time linearly interpolated, ids 1..n), and frames of
/// (x, y = 0) every frame_dt.
struct DiskRun {
  double L = 0.0;
  std::size_t n = 0;
  Crossings crossings;
  std::vector<double> frame_time;
  std::vector<std::vector<double>> frames;  ///< x, y interleaved
};
inline DiskRun simulate_disks(Rng& rng, double L, std::vector<double> X, double t1, double h, double frame_dt,
                              double D, const std::function<double(std::size_t, double, double)>& v) {
  DiskRun r;
  r.L = L;
  r.n = X.size();
  const double s = std::sqrt(2.0 * D * h);
  struct Ev {
    double t;
    int p, d;
  };
  std::vector<Ev> ev;
  const auto steps = static_cast<std::size_t>(std::llround(t1 / h));
  const auto every = static_cast<std::size_t>(std::llround(frame_dt / h));
  auto side = [&](double x) { return std::floor((x - 0.5 * L) / L); };
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * h;
    if (every > 0 && k % every == 0) {
      std::vector<double> xy(2 * X.size(), 0.0);
      for (std::size_t i = 0; i < X.size(); ++i) xy[2 * i] = X[i] - L * std::floor(X[i] / L);
      r.frame_time.push_back(t);
      r.frames.push_back(std::move(xy));
    }
    if (k == steps) break;
    for (std::size_t i = 0; i < X.size(); ++i) {
      const double a = X[i];
      const double b = a + v(i, a, t) * h + (s > 0.0 ? s * rng.normal() : 0.0);
      const double sa = side(a), sb = side(b);
      if (sa != sb) {
        const double plane = 0.5 * L + L * std::max(sa, sb);
        ev.push_back({t + h * (plane - a) / (b - a), static_cast<int>(i + 1), sb > sa ? 1 : -1});
      }
      X[i] = b;
    }
  }
  std::stable_sort(ev.begin(), ev.end(), [](const Ev& p, const Ev& q) { return p.t < q.t; });
  for (const Ev& e : ev) {
    r.crossings.time.push_back(e.t);
    r.crossings.particle.push_back(e.p);
    r.crossings.direction.push_back(e.d);
  }
  return r;
}

inline std::vector<double> uniform_positions(Rng& rng, std::size_t n, double L) {
  std::vector<double> x(n);
  for (double& xi : x) xi = L * rng.uniform();
  return x;
}

/// Stationary Gaussian AR(1): x_t = phi x_{t-1} + e_t, Var x = var, plus mean.
inline std::vector<double> ar1_series(Rng& rng, std::size_t n, double phi, double var, double mean = 0.0) {
  std::vector<double> x(n);
  const double se = std::sqrt(var * (1.0 - phi * phi));
  double v = std::sqrt(var) * rng.normal();
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) v = phi * v + se * rng.normal();
    x[i] = mean + v;
  }
  return x;
}

/// Two-sided band [lo, hi] for a Binomial(n, p) count holding with
/// probability at least 1 - tail (tail/2 each side), from GSL's binomial CDF.
struct CountBand {
  unsigned lo = 0, hi = 0;
};
inline CountBand binomial_band(double p, unsigned n, double tail = 1e-3) {
  CountBand b;
  while (b.lo < n && gsl_cdf_binomial_P(b.lo, p, n) < 0.5 * tail) ++b.lo;  // P(X <= lo) >= tail/2
  b.hi = n;
  while (b.hi > 0 && gsl_cdf_binomial_Q(b.hi - 1, p, n) < 0.5 * tail) --b.hi;  // P(X >= hi) >= tail/2
  return b;
}

}  // namespace granflow::analysis::test
