#include "libanalysis/report/analyze.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

#include "libsim/core/format.hpp"
#include "libanalysis/flux/flux_spectrum.hpp"
#include "libanalysis/onset/onset.hpp"

namespace granflow::analysis::report {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

std::string num(double x) { return sim::format_4g(x); }

// Mean E rose in each of three steps between four equal windows over the
// second half of [t_begin, t_end], each step beyond two combined standard
// errors, and by at least half in all. A plateau (uniform flow) or a single
// step up (clustering) does not pass; steady acceleration does.
bool kept_growing(std::span<const double> t, std::span<const double> E, double t_begin, double t_end) {
  const double a = t_begin + 0.5 * (t_end - t_begin);
  const double w = 0.25 * (t_end - a);
  if (!(w > 0.0)) return false;
  SeriesStats prev;
  for (int j = 0; j < 4; ++j) {
    const double lo = a + j * w, hi = j == 3 ? inf : a + (j + 1) * w;
    const SeriesStats s = window_stats(t, E, lo, hi);
    if (s.n < 4 || !std::isfinite(s.standard_error)) return false;
    if (j > 0) {
      const double need = 2.0 * std::hypot(s.standard_error, prev.standard_error);
      if (!(s.mean - prev.mean > need)) return false;
    }
    if (j == 3) {
      const SeriesStats first = window_stats(t, E, a, a + w);
      if (!(s.mean >= 1.5 * first.mean)) return false;
    }
    prev = s;
  }
  return true;
}

void flow_state(const RunInput& in, const AnalyzeOptions& o, double transient, FlowState& f) {
  f.static_below = o.static_below > 0.0 ? o.static_below
                   : in.stop_mean_E_below > 0.0 ? in.stop_mean_E_below
                                                : o.default_static_below;
  f.accelerated_above = o.accelerated_above;
  if (in.mean_E.empty()) {
    f.missing = "no mean E series in the file";
    return;
  }
  f.available = true;
  f.final_mean_E = in.mean_E.back();
  f.max_mean_E = *std::max_element(in.mean_E.begin(), in.mean_E.end());
  f.growing = kept_growing(in.energy_time, in.mean_E, std::min(transient, in.t_reached), in.t_reached);
  if (in.end.find("mean E below") != std::string::npos) {
    f.state = "static";
    f.why = "the run stopped on its stop.mean_E_below";
  } else if (f.final_mean_E < f.static_below) {
    f.state = "static";
    f.why = "mean E at the end is below " + num(f.static_below);
  } else if (in.end.find("mean E above") != std::string::npos) {
    f.state = "accelerated";
    f.why = "the run stopped on its stop.mean_E_above";
  } else if (f.max_mean_E > f.accelerated_above) {
    f.state = "accelerated";
    f.why = "mean E exceeded " + num(f.accelerated_above);
  } else if (f.growing) {
    f.state = "accelerated";
    f.why = "mean E kept growing over the last half of the run";
  } else {
    f.state = "uniform";
    f.why = "mean E stayed between " + num(f.static_below) + " and " + num(f.accelerated_above) +
            " without growing";
  }
}

Plateau plateau(std::span<const double> t, std::span<const double> x, double t_begin, double t_end,
                const TrendOptions& trend) {
  Plateau p;
  p.t_begin = t_begin;
  p.t_end = t_end;
  p.stats = window_stats(t, x, t_begin, t_end);
  p.trend = window_trend(t, x, t_begin, t_end, trend);
  if (p.stats.n < 2) p.missing = "fewer than 2 samples in t = " + num(t_begin) + " .. " + num(t_end);
  else p.available = true;
  return p;
}

}  // namespace

RunReport analyze_run(const RunInput& in, const AnalyzeOptions& o) {
  RunReport rep;
  RunSummary& s = rep.summary;
  RunSeries& ser = rep.series;
  s.scene = {in.path, in.name, in.n, in.n_s, in.L, in.rho(), in.sin_theta, in.t_end, in.t_reached,
             in.completed, in.end, in.failure, in.flags};
  const double t_end = in.t_reached;
  s.transient = o.transient >= 0.0 ? o.transient : std::min(300.0, t_end / 4.0);
  s.dt_flux = o.dt_flux;
  const double transient = s.transient;

  flow_state(in, o, transient, s.flow);

  // Phi(t) in whole bins from t = 0 (any partial last bin dropped).
  if (!(t_end > o.dt_flux)) {
    s.flux.missing = "the run is shorter than one flux bin (t reached " + num(t_end) + ")";
  } else {
    ser.flux = bin_flux({in.crossing_time, in.crossing_particle, in.crossing_direction}, 0.0, t_end, o.dt_flux);
    const std::size_t first = ser.flux.first_bin_from(transient);
    FluxSummary& fl = s.flux;
    fl.dt = o.dt_flux;
    fl.bins = ser.flux.size() - first;
    if (fl.bins == 0) {
      fl.missing = "no whole flux bin after the transient (t = " + num(transient) + ")";
    } else {
      fl.available = true;
      fl.t_begin = ser.flux.bin_start(first);
      fl.t_end = ser.flux.bin_start(ser.flux.size());
      const SeriesStats st = series_stats(std::span<const double>(ser.flux.net).subspan(first));
      fl.mean_Phi = st.mean;
      fl.sd_Phi = st.stddev;
      for (std::size_t k = first; k < ser.flux.size(); ++k) {
        fl.down += static_cast<std::size_t>(ser.flux.down[k]);
        fl.up += static_cast<std::size_t>(ser.flux.up[k]);
      }
    }
  }

  // Clustered or not: a line in the flux spectrum above red noise.
  ClusteringVerdict& cv = s.clustering;
  cv.alpha = o.periodicity.alpha;
  if (!s.flux.available) {
    cv.missing = s.flux.missing;
  } else if (s.flux.bins < o.min_flux_bins) {
    cv.missing = "series too short: " + std::to_string(s.flux.bins) + " flux bins after the transient, need " +
                 std::to_string(o.min_flux_bins);
  } else if (!(s.flux.sd_Phi > 0.0)) {
    cv.missing = "the flux is constant after the transient";
  } else {
    try {
      const FluxPeriodicity fp = flux_periodicity(ser.flux, transient, in.L, o.periodicity);
      ser.periodicity = fp.report;
      ser.have_spectrum = true;
      cv.available = true;
      cv.flux_line = fp.report.periodic;
      cv.clustered = cv.flux_line;  // the geometry may add to it below
      cv.p_red = fp.report.p_red;
      cv.p_red_chi_square = fp.report.p_red_chi_square;
      cv.p_white = fp.report.white.p_value;
      cv.period = fp.period;
      cv.v_c = fp.speed;
      cv.t_begin = fp.t_begin;
      cv.bins = fp.report.samples;
    } catch (const std::exception& e) {
      cv.missing = std::string("flux spectrum failed: ") + e.what();
    }
  }

  // Onset of clustering, or censored at the end.
  OnsetSummary& on = s.onset;
  on.window = o.onset_window;
  on.alpha = o.onset_alpha;
  on.reference_begin = transient;
  on.reference_end = transient + std::min(o.reference_length, (t_end - transient) / 4.0);
  if (!s.flux.available) {
    on.missing = s.flux.missing;
  } else if (s.flux.bins < o.min_flux_bins || t_end - on.reference_end < 2.0 * o.onset_window) {
    on.missing = "series too short for the onset test: needs " + std::to_string(o.min_flux_bins) +
                 " flux bins after the transient and two windows (" + num(2.0 * o.onset_window) +
                 ") after the reference window";
  } else if (!(s.flux.sd_Phi > 0.0)) {
    on.missing = "the flux is constant after the transient";
  } else {
    try {
      OnsetOptions oo;
      oo.reference_begin = on.reference_begin;
      oo.reference_end = on.reference_end;
      oo.window = o.onset_window;
      oo.alpha = o.onset_alpha;
      const OnsetResult r = detect_onset(ser.flux.net, ser.flux.t0, ser.flux.dt, oo);
      on.available = true;
      on.censored = r.censored;
      on.t_onset = r.t_onset;
      on.t_detect = r.t_detect;
      on.t_end = r.t_end;
      on.threshold = r.threshold;
      on.p_value = r.p_value;
      on.phi = r.phi;
      on.before_reference = r.censored && cv.available && cv.flux_line;
    } catch (const std::exception& e) {
      on.missing = std::string("onset test failed: ") + e.what();
    }
  }
  const bool onset_seen = on.available && !on.censored;

  // Snapshots: the cluster after onset (else after the transient), and the
  // density rows of the space-time diagram over the whole run.
  ClusterGeometry& cg = s.cluster;
  cg.t_from = onset_seen ? on.t_onset : transient;
  const std::size_t frames = in.snapshot_time.size();
  std::vector<Cluster> clusters;
  std::vector<double> cluster_t;
  if (frames == 0 || !in.snapshot_positions) {
    cg.missing = "no snapshots in the file";
  } else {
    const std::size_t stride = std::max<std::size_t>(1, (frames + o.spacetime_frames - 1) / std::max<std::size_t>(o.spacetime_frames, 1));
    std::size_t zoom = std::min<std::size_t>(frames, 100);
    if (frames >= 2 && std::isfinite(cv.period)) {
      const double every = (in.snapshot_time.back() - in.snapshot_time.front()) / static_cast<double>(frames - 1);
      const double want = every > 0.0 ? std::ceil(o.zoom_periods * cv.period / every) : 100.0;
      zoom = std::min(frames, static_cast<std::size_t>(std::clamp(want, 20.0, 150.0)));
    }
    const std::size_t zoom_first = frames - zoom;
    std::vector<double> x(static_cast<std::size_t>(in.n)), y(x.size());
    for (std::size_t k = 0; k < frames; ++k) {
      const bool row = k % stride == 0;
      const bool zoomed = k >= zoom_first;
      const bool for_cluster = in.snapshot_time[k] >= cg.t_from;
      if (!row && !zoomed && !for_cluster) continue;
      const std::vector<double> xy = in.snapshot_positions(k);
      if (xy.size() != 2 * x.size())
        throw std::invalid_argument("snapshot frame " + std::to_string(k) + " holds " + std::to_string(xy.size() / 2) +
                                    " positions, not n = " + std::to_string(in.n));
      for (std::size_t i = 0; i < x.size(); ++i) {
        x[i] = xy[2 * i];
        y[i] = xy[2 * i + 1];
      }
      if (row || zoomed) {
        const DensityProfile p = coarse_density(x, in.L, o.cluster.density);
        ser.density_bins = p.bins();
        ser.density_bin_width = p.bin_width;
        if (row) {
          ser.density_time.push_back(in.snapshot_time[k]);
          ser.density.insert(ser.density.end(), p.density.begin(), p.density.end());
        }
        if (zoomed) {
          ser.zoom_time.push_back(in.snapshot_time[k]);
          ser.zoom_density.insert(ser.zoom_density.end(), p.density.begin(), p.density.end());
        }
      }
      if (for_cluster) {
        clusters.push_back(find_cluster(x, y, in.L, o.cluster));
        cluster_t.push_back(in.snapshot_time[k]);
      }
    }
    cg.snapshots = clusters.size();
    const ClusterSummary cs = summarise_clusters(clusters);
    cg.found = cs.found;
    if (cv.available) {
      const ClusteredVerdict v = clustered_verdict(cv.flux_line, onset_seen, cs);
      cv.geometric = v.geometric;
      cv.clustered = v.clustered();
    }
    ClusterEpisodes& ce = s.cluster_episodes;
    if (!clusters.empty()) {
      std::vector<std::uint8_t> present(clusters.size());
      for (std::size_t k = 0; k < clusters.size(); ++k) present[k] = clusters[k].found ? 1 : 0;
      ce.available = true;
      ce.episodes = presence_episodes(cluster_t, present, o.episodes);
      for (const Episode& e : ce.episodes) {
        ce.dissolved += e.dissolved;
        ce.longest_frames = std::max(ce.longest_frames, e.frames);
      }
      if (cv.available && onset_seen && ce.longest_frames >= o.min_episode_frames) {
        cv.episode = true;
        cv.clustered = true;
      }
    } else {
      ce.missing = "no snapshots at or after t = " + num(cg.t_from);
    }
    if (cg.snapshots == 0) {
      cg.missing = "no snapshots at or after t = " + num(cg.t_from);
    } else if (cg.found == 0) {
      cg.missing = "no cluster in any of the " + std::to_string(cg.snapshots) + " snapshots from t = " + num(cg.t_from);
    } else {
      cg.available = true;
      cg.length = cs.mean_length;
      cg.length_error = cs.length_error;
      cg.core_length = cs.mean_core_length;
      cg.core_length_error = cs.core_length_error;
      cg.height = cs.mean_height;
      cg.height_error = cs.height_error;
      double parts = 0.0;
      for (const Cluster& c : clusters)
        if (c.found) parts += static_cast<double>(c.particles);
      cg.particles = parts / static_cast<double>(cg.found);
    }
  }

  // The class of the density structure, from the crossings and the snapshots
  // after the transient. It alone decides "clustered".
  FlowClassSummary& fc = s.flow_class;
  if (!(t_end > transient) || in.crossing_time.empty()) {
    fc.missing = in.crossing_time.empty() ? "no crossings in the file" : "nothing after the transient";
  } else {
    try {
      FlowAnalysisOptions fo = o.flow_class;
      fo.cluster = o.cluster;
      const auto n = static_cast<std::size_t>(std::max<std::int64_t>(in.n, 0));
      ser.flow_class = analyse_flow({in.crossing_time, in.crossing_particle, in.crossing_direction}, transient, t_end, n,
                                    in.L, in.snapshot_time, in.snapshot_positions, fo);
      ser.have_flow_class = true;
      const FlowAnalysis& a = ser.flow_class;
      fc.available = true;
      fc.verdict = to_string(a.classification.verdict);
      fc.evidence = a.classification.evidence;
      fc.t_begin = a.t_begin;
      fc.t_end = a.t_end;
      fc.mean_velocity = a.mean_velocity;
      fc.crossing_available = a.crossing_available;
      fc.crossing_missing = a.crossing_missing;
      if (a.crossing_available) {
        const CrossingSpectrum& cs = a.crossing;
        fc.flux_line = cs.significant;
        fc.events = cs.events;
        fc.p = cs.p_value;
        fc.alpha = cs.alpha;
        fc.frequency = cs.frequency_refined;
        fc.period = cs.period;
        fc.ratio = cs.ratio;
        fc.lap_frequency = cs.lap_frequency;
        fc.fastest_lap_frequency = cs.fastest_lap_frequency;
        fc.delta = cs.delta;
        fc.f_max = cs.frequency[cs.band_last];
      }
      fc.lap_harmonic = a.classification.lap_harmonic;
      fc.frames = a.frames;
      fc.frame_dt = a.frame_dt;
      fc.cadence = a.cadence;
      fc.spacetime_available = a.spacetime_available;
      fc.spacetime_missing = a.spacetime_missing;
      if (a.spacetime_available) {
        fc.modes = a.spacetime.modes;
        fc.growth_begin = a.spacetime.growth_begin;
        fc.growth_end = a.spacetime.growth_end;
        if (a.spacetime.dominant < a.spacetime.modes.size()) {
          const ModeSummary& m = a.spacetime.modes[a.spacetime.dominant];
          fc.mode = m.m;
          fc.mode_power = m.power;
          fc.phase_speed = m.phase_speed;
        }
      }
      fc.tracks_available = a.tracks_available;
      fc.tracks_missing = a.tracks_missing;
      fc.presence = a.presence;
      fc.cluster_speed = a.cluster_speed;
      fc.member_velocity = a.member_velocity;
      fc.typical_clusters = a.typical_clusters;
      fc.max_clusters = a.tracks.max_count;
      fc.clusters = a.tracks.clusters;
      for (TrackedCluster& c : fc.clusters) {
        c.time.clear();
        c.centre.clear();
        fc.dissolved += c.dissolved() ? 1 : 0;
        fc.merged += c.merged ? 1 : 0;
        fc.alive_at_end += c.alive_at_end ? 1 : 0;
      }
      fc.flux_over_cluster = a.classification.flux_over_cluster;
      fc.flux_matches_clusters = a.classification.flux_matches_clusters;
      fc.body_speed = a.classification.body_speed;
    } catch (const std::invalid_argument& e) {
      // A damaged frame is the reader's (InputError, not invalid_argument) and propagates.
      fc.missing = std::string("class analysis failed: ") + e.what();
    }
  }
  if (cv.available) cv.clustered = fc.available && fc.verdict == "cluster";
  // No onset after the reference window while clustered: the cluster was
  // there before it (by the class verdict, not the binned flux line alone).
  if (on.available) on.before_reference = on.censored && cv.available && cv.clustered;

  // Cluster speed from the centre's motion, against v_c = L / T.
  SpeedSummary& sp = s.speed;
  sp.tolerance = o.speed_tolerance;
  sp.v_c = cv.v_c;
  // The longest run of consecutive snapshots with a cluster (clusters[] is
  // every frame from t_from on, in order).
  std::size_t best_first = 0, best_len = 0;
  for (std::size_t k = 0; k < clusters.size();) {
    if (!clusters[k].found) {
      ++k;
      continue;
    }
    std::size_t len = 0;
    while (k + len < clusters.size() && clusters[k + len].found) ++len;
    if (len > best_len) {
      best_first = k;
      best_len = len;
    }
    k += len;
  }
  std::vector<double> ct, cc;
  for (std::size_t k = best_first; k < best_first + best_len; ++k) {
    ct.push_back(cluster_t[k]);
    cc.push_back(clusters[k].centre);
  }
  if (ct.size() < 3) {
    sp.missing = cg.snapshots == 0 ? cg.missing : "no 3 consecutive snapshots with a cluster";
  } else {
    const ClusterSpeed v = cluster_speed(ct, cc, in.L);
    sp.available = true;
    sp.speed = v.speed;
    sp.error = v.speed_error;
    sp.points = ct.size();
    sp.t_begin = ct.front();
    sp.t_end = ct.back();
    ser.centre_time = ct;
    ser.centre = v.unwrapped;
    if (std::isfinite(sp.v_c) && sp.v_c != 0.0) {
      sp.relative_difference = (sp.speed - sp.v_c) / sp.v_c;
      sp.agrees = std::fabs(sp.relative_difference) <= sp.tolerance;
    }
  }

  // Energy plateaus before and after onset.
  EnergySummary& en = s.energy;
  const double split = onset_seen ? on.t_onset : inf;
  en.before = plateau(in.energy_time, in.mean_E, transient, split, o.trend);
  if (onset_seen) en.after = plateau(in.energy_time, in.mean_E, on.t_onset, inf, o.trend);
  else en.after.missing = on.available ? "no onset: uniform to the end" : "no onset test";
  en.tracked = in.tracked_particle;
  if (in.tracked_particle == 0 || in.E_tracked.size() != in.energy_time.size()) {
    en.tracked_before.missing = en.tracked_after.missing = "no tracked particle in the file";
  } else {
    en.tracked_before = plateau(in.energy_time, in.E_tracked, transient, split, o.trend);
    if (onset_seen) en.tracked_after = plateau(in.energy_time, in.E_tracked, on.t_onset, inf, o.trend);
    else en.tracked_after.missing = en.after.missing;
  }

  // Uniform only once the last plateau is one: mean E stationary there.
  FlowState& f = s.flow;
  if (f.available && f.state == "uniform") {
    const double from = onset_seen ? on.t_onset : transient;
    f.trend = window_trend(in.energy_time, in.mean_E, from, inf, o.state_trend);
    const std::string where = " over t = " + num(from) + " .. end: ";
    switch (f.trend.verdict) {
      case Trend::stationary: f.why += "; mean E stationary" + where + f.trend.why; break;
      case Trend::rising:
      case Trend::falling:
        f.state = "transient";
        f.why = std::string("still ") + (f.trend.verdict == Trend::rising ? "rising" : "falling") + where +
                f.trend.why + " (no verdict yet)";
        break;
      case Trend::undecided:
        f.state = "undecided";
        f.why = "mean E between " + num(f.static_below) + " and " + num(f.accelerated_above) + ", trend" + where +
                f.trend.why;
        break;
    }
  }
  // A state still rising or falling has no class yet: the class verdict says
  // "transient" and nothing is called clustered (the hook of the class module).
  if (f.available && f.state == "transient" && fc.available) {
    fc.evidence.insert(fc.evidence.begin(), "the class would be " + fc.verdict + ", but mean E is " + f.why);
    fc.verdict = to_string(FlowClass::transient);
    if (cv.available) cv.clustered = false;
    if (on.available) on.before_reference = false;
  }
  // A failed run (NaN, an overlap beyond d/2) ended on the numerics, not on
  // the physics: its growth or its clusters say nothing about the flow, so it
  // gets no flow state and no class (its series are still reported).
  if (in.end == "failed") {
    const std::string why = "the run failed" + (in.failure.empty() ? std::string() : ": " + in.failure);
    if (f.available) {
      f.state = "failed";
      f.why = why + " (no flow state from a failed run)";
    }
    fc.available = false;
    fc.verdict.clear();
    fc.missing = "no flow class from a failed run (" + why + ")";
    if (cv.available) cv.clustered = false;
  }
  return rep;
}

EnsembleSummary analyze_ensemble(std::span<const RunSummary> runs, double confidence) {
  EnsembleSummary e;
  e.runs = runs.size();
  e.confidence = confidence;
  for (const RunSummary& r : runs) {
    const std::string& st = r.flow.state;
    if (st == "accelerated") ++e.accelerated;
    else if (st == "static") ++e.static_;
    else if (st == "uniform") ++e.uniform;
    else if (st == "transient") ++e.transient;
    else if (st == "undecided") ++e.undecided;
    else ++e.unknown;
    e.flagged += !r.scene.flags.empty();
    if (r.cluster_episodes.available)
      for (const Episode& ep : r.cluster_episodes.episodes) {
        e.cluster_times.push_back(ep.duration());
        e.cluster_observed.push_back(ep.dissolved ? 1 : 0);
      }
    if (r.flow_class.available && r.flow_class.tracks_available) {
      const Durations d = track_lifetimes(r.flow_class.clusters);
      e.tracked_times.insert(e.tracked_times.end(), d.time.begin(), d.time.end());
      e.tracked_observed.insert(e.tracked_observed.end(), d.observed.begin(), d.observed.end());
    }
    if (r.clustering.available && r.clustering.clustered) ++e.clustered;
    // Transient or undecided mean E says nothing against uniform flow before
    // an onset: such runs enter; accelerated and static ones never flowed uniformly.
    if (st != "uniform" && st != "transient" && st != "undecided") {
      e.excluded.push_back(r.scene.path + ": flow is " + st);
    } else if (!r.onset.available) {
      e.excluded.push_back(r.scene.path + ": " + r.onset.missing);
    } else if (r.onset.before_reference) {
      e.excluded.push_back(r.scene.path + ": clustered before the end of the onset reference window (t = " +
                           num(r.onset.reference_end) + "); lifetime unknown");
    } else {
      e.names.push_back(r.scene.path);
      e.times.push_back(r.onset.censored ? r.onset.t_end : r.onset.t_onset);
      e.observed.push_back(r.onset.censored ? 0 : 1);
    }
  }
  if (!e.cluster_times.empty()) {
    e.cluster_life.available = true;
    e.cluster_survival = kaplan_meier(e.cluster_times, e.cluster_observed, confidence);
    e.cluster_median = median_lifetime(e.cluster_survival);
  } else {
    e.cluster_life.missing = "no cluster episode in any run";
  }
  if (!e.tracked_times.empty()) {
    e.tracked_life.available = true;
    e.tracked_survival = kaplan_meier(e.tracked_times, e.tracked_observed, confidence);
    e.tracked_median = median_lifetime(e.tracked_survival);
  } else {
    e.tracked_life.missing = "no tracked cluster in any run";
  }
  if (e.times.empty()) {
    e.missing = "no run with uniform flow and an onset test";
    return e;
  }
  e.available = true;
  e.survival = kaplan_meier(e.times, e.observed, confidence);
  e.median = median_lifetime(e.survival);
  e.exponential = exponential_mle(e.times, e.observed, confidence);
  return e;
}

}  // namespace granflow::analysis::report
