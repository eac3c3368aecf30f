#include "libanalysis/flux/crossing_spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

#include "libanalysis/spectra/fft.hpp"

namespace granflow::analysis {

namespace {

void check(const CrossingEvents& ev) {
  if (ev.direction.size() != ev.time.size())
    throw std::invalid_argument("crossing_spectrum: " + std::to_string(ev.time.size()) + " times but " +
                                std::to_string(ev.direction.size()) + " directions");
  if (!ev.particle.empty() && ev.particle.size() != ev.time.size())
    throw std::invalid_argument("crossing_spectrum: " + std::to_string(ev.time.size()) + " times but " +
                                std::to_string(ev.particle.size()) + " particle ids");
}

}  // namespace

double ratio_to_order_statistic_p(double r, std::size_t w, std::size_t j) {
  if (!(r > 0.0)) return 1.0;
  double logp = 0.0;
  for (std::size_t i = 1; i <= j; ++i) {
    const double a = static_cast<double>(w - i + 1);
    logp -= std::log1p(r / a);
  }
  return std::exp(logp);
}

double crossing_periodogram(const CrossingEvents& ev, double t0, double t1, double f) {
  const double T = t1 - t0;
  const double w = 2.0 * std::numbers::pi * f;
  std::complex<double> s = 0.0;
  double marks = 0.0;
  std::size_t N = 0;
  for (std::size_t j = 0; j < ev.time.size(); ++j) {
    const double t = ev.time[j];
    if (t < t0 || t >= t1) continue;
    const double m = ev.direction[j];
    s += m * std::polar(1.0, -w * (t - t0));
    marks += m;
    ++N;
  }
  if (N == 0) return 0.0;
  // int_0^T e^{-i w t} dt / T: the rate's own transform, zero on the grid k / T.
  const std::complex<double> rate_term =
      w == 0.0 ? std::complex<double>(1.0) : (1.0 - std::polar(1.0, -w * T)) / std::complex<double>(0.0, w * T);
  return std::norm(s - marks * rate_term) / static_cast<double>(N);
}

CrossingSpectrum crossing_spectrum(const CrossingEvents& ev, double t0, double t1, std::size_t n_particles,
                                   const CrossingSpectrumOptions& o) {
  check(ev);
  if (!(t1 > t0)) throw std::invalid_argument("crossing_spectrum: t_end must exceed t_begin");
  CrossingSpectrum r;
  r.alpha = o.alpha;
  r.t_begin = t0;

  // Per-disk net crossings: the lap frequencies.
  std::size_t N = 0;
  double net = 0.0;
  std::vector<double> per;
  for (std::size_t j = 0; j < ev.time.size(); ++j) {
    if (ev.time[j] < t0 || ev.time[j] >= t1) continue;
    ++N;
    net += ev.direction[j];
    if (!ev.particle.empty() && ev.particle[j] >= 0) {
      const auto id = static_cast<std::size_t>(ev.particle[j]);
      if (id >= per.size()) per.resize(id + 1, 0.0);
      per[id] += ev.direction[j];
    }
  }
  if (N < 2) throw std::invalid_argument("crossing_spectrum: fewer than 2 crossings in t = " + std::to_string(t0) +
                                         " .. " + std::to_string(t1));
  r.events = N;
  const double T_asked = t1 - t0;
  if (n_particles > 0) r.lap_frequency = net / (static_cast<double>(n_particles) * T_asked);
  double fastest = 0.0;
  for (double c : per) fastest = std::max(fastest, std::fabs(c));
  if (fastest > 0.0) r.fastest_lap_frequency = fastest / T_asked;

  double delta = o.delta;
  if (!(delta > 0.0)) {
    // No disk ids (or no net laps): from the mean spacing of the events,
    // which is shorter than any one disk's lap.
    delta = std::isfinite(r.fastest_lap_frequency) ? 1.0 / (o.resolution * r.fastest_lap_frequency)
                                                   : T_asked / (static_cast<double>(N) * 4.0);
    // An explicit band top stays at half Nyquist or below.
    if (o.f_max > 0.0) delta = std::min(delta, 0.25 / o.f_max);
  }
  std::size_t bins = static_cast<std::size_t>(std::floor(T_asked / delta));
  if (bins > o.max_bins) {
    bins = o.max_bins;
    delta = T_asked / static_cast<double>(bins);
    r.delta_raised = true;
  }
  if (bins < 4) throw std::invalid_argument("crossing_spectrum: fewer than 4 bins of width " + std::to_string(delta));
  // Even length: FFTW's r2c is fastest there, and the grid k / T is the same.
  bins -= bins % 2;
  r.delta = delta;
  const double T = static_cast<double>(bins) * delta;
  r.t_end = t0 + T;

  RealFft fft(bins);
  auto x = fft.real();
  std::fill(x.begin(), x.end(), 0.0);
  std::size_t used = 0;
  double marks = 0.0;
  for (std::size_t j = 0; j < ev.time.size(); ++j) {
    const double t = ev.time[j];
    if (t < t0 || t >= r.t_end) continue;
    const auto k = std::min(bins - 1, static_cast<std::size_t>((t - t0) / delta));
    x[k] += ev.direction[j];
    marks += ev.direction[j];
    ++used;
  }
  if (used < 2) throw std::invalid_argument("crossing_spectrum: fewer than 2 crossings in the analysed span");
  r.events = used;
  const double mean = marks / static_cast<double>(bins);
  for (double& v : x) v -= mean;
  fft.forward();
  const auto X = fft.spectrum();
  const std::size_t nf = X.size();
  r.frequency.resize(nf);
  r.power.resize(nf);
  r.background.assign(nf, 0.0);
  for (std::size_t k = 0; k < nf; ++k) {
    r.frequency[k] = static_cast<double>(k) / T;
    r.power[k] = std::norm(X[k]) / static_cast<double>(used);
  }

  std::size_t h = o.neighbours;
  if (h == 0) {
    const double laps = std::isfinite(r.lap_frequency) ? std::fabs(r.lap_frequency) * T : 0.0;
    h = std::clamp(static_cast<std::size_t>(laps / 4.0), o.min_neighbours, o.max_neighbours);
  }
  h = std::max<std::size_t>(h, 1);
  r.neighbours = h;
  const double nyquist = 0.5 / delta;
  double f_max = o.f_max > 0.0 ? o.f_max
                 : std::isfinite(r.fastest_lap_frequency) ? o.harmonics * r.fastest_lap_frequency
                                                          : 0.5 * nyquist;
  f_max = std::min(f_max, nyquist);
  r.band_first = h + 1;
  const auto top = static_cast<std::size_t>(std::floor(f_max * T));
  r.band_last = std::min(top, nf - 1 - h);
  if (r.band_last < r.band_first)
    throw std::invalid_argument("crossing_spectrum: the band up to f = " + std::to_string(f_max) +
                                " holds no ordinate above the " + std::to_string(h) + " lowest (record too short)");

  std::vector<double> win(2 * h), ratio(nf, 0.0);
  double best = -1.0;
  for (std::size_t k = r.band_first; k <= r.band_last; ++k) {
    std::size_t m = 0;
    for (std::size_t i = k - h; i <= k + h; ++i)
      if (i != k) win[m++] = r.power[i];
    std::nth_element(win.begin(), win.begin() + static_cast<std::ptrdiff_t>(h - 1), win.end());
    r.background[k] = win[h - 1];
    ratio[k] = r.background[k] > 0.0 ? r.power[k] / r.background[k] : 0.0;
    if (ratio[k] > best) {
      best = ratio[k];
      r.strongest = k;
    }
  }
  const double m = static_cast<double>(r.band_last + 1 - r.band_first);
  auto global_p = [&](double ratio_value) {
    const double p1 = ratio_to_order_statistic_p(ratio_value, 2 * h, h);
    return -std::expm1(m * std::log1p(-std::min(p1, 1.0 - 1e-300)));
  };
  r.peak = r.strongest;
  // The fundamental of a comb, tested on its own at the same alpha.
  if (global_p(best) <= o.alpha)
    for (std::size_t j = o.max_subharmonic; j >= 2; --j) {
      const auto c = static_cast<std::size_t>(std::llround(static_cast<double>(r.strongest) / static_cast<double>(j)));
      std::size_t at = 0;
      double near_most = -1.0;  // the largest ratio at the fundamental's bin or beside it
      for (std::size_t i = c > 0 ? c - 1 : 0; i <= c + 1; ++i)
        if (i >= r.band_first && i <= r.band_last && ratio[i] > near_most) {
          near_most = ratio[i];
          at = i;
        }
      if (near_most > 0.0 && global_p(near_most) <= o.alpha) {
        r.peak = at;
        r.subharmonic = j;
        break;
      }
    }
  // The test is on the search's maximum, whichever ordinate is then reported.
  r.ratio = best;
  r.p_single = ratio_to_order_statistic_p(best, 2 * h, h);
  r.p_value = global_p(best);
  r.significant = r.p_value <= o.alpha;

  // The line's frequency between grid points: the exact periodogram (no
  // bins) on 65 points over +-1/T, then a parabola through the top three.
  const double fk = r.frequency[r.peak];
  constexpr int steps = 32;
  std::vector<double> fg(2 * steps + 1), pg(fg.size());
  std::size_t imax = 0;
  for (std::size_t i = 0; i < fg.size(); ++i) {
    fg[i] = fk + (static_cast<double>(i) - steps) / (steps * T);
    pg[i] = crossing_periodogram(ev, t0, r.t_end, fg[i]);
    if (pg[i] > pg[imax]) imax = i;
  }
  double f = fg[imax];
  if (imax > 0 && imax + 1 < fg.size()) {
    const double a = pg[imax - 1], b = pg[imax], c = pg[imax + 1];
    const double den = a - 2.0 * b + c;
    if (den < 0.0) f += 0.5 * (a - c) / den * (fg[1] - fg[0]);
  }
  r.frequency_refined = f;
  r.period = 1.0 / f;
  return r;
}

}  // namespace granflow::analysis
