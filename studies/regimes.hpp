#pragma once
// Study 2 (docs/model.md result 2): one disk (scene.n = 1) on the rough slope,
// over a grid of sin theta and a set of starts; each run classified
//   stopped     (regime A behaviour): E stays below stop_below for stop_confirm;
//   accelerated (regime C): E exceeds accelerated_above;
//   steady      (regime B): neither by t_max; its mean velocity down the slope
//               is measured over the final window.
// A run that neither stops nor crosses accelerated_above by t_max is then
// classified by the growth of E over the final window (analysis::growth_test:
// block-mean trend with autocorrelation-corrected errors): stationary ->
// steady, growing -> accelerated, anything else -> undecided at t_max. The
// threshold-only class (steady whenever E stayed below accelerated_above)
// is kept beside it as threshold_outcome and the two are compared.
// A disk resting in a groove is stable for every sin theta below ~0.5, so
// stopping competes with every moving state: each sin theta is reported as
// the fractions of starts that stop, stay steady or accelerate, and the
// boundaries are read from those fractions (regimes.cpp, docs/results.md).
#include <cmath>
#include <string>
#include <vector>

#include "studies/common.hpp"

namespace granflow::studies {

struct RegimesOptions {
  std::vector<double> sin_theta;         // default 0.05:0.25:0.005
  std::vector<double> u0{0.5, 1.0, 2.0, 4.0};  // initial velocity down the slope
  std::vector<double> v0{0.0};           // initial vertical velocity
  int repeats = 4;                       // starts per (u0, v0): each a different drop height alpha xi
  double alpha = 3.0;                    // the start's height above the base: y(0) = 1.002 + alpha xi
  double t_max = 1000.0;
  double window = 0.5;                   // the final window: the last `window` fraction of t_max
  double stop_below = 1e-8;              // "stopped": E below this ...
  double stop_confirm = 1.0;             // ... for this long without a break
  double accelerated_above = 50.0;       // "accelerated": E above this (the starts hold at most 8)
  double sample_every = 0.1;             // E sampled this often in the final window for the growth test
  double trend_alpha = 0.01;             // level of the growth test
  // Steady runs at one sin theta reach "the same" mean velocity when their
  // spread (sd / mean over the starts) is at most this.
  double same_velocity_tolerance = 0.1;
  int n_s = 20;                          // L = 20.04; with one disk L only sets the wrap
  StudyOptions study;
};

enum class Outcome { stopped, steady, accelerated, undecided, failed };
std::string to_string(Outcome o);

struct RegimeRun {
  double sin_theta = 0.0, u0 = 0.0, v0 = 0.0;
  int repeat = 0;
  Outcome outcome = Outcome::failed;
  double t_end = 0.0;         // when the run ended (t_max for steady)
  double mean_u = 0.0;        // mean velocity down the slope over the final window (steady), else over the run
  double mean_u_first = 0.0;  // over the first and the second half of the window: a drift check
  double mean_u_second = 0.0;
  double mean_E = 0.0;        // over the final window (steady)
  double max_E = 0.0;
  Outcome threshold_outcome = Outcome::failed;  // thresholds alone: steady when E stayed below accelerated_above
  std::string growth;                           // growth_test verdict and its evidence over the final window ("" when the run ended early)
  double E_slope = NAN, E_slope_error = NAN, E_trend_p = NAN;  // of E over the final window
};

struct RegimePoint {
  double sin_theta = 0.0;
  int runs = 0, stopped = 0, steady = 0, accelerated = 0, undecided = 0, failed = 0;
  int threshold_steady = 0, threshold_accelerated = 0;  // by thresholds alone
  int disagree = 0;  // runs whose outcome differs from threshold_outcome
  double mean_u = 0.0, sd_u = 0.0, spread = 0.0;  // of the steady runs' mean velocities; spread = sd / mean
  std::string label;  // A (all stop), B (movers steady), C (movers accelerate), B|C (both), - (failed)
};

// Read from the fractions (regime_boundaries documents each rule).
struct RegimeBoundaries {
  // NaN when not seen on the grid.
  double B_low = NAN, B_high = NAN;  // the longest run of consecutive grid points that each have a steady start
  double below_B = NAN;              // the grid point just below B_low
  double A_B = NAN;                  // midpoint of below_B and B_low
  std::vector<double> isolated_steady;  // points with a steady start outside [B_low, B_high]
  double first_moving = NAN;         // lowest sin theta where some start keeps moving (steady or accelerating)
  double first_accelerated = NAN;    // lowest sin theta where some start accelerates
  double last_steady = NAN;          // highest sin theta where some start stays steady
  double C_from = NAN;               // lowest sin theta above last_steady with an accelerating start: regime C
  // Where the outcome depends on the start (steady at some starts, accelerating
  // at others): [first_accelerated, last_steady] when they overlap. Otherwise
  // every start stops in the gap between last_steady and first_accelerated.
  bool band_depends_on_start = false;
  double max_spread_B = NAN;         // largest sd/mean of steady velocities in [B_low, B_high]
  int points_same_velocity = 0, points_with_two_steady = 0;
  // "With too little initial energy a particle may stop in B and in part of C":
  // the fraction of starts that stop, per u0, in [B_low, B_high] and from C_from on.
  std::vector<double> u0;
  std::vector<double> stopped_in_B, stopped_in_C;
};

struct RegimesResult : StudyResult<RegimesOptions> {
  std::vector<RegimeRun> runs;
  std::vector<RegimePoint> points;
  RegimeBoundaries boundaries;
};

std::vector<double> default_regimes_grid();
RegimesResult run_regimes(const RegimesOptions& options);
// From the runs alone (tests feed it made-up runs).
std::vector<RegimePoint> regime_points(const std::vector<RegimeRun>& runs, const RegimesOptions& options);
RegimeBoundaries regime_boundaries(const std::vector<RegimePoint>& points, const std::vector<RegimeRun>& runs,
                                   const RegimesOptions& options);
std::vector<Comparison> compare_regimes(const RegimeBoundaries& b, const Reference& ref);
std::string regimes_table(const RegimesResult& r);
Json regimes_json(const RegimesResult& r);
void regimes_plots(const RegimesResult& r, const std::string& dir);

}  // namespace granflow::studies
