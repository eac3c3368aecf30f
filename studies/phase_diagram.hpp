#pragma once
// Study 3 (docs/model.md results 4 and 5): the paper's phase diagram at
// L = 20.04. Per (sin theta, rho) point `trials` runs from the paper's
// initial condition, each with its own seed; a run is
//   accelerated when mean E exceeds 500 by t_max (= 20000),
//   static      when mean E falls below static_below (from below_after on),
//   uniform     otherwise;
// the run stops as soon as its class is known (stop.mean_E_above,
// stop.mean_E_below, stop.below_after). A point takes the class of more than
// half of its runs, else it is "mixed".
// Beside the paper's rule, a class from the growth of mean E over the second
// half of a run that reached t_max (analysis::growth_test): stationary ->
// uniform, growing -> accelerated, otherwise undecided at t_max; runs that
// stopped keep their class. Both are reported and compared point by point.
#include <cmath>
#include <string>
#include <vector>

#include "studies/common.hpp"

namespace granflow::studies {

struct PhaseDiagramOptions {
  std::vector<double> sin_theta, rho;  // the grid
  int trials = 10;
  double t_max = 20000.0;
  double accelerated_above = 500.0;
  double static_below = 1e-6;  // "E becomes zero" (docs/model.md: a documented threshold)
  double below_after = 10.0;   // every run starts at rest: the static test starts here
  int n_s = 20;                // L = 20.04
  double alpha = 3.0;
  double trend_alpha = 0.01;  // level of the growth test
  StudyOptions study;
};

// The grid of --quick: finishes in about five minutes on two cores here.
PhaseDiagramOptions quick_phase_diagram();
// The default grid when none is given.
std::vector<double> default_phase_sin_theta();
std::vector<double> default_phase_rho();

struct PhaseRun {
  double sin_theta = 0, rho = 0;
  int trial = 0;
  std::int64_t n = 0;
  std::string cls;  // accelerated | uniform | static | failed
  double t_end = 0, final_E = 0, max_E = 0, mean_E_late = 0;  // mean_E_late: time average over the second half
  std::string trend_cls;  // accelerated | uniform | undecided | static | failed (from the growth test)
  double E_slope = NAN, E_slope_error = NAN, E_trend_p = NAN;  // of mean E over the second half
};

struct PhasePoint {
  double sin_theta = 0, rho = 0;
  std::int64_t n = 0;
  int runs = 0, accelerated = 0, uniform = 0, static_ = 0, failed = 0;
  std::string cls;  // the majority (> 50%) class, or "mixed"
  int trend_accelerated = 0, trend_uniform = 0, trend_undecided = 0;
  std::string trend_cls;  // the same majority rule on the trend classes
  int disagree = 0;       // runs whose two classes differ
  double mean_E_uniform = NAN;  // mean over its uniform runs of their late time-average
};

struct PhaseDiagramResult : StudyResult<PhaseDiagramOptions> {
  std::vector<PhaseRun> runs;
  std::vector<PhasePoint> points;
};

PhaseDiagramResult run_phase_diagram(const PhaseDiagramOptions& options);
std::vector<PhasePoint> phase_points(const std::vector<PhaseRun>& runs);
std::vector<Comparison> compare_phase_diagram(const std::vector<PhasePoint>& points, const Reference& ref);
std::string phase_diagram_table(const PhaseDiagramResult& r);
Json phase_diagram_json(const PhaseDiagramResult& r);
void phase_diagram_plots(const PhaseDiagramResult& r, const std::string& dir);

}  // namespace granflow::studies
