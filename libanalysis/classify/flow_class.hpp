#pragma once
// Cluster, density wave, lapping or noise: the class of a run's density
// structure, decided from three measurements that each see a different
// thing, with the evidence kept beside the verdict.
//   - the crossing spectrum (flux/crossing_spectrum): is there a line, and
//     is it at (a multiple of) the disks' own lap frequency <u> / L?
//   - the tracked clusters (clusters/tracking): a localised dense body that
//     persists, its speed against the mean velocity of the disks inside it;
//   - the space-time spectrum (clusters/spacetime): the dominant mode's
//     phase speed against the disks' mean velocity.

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace granflow::analysis {

enum class FlowClass { noise, lapping, density_wave, cluster, transient, undecided };
[[nodiscard]] const char* to_string(FlowClass c);

struct ClassifyOptions {
  /// A cluster is present when tracked clusters cover at least this share of
  /// the analysed frames.
  double min_presence = 0.5;
  /// Travels with its disks: |v_cluster - v_members| <= this x |v_members|.
  double with_disks_tolerance = 0.25;
  /// Tracks shorter than this many laps give no reliable body speed (a body
  /// that breaks up and re-forms); the dominant mode's phase speed is used
  /// for the body instead when it is resolved.
  double min_track_laps = 1.0;
  /// A flux line at j <u> / L (j = 1..max_harmonic) within this fraction is lapping.
  double lap_tolerance = 0.05;
  std::size_t max_harmonic = 4;
  /// A mode is a wave of its own when its phase speed differs from <u> by
  /// more than this x |<u>| and its power exceeds wave_power (1: independent
  /// uniform disks).
  double wave_speed_tolerance = 0.25;
  double wave_power = 4.0;
};

/// What the classifier is given (NaN / false: not measured).
struct ClassInput {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  bool transient = false;  ///< hook: a stationarity test (not part of this module) says "still changing"
  double L = nan;
  double mean_velocity = nan;  ///< <u> of all disks (its lap frequency is <u> / L)
  // Crossing spectrum.
  bool flux_available = false, flux_line = false;
  double flux_frequency = nan, flux_p = nan;
  // Tracked clusters (only when the snapshots resolve them).
  bool tracks_available = false;
  double presence = nan;          ///< share of frames with a tracked cluster
  std::size_t clusters = 0;       ///< tracked clusters alive at once, typical (rounded mean over clustered frames)
  double cluster_speed = nan;     ///< mean over tracks, weighted by duration
  double longest_track_laps = nan;  ///< |laps| of the longest track
  double member_velocity = nan;   ///< mean velocity of the disks inside clusters
  // Space-time spectrum (only resolved modes).
  bool spacetime_available = false;
  std::size_t mode = 0;           ///< dominant resolved mode m (0: none)
  double mode_power = nan, mode_phase_speed = nan;
};

struct Classification {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  FlowClass verdict = FlowClass::undecided;
  std::vector<std::string> evidence;  ///< one line each, in the order tested
  /// The flux line's frequency over |v_cluster| / L: the number of clusters
  /// passing x_f per lap of one (NaN without both); checked against clusters.
  double flux_over_cluster = nan;
  bool flux_matches_clusters = false;
  std::size_t lap_harmonic = 0;  ///< j of the flux line at j <u> / L (0: not at a lap harmonic)
  double body_speed = nan;       ///< the speed the cluster test used (tracks, or the dominant mode's phase speed)
};

[[nodiscard]] Classification classify_flow(const ClassInput& in, const ClassifyOptions& options = {});

}  // namespace granflow::analysis
