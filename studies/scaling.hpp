#pragma once
// Study 4 (docs/model.md results 6 and 7): long runs at sin theta = 0.45 over a
// list of system sizes L and densities rho, several seeds each, analysed with
// libanalysis: the onset of clustering (or censoring), whether the flux turns
// periodic (a travelling cluster), the cluster's length l and height h; then
// per rho the exponents l ~ L^beta, h ~ L^beta', beta + beta' = 1 and the
// critical size L_c with l(L_c) = L_c, and per (L, rho) the survival curve of
// uniform flow (Kaplan-Meier).
#include <cmath>
#include <string>
#include <vector>

#include "studies/common.hpp"
#include "libanalysis/clusters/cluster.hpp"
#include "libanalysis/fits/power_law.hpp"
#include "libanalysis/lifetimes/exponential.hpp"
#include "libanalysis/lifetimes/kaplan_meier.hpp"
#include "libanalysis/report/analyze.hpp"
#include "libsim/scene/scene.hpp"

namespace granflow::studies {

struct ScalingOptions {
  std::vector<double> L{125.25, 250.5, 501.0};  // each (1 + 2 epsilon) n_s for a whole n_s; three for a fit
  std::vector<double> rho{0.75};
  int seeds = 2;
  double t_end = 3000.0;
  double sin_theta = 0.45;
  double alpha = 3.0;
  double transient = 300.0;         // the paper's end of the transient (L = 1002)
  double snapshot_every = 10.0;     // cluster geometry is measured on these frames
  double dt_flux = 10.0;            // Delta t of Phi(t)
  double reference_length = 700.0;  // onset reference window [transient, transient + this), shortened to a quarter of a short run
  double onset_window = 200.0;
  analysis::ClusterOptions cluster{};
  double confidence = 0.95;
  StudyOptions study;
};

// The paper-size setting (docs/results.md gives its cost): L = 250.5 .. 2004, rho 0.75 and 1, 5 seeds, t = 10000.
ScalingOptions paper_scaling();

struct ScalingRun {
  double L = 0, rho = 0;
  int seed_index = 0;
  std::int64_t n = 0;
  std::string end;
  double t_end = 0;
  bool clustered = false;        // the class verdict is "cluster" (granflow analyze's rule)
  std::string class_verdict;     // cluster | density wave | lapping | noise | transient | undecided
  bool periodic = false;         // old detector, not the verdict: the flux has a line above red noise (p_red <= 0.01)
  bool geometric = false;        // old detector, not the verdict: onset located and a cluster in >= half the snapshots after it
  bool clustered_early = false;  // clustered before the onset reference window ended: lifetime unknown
  double reference_end = NAN;
  double p_red = NAN, period = NAN, v_c = NAN;
  bool onset_censored = true;
  double t_onset = NAN, lifetime = NAN;
  int lifetime_observed = 0;
  std::size_t snapshots = 0, found = 0;
  double l = NAN, l_error = NAN, core_l = NAN, h = NAN, h_error = NAN;
  double E_before = NAN, E_after = NAN;
};

struct ScalingPoint {
  double L = 0, rho = 0;
  std::int64_t n = 0;
  int runs = 0, clustered = 0, onsets = 0, geometry_runs = 0;
  int early = 0;               // runs clustered before the reference window ended (not in the survival curve)
  double early_before = NAN;   // the latest such reference end
  double l = NAN, l_error = NAN, h = NAN, h_error = NAN;
  analysis::KaplanMeier survival;
  analysis::MedianLifetime median{NAN, NAN, NAN};
  analysis::ExponentialFit exponential;
  std::string verdict;  // clustered | uniform (the majority of its runs) | mixed
};

struct ScalingFit {
  double rho = 0;
  std::size_t sizes = 0;  // L values with a cluster geometry
  bool fitted = false;
  analysis::PowerLawFit length, height;
  analysis::ExponentSum sum;
  analysis::CriticalSize L_c;
};

struct ScalingResult : StudyResult<ScalingOptions> {
  std::vector<ScalingRun> runs;
  std::vector<ScalingPoint> points;
  std::vector<ScalingFit> fits;
};

ScalingResult run_scaling(const ScalingOptions& options);
// The options analyze_run gets for one of the study's runs (its transient,
// flux bins, onset windows and cluster options).
analysis::report::AnalyzeOptions scaling_analyze_options(const ScalingOptions& options);
// One run of the study and its record (what `granflow analyze` with
// scaling_analyze_options says about the same run's file).
Record scaling_task(const ScalingOptions& options, const sim::Scene& scene);
// The scene of the study's run at (L, rho) with this seed (L = 1.002 n_s).
sim::Scene scaling_scene(const ScalingOptions& options, double L, double rho, std::uint64_t seed);
std::vector<ScalingPoint> scaling_points(const std::vector<ScalingRun>& runs, double confidence);
std::vector<ScalingFit> scaling_fits(const std::vector<ScalingPoint>& points, double confidence);
std::vector<Comparison> compare_scaling(const std::vector<ScalingPoint>& points, const std::vector<ScalingFit>& fits,
                                        const Reference& ref);
std::string scaling_table(const ScalingResult& r);
Json scaling_json(const ScalingResult& r);
void scaling_plots(const ScalingResult& r, const std::string& dir);

}  // namespace granflow::studies
