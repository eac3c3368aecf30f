#pragma once
// What accuracy costs in time: for each integrator and dt, the error of a set
// of measures against a reference of the same model, and the cost of a flow
// run, measured in the same study (`granflow accuracy`, docs/accuracy.md).
//
// Measures (each a relative error, so one tolerance applies to all):
//   en_pair, en_base  e_n of a head-on free pair / disk on a glued disk, averaged
//                     over touch phases (tests/sim/test_contact.cpp), against the
//                     analytic e_n of the linear law;
//   position, velocity, energy
//                     one disk bouncing down the slope for t_single, against a
//                     reference run at dt_ref_single (|dr| over the distance
//                     travelled, |dv| / |v|, |dE| / E with E = E_1);
//   mean_E            time average of mean E in uniform flow (sin theta 0.45,
//                     L 20.04, rho 1) over seeds, against a reference at
//                     dt_ref_stat; statistical, so it carries a noise floor
//                     (2 sigma of the difference) and the class of each run.
// Cost: wall seconds per unit simulated time and moving-particle-steps per
// second of the flow scene at each (integrator, dt), timed in this same study
// but in runs of their own: windows of equal steps, interleaved over the points
// and repeated, each point taking its median, as wall time and as this
// thread's CPU time. The machine is shared, so the recommendation ranks by CPU
// time, which is what wall time is on an idle core.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "libanalysis/present/json.hpp"

namespace granflow::studies::accuracy {

// The name of every integrator of the registry, in its order.
std::vector<std::string> every_integrator();

struct AccuracyConfig {
  std::vector<std::string> integrators = every_integrator();  // the registry's (libsim/integrate/registry.cpp)
  std::vector<double> dts{1e-5, 4e-5, 1e-4, 4e-4, 1e-3, 2e-3};  // about two a decade, dividing t_single and t_flow
  // numerics.free_flight of each point: step (every disk every step) and/or
  // jump (free flight in one jump); the references are always stepped.
  std::vector<std::string> free_flights{"step"};
  bool restitution = true;  // en_pair, en_base
  bool single = true;       // position, velocity, energy
  bool flow = true;         // mean_E (also gives the cost)
  int phases = 8;           // touch phases averaged for e_n
  // Single disk: released at (x_single, y_single) with (u_single, 0) on sin theta_single.
  double sin_theta_single = 0.45, t_single = 10.0, x_single = 5.5 * 1.002, y_single = 3.0, u_single = 0.0;
  double dt_ref_single = 1e-6;
  std::string ref_integrator = "gear3";
  // Flow: fig. 2 geometry at rho 1.
  int seeds = 4;
  double t_flow = 100.0, t_warm = 10.0, sample_every = 0.1;
  double dt_ref_flow = 5e-6;
  // Timing: `timing_repeats` windows of `timing_steps` after `timing_warmup` of simulated time.
  std::int64_t timing_steps = 20000;
  int timing_repeats = 7;
  double timing_warmup = 2.0;
  double tolerance = 0.0;  // > 0: recommend the cheapest point meeting it
  // The error runs go through the studies' ensemble runner (studies/runner.hpp):
  // worker threads (0: every core), a DIR for a file per finished run (a rerun
  // reuses them; empty: none), progress on stderr unless quiet. The timed
  // windows stay in this thread, after them, interleaved.
  int jobs = 0;
  std::string dir;
  bool quiet = true;
};

// The short default, and the --full one documented in docs/accuracy.md.
AccuracyConfig default_config();
AccuracyConfig full_config();

inline constexpr const char* kMeasures[] = {"en_pair", "en_base", "position", "velocity", "energy", "mean_E"};
inline constexpr int kMeasureCount = 6;

struct FlowResult {
  double mean_E = 0.0, se = 0.0;  // mean over seeds of the time-averaged mean E, its standard error
  int accelerated = 0, uniform = 0, stopped = 0;  // class of each run
  std::string classes() const;
};

struct Point {
  std::string integrator;
  double dt = 0.0;
  std::string free_flight = "step";
  bool stable = true;  // dt within check_dt()'s bound; unstable points are not run
  double en_pair = 0.0, en_base = 0.0;
  double error[kMeasureCount] = {};  // relative errors, NaN when the measure was not run
  double noise_mean_E = 0.0;         // noise floor of error[mean_E] (2 sigma, relative)
  FlowResult flow;
  bool class_changed = false;
  double wall_per_time = 0.0;        // wall s per unit simulated time (flow scene, median window)
  double cpu_per_time = 0.0;         // the same in this thread's CPU seconds
  double force_evaluations_per_time = 0.0;  // disk force evaluations per unit simulated time (timed windows):
                                            // n / dt when stepped, fewer with free-flight jumps
  double particle_steps_per_s = 0.0;      // moving-particle-steps per wall second
  double cpu_particle_steps_per_s = 0.0;  // per CPU second
  bool meets(double tolerance) const;  // every measure run meets it (mean_E within tolerance + noise, same class)
};

struct Order {
  std::string integrator, measure;
  int nominal = 0;
  double observed = 0.0;  // fitted slope of log error against log dt (NaN: fewer than 3 points)
  int points = 0;
};

// Where one disk on the slope ends: x (unwrapped), y, speed, E and the
// distance from its start.
struct SingleEnd {
  double x = 0.0, y = 0.0, speed = 0.0, E = 0.0, travel = 0.0;
};

struct AccuracyReport {
  AccuracyConfig config;
  double en_pair_analytic = 0.0, en_base_analytic = 0.0;
  // Single-disk reference and an estimate of its own error (from the observed
  // order of the reference integrator: err(dt_min) (dt_ref / dt_min)^p).
  SingleEnd ref;
  double ref_single_error = 0.0;
  FlowResult ref_flow;
  std::vector<Point> points;
  std::vector<Order> orders;
  std::optional<Point> recommended;  // cheapest point meeting config.tolerance (by CPU time)
  double speedup_vs_gear3_1e4 = 0.0;  // cpu_per_time(gear3, 1e-4) / cpu_per_time(recommended)
  double wall_speedup_vs_gear3_1e4 = 0.0;  // the same in wall time
  std::string footer;                 // commit, compiler, flags, CPU
};

AccuracyReport run_accuracy(const AccuracyConfig& config, const std::function<void(const std::string&)>& log = {});

// The cheapest stable point meeting `tolerance` on every measure, by CPU time
// per unit time, among those whose every smaller dt (same integrator) meets it too.
std::optional<Point> cheapest_meeting(const std::vector<Point>& points, double tolerance);
// Observed orders per integrator and deterministic measure, fitted over errors
// in (floor, 0.3) (at least 3 points, else NaN): above 0.3 the error is no
// longer small, below the floor it is the reference's. `floor` applies to the
// single-disk measures; e_n is against its analytic value (floor 1e-12).
std::vector<Order> observed_orders(const std::vector<Point>& points, double floor);

std::string format_table(const AccuracyReport& r);
present::Json to_json(const AccuracyReport& r);
// Writes DIR/accuracy.dat, DIR/work_precision.gp and runs gnuplot on it
// (present::run_gnuplot) for DIR/work_precision.png (error against wall time)
// and DIR/error_vs_dt.png; also DIR/work_precision_cpu.png (against CPU
// time), the table and the JSON (DIR/accuracy.txt, DIR/accuracy.json).
// Returns what it did (or why gnuplot did not run).
std::string write_plots(const AccuracyReport& r, const std::string& dir);

}  // namespace granflow::studies::accuracy
