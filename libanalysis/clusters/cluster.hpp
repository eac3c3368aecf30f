#pragma once
// The travelling cluster in one snapshot, its statistics over many, and its
// speed.

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "libanalysis/clusters/density.hpp"

namespace granflow::analysis {

struct ClusterOptions {
  DensityOptions density{};      ///< bins of width ~1 d, Gaussian smoothing sigma = 2 d
  double threshold_factor = 2.0; ///< a bin belongs to a cluster when density > factor * n / L
  /// Shorter runs are not reported (noise excursions above 2x mean are a
  /// few bins long at rho = 1, sigma = 2).
  double min_length = 10.0;
  /// The run must also hold more particles than uniform placement would put
  /// there: p = (L / l) P(Poisson(n l / L) >= N_in) <= max_false_alarm (a
  /// Bonferroni scan bound over the L / l places a run of that length could
  /// sit). This is what keeps dilute snapshots (rho = 0.5) from showing
  /// clusters that are only noise.
  double max_false_alarm = 1e-4;
  double height_quantile = 0.9;  ///< h = this quantile of y over the particles inside
};

struct Cluster {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  bool found = false;
  double length = nan;        ///< l = bins in the run * bin width
  /// Width of the contiguous bins around the peak whose density is >= half
  /// the run's mean density (a half-height width with a level that, unlike
  /// the noisy peak value, is averaged over the run).
  double core_length = nan;
  double height = nan;        ///< h = height_quantile of y inside
  double centre = nan;        ///< circular mean of x inside, in [0, L)
  double peak_density = nan;  ///< max smoothed density in the run
  std::size_t particles = 0;  ///< particles whose bin is in the run
  double p_uniform = nan;     ///< the scan p-value above
  std::size_t first_bin = 0;  ///< run start (it may wrap past the last bin)
  std::size_t bins = 0;
};

/// The largest (most bins; ties: most particles) connected periodic run of
/// bins above threshold; found when it is at least min_length long and
/// passes the uniform-placement test. Length: the run (its edges sit
/// outside a sharp cluster edge by about sigma Phi^{-1}((rho_in - thr) /
/// (rho_in - rho_out)) each, up to ~2 sigma at strong contrast); core_length is
/// close to unbiased for a flat-topped cluster much longer than sigma.
[[nodiscard]] Cluster find_cluster(std::span<const double> x, std::span<const double> y, double L,
                                   const ClusterOptions& options = {});

/// Every run above threshold that passes the same tests as find_cluster's
/// (each with its own scan p-value), in order of position: a ring may carry
/// several clusters at once. Runs closer than merge_gap (length) are one
/// body with a dip under threshold inside and are merged first (gap included).
[[nodiscard]] std::vector<Cluster> find_clusters(std::span<const double> x, std::span<const double> y, double L,
                                                 const ClusterOptions& options = {}, double merge_gap = 0.0);

struct ClusterSummary {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::size_t snapshots = 0;  ///< given
  std::size_t found = 0;      ///< with a cluster (the others are left out)
  double mean_length = nan, length_error = nan;
  double mean_height = nan, height_error = nan;
  double mean_core_length = nan, core_length_error = nan;
  /// Effective numbers of independent snapshots behind the errors:
  /// found / tau_int (integrated autocorrelation time of the series in
  /// snapshot order, floored at 1); needs >= 4 snapshots with a cluster,
  /// else found is used.
  double length_samples = nan, height_samples = nan, core_length_samples = nan;
};
/// Snapshots in time order, so consecutive correlation is accounted for.
[[nodiscard]] ClusterSummary summarise_clusters(std::span<const Cluster> clusters);

/// The verdict "clustered" (granflow analyze and the scaling study), from two
/// detectors. The flux line: the flux spectrum has a line above red noise (a
/// cluster passing x_f once per lap). The geometry: an onset of clustering was
/// located and find_cluster (with its own false-alarm bound per snapshot)
/// finds a cluster in at least half the snapshots after it. The second keeps
/// a cluster whose speed wanders (a broad line, p just above alpha) from
/// being called uniform; without a located onset it never decides alone.
struct ClusteredVerdict {
  bool flux_line = false;
  bool geometric = false;
  [[nodiscard]] bool clustered() const { return flux_line || geometric; }
};
[[nodiscard]] ClusteredVerdict clustered_verdict(bool flux_line, bool onset_located, const ClusterSummary& after_onset);

struct ClusterSpeed {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double speed = nan;        ///< slope of the unwrapped centre against t (GSL least squares)
  double speed_error = nan;  ///< from the residual scatter
  double intercept = nan;
  std::vector<double> unwrapped;
};
/// centre[i] at time t[i], increasing t; each step is unwrapped to the
/// periodic image nearest the previous one, so the cluster must move less
/// than L/2 between snapshots.
[[nodiscard]] ClusterSpeed cluster_speed(std::span<const double> t, std::span<const double> centre, double L);

}  // namespace granflow::analysis
