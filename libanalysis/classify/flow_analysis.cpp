#include "libanalysis/classify/flow_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>

#include "libsim/core/format.hpp"

namespace granflow::analysis {

namespace {
std::string num(double x) { return sim::format_4g(x); }
}  // namespace

FlowAnalysis analyse_flow(const CrossingEvents& ev, double t0, double t1, std::size_t n, double L,
                          std::span<const double> frame_time,
                          const std::function<std::vector<double>(std::size_t)>& positions,
                          const FlowAnalysisOptions& o, bool transient) {
  if (!(L > 0.0)) throw std::invalid_argument("analyse_flow: L = " + num(L) + " must be positive");
  FlowAnalysis r;
  r.t_begin = t0;
  r.t_end = t1;
  try {
    r.crossing = crossing_spectrum(ev, t0, t1, n, o.crossing);
    r.crossing_available = true;
    r.mean_velocity = r.crossing.lap_frequency * L;
  } catch (const std::invalid_argument& e) {
    r.crossing_missing = e.what();
  }
  if (!std::isfinite(r.mean_velocity) && n > 0 && t1 > t0) {
    double net = 0.0;
    for (std::size_t j = 0; j < ev.time.size(); ++j)
      if (ev.time[j] >= t0 && ev.time[j] < t1) net += ev.direction[j];
    r.mean_velocity = net * L / (static_cast<double>(n) * (t1 - t0));
  }
  const double u = r.mean_velocity;

  // Frames in the window; they must be evenly spaced for the 2D FFT.
  std::vector<std::size_t> idx;
  for (std::size_t k = 0; k < frame_time.size(); ++k)
    if (frame_time[k] >= t0 && frame_time[k] <= t1) idx.push_back(k);
  r.frames = idx.size();
  bool even = idx.size() >= 2;
  if (even) {
    r.frame_dt = (frame_time[idx.back()] - frame_time[idx.front()]) / static_cast<double>(idx.size() - 1);
    for (std::size_t i = 1; i < idx.size(); ++i)
      if (std::fabs(frame_time[idx[i]] - frame_time[idx[i - 1]] - r.frame_dt) > o.even_tolerance * r.frame_dt)
        even = false;
  }
  const std::string none = idx.empty() ? "no snapshots in t = " + num(t0) + " .. " + num(t1)
                           : idx.size() < 8 ? std::to_string(idx.size()) + " snapshots in t = " + num(t0) + " .. " + num(t1) + ", need 8"
                           : !even ? "snapshot times are not evenly spaced"
                                   : std::string();
  const bool frames_ok = none.empty() && positions;
  const bool step_ok = frames_ok && std::isfinite(u) && std::fabs(u) * r.frame_dt <= o.max_step_fraction * L;
  if (frames_ok && !step_ok) {
    r.cadence.push_back("snapshots every " + num(r.frame_dt) + " are too coarse to track clusters: the disks move " +
                        num(std::fabs(u) * r.frame_dt / L) + " L between frames (need <= " +
                        num(o.max_step_fraction) + " L, i.e. snapshot_every <= " +
                        num(o.max_step_fraction * L / std::fabs(u)) + ")");
  }

  if (frames_ok) {
    DensityField field;
    field.L = L;
    field.t0 = frame_time[idx.front()];
    field.dt = r.frame_dt;
    field.bins = std::max<std::size_t>(4, static_cast<std::size_t>(std::llround(L / o.density_bin_width)));
    std::vector<std::vector<Body>> found;
    std::vector<double> prev_x;
    std::vector<Body> prev_c;
    const std::size_t cbins = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(L / o.cluster.density.bin_width)));
    double mv = 0.0;
    std::size_t mv_n = 0;
    std::vector<double> x(n), y(n);
    for (std::size_t k : idx) {
      const std::vector<double> xy = positions(k);
      if (xy.size() != 2 * n)
        throw std::invalid_argument("snapshot frame " + std::to_string(k) + " holds " + std::to_string(xy.size() / 2) +
                                    " positions, not n = " + std::to_string(n));
      for (std::size_t i = 0; i < n; ++i) {
        x[i] = xy[2 * i];
        y[i] = xy[2 * i + 1];
      }
      add_frame(field, x);
      r.frame_time.push_back(frame_time[k]);
      if (step_ok) {
        std::vector<Body> c = find_bodies(x, y, L, o.cluster, o.merge_gap, o.tracking.continue_fraction);
        if (!prev_x.empty())
          for (const Body& pc : prev_c) {
            if (!pc.strong) continue;  // the disks of the dense bodies, not of their faint outlines
            const double v = member_velocity(pc.cluster, cbins, prev_x, x, L, r.frame_dt);
            if (std::isfinite(v)) {
              mv += v;
              ++mv_n;
            }
          }
        prev_x = x;
        prev_c = c;
        found.push_back(std::move(c));
      }
    }
    // Which modes the cadence resolves is decided inside space_time; say it here.
    try {
      r.spacetime = space_time(field, u, o.spacetime);
      r.spacetime_available = true;
      std::size_t resolved = 0;
      for (const ModeSummary& m : r.spacetime.modes) resolved += m.resolved ? 1 : 0;
      if (resolved < r.spacetime.modes.size())
        r.cadence.push_back("space-time spectrum: snapshots every " + num(r.frame_dt) + " resolve " +
                            std::to_string(resolved) + " of " + std::to_string(r.spacetime.modes.size()) +
                            " modes (mode m needs L / (2 m dt) >= " + num(o.spacetime.speed_margin) + " |<u>| = " +
                            num(o.spacetime.speed_margin * std::fabs(u)) + ")");
    } catch (const std::invalid_argument& e) {
      r.spacetime_missing = e.what();
    }
    if (step_ok) {
      r.tracks = track_clusters(r.frame_time, found, L, u, o.tracking);
      r.tracks_available = true;
      r.presence = static_cast<double>(r.tracks.frames_with_cluster) / static_cast<double>(r.frame_time.size());
      double s = 0.0, c = 0.0;
      for (std::size_t k : r.tracks.count)
        if (k > 0) {
          s += static_cast<double>(k);
          c += 1.0;
        }
      r.typical_clusters = c > 0.0 ? static_cast<std::size_t>(std::llround(s / c)) : 0;
      double vs = 0.0, ws = 0.0;
      for (const TrackedCluster& t : r.tracks.clusters) {
        const double w = t.death - t.birth;
        vs += w * t.speed;
        ws += w;
      }
      if (ws > 0.0) r.cluster_speed = vs / ws;
      for (const TrackedCluster& t : r.tracks.clusters)
        if (!(std::fabs(t.laps) <= r.longest_track_laps)) r.longest_track_laps = std::fabs(t.laps);
      if (mv_n) r.member_velocity = mv / static_cast<double>(mv_n);
    } else {
      r.tracks_missing = r.cadence.empty() ? "no mean disk velocity" : r.cadence.front();
    }
  } else {
    r.spacetime_missing = r.tracks_missing = positions ? none : "no snapshot loader";
  }

  ClassInput ci;
  ci.transient = transient;
  ci.L = L;
  ci.mean_velocity = u;
  ci.flux_available = r.crossing_available;
  if (r.crossing_available) {
    ci.flux_line = r.crossing.significant;
    ci.flux_frequency = r.crossing.frequency_refined;
    ci.flux_p = r.crossing.p_value;
  }
  ci.tracks_available = r.tracks_available;
  ci.presence = r.presence;
  ci.clusters = r.typical_clusters;
  ci.cluster_speed = r.cluster_speed;
  ci.longest_track_laps = r.longest_track_laps;
  ci.member_velocity = r.member_velocity;
  ci.spacetime_available = r.spacetime_available;
  if (r.spacetime_available && r.spacetime.dominant < r.spacetime.modes.size()) {
    const ModeSummary& m = r.spacetime.modes[r.spacetime.dominant];
    ci.mode = m.m;
    ci.mode_power = m.power;
    ci.mode_phase_speed = m.phase_speed;
  }
  r.classification = classify_flow(ci, o.classify);
  for (const std::string& s : r.cadence) r.classification.evidence.push_back("cadence: " + s);
  return r;
}

}  // namespace granflow::analysis
