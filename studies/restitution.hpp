#pragma once
// Study 1 (docs/model.md result 1): one collision at a time, a free pair head-on
// and a moving disk dropped on a glued disk, over several impact speeds and
// time steps; e_n and the contact time against the linear spring-dashpot's
// analytic values and the paper's "around 0.7".
#include <string>
#include <vector>

#include "studies/common.hpp"

namespace granflow::studies {

struct RestitutionOptions {
  std::vector<double> speeds{0.5, 1.0, 2.0, 4.0};  // impact speed: relative normal speed before touch-down
  std::vector<double> dts{1e-4, 1e-5};
  // Touch phases averaged over: the dashpot switches on with a jump at
  // touch-down, so one collision's e_n depends on where in a step the touch
  // falls (docs/model.md); phase k starts the gap at 0.01 + speed dt (k + 1/2) / phases.
  int phases = 8;
  // Agreement with the analytic value: |e_n / e_analytic - 1| <= tolerance_at_1e-4 * (dt / 1e-4)
  // (first order in dt, as the touch-down jump makes it). Contact time: within contact_time_tolerance.
  double tolerance_at_1e4 = 0.01;
  double contact_time_tolerance = 0.02;
  StudyOptions study;
};

struct RestitutionRow {
  std::string configuration;  // free_pair | glued
  double m_eff = 0.0, speed = 0.0, dt = 0.0;
  double e_n = 0.0, e_n_min = 0.0, e_n_max = 0.0, contact_time = 0.0;  // phase average, spread over phases
  double e_n_analytic = 0.0, contact_time_analytic = 0.0;
  double e_n_error = 0.0, contact_time_error = 0.0;  // relative to analytic
  bool within = false;                                 // both within tolerance
};

struct RestitutionResult : StudyResult<RestitutionOptions> {
  std::vector<RestitutionRow> rows;
};

// The analytic e_n and t_c: sim::contact::analytic_collision (libsim/contact/analytic.hpp).

RestitutionResult run_restitution(const RestitutionOptions& options);
std::vector<Comparison> compare_restitution(const std::vector<RestitutionRow>& rows, const RestitutionOptions& options,
                                            const Reference& ref);
std::string restitution_table(const RestitutionResult& r);
Json restitution_json(const RestitutionResult& r);
void restitution_plots(const RestitutionResult& r, const std::string& dir);

}  // namespace granflow::studies
