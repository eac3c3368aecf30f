#pragma once
// One pass over a run's crossings and snapshots that gathers the evidence
// classify_flow needs: the crossing spectrum, the disks' mean velocity, the
// space-time spectrum and the tracked clusters, each with what the
// snapshot cadence can and cannot resolve said in words.

#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "libanalysis/classify/flow_class.hpp"
#include "libanalysis/clusters/cluster.hpp"
#include "libanalysis/clusters/spacetime.hpp"
#include "libanalysis/clusters/tracking.hpp"
#include "libanalysis/flux/crossing_spectrum.hpp"

namespace granflow::analysis {

struct FlowAnalysisOptions {
  CrossingSpectrumOptions crossing{};
  SpaceTimeOptions spacetime{};
  ClusterOptions cluster{};
  TrackingOptions tracking{};
  ClassifyOptions classify{};
  double density_bin_width = 1.0;  ///< of the space-time field (d)
  /// Dense runs closer than this are one body (find_clusters' merge_gap):
  /// the shortest cluster find_cluster accepts, 10 d. Without it the L = 1002
  /// cluster of fig. 4 fell apart into ~260 tracks shorter than a lap.
  double merge_gap = 10.0;
  /// Tracking and member velocities need the disks to move less than this
  /// share of L between frames (nearest-image steps, predicted positions).
  double max_step_fraction = 0.25;
  /// Frames closer to evenly spaced than this relative error count as even.
  double even_tolerance = 1e-6;
};

struct FlowAnalysis {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double t_begin = nan, t_end = nan;
  double mean_velocity = nan;  ///< <u> = L x net crossings / (n T)
  bool crossing_available = false;
  std::string crossing_missing;
  CrossingSpectrum crossing;

  std::size_t frames = 0;
  double frame_dt = nan;
  std::vector<std::string> cadence;  ///< what the snapshot spacing cannot resolve, plainly
  bool spacetime_available = false;
  std::string spacetime_missing;
  SpaceTime spacetime;
  bool tracks_available = false;
  std::string tracks_missing;
  std::vector<double> frame_time;
  ClusterTracks tracks;
  double presence = nan;         ///< share of frames with a tracked cluster
  std::size_t typical_clusters = 0;
  double cluster_speed = nan;    ///< duration-weighted mean of the tracks' speeds
  double member_velocity = nan;  ///< of the disks inside the clusters found
  double longest_track_laps = nan;

  Classification classification;
};

/// crossings: the run's table; frames: times (increasing) and a loader of
/// frame k's positions (x, y interleaved, n pairs); only frames with
/// t_begin <= t <= t_end are used. transient: the hook of part b (a
/// stationarity test); true gives the verdict "transient".
[[nodiscard]] FlowAnalysis analyse_flow(const CrossingEvents& crossings, double t_begin, double t_end, std::size_t n,
                                        double L, std::span<const double> frame_time,
                                        const std::function<std::vector<double>(std::size_t)>& positions,
                                        const FlowAnalysisOptions& options = {}, bool transient = false);

}  // namespace granflow::analysis
