#pragma once
// Clusters followed as objects from snapshot to snapshot: how many there
// are, each one's speed from its own unwrapped centre (so two clusters on
// the ring neither double the speed nor flip its sign), when each formed
// and when it dissolved.
//
// One travelling body must stay one track although its outline is noisy: a
// broad cluster is often seen in two or three pieces (dips under the
// threshold inside it), pieces join again, and its density hovers near the
// threshold. Hence (each measured on fig. 4, where the first tracker cut one
// body into 189 tracks; docs/results.md):
//   - hysteresis (bodies.hpp): born on a run above the cluster threshold,
//     followed down to a lower level;
//   - association by overlap: every body whose outline overlaps a track's
//     predicted outline belongs to it (a body seen in pieces is one
//     observation, its centre the particle-weighted centre of the pieces);
//   - merges: tracks whose predicted outlines reach the same body become one,
//     the track seen in most frames goes on, the others end as "merged"
//     (not dissolved);
//   - splits: the predicted outline has the length of the track's largest
//     piece, so pieces drifting apart are released, and a strong one starts
//     its own track;
//   - a minimum lifetime: shorter tracks are flicker.

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "libanalysis/clusters/bodies.hpp"
#include "libanalysis/clusters/cluster.hpp"
#include "libanalysis/lifetimes/episodes.hpp"

namespace granflow::analysis {

struct TrackingOptions {
  /// A body continues a track when its outline overlaps the track's outline
  /// moved by v dt (v: the track's speed so far, else the disks' mean
  /// velocity), widened by this fraction of |v| dt each side (a speed error).
  double speed_tolerance = 0.25;
  /// A track missing in more consecutive frames than this has dissolved
  /// (single frames drop out when the density dips under even the lower level).
  std::size_t max_gap = 2;
  std::size_t min_frames = 5;  ///< shorter tracks are flicker, not clusters
  double confidence = 0.95;    ///< of the speed interval
  /// The track's speed for the prediction: least-squares slope of its last
  /// this many centres (a wandering speed is followed, jitter averaged out).
  std::size_t velocity_frames = 16;
  /// Hysteresis for find_bodies: bodies are outlined at this fraction of the
  /// cluster threshold (2 x n / L -> 1.5 x n / L); 1: none.
  double continue_fraction = 0.75;
};

struct TrackedCluster {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double birth = nan, death = nan;  ///< first and last frame it was seen in
  bool born_before = false;         ///< seen in the first frame: formed before (birth censored)
  bool alive_at_end = false;        ///< seen in the last frame: not dissolved (death censored)
  bool merged = false;              ///< ended by joining another track's body (not dissolved)
  std::vector<double> time, centre; ///< centre unwrapped along the track
  /// Means over the frames seen: the extent of its outline (all pieces, at
  /// the lower level of find_bodies: wider than find_cluster's l) and the
  /// disks inside.
  double mean_length = nan, mean_particles = nan;
  std::size_t frames_in_pieces = 0; ///< frames where its body was seen as more than one run
  double laps = nan;                ///< unwrapped displacement / L
  double speed = nan;               ///< displacement / (death - birth)
  /// Spread and interval from the speeds over consecutive windows of one lap
  /// time (at least 5 frames): sd, and mean +- t quantile sd / sqrt(windows).
  std::size_t windows = 0;
  double speed_sd = nan, speed_low = nan, speed_high = nan;
  /// Ended inside the record neither by the record's end nor by a merger.
  [[nodiscard]] bool dissolved() const { return !alive_at_end && !merged; }
  /// death - birth: from the first to the last frame it was seen in (the
  /// true death lies before the next frame; a lower bound when born_before).
  [[nodiscard]] double lifetime() const { return death - birth; }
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

/// frames[i]: the bodies found at t[i] (find_bodies), t increasing.
/// u: the disks' mean velocity, the first guess of a new cluster's speed.
[[nodiscard]] ClusterTracks track_clusters(std::span<const double> t, std::span<const std::vector<Body>> frames,
                                           double L, double u, const TrackingOptions& options = {});

/// The same with every cluster a strong body (no hysteresis).
[[nodiscard]] ClusterTracks track_clusters(std::span<const double> t, std::span<const std::vector<Cluster>> frames,
                                           double L, double u, const TrackingOptions& options = {});

/// (time, observed) for kaplan_meier: each track's lifetime, observed when
/// it dissolved; one alive at the end or merged into another is censored
/// there (its body did not dissolve while it was watched).
[[nodiscard]] Durations track_lifetimes(std::span<const TrackedCluster> tracks);

}  // namespace granflow::analysis
