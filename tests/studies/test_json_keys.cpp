// The keys of every study's --json, in order: what scripts read off these
// files is a contract, so a renamed, dropped or reordered key fails here.
// The lists are those of the studies before they moved to studies/ (issue 13).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "studies/accuracy.hpp"
#include "studies/phase_diagram.hpp"
#include "studies/regimes.hpp"
#include "studies/restitution.hpp"
#include "studies/scaling.hpp"
#include "quiet.hpp"

using namespace granflow::studies;
using granflow::test::quiet_study;
using Keys = std::vector<std::string>;

namespace {

// The key of a line `<indent spaces>"key": ...`, or "" for another line.
std::string key_of(const std::string& line, std::size_t indent) {
  if (line.size() < indent + 2 || line.compare(0, indent, std::string(indent, ' ')) != 0 || line[indent] != '"')
    return "";
  const std::size_t end = line.find("\": ", indent + 1);
  return end == std::string::npos ? "" : line.substr(indent + 1, end - indent - 1);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  for (std::size_t a = 0; a < text.size();) {
    const std::size_t b = text.find('\n', a);
    out.push_back(text.substr(a, b - a));
    a = b == std::string::npos ? text.size() : b + 1;
  }
  return out;
}

// The top-level keys.
Keys top_keys(const std::string& json) {
  Keys out;
  for (const auto& l : lines_of(json))
    if (auto k = key_of(l, 2); !k.empty()) out.push_back(k);
  return out;
}

// The keys of top-level member `name` when it is an object, or of the first
// element of it when it is an array of objects.
Keys member_keys(const std::string& json, const std::string& name) {
  const auto ls = lines_of(json);
  std::size_t k = 0;
  while (k < ls.size() && key_of(ls[k], 2) != name) ++k;
  if (k == ls.size()) return {"(no member " + name + ")"};
  const bool array = ls[k].ends_with("[");
  const std::size_t indent = array ? 6 : 4;
  const std::string close = std::string(indent - 2, ' ') + "}";  // of the first element, or of the object
  Keys out;
  for (++k; k < ls.size() && ls[k] != close && ls[k] != close + ","; ++k) {
    if (auto key = key_of(ls[k], indent); !key.empty()) out.push_back(key);
  }
  return out;
}

const Keys kComparison{"id", "quantity", "paper", "measured", "verdict", "where"};

// "" for the top level, else a top-level member, with the keys it must have.
using Expected = std::vector<std::pair<std::string, Keys>>;

void expect_keys(const std::string& json, const Expected& expected) {
  for (const auto& [member, keys] : expected)
    EXPECT_EQ(member.empty() ? top_keys(json) : member_keys(json, member), keys) << (member.empty() ? "top" : member)
                                                                                  << "\n" << json;
}


}  // namespace

TEST(JsonKeys, Restitution) {
  RestitutionOptions o;
  o.speeds = {1.0}; o.dts = {1e-4}; o.phases = 1;
  o.study = quiet_study(2);
  const std::string j = restitution_json(run_restitution(o)).dump();
  expect_keys(j, {{"", {"study", "parameters", "rows", "comparison", "run"}},
                   {"parameters", {"speeds", "dt", "phases", "tolerance_at_dt_1e-4", "contact_time_tolerance"}},
                   {"rows", {"configuration", "m_eff", "speed", "dt", "e_n", "e_n_min", "e_n_max", "e_n_analytic",
                             "e_n_relative_error", "contact_time", "contact_time_analytic",
                             "contact_time_relative_error", "within_tolerance"}},
                   {"comparison", kComparison},
                   {"run", {"tasks"}}});
}

TEST(JsonKeys, Regimes) {
  RegimesOptions o;
  o.sin_theta = {0.1}; o.u0 = {1.0}; o.repeats = 1; o.t_max = 100.0;
  o.study = quiet_study(2);
  const std::string j = regimes_json(run_regimes(o)).dump();
  expect_keys(j, {{"", {"study", "parameters", "points", "boundaries", "runs", "comparison", "run"}},
                   {"parameters", {"sin_theta", "u0", "v0", "repeats", "alpha", "t_max", "window", "stop_below",
                                   "stop_confirm", "accelerated_above", "sample_every", "trend_alpha",
                                   "same_velocity_tolerance", "n_s", "seed"}},
                   {"points", {"sin_theta", "runs", "stopped", "steady", "accelerated", "failed", "undecided",
                               "threshold_steady", "threshold_accelerated", "disagree", "mean_u_steady",
                               "sd_u_steady", "regime"}},
                   {"boundaries", {"B_low", "B_high", "below_B", "A_B", "isolated_steady", "first_moving",
                                   "first_accelerated", "last_steady", "C_from", "band_depends_on_start",
                                   "max_spread_B", "u0", "stopped_in_B", "stopped_in_C"}},
                   {"runs", {"sin_theta", "u0", "v0", "repeat", "outcome", "t_end", "mean_u", "mean_u_first_half",
                             "mean_u_second_half", "mean_E", "max_E", "threshold_outcome", "growth", "E_slope",
                             "E_slope_error", "E_trend_p"}},
                   {"comparison", kComparison}});
}

TEST(JsonKeys, PhaseDiagram) {
  PhaseDiagramOptions o;
  o.sin_theta = {0.45}; o.rho = {0.5}; o.trials = 1; o.t_max = 20.0;
  o.study = quiet_study(2);
  const std::string j = phase_diagram_json(run_phase_diagram(o)).dump();
  expect_keys(j, {{"", {"study", "parameters", "points", "runs", "comparison", "run"}},
                   {"parameters", {"sin_theta", "rho", "trials", "t_max", "accelerated_above", "static_below",
                                   "below_after", "n_s", "L", "alpha", "trend_alpha", "seed"}},
                   {"points", {"sin_theta", "rho", "n", "runs", "accelerated", "uniform", "static", "failed", "class",
                               "mean_E_uniform", "trend_accelerated", "trend_uniform", "trend_undecided",
                               "trend_class", "disagree"}},
                   {"runs", {"sin_theta", "rho", "trial", "class", "t_end", "final_E", "max_E", "mean_E_late",
                             "trend_class", "E_slope", "E_slope_error", "E_trend_p"}},
                   {"comparison", kComparison}});
}

TEST(JsonKeys, Scaling) {
  ScalingOptions o;
  o.L = {20.04}; o.rho = {1.0}; o.seeds = 1; o.t_end = 100.0; o.transient = 50.0; o.snapshot_every = 5.0;
  o.study = quiet_study(2);
  const std::string j = scaling_json(run_scaling(o)).dump();
  expect_keys(j, {{"", {"study", "parameters", "runs", "points", "fits", "comparison", "run"}},
                   {"parameters", {"L", "rho", "seeds", "t_end", "sin_theta", "alpha", "transient", "snapshot_every",
                                   "dt_flux", "seed"}},
                   {"runs", {"L", "rho", "seed_index", "n", "end", "t_end", "clustered", "class", "periodic",
                             "geometric", "clustered_early", "reference_end", "p_red", "period", "v_c",
                             "onset_censored", "t_onset", "lifetime", "lifetime_observed", "snapshots", "found", "l",
                             "l_error", "core_l", "h", "h_error", "E_before", "E_after"}},
                   {"points", {"L", "rho", "n", "runs", "clustered", "onsets", "clustered_early", "verdict", "l",
                               "l_error", "h", "h_error", "survival", "median_lifetime", "median_lower",
                               "median_upper", "exponential_mean", "exponential_lower", "exponential_upper"}},
                   {"comparison", kComparison}});
}

TEST(JsonKeys, Accuracy) {
  accuracy::AccuracyConfig c;
  c.integrators = {"verlet"}; c.dts = {2e-4, 4e-4}; c.seeds = 2; c.t_flow = 1.0; c.t_warm = 0.1; c.t_single = 2.0;
  c.dt_ref_single = 1e-5; c.dt_ref_flow = 5e-5; c.timing_steps = 500; c.timing_repeats = 1; c.timing_warmup = 0.1;
  c.tolerance = 0.1;
  const std::string j = accuracy::to_json(accuracy::run_accuracy(c)).dump();
  expect_keys(j, {{"", {"config", "reference", "points", "orders", "recommended", "footer"}},
                   {"config", {"integrators", "dts", "phases", "sin_theta_single", "t_single", "dt_ref_single",
                               "ref_integrator", "seeds", "t_flow", "t_warm", "dt_ref_flow", "tolerance"}},
                   {"reference", {"en_pair", "en_base", "single", "flow"}},
                   {"points", {"integrator", "dt", "free_flight", "stable", "en_pair", "en_base", "errors",
                               "noise_mean_E", "mean_E", "mean_E_se", "classes", "class_changed",
                               "wall_per_unit_time", "cpu_per_unit_time", "force_evaluations_per_unit_time",
                               "particle_steps_per_s", "cpu_particle_steps_per_s"}},
                   {"orders", {"integrator", "measure", "nominal", "observed", "points"}}});
}
