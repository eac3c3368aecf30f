#include "libanalysis/energy/trend.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_statistics_double.h>

#include "libsim/core/format.hpp"
#include "libanalysis/spectra/autocorrelation.hpp"

namespace granflow::analysis {

std::string to_string(Trend t) {
  switch (t) {
    case Trend::stationary: return "stationary";
    case Trend::rising: return "rising";
    case Trend::falling: return "falling";
    case Trend::undecided: return "undecided";
  }
  return "?";
}

namespace {
std::string g4(double x) { return sim::format_4g(x); }
// a + b u + c u^2 by least squares in the centred, scaled time u (for
// conditioning; c is then the bend over the record), GSL's multifit, whose
// covariance comes from the residual scatter. Returns {a, b, c, sd(c)}.
std::vector<double> quadratic_fit(std::span<const double> t, std::span<const double> x,
                                  std::vector<double>* residuals = nullptr) {
  const std::size_t n = x.size();
  const double mid = 0.5 * (t.front() + t.back());
  const double half = std::max(0.5 * (t.back() - t.front()), 1e-300);
  gsl_matrix* X = gsl_matrix_alloc(n, 3);
  gsl_vector* y = gsl_vector_alloc(n);
  gsl_vector* c = gsl_vector_alloc(3);
  gsl_matrix* cov = gsl_matrix_alloc(3, 3);
  gsl_multifit_linear_workspace* w = gsl_multifit_linear_alloc(n, 3);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = (t[i] - mid) / half;
    gsl_matrix_set(X, i, 0, 1.0);
    gsl_matrix_set(X, i, 1, u);
    gsl_matrix_set(X, i, 2, u * u);
    gsl_vector_set(y, i, x[i]);
  }
  double chisq = 0.0;
  gsl_multifit_linear(X, y, c, cov, &chisq, w);
  const std::vector<double> out{gsl_vector_get(c, 0), gsl_vector_get(c, 1), gsl_vector_get(c, 2),
                                std::sqrt(std::max(0.0, gsl_matrix_get(cov, 2, 2)))};
  if (residuals) {
    residuals->resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double u = (t[i] - mid) / half;
      (*residuals)[i] = x[i] - (out[0] + out[1] * u + out[2] * u * u);
    }
  }
  gsl_multifit_linear_free(w);
  gsl_matrix_free(cov);
  gsl_vector_free(c);
  gsl_vector_free(y);
  gsl_matrix_free(X);
  return out;
}

std::vector<double> quadratic_residuals(std::span<const double> t, std::span<const double> x) {
  std::vector<double> res;
  (void)quadratic_fit(t, x, &res);
  return res;
}

}  // namespace

TrendResult trend_test(std::span<const double> t, std::span<const double> x, const TrendOptions& o) {
  if (t.size() != x.size()) throw std::invalid_argument("trend_test: t and x differ in length");
  if (!(o.alpha > 0.0 && o.alpha < 1.0)) throw std::invalid_argument("trend_test: alpha must be in (0, 1)");
  if (o.min_blocks < 3 || o.max_blocks < o.min_blocks)
    throw std::invalid_argument("trend_test: need 3 <= min_blocks <= max_blocks");
  TrendResult r;
  r.n = x.size();
  if (r.n < 2 * o.min_blocks) {
    r.why = "too short for a trend test: " + std::to_string(r.n) + " samples";
    if (r.n > 0) r.mean = gsl_stats_mean(x.data(), 1, r.n);
    return r;
  }
  r.t_begin = t.front();
  r.t_end = t.back();
  r.mean = gsl_stats_mean(x.data(), 1, r.n);

  // tau from the series less a quadratic: a trend, or the curvature of an
  // accelerating or settling one, would read as a long correlation time and
  // leave too few blocks to say anything.
  const std::vector<double> res = quadratic_residuals(t, x);
  // Round-off residuals of an exact polynomial carry no correlation time.
  const double scale = std::fabs(r.mean) + gsl_stats_sd(x.data(), 1, r.n);
  const bool exact = gsl_stats_sd(res.data(), 1, r.n) <= 1e-12 * scale;
  r.tau_int = exact ? 1.0 : std::max(1.0, integrated_autocorrelation_time(res).tau);
  if (!exact && o.ar1_floor) {
    // Sokal's windowed sum of a few noisy lags comes out low in a short
    // record, blocks sized by it are correlated and the test turns liberal
    // (AR(1) phi 0.7, 30 samples: 13% false trends at 5%). The AR(1) time
    // (1 + phi) / (1 - phi) from the lag-1 autocorrelation, corrected for
    // its small-sample bias, is a floor: phi + (1 + 3 phi) / n (Kendall) for
    // the mean removed, and 2 / n more for the slope and bend of the
    // quadratic taken out first.
    const double r1 = gsl_stats_lag1_autocorrelation(res.data(), 1, r.n);
    const double nn = static_cast<double>(r.n);
    const double phi = std::clamp(r1 + (1.0 + 3.0 * r1) / nn + o.ar1_bias_extra / nn, 0.0, 0.995);
    r.tau_ar1 = (1.0 + phi) / (1.0 - phi);
    r.tau_int = std::max(r.tau_int, r.tau_ar1);
    r.phi = phi;
  }
  double c0, c1, cov00, cov01, cov11, ss;
  r.block_length = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(o.block_taus * r.tau_int)));
  r.blocks = std::min(r.n / r.block_length, o.max_blocks);
  // The blocks share the whole record (at least block_taus tau each): a
  // remainder of up to a block dropped at the start shortened the span the
  // slope is measured over, and a rising series loses its lowest part.
  if (r.blocks > 0) r.block_length = r.n / r.blocks;
  if (r.blocks < o.min_blocks) {
    r.why = "too short for its correlation time: " + std::to_string(r.n) + " samples, tau_int = " + g4(r.tau_int) +
            ", " + std::to_string(r.blocks) + " blocks of " + std::to_string(r.block_length) + " (need " +
            std::to_string(o.min_blocks) + ")";
    return r;
  }
  // The end of the record is what a verdict at t_max is about: the
  // remainder is dropped at the start.
  const std::size_t first = r.n - r.blocks * r.block_length;
  std::vector<double> bt(r.blocks), bx(r.blocks);
  for (std::size_t b = 0; b < r.blocks; ++b) {
    const std::size_t a = first + b * r.block_length;
    bt[b] = gsl_stats_mean(t.data() + a, 1, r.block_length);
    bx[b] = gsl_stats_mean(x.data() + a, 1, r.block_length);
  }
  gsl_fit_linear(bt.data(), 1, bx.data(), 1, r.blocks, &c0, &c1, &cov00, &cov01, &cov11, &ss);
  r.slope = c1;
  r.slope_error = std::sqrt(cov11);
  if (o.ar1_floor && r.phi > 0.0) {
    // Blocks of 4 tau are not independent: for AR(1) the means of adjacent
    // blocks of m samples correlate by rho_B = phi (1 - phi^m)^2 / (m (1 -
    // phi^2) - 2 phi (1 - phi^m)) (~1/12 at m = 3 tau), which widens the
    // slope's variance by (1 + rho_B) / (1 - rho_B).
    const double m = static_cast<double>(r.block_length), pm = std::pow(r.phi, m);
    const double den = m * (1.0 - r.phi * r.phi) - 2.0 * r.phi * (1.0 - pm);
    r.block_correlation = den > 0.0 ? std::clamp(r.phi * (1.0 - pm) * (1.0 - pm) / den, 0.0, 0.9) : 0.0;
    r.slope_error *= std::sqrt((1.0 + r.block_correlation) / (1.0 - r.block_correlation));
  }
  r.dof = static_cast<double>(r.blocks - 2);
  const double span = r.t_end - r.t_begin;
  r.change = r.slope * span;
  if (!(r.slope_error > 0.0)) {
    // Block means exactly on a line: a constant, or a noiseless ramp.
    r.t_statistic = r.slope == 0.0 ? 0.0 : std::copysign(INFINITY, r.slope);
    r.p_value = r.slope == 0.0 ? 1.0 : 0.0;
  } else {
    r.t_statistic = r.slope / r.slope_error;
    r.p_value = 2.0 * gsl_cdf_tdist_Q(std::fabs(r.t_statistic), r.dof);
  }
  const double tq = gsl_cdf_tdist_Qinv(o.alpha, r.dof);
  r.change_bound = (std::fabs(r.slope) + tq * r.slope_error) * span;
  const std::string evidence = "slope " + g4(r.slope) + " +- " + g4(r.slope_error) + " (p = " + g4(r.p_value) +
                               ", " + std::to_string(r.blocks) + " blocks)";
  if (r.p_value <= o.alpha) {
    r.verdict = r.slope > 0.0 ? Trend::rising : Trend::falling;
    r.why = evidence + ": change " + g4(r.change) + " over t = " + g4(r.t_begin) + " .. " + g4(r.t_end);
  } else if (r.change_bound <= o.tolerance * std::fabs(r.mean)) {
    r.verdict = Trend::stationary;
    r.why = evidence + ": change at most " + g4(r.change_bound) + " <= " + g4(o.tolerance) + " x mean";
  } else {
    r.verdict = Trend::undecided;
    r.why = evidence + ": no significant slope, but a change up to " + g4(r.change_bound) + " (> " +
            g4(o.tolerance) + " x mean " + g4(r.mean) + ") cannot be excluded";
  }
  return r;
}

TrendResult window_trend(std::span<const double> t, std::span<const double> x, double t_begin, double t_end,
                         const TrendOptions& o) {
  if (t.size() != x.size()) throw std::invalid_argument("window_trend: t and x differ in length");
  const auto lo = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t_begin) - t.begin());
  const auto hi = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t_end) - t.begin());
  if (hi <= lo) return trend_test({}, {}, o);
  return trend_test(t.subspan(lo, hi - lo), x.subspan(lo, hi - lo), o);
}

std::string to_string(Growth g) {
  switch (g) {
    case Growth::stationary: return "stationary";
    case Growth::growing: return "growing";
    case Growth::slowing: return "slowing";
    case Growth::falling: return "falling";
    case Growth::undecided: return "undecided";
  }
  return "?";
}

GrowthResult growth_test(std::span<const double> t, std::span<const double> x, const TrendOptions& o) {
  GrowthResult g;
  g.whole = trend_test(t, x, o);
  g.why = g.whole.why;
  switch (g.whole.verdict) {
    case Trend::stationary: g.verdict = Growth::stationary; return g;
    case Trend::falling: g.verdict = Growth::falling; return g;
    case Trend::undecided: g.verdict = Growth::undecided; return g;
    case Trend::rising: break;
  }
  const TrendResult& w = g.whole;
  const std::size_t B = w.blocks, m = w.block_length, first = w.n - B * m;
  std::vector<double> bt(B), bx(B);
  for (std::size_t b = 0; b < B; ++b) {
    bt[b] = gsl_stats_mean(t.data() + first + b * m, 1, m);
    bx[b] = gsl_stats_mean(x.data() + first + b * m, 1, m);
  }
  const std::vector<double> fit = quadratic_fit(bt, bx);
  g.curvature = fit[2];
  g.curvature_error = fit[3];
  const double dof = static_cast<double>(B - 3);
  if (!(g.curvature_error > 0.0)) g.curvature_p = g.curvature < 0.0 ? 0.0 : 1.0;
  else g.curvature_p = gsl_cdf_tdist_P(g.curvature / g.curvature_error, dof);
  const bool slowing = g.curvature_p <= o.alpha;
  g.verdict = slowing ? Growth::slowing : Growth::growing;
  g.why += "; bend " + g4(g.curvature) + " +- " + g4(g.curvature_error) + (slowing ? " (levelling off, p = " : " (not levelling off, p = ") +
           g4(g.curvature_p) + ")";
  return g;
}

}  // namespace granflow::analysis
