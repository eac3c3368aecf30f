#include "libanalysis/clusters/cluster.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_statistics_double.h>

#include "libanalysis/spectra/autocorrelation.hpp"

namespace granflow::analysis {

namespace {

struct Run {
  std::size_t first = 0, bins = 0, particles = 0;
};

struct Scan {
  DensityProfile profile;
  std::vector<std::size_t> count;
  std::vector<Run> runs;  ///< every connected periodic run above threshold
};

Scan scan_runs(std::span<const double> x, std::span<const double> y, double L, const ClusterOptions& o) {
  if (x.size() != y.size()) throw std::invalid_argument("find_cluster: x and y differ in length");
  if (!(o.height_quantile >= 0.0 && o.height_quantile <= 1.0))
    throw std::invalid_argument("find_cluster: height_quantile must be in [0, 1]");
  Scan sc;
  if (x.empty()) return sc;
  sc.profile = coarse_density(x, L, o.density);
  const DensityProfile& p = sc.profile;
  const std::size_t nb = p.bins();
  const double thr = o.threshold_factor * p.mean;
  std::vector<char> above(nb);
  for (std::size_t k = 0; k < nb; ++k) above[k] = p.density[k] > thr;
  // Start the scan just after a bin below threshold so no run is cut by the wrap.
  std::size_t start = nb;
  for (std::size_t k = 0; k < nb; ++k)
    if (!above[k]) {
      start = (k + 1) % nb;
      break;
    }
  if (start == nb) return sc;  // everything above threshold: no localised cluster
  sc.count.assign(nb, 0);
  for (double xi : x) ++sc.count[density_bin(xi, L, nb)];
  for (std::size_t i = 0; i < nb;) {
    const std::size_t k = (start + i) % nb;
    if (!above[k]) {
      ++i;
      continue;
    }
    Run r;
    r.first = k;
    while (i < nb && above[(start + i) % nb]) {
      r.particles += sc.count[(start + i) % nb];
      ++r.bins;
      ++i;
    }
    sc.runs.push_back(r);
  }
  return sc;
}

// The tests (length, uniform-placement scan p) and the run's geometry.
Cluster describe(const Scan& sc, const Run& run, std::span<const double> x, std::span<const double> y, double L,
                 const ClusterOptions& o) {
  Cluster c;
  const DensityProfile& p = sc.profile;
  const std::size_t nb = p.bins();
  c.first_bin = run.first;
  c.bins = run.bins;
  c.particles = run.particles;
  c.length = static_cast<double>(run.bins) * p.bin_width;
  const double expected = p.mean * c.length;
  c.p_uniform = run.particles == 0
                    ? 1.0
                    : std::min(1.0, L / c.length * gsl_cdf_poisson_Q(static_cast<unsigned>(run.particles - 1), expected));
  if (c.length < o.min_length || c.p_uniform > o.max_false_alarm) return c;
  c.found = true;

  std::size_t peak = run.first;
  c.peak_density = 0.0;
  double run_mean = 0.0;
  for (std::size_t i = 0; i < run.bins; ++i) {
    const std::size_t k = (run.first + i) % nb;
    run_mean += p.density[k];
    if (p.density[k] > c.peak_density) {
      c.peak_density = p.density[k];
      peak = k;
    }
  }
  const double level = 0.5 * run_mean / static_cast<double>(run.bins);
  std::size_t core = 1;  // the peak bin, then outwards both ways while >= level
  for (std::size_t k = (peak + 1) % nb; core < nb && p.density[k] >= level; k = (k + 1) % nb) ++core;
  for (std::size_t k = (peak + nb - 1) % nb; core < nb && p.density[k] >= level; k = (k + nb - 1) % nb) ++core;
  c.core_length = static_cast<double>(core) * p.bin_width;
  auto inside = [&](std::size_t k) { return (k + nb - run.first) % nb < run.bins; };
  std::vector<double> heights;
  double sx = 0.0, cx = 0.0;
  const double phase = 2.0 * std::numbers::pi / L;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!inside(density_bin(x[i], L, nb))) continue;
    heights.push_back(y[i]);
    sx += std::sin(phase * x[i]);
    cx += std::cos(phase * x[i]);
  }
  std::sort(heights.begin(), heights.end());
  c.height = gsl_stats_quantile_from_sorted_data(heights.data(), 1, heights.size(), o.height_quantile);
  double centre = std::atan2(sx, cx) / phase;
  if (centre < 0.0) centre += L;
  c.centre = centre;
  return c;
}

}  // namespace

Cluster find_cluster(std::span<const double> x, std::span<const double> y, double L, const ClusterOptions& o) {
  const Scan sc = scan_runs(x, y, L, o);
  const Run* best = nullptr;
  for (const Run& r : sc.runs)
    if (!best || r.bins > best->bins || (r.bins == best->bins && r.particles > best->particles)) best = &r;
  if (!best) return {};
  return describe(sc, *best, x, y, L, o);
}

std::vector<Cluster> find_clusters(std::span<const double> x, std::span<const double> y, double L,
                                   const ClusterOptions& o, double merge_gap) {
  Scan sc = scan_runs(x, y, L, o);
  const std::size_t nb = sc.profile.bins();
  if (merge_gap > 0.0 && sc.runs.size() > 1) {
    // Runs in scan order go round the ring once; merge each into the previous
    // one when the gap between them is shorter than merge_gap (a dip inside
    // one body, not two bodies), the last with the first across the wrap.
    const auto gap_bins = [&](const Run& a, const Run& b) { return (b.first + nb - (a.first + a.bins) % nb) % nb; };
    const auto limit = static_cast<std::size_t>(merge_gap / sc.profile.bin_width);
    const auto absorb = [&](Run& a, const Run& b) {
      const std::size_t gap = gap_bins(a, b);
      for (std::size_t i = 0; i < gap; ++i) a.particles += sc.count[(a.first + a.bins + i) % nb];
      a.bins += gap + b.bins;
      a.particles += b.particles;
    };
    std::vector<Run> merged{sc.runs.front()};
    for (std::size_t i = 1; i < sc.runs.size(); ++i) {
      if (gap_bins(merged.back(), sc.runs[i]) < limit) absorb(merged.back(), sc.runs[i]);
      else merged.push_back(sc.runs[i]);
    }
    if (merged.size() > 1 && gap_bins(merged.back(), merged.front()) < limit) {
      absorb(merged.back(), merged.front());
      merged.erase(merged.begin());
    }
    if (merged.size() == 1 && merged.front().bins >= nb) merged.clear();  // the whole ring: not localised
    sc.runs = std::move(merged);
  }
  std::vector<Cluster> out;
  for (const Run& r : sc.runs) {
    Cluster c = describe(sc, r, x, y, L, o);
    if (c.found) out.push_back(c);
  }
  return out;
}

namespace {
void mean_and_error(const std::vector<double>& v, double& mean, double& err, double& samples) {
  const std::size_t n = v.size();
  if (n == 0) return;
  mean = gsl_stats_mean(v.data(), 1, n);
  if (n < 2) return;
  const double sd = gsl_stats_sd_m(v.data(), 1, n, mean);
  samples = static_cast<double>(n);
  if (n >= 4) samples /= std::max(1.0, integrated_autocorrelation_time(v).tau);
  err = sd / std::sqrt(samples);
}
}  // namespace

ClusterSummary summarise_clusters(std::span<const Cluster> clusters) {
  ClusterSummary s;
  s.snapshots = clusters.size();
  std::vector<double> l, h, w;  // w: core_length
  for (const auto& c : clusters)
    if (c.found) {
      l.push_back(c.length);
      h.push_back(c.height);
      w.push_back(c.core_length);
    }
  s.found = l.size();
  mean_and_error(l, s.mean_length, s.length_error, s.length_samples);
  mean_and_error(h, s.mean_height, s.height_error, s.height_samples);
  mean_and_error(w, s.mean_core_length, s.core_length_error, s.core_length_samples);
  return s;
}

ClusterSpeed cluster_speed(std::span<const double> t, std::span<const double> centre, double L) {
  if (t.size() != centre.size()) throw std::invalid_argument("cluster_speed: t and centre differ in length");
  if (t.size() < 3) throw std::invalid_argument("cluster_speed: need at least 3 snapshots");
  ClusterSpeed s;
  s.unwrapped.resize(t.size());
  s.unwrapped[0] = centre[0];
  for (std::size_t i = 1; i < t.size(); ++i) {
    double d = std::remainder(centre[i] - centre[i - 1], L);  // in [-L/2, L/2]
    s.unwrapped[i] = s.unwrapped[i - 1] + d;
  }
  double c0 = 0, c1 = 0, cov00 = 0, cov01 = 0, cov11 = 0, sumsq = 0;
  gsl_fit_linear(t.data(), 1, s.unwrapped.data(), 1, t.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  s.intercept = c0;
  s.speed = c1;
  s.speed_error = std::sqrt(cov11);
  return s;
}

ClusteredVerdict clustered_verdict(bool flux_line, bool onset_located, const ClusterSummary& after_onset) {
  ClusteredVerdict v;
  v.flux_line = flux_line;
  v.geometric = onset_located && after_onset.snapshots > 0 && 2 * after_onset.found >= after_onset.snapshots;
  return v;
}

}  // namespace granflow::analysis
