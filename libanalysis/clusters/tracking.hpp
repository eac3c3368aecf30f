#pragma once
// Clusters followed as objects from snapshot to snapshot: how many there
// are, each one's speed from its own unwrapped centre (so two clusters on
// the ring neither double the speed nor flip its sign), when each formed
// and when it dissolved.

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "libanalysis/clusters/cluster.hpp"

namespace granflow::analysis {

struct TrackingOptions {
  /// A detection continues a track when its centre lies within
  /// (l_track + l_new) / 2 + speed_tolerance |v| dt of the predicted
  /// position x + v dt (v: the track's speed so far, else the disks' mean
  /// velocity): the bodies overlap after the predicted move, up to a speed
  /// error of this fraction.
  double speed_tolerance = 0.25;
  /// A track missing in more consecutive frames than this has dissolved
  /// (single frames drop out when the density dips under threshold).
  std::size_t max_gap = 2;
  std::size_t min_frames = 5;  ///< shorter tracks are flicker, not clusters
  double confidence = 0.95;    ///< of the speed interval
};

struct TrackedCluster {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double birth = nan, death = nan;  ///< first and last frame it was seen in
  bool born_before = false;         ///< seen in the first frame: formed before (birth censored)
  bool alive_at_end = false;        ///< seen in the last frame: not dissolved (death censored)
  std::vector<double> time, centre; ///< centre unwrapped along the track
  double mean_length = nan, mean_particles = nan;
  double laps = nan;                ///< unwrapped displacement / L
  double speed = nan;               ///< displacement / (death - birth)
  /// Spread and interval from the speeds over consecutive windows of one lap
  /// time (at least 5 frames): sd, and mean +- t quantile sd / sqrt(windows).
  std::size_t windows = 0;
  double speed_sd = nan, speed_low = nan, speed_high = nan;
};

struct ClusterTracks {
  std::vector<TrackedCluster> clusters;  ///< in order of birth
  std::vector<std::size_t> count;        ///< tracked clusters present per frame
  std::size_t max_count = 0;
  double mean_count = 0.0;               ///< over frames
  std::size_t frames_with_cluster = 0;
};

/// Mean velocity of the disks inside cluster c (its bins of a profile with
/// `bins` bins) between two frames dt apart: each disk's step to the nearest
/// image, so it needs |u| dt < L / 2. Disks are matched by index (snapshots
/// keep particle order). NaN when the cluster holds no disk.
[[nodiscard]] double member_velocity(const Cluster& c, std::size_t bins, std::span<const double> x_now,
                                     std::span<const double> x_next, double L, double dt);

/// frames[i]: the clusters found at t[i] (find_clusters), t increasing.
/// u: the disks' mean velocity, the first guess of a new cluster's speed.
[[nodiscard]] ClusterTracks track_clusters(std::span<const double> t, std::span<const std::vector<Cluster>> frames,
                                           double L, double u, const TrackingOptions& options = {});

}  // namespace granflow::analysis
