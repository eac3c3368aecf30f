#include "libanalysis/report/text.hpp"

#include <algorithm>
#include <cmath>
#include <vector>
#include <cstdio>

namespace granflow::analysis::report {

namespace {

// 4 significant digits; "-" for NaN, "inf" for infinity.
std::string g(double v, int digits = 4) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string missing(const Part& p) { return "[missing: " + p.missing + "]"; }

void line(std::string& out, const char* label, const std::string& text) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "  %-11s ", label);
  out += buf;
  out += text;
  out += '\n';
}

// A window mean is only called a plateau when its trend test says
// stationary; otherwise the same numbers are shown as what they are.
std::string plateau(const Plateau& p, bool with_sd) {
  if (!p.available) return missing(p);
  const TrendResult& tr = p.trend;
  std::string s;
  switch (tr.verdict) {
    case Trend::stationary: s = "plateau "; break;
    case Trend::rising: s = "transient (still rising): mean "; break;
    case Trend::falling: s = "transient (still falling): mean "; break;
    case Trend::undecided: s = "undecided (no plateau verdict): mean "; break;
  }
  s += g(p.stats.mean) + " +- " + g(p.stats.standard_error, 2);
  if (with_sd) s += ", sd " + g(p.stats.stddev);
  s += " (t = " + g(p.t_begin, 6) + " .. " + (std::isinf(p.t_end) ? std::string("end") : g(p.t_end, 6)) + ")";
  if (std::isfinite(tr.slope))
    s += ", trend " + g(tr.slope, 3) + " +- " + g(tr.slope_error, 2) + " per unit t (p = " + g(tr.p_value, 2) +
         ", change " + g(tr.change, 3) + ")";
  else if (tr.verdict == Trend::undecided)
    s += ", " + tr.why;
  return s;
}

}  // namespace

std::string format_run(const RunSummary& r) {
  std::string out = "== " + r.scene.name + " (" + r.scene.path + ")\n";
  const SceneSummary& sc = r.scene;
  for (const std::string& flag : sc.flags) line(out, "WARNING", flag);
  std::string ended = sc.end == "running" ? std::string("not finished (running, or killed)") : sc.end;
  if (!sc.failure.empty()) ended += ": " + sc.failure;
  line(out, "scene", "n = " + std::to_string(sc.n) + ", L = " + g(sc.L, 6) + ", rho = " + g(sc.rho) +
                         ", sin theta = " + g(sc.sin_theta) + "; t = " + g(sc.t_reached, 6) + " of " +
                         g(sc.t_end, 6) + ", " + ended);

  const FlowState& f = r.flow;
  line(out, "flow", f.available ? f.state + ": " + f.why + " (mean E last " + g(f.final_mean_E) + ", max " +
                                      g(f.max_mean_E) + ")"
                                : missing(f));

  const ClusteringVerdict& c = r.clustering;
  std::string by_geometry = c.geometric && !c.flux_line
                                ? "a cluster in " + std::to_string(r.cluster.found) + " of " +
                                      std::to_string(r.cluster.snapshots) + " snapshots after the onset; "
                                : "";
  if (c.episode && !c.geometric && !c.flux_line)
    by_geometry = "a cluster episode of " + std::to_string(r.cluster_episodes.longest_frames) +
                  " snapshots after the onset; ";
  const FlowClassSummary& fc = r.flow_class;
  line(out, "clustered", c.available ? std::string(c.clustered ? "yes" : "no") + ": class " +
                                           (fc.available ? fc.verdict : std::string("not decided")) +
                                           "; the 10-unit flux bins: " + by_geometry + "red-noise p = " +
                                           g(c.p_red, 3) + (c.flux_line ? " <= " : " > ") + "alpha = " + g(c.alpha) +
                                           " (flux from t = " + g(c.t_begin, 6) + ", " + std::to_string(c.bins) +
                                           " bins; white-noise p = " + g(c.p_white, 3) + ")"
                                     : missing(c));
  if (!fc.available) {
    line(out, "class", missing(fc));
  } else {
    line(out, "class", fc.verdict + " (t = " + g(fc.t_begin, 6) + " .. " + g(fc.t_end, 6) + ")");
    for (const std::string& e : fc.evidence) line(out, "", e);
    if (fc.crossing_available)
      line(out, "crossings", std::to_string(fc.events) + " events, spectrum to f = " + g(fc.f_max) + " (bins of " +
                                 g(fc.delta, 3) + "): T = " + g(fc.period) + ", p = " + g(fc.p, 3) + " (alpha " +
                                 g(fc.alpha) + "), lap frequency " + g(fc.lap_frequency) + " (fastest disk " +
                                 g(fc.fastest_lap_frequency) + ")");
    // The longest tracks (a broken-up body leaves many short ones; JSON has all).
    std::vector<const TrackedCluster*> order;
    for (const TrackedCluster& k : fc.clusters) order.push_back(&k);
    std::stable_sort(order.begin(), order.end(), [](const TrackedCluster* a, const TrackedCluster* b) {
      return a->death - a->birth > b->death - b->birth;
    });
    constexpr std::size_t shown = 8;
    for (std::size_t i = 0; i < order.size() && i < shown; ++i) {
      const TrackedCluster& k = *order[i];
      const std::string end = k.alive_at_end ? " (alive at the end, lifetime >= " + g(k.lifetime(), 4) + ")"
                              : k.merged     ? " (merged into another, lifetime " + g(k.lifetime(), 4) + ")"
                                             : " (dissolved, lifetime " + g(k.lifetime(), 4) +
                                               (k.born_before ? " or more)" : ")");
      line(out, "tracked", "t = " + g(k.birth, 6) + (k.born_before ? " (or before)" : "") + " .. " + g(k.death, 6) +
                               end + ": speed " + g(k.speed) +
                               " [" + g(k.speed_low) + ", " + g(k.speed_high) + "], sd " + g(k.speed_sd, 2) + " over " +
                               std::to_string(k.windows) + " laps, " + g(k.laps, 3) + " laps, l " +
                               g(k.mean_length, 3) + ", " + g(k.mean_particles, 3) + " disks");
    }
    if (order.size() > shown)
      line(out, "tracked", "and " + std::to_string(order.size() - shown) + " shorter tracks (all in --json)");
    if (fc.tracks_available)
      line(out, "lifetimes", std::to_string(fc.clusters.size()) + " tracked cluster" +
                                 (fc.clusters.size() == 1 ? "" : "s") + ": " + std::to_string(fc.dissolved) +
                                 " dissolved, " + std::to_string(fc.merged) + " merged into another, " +
                                 std::to_string(fc.alive_at_end) + " alive at the end (t = " + g(fc.t_end, 6) + ")");
    if (fc.spacetime_available) {
      std::string m;
      for (const ModeSummary& x : fc.modes) {
        if (x.m > 4) break;
        if (!m.empty()) m += "; ";
        m += "m " + std::to_string(x.m) + ": P " + g(x.power, 3) + ", c " + (x.resolved ? g(x.phase_speed, 3) : std::string("unresolved")) +
             ", sigma " + g(x.growth_rate, 2) + " +- " + g(x.growth_error, 1);
      }
      line(out, "modes", m + " (sigma over t = " + g(fc.growth_begin, 6) + " .. " + g(fc.growth_end, 6) + ")");
    }
  }

  const FluxSummary& fl = r.flux;
  line(out, "flux", fl.available ? "mean Phi " + g(fl.mean_Phi) + ", sd " + g(fl.sd_Phi) + " per " + g(fl.dt) +
                                       "; " + std::to_string(fl.down) + " down, " + std::to_string(fl.up) +
                                       " up in t = " + g(fl.t_begin, 6) + " .. " + g(fl.t_end, 6)
                                 : missing(fl));

  const OnsetSummary& on = r.onset;
  std::string onset;
  if (!on.available) onset = missing(on);
  else if (on.before_reference)
    onset = "none after the reference window, yet the flux is clustered: clustering began before t = " +
            g(on.reference_end, 6) + " (lifetime unknown)";
  else if (on.censored) onset = "stayed uniform to the end (censored at t = " + g(on.t_end, 6) + ")";
  else onset = "t = " + g(on.t_onset, 6) + " (confirmed at t = " + g(on.t_detect, 6) + ")";
  if (on.available)
    onset += "; reference t = " + g(on.reference_begin, 6) + " .. " + g(on.reference_end, 6) + "; p = " +
             g(on.p_value, 3) + (on.censored ? " > " : " <= ") + "alpha = " + g(on.alpha) +
             " against AR(1) red noise (phi = " + g(on.phi, 3) + ")";
  line(out, "onset", onset);

  line(out, "period", c.available ? "T = " + g(c.period) + ", v_c = L/T = " + g(c.v_c) +
                                        (c.flux_line ? "" : " (line not significant)")
                                  : missing(c));

  const ClusterGeometry& cg = r.cluster;
  if (cg.available)
    line(out, "cluster", "l = " + g(cg.length) + " +- " + g(cg.length_error, 2) + ", h = " + g(cg.height) + " +- " +
                             g(cg.height_error, 2) + " (core l " + g(cg.core_length) + " +- " +
                             g(cg.core_length_error, 2) + ", " + g(cg.particles, 3) + " particles) in " +
                             std::to_string(cg.found) + " of " + std::to_string(cg.snapshots) +
                             " snapshots from t = " + g(cg.t_from, 6));
  else
    line(out, "cluster", missing(cg));

  const SpeedSummary& sp = r.speed;
  if (sp.available) {
    std::string s = g(sp.speed) + " +- " + g(sp.error, 2) + " from the centre (" + std::to_string(sp.points) +
                    " consecutive snapshots, t = " + g(sp.t_begin, 6) + " .. " + g(sp.t_end, 6) + ")";
    if (std::isfinite(sp.relative_difference)) {
      char pct[32];
      std::snprintf(pct, sizeof pct, "%+.1f%%", 100.0 * sp.relative_difference);
      s += "; v_c = " + g(sp.v_c) + ": differs by " + pct + (sp.agrees ? ", agrees" : ", disagrees") +
           " (tolerance " + g(100.0 * sp.tolerance) + "%)";
    } else {
      s += "; no v_c to compare";
    }
    line(out, "speed", s);
  } else {
    line(out, "speed", missing(sp));
  }

  const ClusterEpisodes& ce = r.cluster_episodes;
  if (ce.available) {
    std::string e = std::to_string(ce.episodes.size()) + " episode" + (ce.episodes.size() == 1 ? "" : "s") + " (" +
                    std::to_string(ce.dissolved) + " dissolved)";
    for (std::size_t i = 0; i < ce.episodes.size() && i < 6; ++i) {
      const Episode& ep = ce.episodes[i];
      e += std::string(i ? "; " : ": ") + "t = " + g(ep.birth, 6) + " .. " + g(ep.end, 6) +
           (ep.dissolved ? " dissolved" : " still there at the end");
    }
    if (ce.episodes.size() > 6) e += "; ...";
    line(out, "episodes", e);
  } else {
    line(out, "episodes", missing(ce));
  }

  // Before and after onset; one plateau when there was none.
  const EnergySummary& en = r.energy;
  const bool split = on.available && !on.censored;
  const std::string tracked = en.tracked > 0 ? "E_" + std::to_string(en.tracked) : "E_1";
  if (split) {
    line(out, "mean E", "before onset " + plateau(en.before, false) + "; after " + plateau(en.after, false));
    line(out, tracked.c_str(), "before onset " + plateau(en.tracked_before, true) + "; after " +
                                   plateau(en.tracked_after, true));
  } else {
    line(out, "mean E", plateau(en.before, false) + "; no onset");
    line(out, tracked.c_str(), plateau(en.tracked_before, true) + "; no onset");
  }
  return out;
}

std::string format_ensemble(const EnsembleSummary& e) {
  std::string out = "== ensemble of " + std::to_string(e.runs) + " runs: " + std::to_string(e.uniform) +
                    " uniform, " + std::to_string(e.accelerated) + " accelerated, " + std::to_string(e.static_) +
                    " static";
  if (e.transient) out += ", " + std::to_string(e.transient) + " transient";
  if (e.undecided) out += ", " + std::to_string(e.undecided) + " undecided";
  if (e.unknown) out += ", " + std::to_string(e.unknown) + " unknown";
  if (e.flagged) out += " (" + std::to_string(e.flagged) + " flagged: incomplete or failed)";
  out += "; " + std::to_string(e.clustered) + " clustered\n";
  const std::string conf = g(100.0 * e.confidence) + "%";
  if (!e.available) {
    line(out, "lifetime", missing(e));
  } else {
    std::size_t events = 0;
    for (int o : e.observed) events += o != 0;
    line(out, "lifetime", "uniform flow in " + std::to_string(e.times.size()) + " run" +
                              (e.times.size() == 1 ? "" : "s") + ": " + std::to_string(events) + " onset" +
                              (events == 1 ? "" : "s") + ", " + std::to_string(e.times.size() - events) + " censored");
    std::string km;
    for (std::size_t i = 0; i < e.survival.time.size(); ++i) {
      if (i) km += "; ";
      km += "t = " + g(e.survival.time[i], 6) + ": " + g(e.survival.survival[i], 3) + " [" +
            g(e.survival.lower[i], 3) + ", " + g(e.survival.upper[i], 3) + "]";
    }
    line(out, "survival", km.empty() ? "S = 1 throughout (no onset seen)" : "Kaplan-Meier S(t) " + km);
    line(out, "median", (std::isinf(e.median.median) ? std::string("not reached (S > 1/2 throughout)")
                                                       : g(e.median.median, 6)) +
                            " [" + g(e.median.lower, 6) + ", " + g(e.median.upper, 6) + "] (" + conf +
                            ", Brookmeyer-Crowley)");
    line(out, "exp. MLE", "mean " + g(e.exponential.mean, 6) + " [" + g(e.exponential.mean_lower, 6) + ", " +
                              g(e.exponential.mean_upper, 6) + "] (" + conf + ")");
  }
  if (e.cluster_life.available) {
    std::size_t ends = 0;
    for (int o : e.cluster_observed) ends += o != 0;
    line(out, "clusters", std::to_string(e.cluster_times.size()) + " episodes: " + std::to_string(ends) +
                              " dissolved, " + std::to_string(e.cluster_times.size() - ends) +
                              " censored; median lifetime " +
                              (std::isinf(e.cluster_median.median) ? std::string("not reached")
                                                                    : g(e.cluster_median.median, 6)) +
                              " [" + g(e.cluster_median.lower, 6) + ", " + g(e.cluster_median.upper, 6) + "] (" +
                              conf + ", Kaplan-Meier)");
  }
  if (e.tracked_life.available) {
    std::size_t ends = 0;
    for (int o : e.tracked_observed) ends += o != 0;
    line(out, "tracked", std::to_string(e.tracked_times.size()) + " tracked clusters: " + std::to_string(ends) +
                             " dissolved, " + std::to_string(e.tracked_times.size() - ends) +
                             " censored (merged or alive at the end); median lifetime " +
                             (std::isinf(e.tracked_median.median) ? std::string("not reached")
                                                                  : g(e.tracked_median.median, 6)) +
                             " [" + g(e.tracked_median.lower, 6) + ", " + g(e.tracked_median.upper, 6) + "] (" +
                             conf + ", Kaplan-Meier)");
  }
  for (const std::string& x : e.excluded) line(out, "excluded", x);
  return out;
}

}  // namespace granflow::analysis::report
