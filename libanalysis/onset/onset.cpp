#include "libanalysis/onset/onset.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gsl/gsl_statistics_double.h>

#include "libanalysis/common/rng.hpp"

namespace granflow::analysis {

namespace {

std::size_t bin_at(double t, double t0, double dt) {
  if (t <= t0) return 0;
  return static_cast<std::size_t>(std::llround((t - t0) / dt));
}

// Maximum-likelihood split of x[0, n) into two Gaussian pieces (own mean and
// variance): minimise tau log s1^2 + (n - tau) log s2^2 for tau in [lo, hi].
std::size_t change_point(std::span<const double> x, std::size_t lo, std::size_t hi) {
  const std::size_t n = x.size();
  std::vector<double> s1(n + 1, 0.0), s2(n + 1, 0.0);  // prefix sums
  for (std::size_t i = 0; i < n; ++i) {
    s1[i + 1] = s1[i] + x[i];
    s2[i + 1] = s2[i] + x[i] * x[i];
  }
  auto ml_var = [&](std::size_t a, std::size_t b) {
    const double m = static_cast<double>(b - a);
    const double mean = (s1[b] - s1[a]) / m;
    return std::max((s2[b] - s2[a]) / m - mean * mean, 1e-300);
  };
  std::size_t best = lo;
  double best_cost = std::numeric_limits<double>::infinity();
  for (std::size_t tau = lo; tau <= hi; ++tau) {
    const double cost = static_cast<double>(tau) * std::log(ml_var(0, tau)) +
                        static_cast<double>(n - tau) * std::log(ml_var(tau, n));
    if (cost < best_cost) {
      best_cost = cost;
      best = tau;
    }
  }
  return best;
}

// The bin geometry shared by the data and every surrogate (indices relative
// to reference_begin).
struct Layout {
  std::size_t ref = 0;      // reference bins [0, ref)
  std::size_t w = 0;        // window bins
  std::size_t step = 1;
  std::size_t persist = 1;  // consecutive windows
};

struct Whitened {
  std::vector<double> e;
  double phi = 0.0;
  double ref_var = 0.0;
};

// Without the correction the lag-1 estimate from R ~ 70 bins of noise with a
// correlation time of 40 bins sits near 0.9 instead of 0.975, and the
// residuals keep a red part that the windows read as an onset.
Whitened prewhiten(std::span<const double> x, const Layout& g) {
  Whitened out;
  const double R = static_cast<double>(g.ref);
  const double m = gsl_stats_mean(x.data(), 1, g.ref);
  const double raw = gsl_stats_lag1_autocorrelation_m(x.data(), 1, g.ref, m);
  out.phi = std::clamp(raw + (1.0 + 3.0 * raw) / R, -0.99, 0.995);
  out.e.resize(x.size());
  // Prais-Winsten first term keeps e_0 on the innovation scale and the
  // indices of e those of x.
  out.e[0] = (x[0] - m) * std::sqrt(1.0 - out.phi * out.phi);
  for (std::size_t k = 1; k < x.size(); ++k) out.e[k] = (x[k] - m) - out.phi * (x[k - 1] - m);
  out.ref_var = gsl_stats_variance(out.e.data(), 1, g.ref);
  return out;
}

// r for every window start 0, step, ... and S, the largest level r holds
// over `persist` consecutive windows (the max of running minima).
double persistent_max(const Whitened& wh, const Layout& g, std::vector<double>* ratios) {
  const std::size_t n = wh.e.size();
  std::vector<double> s1(n + 1, 0.0), s2(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    s1[i + 1] = s1[i] + wh.e[i];
    s2[i + 1] = s2[i] + wh.e[i] * wh.e[i];
  }
  const double W = static_cast<double>(g.w);
  std::vector<double> r;
  for (std::size_t a = 0; a + g.w <= n; a += g.step) {
    const double sum = s1[a + g.w] - s1[a];
    const double var = std::max(0.0, (s2[a + g.w] - s2[a] - sum * sum / W) / (W - 1.0));
    r.push_back(var / wh.ref_var);
  }
  double best = 0.0;
  for (std::size_t j = 0; j + g.persist <= r.size(); ++j) {
    double lo = r[j];
    for (std::size_t k = 1; k < g.persist && lo > best; ++k) lo = std::min(lo, r[j + k]);
    best = std::max(best, lo);
  }
  if (ratios) *ratios = std::move(r);
  return best;
}

}  // namespace

OnsetResult detect_onset(std::span<const double> x_all, double t0, double dt, const OnsetOptions& o) {
  if (!(dt > 0.0)) throw std::invalid_argument("detect_onset: dt must be positive");
  if (!(o.alpha > 0.0 && o.alpha < 1.0)) throw std::invalid_argument("detect_onset: alpha must be in (0, 1)");
  const auto rank = static_cast<std::size_t>(std::floor(o.alpha * static_cast<double>(o.surrogates + 1) + 1e-9));
  if (rank < 1)
    throw std::invalid_argument("detect_onset: alpha (surrogates + 1) must be at least 1 (more surrogates or a larger alpha)");
  const std::size_t n_all = x_all.size();
  const std::size_t r0 = bin_at(o.reference_begin, t0, dt);
  const std::size_t r1 = std::min(n_all, bin_at(o.reference_end, t0, dt));
  if (r1 < r0 + 8) throw std::invalid_argument("detect_onset: reference window needs at least 8 bins inside the series");
  Layout g;
  g.ref = r1 - r0;
  g.w = static_cast<std::size_t>(std::llround(o.window / dt));
  if (g.w < 3) throw std::invalid_argument("detect_onset: window needs at least 3 bins");
  g.step = o.step > 0.0 ? std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(o.step / dt))) : 1;
  const double persist_time = o.persistence > 0.0 ? o.persistence : o.window;
  g.persist = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::ceil(persist_time / (static_cast<double>(g.step) * dt) - 1e-9)));

  OnsetResult r;
  r.t_end = t0 + static_cast<double>(n_all) * dt;
  const auto x = x_all.subspan(r0);
  const Whitened wh = prewhiten(x, g);
  if (!(wh.ref_var > 0.0)) throw std::invalid_argument("detect_onset: reference window has zero variance");
  r.phi = wh.phi;
  r.reference_variance = wh.ref_var;
  r.statistic = persistent_max(wh, g, &r.ratio);
  for (std::size_t j = 0; j < r.ratio.size(); ++j)
    r.window_end.push_back(t0 + static_cast<double>(r0 + j * g.step + g.w) * dt);

  // The surrogates' scale and mean do not matter (r is a variance ratio):
  // unit-variance AR(1) started in its stationary law.
  Rng rng(data_seed(o.seed, x));
  std::vector<double> sur(x.size()), s_stat(o.surrogates);
  const double innov = std::sqrt(1.0 - wh.phi * wh.phi);
  for (std::size_t s = 0; s < o.surrogates; ++s) {
    double v = rng.normal();
    for (std::size_t k = 0; k < sur.size(); ++k) {
      if (k > 0) v = wh.phi * v + innov * rng.normal();
      sur[k] = v;
    }
    const Whitened ws = prewhiten(sur, g);
    s_stat[s] = ws.ref_var > 0.0 ? persistent_max(ws, g, nullptr) : 0.0;
  }
  std::size_t exceed = 0;
  for (double v : s_stat) exceed += v >= r.statistic;
  r.p_value = static_cast<double>(1 + exceed) / static_cast<double>(1 + o.surrogates);
  // p <= alpha exactly when S is above the rank-th largest surrogate value.
  std::sort(s_stat.begin(), s_stat.end(), std::greater<>());
  r.threshold = std::max(o.min_ratio, s_stat[rank - 1]);
  if (!(r.p_value <= o.alpha) || !(r.statistic > r.threshold)) return r;

  std::size_t run = 0, detect_end = 0;  // one past the last bin of the confirming window
  for (std::size_t j = 0; j < r.ratio.size(); ++j) {
    run = r.ratio[j] > r.threshold ? run + 1 : 0;
    if (run == g.persist) {
      detect_end = j * g.step + g.w;
      break;
    }
  }
  r.censored = false;
  r.t_detect = t0 + static_cast<double>(r0 + detect_end) * dt;
  const auto seg = std::span<const double>(wh.e).subspan(0, detect_end);
  const std::size_t lo = std::max<std::size_t>(g.ref, 2);
  const std::size_t hi = seg.size() >= 2 ? seg.size() - 2 : 0;
  const std::size_t tau = lo <= hi ? change_point(seg, lo, hi) : lo;
  r.t_onset = t0 + static_cast<double>(r0 + tau) * dt;
  return r;
}

Lifetime uniform_flow_lifetime(const OnsetResult& onset, double t_start) {
  Lifetime l;
  l.observed = onset.censored ? 0 : 1;
  l.time = (onset.censored ? onset.t_end : onset.t_onset) - t_start;
  return l;
}

}  // namespace granflow::analysis
