#include "libanalysis/spectra/periodicity.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gsl/gsl_cdf.h>

#include "libanalysis/common/rng.hpp"
#include "libanalysis/spectra/detrend.hpp"

namespace granflow::analysis {

namespace {

struct RedStatistic {
  double ratio = 0.0;
  std::size_t index = 0;
  double scale = 0.0;
};

// R* = max_k P_k / (scale shape_k), shape_k = 1 / (1 - 2 phi cos_k + phi^2),
// scale fitted so that sum_band scale shape = sum_band P (the constant 2 dt s_e^2
// of ar1_spectrum is absorbed in scale).
RedStatistic red_statistic(std::span<const double> power, const Band& band, double phi,
                           std::span<const double> cosines) {
  double sp = 0.0, ss = 0.0;
  for (std::size_t k = band.first; k <= band.last; ++k) {
    sp += power[k];
    ss += 1.0 / (1.0 - 2.0 * phi * cosines[k] + phi * phi);
  }
  RedStatistic r;
  r.index = band.first;
  r.scale = sp / ss;
  if (!(r.scale > 0.0)) return r;  // a constant series: nothing stands out
  r.ratio = -1.0;
  for (std::size_t k = band.first; k <= band.last; ++k) {
    const double bg = r.scale / (1.0 - 2.0 * phi * cosines[k] + phi * phi);
    const double ratio = power[k] / bg;
    if (ratio > r.ratio) {
      r.ratio = ratio;
      r.index = k;
    }
  }
  return r;
}

Peak peak_at(const Spectrum& s, std::size_t k) {
  Peak p;
  p.index = k;
  p.frequency = s.frequency[k];
  p.period = 1.0 / p.frequency;
  p.power = s.power[k];
  return p;
}

}  // namespace

PeriodicityReport analyse_periodicity(std::span<const double> x, double dt, const PeriodicityOptions& o) {
  if (x.size() < 16) throw std::invalid_argument("analyse_periodicity: need at least 16 samples");
  if (!(o.alpha > 0.0 && o.alpha < 1.0)) throw std::invalid_argument("analyse_periodicity: alpha must be in (0, 1)");
  const double f_min = o.max_period > 0.0 ? 1.0 / o.max_period : 0.0;
  const double f_max = o.min_period > 0.0 ? 1.0 / o.min_period : 0.0;

  PeriodicityReport r;
  r.samples = x.size();
  r.dt = dt;
  const std::vector<double> y = detrend_linear(x);

  WelchEstimator welch_of(y.size(), dt, o.welch);
  r.spectrum = welch_of(y);
  r.band = frequency_band(r.spectrum.segment_length, dt, f_min, f_max);
  r.max_power = dominant_peak(r.spectrum, r.band);

  // White-noise null: the raw periodogram has independent chi^2_2 ordinates
  // under Gaussian white noise, which is what Fisher's exact formula assumes
  // (a taper or segment averaging would break it).
  {
    const Spectrum raw = periodogram(y, dt, Window::rectangular, Detrend::none);
    const Band b = frequency_band(raw.segment_length, dt, f_min, f_max);
    r.white = fisher_g_test(std::span<const double>(raw.power).subspan(b.first, b.size()));
    r.white.index += b.first;
  }

  // Red-noise null.
  r.ar1 = fit_ar1(y);
  std::vector<double> cosines(r.spectrum.frequency.size());
  for (std::size_t k = 0; k < cosines.size(); ++k)
    cosines[k] = std::cos(2.0 * std::numbers::pi * r.spectrum.frequency[k] * dt);
  const RedStatistic obs = red_statistic(r.spectrum.power, r.band, r.ar1.phi, cosines);
  r.red_ratio = obs.ratio;
  r.peak = peak_at(r.spectrum, obs.index);
  r.red_background.assign(cosines.size(), 0.0);
  for (std::size_t k = r.band.first; k <= r.band.last; ++k)
    r.red_background[k] = obs.scale / (1.0 - 2.0 * r.ar1.phi * cosines[k] + r.ar1.phi * r.ar1.phi);

  const double nu = r.spectrum.dof;
  const double p1 = gsl_cdf_chisq_Q(nu * obs.ratio, nu);
  // Sidak over the band: 1 - (1 - p1)^m, conservative where ordinates
  // are correlated (taper leakage), as their effective number is smaller.
  r.p_red_chi_square = -std::expm1(static_cast<double>(r.band.size()) * std::log1p(-std::min(p1, 1.0 - 1e-16)));

  if (o.surrogates > 0) {
    // Parametric bootstrap: AR(1) series with the fitted phi and variance,
    // each put through the same pipeline (detrend, AR(1) refit, Welch,
    // scaling, max ratio), so the estimation of phi is part of the null.
    // data_seed: the same data always meet the same surrogates (reproducible),
    // while different series meet independent ones, as a false-alarm rate over
    // many series needs (one fixed surrogate set would give that of one draw).
    Rng rng(data_seed(o.seed, x));
    const double sd0 = std::sqrt(r.ar1.variance);
    const double sde = std::sqrt(r.ar1.innovation_variance);
    std::vector<double> s(y.size());
    std::vector<double> ps(welch_of.bins());
    std::size_t exceed = 0;
    // Cost per surrogate: n normals, K FFTs of length M, O(n) detrend and fit
    // (about 85 us for n = 1024, M = 256, K = 7).
    for (std::size_t i = 0; i < o.surrogates; ++i) {
      s[0] = sd0 * rng.normal();  // stationary start
      for (std::size_t t = 1; t < s.size(); ++t) s[t] = r.ar1.phi * s[t - 1] + sde * rng.normal();
      detrend(s, Detrend::linear);
      const Ar1 fit = fit_ar1(s);
      welch_of.estimate(s, ps);
      if (red_statistic(ps, r.band, fit.phi, cosines).ratio >= obs.ratio) ++exceed;
    }
    r.p_red_surrogate = static_cast<double>(exceed + 1) / static_cast<double>(o.surrogates + 1);
  }
  r.p_red = (o.verdict == RedNoiseMethod::surrogates && o.surrogates > 0) ? r.p_red_surrogate : r.p_red_chi_square;
  r.periodic = r.p_red <= o.alpha;

  const double dfw = r.spectrum.df();
  r.frequency = refine_frequency(y, dt, r.peak.frequency - dfw, r.peak.frequency + dfw, o.zero_pad);
  r.period = 1.0 / r.frequency;
  return r;
}

}  // namespace granflow::analysis
