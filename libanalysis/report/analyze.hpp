#pragma once
// `granflow analyze`: what one run did (scene, state of the flow, clustering,
// its onset, the cluster's size and speed, energy plateaus) and, over several
// runs, how long uniform flow survives. Every choice the issue leaves open is
// an option here with its default; libanalysis/README.md ("granflow analyze")
// says why each default is what it is.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "libanalysis/classify/flow_analysis.hpp"
#include "libanalysis/clusters/cluster.hpp"
#include "libanalysis/energy/series_stats.hpp"
#include "libanalysis/energy/trend.hpp"
#include "libanalysis/flux/flux.hpp"
#include "libanalysis/lifetimes/episodes.hpp"
#include "libanalysis/lifetimes/exponential.hpp"
#include "libanalysis/lifetimes/kaplan_meier.hpp"
#include "libanalysis/report/run_input.hpp"
#include "libanalysis/onset/onset.hpp"
#include "libanalysis/spectra/periodicity.hpp"

namespace granflow::analysis::report {

inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();

struct AnalyzeOptions {
  /// Flux, spectrum, onset and plateaus start here; < 0: min(300, t_reached / 4)
  /// (300 is the paper's end of the transient at L = 1002).
  double transient = -1.0;
  double dt_flux = 10.0;  ///< Delta t of Phi(t) (the paper's 10)
  /// Static when the last mean E is below this; <= 0: the run's own
  /// stop.mean_E_below when it set one, else default_static_below.
  double static_below = 0.0;
  double default_static_below = 1e-4;
  double accelerated_above = 500.0;  ///< docs/model.md result 5
  /// Onset reference window: [transient, transient + min(reference_length, (t_reached - transient) / 4)).
  double reference_length = 700.0;
  double onset_window = 200.0;      ///< sliding window of the onset statistic (20 bins of Delta t = 10)
  std::size_t min_flux_bins = 32;   ///< fewer bins after the transient: no spectrum (too short)
  PeriodicityOptions periodicity{};  ///< red-noise verdict at alpha = 0.01
  ClusterOptions cluster{};
  /// Cluster speed and v_c agree when |v - v_c| <= tolerance v_c.
  double speed_tolerance = 0.05;
  std::size_t spacetime_frames = 400;  ///< at most this many frames kept for the space-time diagram
  /// The zoomed space-time panel covers the last zoom_periods T (at least
  /// 20, at most 150 frames; the last 100 frames when there is no T).
  double zoom_periods = 2.0;
  /// The class verdict (cluster, density wave, lapping, noise) from the
  /// crossings and snapshots after the transient; its cluster options are
  /// replaced by `cluster` above so --cluster-smoothing / --cluster-threshold act on both.
  FlowAnalysisOptions flow_class{};
  /// Plateaus and the uniform state need a stationary mean E (trend test);
  /// a rising or falling one is a transient, an imprecise one undecided.
  TrendOptions trend{};
  /// The flow state is a class (uniform against growing), not a plateau
  /// value: its stationarity allows a change up to the mean (class_trend_options).
  TrendOptions state_trend = class_trend_options();
  double onset_alpha = OnsetOptions{}.alpha;  ///< false alarms per run against AR(1) red noise
  /// Episodes of the geometric detector (a cluster present in consecutive
  /// snapshots, one-frame misses bridged); one of at least this many
  /// snapshots after a located onset makes the run clustered.
  EpisodeOptions episodes{};
  std::size_t min_episode_frames = 10;
};

/// A part of the summary that may be missing (no snapshots, series too short).
struct Part {
  bool available = false;
  std::string missing;  ///< why not, when not available
};

struct SceneSummary {
  std::string path, name;
  std::int64_t n = 0, n_s = 0;
  double L = nan, rho = nan, sin_theta = nan, t_end = nan, t_reached = nan;
  bool completed = false;
  std::string end, failure;
  std::vector<std::string> flags;  ///< RunInput::flags: not a good, finished run
};

struct FlowState : Part {
  /// accelerated | static | uniform | transient | undecided | unknown.
  /// uniform: mean E stationary (trend test) over the last plateau;
  /// transient: still rising or falling there (no verdict yet);
  /// undecided: no significant trend, but too imprecise for a plateau.
  std::string state = "unknown";
  std::string why;                ///< the rule that decided
  double final_mean_E = nan, max_mean_E = nan;
  double static_below = nan, accelerated_above = nan;
  bool growing = false;  ///< mean E rose significantly over the three steps of the last half
  TrendResult trend;     ///< of mean E over the last plateau window (after onset, else from the transient)
};

struct FluxSummary : Part {
  double t_begin = nan, t_end = nan, dt = nan;  ///< whole bins in [t_begin, t_end)
  std::size_t bins = 0;
  std::size_t down = 0, up = 0;  ///< crossings inside those bins
  double mean_Phi = nan, sd_Phi = nan;
};

struct ClusteringVerdict : Part {
  /// The run is clustered: the class verdict (flow_class) is "cluster". The
  /// two older detectors stay below, each with its own meaning.
  bool clustered = false;
  bool flux_line = false;  ///< the flux after the transient has a line above red noise
  bool geometric = false;  ///< onset located and a cluster in >= half the snapshots after it
  /// onset located and a cluster episode of >= min_episode_frames snapshots
  /// after it (one that formed and dissolved within the run counts)
  bool episode = false;
  double p_red = nan, p_red_chi_square = nan, p_white = nan, alpha = nan;
  double period = nan;  ///< T of the tested line (refined), whether or not significant
  double v_c = nan;     ///< L / T
  double t_begin = nan;
  std::size_t bins = 0;
};

/// The class of the density structure and its evidence (classify/).
struct FlowClassSummary : Part {
  std::string verdict = "undecided";  ///< cluster | density wave | lapping | noise | transient | undecided
  std::vector<std::string> evidence;
  double t_begin = nan, t_end = nan;
  double mean_velocity = nan;  ///< <u> of the disks, from the net crossings
  // Crossing spectrum (point process, no bins).
  bool crossing_available = false;
  std::string crossing_missing;
  bool flux_line = false;
  std::size_t events = 0;
  double p = nan, alpha = nan, frequency = nan, period = nan, ratio = nan;
  double lap_frequency = nan, fastest_lap_frequency = nan, delta = nan, f_max = nan;
  std::size_t lap_harmonic = 0;
  // Snapshots.
  std::size_t frames = 0;
  double frame_dt = nan;
  std::vector<std::string> cadence;  ///< what the snapshot spacing cannot resolve
  bool spacetime_available = false;
  std::string spacetime_missing;
  std::size_t mode = 0;  ///< dominant resolved mode (0: none)
  double mode_power = nan, phase_speed = nan;
  std::vector<ModeSummary> modes;
  double growth_begin = nan, growth_end = nan;
  bool tracks_available = false;
  std::string tracks_missing;
  double presence = nan, cluster_speed = nan, member_velocity = nan;
  std::size_t typical_clusters = 0, max_clusters = 0;
  std::vector<TrackedCluster> clusters;  ///< every tracked one (the time series stay out of the text and JSON)
  /// How the tracks ended: dissolved inside the record, merged into another
  /// body, or still there at the last frame (track_lifetimes: censored).
  std::size_t dissolved = 0, merged = 0, alive_at_end = 0;
  double flux_over_cluster = nan;
  bool flux_matches_clusters = false;
  double body_speed = nan;  ///< the speed the cluster test compared with its disks'
};

struct OnsetSummary : Part {
  bool censored = true;
  /// Censored, yet the flux is clustered: clustering began before the end
  /// of the reference window, so the lifetime is unknown (not censored at t_end).
  bool before_reference = false;
  double t_onset = nan, t_detect = nan, t_end = nan;
  double reference_begin = nan, reference_end = nan, window = nan, threshold = nan;
  double p_value = nan, alpha = nan, phi = nan;  ///< AR(1) surrogate null (detect_onset)
};

struct ClusterGeometry : Part {
  double t_from = nan;  ///< snapshots at or after this time (onset, else the transient)
  std::size_t snapshots = 0, found = 0;
  double length = nan, length_error = nan;
  double core_length = nan, core_length_error = nan;
  double height = nan, height_error = nan;
  double particles = nan;  ///< mean number inside
};

struct SpeedSummary : Part {
  double speed = nan, error = nan;  ///< of the unwrapped centre against t
  /// Snapshots used: the longest run of consecutive frames with a cluster
  /// (a gap could hide a lap, which nearest-image unwrapping cannot see).
  std::size_t points = 0;
  double t_begin = nan, t_end = nan;
  double v_c = nan, relative_difference = nan, tolerance = nan;  ///< (speed - v_c) / v_c
  bool agrees = false;
};

struct Plateau : Part {
  double t_begin = nan, t_end = nan;  ///< samples with t_begin <= t < t_end
  SeriesStats stats;
  TrendResult trend;  ///< a plateau only when trend.verdict is stationary
  [[nodiscard]] bool stationary() const { return available && trend.verdict == Trend::stationary; }
};

/// Presence of the geometric detector's cluster over the snapshots from
/// t_from: episodes, each dissolved or censored at the last snapshot.
struct ClusterEpisodes : Part {
  std::vector<Episode> episodes;
  std::size_t dissolved = 0;
  std::size_t longest_frames = 0;
};

struct EnergySummary {
  Plateau before, after;  ///< mean E: [transient, t_onset) and [t_onset, end] (before: to the end when censored)
  std::int64_t tracked = 0;  ///< particle of E_tracked (1: E_1)
  Plateau tracked_before, tracked_after;
};

struct RunSummary {
  SceneSummary scene;
  double transient = nan, dt_flux = nan;
  FlowState flow;
  FluxSummary flux;
  ClusteringVerdict clustering;
  FlowClassSummary flow_class;
  OnsetSummary onset;
  ClusterGeometry cluster;
  SpeedSummary speed;
  EnergySummary energy;
  ClusterEpisodes cluster_episodes;
};

/// What the figures need beyond the summary.
struct RunSeries {
  FluxSeries flux;  ///< from t = 0 to the end, every bin
  bool have_spectrum = false;
  PeriodicityReport periodicity;
  // Space-time diagram: density rows (frames x bins, row-major) over the
  // whole run (strided to at most spacetime_frames), and every frame of the
  // zoomed end.
  std::vector<double> density_time;
  std::vector<double> density;
  std::vector<double> zoom_time;
  std::vector<double> zoom_density;
  std::size_t density_bins = 0;
  double density_bin_width = nan;
  // Cluster centre (unwrapped) where one was found after t_from.
  std::vector<double> centre_time, centre;
  bool have_flow_class = false;
  FlowAnalysis flow_class;  ///< crossing and space-time spectra for the figures
};

struct RunReport {
  RunSummary summary;
  RunSeries series;
};

/// Never throws for a short or empty series (those parts are marked
/// missing); a snapshot loader that throws (a damaged frame) propagates.
[[nodiscard]] RunReport analyze_run(const RunInput& run, const AnalyzeOptions& options = {});

struct EnsembleSummary : Part {
  std::size_t runs = 0;
  std::size_t accelerated = 0, static_ = 0, uniform = 0, unknown = 0, clustered = 0;
  std::size_t transient = 0, undecided = 0, flagged = 0;
  double confidence = 0.95;
  /// Uniform-flow lifetimes of the runs that enter (state uniform, onset assessed):
  /// t_onset (event) or t_end (censored), from t = 0.
  std::vector<std::string> names;  ///< their paths
  std::vector<double> times;
  std::vector<int> observed;
  std::vector<std::string> excluded;  ///< "path: why"
  KaplanMeier survival;
  MedianLifetime median;
  ExponentialFit exponential;
  /// Clusters until they dissolve: every episode of every run, from its first
  /// snapshot to the first snapshot without it (censored at the last one).
  Part cluster_life;
  std::vector<double> cluster_times;
  std::vector<int> cluster_observed;
  KaplanMeier cluster_survival;
  MedianLifetime cluster_median;
  /// The same from the tracker's births and deaths (track_lifetimes): every
  /// tracked cluster of every run, observed when it dissolved, censored when
  /// it merged or was alive at the end.
  Part tracked_life;
  std::vector<double> tracked_times;
  std::vector<int> tracked_observed;
  KaplanMeier tracked_survival;
  MedianLifetime tracked_median;
};
[[nodiscard]] EnsembleSummary analyze_ensemble(std::span<const RunSummary> runs, double confidence = 0.95);

}  // namespace granflow::analysis::report
