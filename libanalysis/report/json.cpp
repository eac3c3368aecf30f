#include "libanalysis/report/json.hpp"

#include <cmath>

#include "libanalysis/present/json.hpp"

namespace granflow::analysis::report {

using present::JsonWriter;

namespace {

void part(JsonWriter& w, const Part& p) {
  w.field("available", p.available);
  if (p.available) w.key("missing").null();
  else w.field("missing", p.missing);
}

// A member object that starts with its part's availability.
void begin_part(JsonWriter& w, std::string_view name, const Part& p) {
  w.key(name).begin_object();
  part(w, p);
}

void trend(JsonWriter& w, const TrendResult& t) {
  w.key("trend").begin_object();
  w.field("verdict", to_string(t.verdict)).field("why", t.why).field("slope", t.slope);
  w.field("slope_error", t.slope_error).field("p_value", t.p_value).field("dof", t.dof);
  w.field("change", t.change).field("change_bound", t.change_bound).field("blocks", t.blocks);
  w.field("block_length", t.block_length).field("tau_int", t.tau_int);
  w.end_object();
}

void stats(JsonWriter& w, std::string_view name, const Plateau& p) {
  begin_part(w, name, p);
  w.field("t_begin", p.t_begin).field("t_end", p.t_end);  // t_end null: to the end of the run
  w.field("samples", p.stats.n).field("mean", p.stats.mean).field("standard_error", p.stats.standard_error);
  w.field("sd", p.stats.stddev).field("tau_int", p.stats.tau_int).field("n_eff", p.stats.n_eff);
  w.field("stationary", p.stationary());
  trend(w, p.trend);
  w.end_object();
}

void run_object(JsonWriter& w, const RunSummary& r) {
  w.begin_object();
  const SceneSummary& s = r.scene;
  w.field("path", s.path).field("name", s.name);
  w.key("scene").begin_object();
  w.field("n", s.n).field("n_s", s.n_s).field("L", s.L).field("rho", s.rho).field("sin_theta", s.sin_theta);
  w.field("t_end", s.t_end).field("t_reached", s.t_reached).field("completed", s.completed);
  w.field("end", s.end).field("failed", s.end == "failed").field("failure", s.failure);
  w.field("good_run", s.flags.empty());
  w.key("flags").begin_array();
  for (const std::string& f : s.flags) w.value(f);
  w.end_array();
  w.end_object();
  w.key("options").begin_object().field("transient", r.transient).field("dt_flux", r.dt_flux).end_object();

  const FlowState& f = r.flow;
  begin_part(w, "flow", f);
  w.field("state", f.state).field("why", f.why).field("final_mean_E", f.final_mean_E);
  w.field("max_mean_E", f.max_mean_E).field("growing", f.growing);
  w.field("static_below", f.static_below).field("accelerated_above", f.accelerated_above);
  trend(w, f.trend);
  w.end_object();

  const ClusteringVerdict& c = r.clustering;
  begin_part(w, "clustering", c);
  w.field("clustered", c.clustered).field("flux_line", c.flux_line).field("geometric", c.geometric).field("p_red", c.p_red).field("p_red_chi_square", c.p_red_chi_square);
  w.field("p_white", c.p_white).field("alpha", c.alpha).field("period", c.period).field("v_c", c.v_c);
  w.field("t_begin", c.t_begin).field("bins", c.bins).field("episode", c.episode);
  w.end_object();

  const FlowClassSummary& fc = r.flow_class;
  begin_part(w, "flow_class", fc);
  w.field("verdict", fc.verdict).field("t_begin", fc.t_begin).field("t_end", fc.t_end);
  w.field("mean_velocity", fc.mean_velocity);
  w.key("evidence").begin_array();
  for (const std::string& e : fc.evidence) w.value(e);
  w.end_array();
  w.key("crossing_spectrum").begin_object();
  w.field("available", fc.crossing_available).field("missing", fc.crossing_missing);
  w.field("line", fc.flux_line).field("events", fc.events).field("p", fc.p).field("alpha", fc.alpha);
  w.field("frequency", fc.frequency).field("period", fc.period).field("ratio", fc.ratio);
  w.field("lap_frequency", fc.lap_frequency).field("fastest_lap_frequency", fc.fastest_lap_frequency);
  w.field("lap_harmonic", fc.lap_harmonic).field("bin", fc.delta).field("f_max", fc.f_max);
  w.end_object();
  w.field("frames", fc.frames).field("frame_dt", fc.frame_dt);
  w.key("cadence").begin_array();
  for (const std::string& e : fc.cadence) w.value(e);
  w.end_array();
  w.key("space_time").begin_object();
  w.field("available", fc.spacetime_available).field("missing", fc.spacetime_missing);
  w.field("mode", fc.mode).field("power", fc.mode_power).field("phase_speed", fc.phase_speed);
  w.field("growth_begin", fc.growth_begin).field("growth_end", fc.growth_end);
  w.key("modes").begin_array();
  for (const ModeSummary& m : fc.modes) {
    w.begin_object().field("m", m.m).field("k", m.k).field("power", m.power).field("resolved", m.resolved);
    w.field("nyquist_speed", m.nyquist_speed).field("frequency", m.frequency).field("phase_speed", m.phase_speed);
    w.field("line_fraction", m.line_fraction).field("sigma", m.growth_rate).field("sigma_error", m.growth_error);
    w.end_object();
  }
  w.end_array();
  w.end_object();
  w.key("tracks").begin_object();
  w.field("available", fc.tracks_available).field("missing", fc.tracks_missing);
  w.field("presence", fc.presence).field("typical_clusters", fc.typical_clusters).field("max_clusters", fc.max_clusters);
  w.field("cluster_speed", fc.cluster_speed).field("member_velocity", fc.member_velocity);
  w.field("flux_over_cluster", fc.flux_over_cluster).field("flux_matches_clusters", fc.flux_matches_clusters);
  w.field("body_speed", fc.body_speed);
  w.field("dissolved", fc.dissolved).field("merged", fc.merged).field("alive_at_end", fc.alive_at_end);
  w.key("clusters").begin_array();
  for (const TrackedCluster& k : fc.clusters) {
    w.begin_object().field("birth", k.birth).field("death", k.death).field("born_before", k.born_before);
    w.field("alive_at_end", k.alive_at_end).field("speed", k.speed).field("speed_sd", k.speed_sd);
    w.field("speed_low", k.speed_low).field("speed_high", k.speed_high).field("windows", k.windows);
    w.field("laps", k.laps).field("length", k.mean_length).field("particles", k.mean_particles);
    w.field("merged", k.merged).field("dissolved", k.dissolved()).field("lifetime", k.lifetime());
    w.field("frames_in_pieces", k.frames_in_pieces);
    w.end_object();
  }
  w.end_array();
  w.end_object();
  w.end_object();

  const FluxSummary& fl = r.flux;
  begin_part(w, "flux", fl);
  w.field("t_begin", fl.t_begin).field("t_end", fl.t_end).field("dt", fl.dt).field("bins", fl.bins);
  w.field("down", fl.down).field("up", fl.up).field("mean_Phi", fl.mean_Phi).field("sd_Phi", fl.sd_Phi);
  w.end_object();

  const OnsetSummary& on = r.onset;
  begin_part(w, "onset", on);
  w.field("censored", on.censored).field("before_reference", on.before_reference);
  w.field("t_onset", on.t_onset).field("t_detect", on.t_detect);
  w.field("t_end", on.t_end).field("reference_begin", on.reference_begin).field("reference_end", on.reference_end);
  w.field("window", on.window).field("threshold", on.threshold);
  w.field("p_value", on.p_value).field("alpha", on.alpha).field("phi", on.phi);
  w.end_object();

  const ClusterEpisodes& ce = r.cluster_episodes;
  begin_part(w, "cluster_episodes", ce);
  w.field("dissolved", ce.dissolved).field("longest_frames", ce.longest_frames);
  w.key("episodes").begin_array();
  for (const Episode& e : ce.episodes) {
    w.begin_object().field("birth", e.birth).field("end", e.end).field("dissolved", e.dissolved);
    w.field("from_start", e.from_start).field("frames", e.frames).end_object();
  }
  w.end_array();
  w.end_object();

  const ClusterGeometry& cg = r.cluster;
  begin_part(w, "cluster", cg);
  w.field("t_from", cg.t_from).field("snapshots", cg.snapshots).field("found", cg.found);
  w.field("l", cg.length).field("l_error", cg.length_error).field("core_l", cg.core_length);
  w.field("core_l_error", cg.core_length_error).field("h", cg.height).field("h_error", cg.height_error);
  w.field("particles", cg.particles);
  w.end_object();

  const SpeedSummary& sp = r.speed;
  begin_part(w, "cluster_speed", sp);
  w.field("speed", sp.speed).field("error", sp.error).field("points", sp.points);
  w.field("t_begin", sp.t_begin).field("t_end", sp.t_end).field("v_c", sp.v_c);
  w.field("relative_difference", sp.relative_difference).field("tolerance", sp.tolerance);
  w.field("agrees", sp.agrees);
  w.end_object();

  const EnergySummary& en = r.energy;
  w.key("energy").begin_object();
  stats(w, "mean_E_before", en.before);
  stats(w, "mean_E_after", en.after);
  w.field("tracked_particle", en.tracked);
  stats(w, "E_tracked_before", en.tracked_before);
  stats(w, "E_tracked_after", en.tracked_after);
  w.end_object();
  w.end_object();
}

template <class T>
void array(JsonWriter& w, std::string_view name, const std::vector<T>& v) {
  w.key(name).begin_array();
  for (const T& x : v) w.value(x);
  w.end_array();
}

// Lifetimes of clusters (episodes or tracked): the sample, its Kaplan-Meier
// curve and median; the median is null when the part is missing.
void lifetimes(JsonWriter& w, std::string_view name, const Part& p, const std::vector<double>& times,
               const std::vector<int>& observed, const KaplanMeier& km, const MedianLifetime& median) {
  begin_part(w, name, p);
  array(w, "lifetimes", times);
  array(w, "observed", observed);
  w.key("kaplan_meier").begin_object();
  array(w, "time", km.time);
  array(w, "survival", km.survival);
  array(w, "lower", km.lower);
  array(w, "upper", km.upper);
  w.end_object();
  w.field("median", p.available ? median.median : nan);
  w.field("median_lower", p.available ? median.lower : nan);
  w.field("median_upper", p.available ? median.upper : nan);
  w.end_object();
}

}  // namespace

std::string report_json(std::span<const RunSummary> runs, const EnsembleSummary* e) {
  JsonWriter w;
  w.begin_object();
  w.key("runs").begin_array();
  for (const RunSummary& r : runs) run_object(w, r);
  w.end_array();
  if (e) {
    begin_part(w, "ensemble", *e);
    w.field("runs", e->runs).field("accelerated", e->accelerated).field("static", e->static_);
    w.field("uniform", e->uniform).field("unknown", e->unknown).field("clustered", e->clustered);
    w.field("transient", e->transient).field("undecided", e->undecided).field("flagged", e->flagged);
    w.field("confidence", e->confidence);
    array(w, "paths", e->names);
    array(w, "lifetimes", e->times);
    array(w, "observed", e->observed);
    array(w, "excluded", e->excluded);
    w.key("kaplan_meier").begin_object();
    array(w, "time", e->survival.time);
    array(w, "at_risk", e->survival.at_risk);
    array(w, "events", e->survival.events);
    array(w, "survival", e->survival.survival);
    array(w, "lower", e->survival.lower);
    array(w, "upper", e->survival.upper);
    w.end_object();
    // Unbounded interval ends (+infinity) are null.
    w.key("median_lifetime").begin_object();
    w.field("median", e->available ? e->median.median : nan).field("lower", e->available ? e->median.lower : nan);
    w.field("upper", e->available ? e->median.upper : nan).end_object();
    w.key("exponential").begin_object();
    w.field("events", e->exponential.events).field("exposure", e->exponential.exposure);
    w.field("mean", e->available ? e->exponential.mean : nan).field("lower", e->available ? e->exponential.mean_lower : nan);
    w.field("upper", e->available ? e->exponential.mean_upper : nan).end_object();
    lifetimes(w, "cluster_lifetimes", e->cluster_life, e->cluster_times, e->cluster_observed, e->cluster_survival,
              e->cluster_median);
    lifetimes(w, "tracked_cluster_lifetimes", e->tracked_life, e->tracked_times, e->tracked_observed,
              e->tracked_survival, e->tracked_median);
    w.end_object();
  }
  w.end_object();
  return w.str() + "\n";
}

}  // namespace granflow::analysis::report
