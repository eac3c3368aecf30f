#include "studies/scaling.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "studies/grid.hpp"
#include "libanalysis/report/analyze.hpp"
#include "libanalysis/report/run_memory.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"
#include "libsim/run/run.hpp"
#include "libsim/scene/scene.hpp"

namespace granflow::studies {

namespace report = analysis::report;

ScalingOptions paper_scaling() {
  ScalingOptions o;
  o.L = {250.5, 501.0, 1002.0, 2004.0};
  o.rho = {0.75, 1.0};
  o.seeds = 5;
  o.t_end = 10000.0;
  return o;
}

namespace {

struct Spec {
  double L, rho;
  int seed_index;
  int n_s;
};

std::string task_id(const Spec& s) {
  return fmt("L%s_rho%s_s%d", value_label(s.L).c_str(), value_label(s.rho).c_str(), s.seed_index);
}

sim::Scene run_scene(const ScalingOptions& o, const Spec& sp, std::uint64_t seed) {
  sim::Scene s = paper_scene(o.study, sp.n_s, o.sin_theta, o.alpha, seed, o.t_end);
  s.rho_given = sp.rho;
  s.energy_every = 1.0;
  s.snapshot_every = o.snapshot_every;
  s.track = {1};
  s.flux_x.reset();
  return validated(std::move(s), o.study);
}

}  // namespace

sim::Scene scaling_scene(const ScalingOptions& o, double L, double rho, std::uint64_t seed) {
  return run_scene(o, Spec{L, rho, 0, static_cast<int>(std::lround(L / 1.002))}, seed);
}

report::AnalyzeOptions scaling_analyze_options(const ScalingOptions& o) {
  report::AnalyzeOptions ao;
  ao.transient = o.transient;
  ao.dt_flux = o.dt_flux;
  ao.reference_length = o.reference_length;
  ao.onset_window = o.onset_window;
  ao.cluster = o.cluster;
  return ao;
}

// One run, analysed by analyze_run itself (what `granflow analyze` does with
// the run's file): "clustered" is the class verdict, and the onset, the
// binned flux line, the cluster geometry and the plateaus are analyze's too,
// so a study and analyze never disagree about a run.
Record scaling_task(const ScalingOptions& o, const sim::Scene& sc) {
  sim::Run run(sc);
  report::FrameStore frames(o.transient);
  Record r;
  std::string end, failure;
  try {
    end = std::string(sim::to_string(run.run(&frames)));
  } catch (const sim::RunFailure& e) {
    end = "failed";
    failure = e.what();
    r.set("failure", failure);
  }
  const double t_end = run.time();
  r.set("end", end);
  r.set("n", static_cast<std::int64_t>(sc.n));
  r.set("t_end", t_end);
  const report::RunInput in = report::memory_run_input(sc.name, sc, run, end, failure, std::move(frames));
  const report::RunSummary s = report::analyze_run(in, scaling_analyze_options(o)).summary;
  const report::ClusteringVerdict& cv = s.clustering;
  const report::OnsetSummary& on = s.onset;
  const bool clustered = cv.available && cv.clustered;
  r.set("class", s.flow_class.available ? s.flow_class.verdict : std::string("undecided"));
  r.set("periodic", cv.flux_line);
  r.set("geometric", cv.geometric);
  r.set("clustered", clustered);
  if (cv.available) {
    r.set("p_red", cv.p_red);
    r.set("period", cv.period);
    r.set("v_c", cv.v_c);
  }
  // Clustered but no onset after the reference window: the cluster was there
  // before it ended, so the uniform flow's lifetime is unknown (below
  // reference_end); such a run is left out of the survival curve, as
  // `granflow analyze` does.
  const bool onset_censored = !on.available || on.censored;
  r.set("clustered_early", on.available && on.before_reference);
  r.set("reference_end", on.available ? on.reference_end : NAN);
  r.set("onset_censored", onset_censored);
  r.set("t_onset", on.available ? on.t_onset : NAN);
  r.set("lifetime", onset_censored ? t_end : on.t_onset);
  r.set("lifetime_observed", onset_censored ? 0 : 1);
  const report::ClusterGeometry& cg = s.cluster;
  r.set("snapshots", static_cast<std::int64_t>(cg.snapshots));
  r.set("found", static_cast<std::int64_t>(cg.found));
  r.set("l", cg.length);  // NaN when no snapshot had a cluster; used only for clustered runs
  r.set("l_error", cg.length_error);
  r.set("core_l", cg.core_length);
  r.set("h", cg.height);
  r.set("h_error", cg.height_error);
  r.set("E_before", s.energy.before.stats.mean);
  r.set("E_after", s.energy.after.available ? s.energy.after.stats.mean : NAN);
  return r;
}

namespace {

bool near(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

}  // namespace

ScalingResult run_scaling(const ScalingOptions& in) {
  ScalingOptions o = in;
  if (o.seeds < 1) throw sim::InputError("--seeds must be at least 1");
  if (!(o.t_end > o.transient)) throw sim::InputError("--t-end must exceed --transient");
  std::vector<Spec> specs;
  std::vector<Task> tasks;
  for (double L : o.L) {
    const int n_s = static_cast<int>(std::lround(L / 1.002));
    if (n_s < 3 || std::abs(1.002 * n_s - L) > 1e-6 * L)
      throw sim::InputError("--L " + value_label(L) + ": L must be (1 + 2 epsilon) n_s = 1.002 n_s for a whole n_s (e.g. 250.5, 501, 1002, 2004)");
    for (double rho : o.rho)
      for (int k = 0; k < o.seeds; ++k) {
        const Spec sp{L, rho, k, n_s};
        specs.push_back(sp);
        const std::string id = task_id(sp);
        const sim::Scene scene = run_scene(o, sp, task_seed(o.study.seed, id));
        tasks.push_back({id, sim::scene_text(scene) +
                                 fmt("\n[scaling]\nresult_format = 3\ntransient = %.17g\ndt_flux = %.17g\nreference_length = %.17g\n"
                                     "onset_window = %.17g\ncluster = %.17g %.17g %.17g %.17g %.17g %.17g\n",
                                     o.transient, o.dt_flux, o.reference_length, o.onset_window,
                                     o.cluster.density.bin_width, o.cluster.density.smoothing,
                                     o.cluster.threshold_factor, o.cluster.min_length, o.cluster.max_false_alarm,
                                     o.cluster.height_quantile),
                         disk_steps(scene)});
      }
  }
  ScalingResult res;
  res.options = o;
  res.ensemble = run_study("scaling-study", o.study, tasks, [&](std::size_t i) {
    return scaling_task(o, run_scene(o, specs[i], task_seed(o.study.seed, tasks[i].id)));
  });
  if (!res.ensemble.root) return res;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const Record& rec = res.ensemble.results[i];
    ScalingRun x;
    x.L = specs[i].L;
    x.rho = specs[i].rho;
    x.seed_index = specs[i].seed_index;
    x.n = rec.integer("n");
    x.end = rec.text("end");
    x.t_end = rec.real("t_end");
    x.clustered = rec.flag("clustered");
    x.class_verdict = rec.text("class");
    x.periodic = rec.flag("periodic");
    x.geometric = rec.flag("geometric");
    x.clustered_early = rec.flag("clustered_early");
    x.reference_end = rec.real("reference_end");
    if (rec.has("p_red")) {
      x.p_red = rec.real("p_red");
      x.period = rec.real("period");
      x.v_c = rec.real("v_c");
    }
    x.onset_censored = rec.flag("onset_censored");
    x.t_onset = rec.real("t_onset");
    x.lifetime = rec.real("lifetime");
    x.lifetime_observed = static_cast<int>(rec.integer("lifetime_observed"));
    x.snapshots = static_cast<std::size_t>(rec.integer("snapshots"));
    x.found = static_cast<std::size_t>(rec.integer("found"));
    x.l = rec.real("l");
    x.l_error = rec.real("l_error");
    x.core_l = rec.real("core_l");
    x.h = rec.real("h");
    x.h_error = rec.real("h_error");
    x.E_before = rec.real("E_before");
    x.E_after = rec.real("E_after");
    res.runs.push_back(x);
  }
  res.points = scaling_points(res.runs, o.confidence);
  res.fits = scaling_fits(res.points, o.confidence);
  res.comparisons = compare_scaling(res.points, res.fits, Reference::load(o.study.reference));
  return res;
}

std::vector<ScalingPoint> scaling_points(const std::vector<ScalingRun>& runs, double confidence) {
  std::vector<ScalingPoint> pts;
  for (const auto& r : runs) {
    bool created = false;
    ScalingPoint* p = &find_or_add(
        pts, [&](const ScalingPoint& q) { return near(q.L, r.L) && near(q.rho, r.rho); }, created);
    if (created) {
      p->L = r.L;
      p->rho = r.rho;
      p->n = r.n;
    }
    ++p->runs;
    p->clustered += r.clustered ? 1 : 0;
    p->onsets += r.onset_censored ? 0 : 1;
  }
  for (auto& p : pts) {
    std::vector<double> times, ls, hs, lerr, herr;
    std::vector<int> observed;
    for (const auto& r : runs) {
      if (!(near(r.L, p.L) && near(r.rho, p.rho))) continue;
      if (r.clustered_early) {
        ++p.early;
        p.early_before = std::isnan(p.early_before) ? r.reference_end : std::max(p.early_before, r.reference_end);
      } else {
        times.push_back(r.lifetime);
        observed.push_back(r.lifetime_observed);
      }
      if (r.clustered && std::isfinite(r.l) && std::isfinite(r.h)) {
        ls.push_back(r.l);
        hs.push_back(r.h);
        lerr.push_back(r.l_error);
        herr.push_back(r.h_error);
      }
    }
    if (!times.empty()) {
      p.survival = analysis::kaplan_meier(times, observed, confidence);
      p.median = analysis::median_lifetime(p.survival);
      p.exponential = analysis::exponential_mle(times, observed, confidence);
    } else {
      p.exponential.mean = p.exponential.mean_lower = p.exponential.mean_upper = NAN;
    }
    p.geometry_runs = static_cast<int>(ls.size());
    // l and h: the mean over runs. Error: the larger of the scatter between
    // runs (sd / sqrt(k)) and the runs' own errors propagated into the mean
    // (sqrt(sum e_i^2) / k), so one run or runs that happen to agree still
    // carry the uncertainty of their snapshot averages.
    auto mean_err = [](const std::vector<double>& v, const std::vector<double>& e, double& m, double& s) {
      if (v.empty()) return;
      const double k = static_cast<double>(v.size());
      m = 0.0;
      for (double x : v) m += x;
      m /= k;
      double own = 0.0;
      for (double x : e) own += std::isfinite(x) ? x * x : 0.0;
      own = std::sqrt(own) / k;
      double ss = 0.0;
      for (double x : v) ss += (x - m) * (x - m);
      s = v.size() > 1 ? std::max(std::sqrt(ss / (k - 1) / k), own) : own;
    };
    mean_err(ls, lerr, p.l, p.l_error);
    mean_err(hs, herr, p.h, p.h_error);
    p.verdict = 2 * p.clustered > p.runs ? "clustered" : 2 * (p.runs - p.clustered) > p.runs ? "uniform" : "mixed";
  }
  return pts;
}

std::vector<ScalingFit> scaling_fits(const std::vector<ScalingPoint>& points, double confidence) {
  std::vector<double> rhos;
  for (const auto& p : points)
    if (std::find_if(rhos.begin(), rhos.end(), [&](double r) { return near(r, p.rho); }) == rhos.end()) rhos.push_back(p.rho);
  std::vector<ScalingFit> fits;
  for (double rho : rhos) {
    ScalingFit f;
    f.rho = rho;
    std::vector<double> L, l, le, h, he;
    for (const auto& p : points)
      if (near(p.rho, rho) && std::isfinite(p.l) && std::isfinite(p.h) && p.l_error > 0 && p.h_error > 0) {
        L.push_back(p.L);
        l.push_back(p.l);
        le.push_back(p.l_error);
        h.push_back(p.h);
        he.push_back(p.h_error);
      }
    f.sizes = L.size();
    if (L.size() >= 3) {  // fit_line needs three points: a line through two has no error
      analysis::PowerLawOptions po;
      po.confidence = confidence;
      f.length = analysis::fit_power_law(L, l, le, po);
      f.height = analysis::fit_power_law(L, h, he, po);
      f.sum = analysis::check_exponent_sum(f.length, f.height);
      f.L_c = analysis::critical_size(f.length);
      f.fitted = true;
    }
    fits.push_back(f);
  }
  return fits;
}

std::vector<Comparison> compare_scaling(const std::vector<ScalingPoint>& points, const std::vector<ScalingFit>& fits,
                                        const Reference& ref) {
  std::vector<Comparison> out;
  // The cases the paper shows (figs. 4 to 6): clustered or not, where this study ran them.
  struct Case {
    const char* id;
    double L, rho;
  };
  for (const Case& c : {Case{"scaling.L250.5_rho1", 250.5, 1.0}, Case{"scaling.L501_rho1", 501.0, 1.0},
                        Case{"scaling.L501_rho2", 501.0, 2.0}, Case{"scaling.L501_rho0.75", 501.0, 0.75},
                        Case{"scaling.L1002_rho1", 1002.0, 1.0}}) {
    const ScalingPoint* p = nullptr;
    for (const auto& q : points)
      if (near(q.L, c.L) && near(q.rho, c.rho)) p = &q;
    if (!p) {
      Comparison x = describe(ref, c.id);
      if (x.verdict != Verdict::no_reference) x.measured = "not run (L, rho not in this study)";
      out.push_back(x);
      continue;
    }
    out.push_back(compare_class(ref, c.id, p->verdict == "mixed" ? std::string("mixed") : p->verdict,
                                fmt("%s: %d of %d runs clustered", p->verdict.c_str(), p->clustered, p->runs)));
  }
  // The onset at L = 1002, rho = 1: growing fluctuations between t = 2000 and 3000.
  {
    const ScalingPoint* p = nullptr;
    for (const auto& q : points)
      if (near(q.L, 1002.0) && near(q.rho, 1.0)) p = &q;
    const double med = p ? p->median.median : NAN;
    out.push_back(compare_number(ref, "scaling.onset_L1002_rho1", p && std::isfinite(med) ? med : NAN,
                                 p ? (std::isfinite(med) ? "median uniform-flow lifetime " + num(med, 4) + " (" +
                                                               std::to_string(p->onsets) + " onsets in " +
                                                               std::to_string(p->runs) + " runs)"
                                                         : "no median: fewer than half the runs entering the survival curve saw an onset" +
                                                               (p->early ? fmt(" (%d clustered before t = %s)", p->early, num(p->early_before, 4).c_str()) : std::string()))
                                   : "not run"));
  }
  const ScalingFit* best = nullptr;
  for (const auto& f : fits)
    if (f.fitted && (!best || f.sizes > best->sizes)) best = &f;
  if (!best) {
    for (const char* id : {"scaling.beta", "scaling.beta_sum", "scaling.L_c"}) {
      Comparison x = describe(ref, id);
      if (x.verdict != Verdict::no_reference) {
        x.verdict = Verdict::not_measured;
        x.measured = "fewer than three sizes with a cluster: no fit";
      }
      out.push_back(x);
    }
    return out;
  }
  out.push_back(compare_interval(ref, "scaling.beta", best->length.exponent, best->length.exponent_lower,
                                 best->length.exponent_upper,
                                 fmt("beta = %s [%s, %s] at rho = %s (%zu sizes)", num(best->length.exponent, 3).c_str(),
                                   num(best->length.exponent_lower, 3).c_str(), num(best->length.exponent_upper, 3).c_str(),
                                   value_label(best->rho).c_str(), best->sizes)));
  {
    Comparison x = describe(ref, "scaling.beta_sum");
    if (x.verdict != Verdict::no_reference) {
      x.measured = fmt("beta + beta' = %s +- %s (p = %s)", num(best->sum.sum, 3).c_str(), num(best->sum.error, 2).c_str(),
                       num(best->sum.p_value, 2).c_str());
      x.verdict = best->sum.consistent ? Verdict::agree : Verdict::disagree;
    }
    out.push_back(x);
  }
  out.push_back(compare_interval(ref, "scaling.L_c", best->L_c.defined ? best->L_c.L_c : NAN,
                                 best->L_c.defined ? best->L_c.lower : NAN, best->L_c.defined ? best->L_c.upper : NAN,
                               best->L_c.defined ? fmt("L_c = %s [%s, %s] at rho = %s", num(best->L_c.L_c, 4).c_str(),
                                                       num(best->L_c.lower, 4).c_str(), num(best->L_c.upper, 4).c_str(),
                                                       value_label(best->rho).c_str())
                                                 : std::string("undefined (beta >= 1)")));
  return out;
}

std::string scaling_table(const ScalingResult& r) {
  const auto& o = r.options;
  std::string out = fmt("Scaling: sin theta = %g, %d seeds per (L, rho), t_end = %g; onset from the flux variance (reference "
                        "from t = %g); clustered when the class verdict of granflow analyze is 'cluster' (a dense body travelling with "
                        "its disks; otherwise the class is shown); p_red, v_c: the old 10-unit flux line, not the verdict\n",
                        o.sin_theta, o.seeds, o.t_end, o.transient);
  Table runs({"L", "rho", "seed", "n", "end", "clustered", "p_red", "v_c", "t_onset", "l", "h", "found", "E before", "E after"});
  for (const auto& x : r.runs)
    runs.row({value_label(x.L), value_label(x.rho), std::to_string(x.seed_index), std::to_string(x.n),
              x.end.substr(0, x.end.find(':')),
              x.clustered ? std::string("yes") : "no (" + x.class_verdict + ")",
              num(x.p_red, 2), num(x.v_c, 3),
              x.clustered_early ? "early" : x.onset_censored ? "censored" : num(x.t_onset, 4),
              x.clustered ? num(x.l, 3) : "-", x.clustered ? num(x.h, 3) : "-",
              fmt("%zu/%zu", x.found, x.snapshots), num(x.E_before, 3), num(x.E_after, 3)});
  out += runs.text() + "\n";
  Table pts({"L", "rho", "n", "runs", "clustered", "onsets", "early", "median lifetime [CI]", "exp. mean [CI]", "l", "h"});
  for (const auto& p : r.points)
    pts.row({value_label(p.L), value_label(p.rho), std::to_string(p.n), std::to_string(p.runs), std::to_string(p.clustered),
             std::to_string(p.onsets), p.early ? fmt("%d (t < %s)", p.early, num(p.early_before, 4).c_str()) : "0",
             num(p.median.median, 4) + " [" + num(p.median.lower, 4) + ", " + num(p.median.upper, 4) + "]",
             num(p.exponential.mean, 4) + " [" + num(p.exponential.mean_lower, 4) + ", " + num(p.exponential.mean_upper, 4) + "]",
             std::isfinite(p.l) ? num(p.l, 4) + " +- " + num(p.l_error, 2) : "-",
             std::isfinite(p.h) ? num(p.h, 4) + " +- " + num(p.h_error, 2) : "-"});
  out += pts.text();
  out += "(early: clustered before the onset reference window ended, lifetime unknown; left out of the survival curve)\n\n";
  for (const auto& f : r.fits) {
    if (!f.fitted) {
      out += fmt("rho = %s: %zu size(s) with a cluster; no fit (needs three)\n", value_label(f.rho).c_str(), f.sizes);
      continue;
    }
    out += fmt("rho = %s (%zu sizes): beta = %s [%s, %s], beta' = %s [%s, %s], beta + beta' = %s +- %s (%s with 1), "
               "L_c = %s [%s, %s]\n",
               value_label(f.rho).c_str(), f.sizes, num(f.length.exponent, 3).c_str(), num(f.length.exponent_lower, 3).c_str(),
               num(f.length.exponent_upper, 3).c_str(), num(f.height.exponent, 3).c_str(),
               num(f.height.exponent_lower, 3).c_str(), num(f.height.exponent_upper, 3).c_str(), num(f.sum.sum, 3).c_str(),
               num(f.sum.error, 2).c_str(), f.sum.consistent ? "consistent" : "inconsistent",
               f.L_c.defined ? num(f.L_c.L_c, 4).c_str() : "undefined", num(f.L_c.lower, 4).c_str(),
               num(f.L_c.upper, 4).c_str());
  }
  out += "\n" + comparisons_text(r.comparisons);
  return out;
}

Json scaling_json(const ScalingResult& r) {
  const auto& o = r.options;
  const Json p = Json::object({{"L", Json(o.L)}, {"rho", Json(o.rho)}, {"seeds", o.seeds}, {"t_end", o.t_end},
                         {"sin_theta", o.sin_theta}, {"alpha", o.alpha}, {"transient", o.transient},
                         {"snapshot_every", o.snapshot_every}, {"dt_flux", o.dt_flux},
                         {"seed", static_cast<std::int64_t>(o.study.seed)}});
  const Json runs = json_array(r.runs, [](const auto& x) {
    return Json::object({{"L", x.L}, {"rho", x.rho}, {"seed_index", x.seed_index}, {"n", x.n}, {"end", x.end},
                         {"t_end", x.t_end}, {"clustered", x.clustered}, {"class", x.class_verdict},
                         {"periodic", x.periodic}, {"geometric", x.geometric},
                         {"clustered_early", x.clustered_early}, {"reference_end", x.reference_end},
                         {"p_red", x.p_red}, {"period", x.period}, {"v_c", x.v_c},
                         {"onset_censored", x.onset_censored}, {"t_onset", x.t_onset}, {"lifetime", x.lifetime},
                         {"lifetime_observed", x.lifetime_observed}, {"snapshots", x.snapshots}, {"found", x.found},
                         {"l", x.l}, {"l_error", x.l_error}, {"core_l", x.core_l}, {"h", x.h},
                         {"h_error", x.h_error}, {"E_before", x.E_before}, {"E_after", x.E_after}});
  });
  Json pts = Json::array();
  for (const auto& q : r.points) {
    Json y = Json::object({{"L", q.L}, {"rho", q.rho}, {"n", q.n}, {"runs", q.runs}, {"clustered", q.clustered},
                           {"onsets", q.onsets}, {"clustered_early", q.early}, {"verdict", q.verdict}, {"l", q.l},
                           {"l_error", q.l_error}, {"h", q.h}, {"h_error", q.h_error}});
    Json km = Json::object({{"time", Json(q.survival.time)}, {"survival", Json(q.survival.survival)},
                            {"lower", Json(q.survival.lower)}, {"upper", Json(q.survival.upper)}});
    y.add({{"survival", km}, {"median_lifetime", q.median.median}, {"median_lower", q.median.lower},
           {"median_upper", q.median.upper}, {"exponential_mean", q.exponential.mean},
           {"exponential_lower", q.exponential.mean_lower}, {"exponential_upper", q.exponential.mean_upper}});
    pts.push(std::move(y));
  }
  Json fits = Json::array();
  for (const auto& f : r.fits) {
    Json y = Json::object({{"rho", f.rho}, {"sizes", f.sizes}, {"fitted", f.fitted}});
    if (f.fitted) {
      y.add({{"beta", f.length.exponent}, {"beta_lower", f.length.exponent_lower},
             {"beta_upper", f.length.exponent_upper}, {"beta_prime", f.height.exponent},
             {"beta_prime_lower", f.height.exponent_lower}, {"beta_prime_upper", f.height.exponent_upper},
             {"beta_sum", f.sum.sum}, {"beta_sum_error", f.sum.error}, {"beta_sum_p", f.sum.p_value},
             {"L_c_defined", f.L_c.defined}, {"L_c", f.L_c.L_c}, {"L_c_lower", f.L_c.lower},
             {"L_c_upper", f.L_c.upper}});
    }
    fits.push(std::move(y));
  }
  return study_json("scaling-study", p, {{"runs", runs}, {"points", pts}, {"fits", fits}}, r.comparisons, r.ensemble);
}

void scaling_plots(const ScalingResult& r, const std::string& dir) {
  // Survival curves per (L, rho): one block each.
  std::string d;
  std::string plot_km = "set xlabel 't'\nset ylabel 'S(t): uniform flow still alive'\nset yrange [0:1.05]\nset key outside right\n"
                        "set title 'survival of uniform flow (Kaplan-Meier), sin {/Symbol q} = " + num(r.options.sin_theta) + "'\nplot ";
  std::size_t block = 0;
  for (const auto& p : r.points) {
    d += fmt("# L = %s rho = %s: t S lower upper\n%.9g 1 1 1\n", value_label(p.L).c_str(), value_label(p.rho).c_str(), 0.0);
    for (std::size_t k = 0; k < p.survival.time.size(); ++k)
      d += fmt("%.9g %.9g %.9g %.9g\n", p.survival.time[k], p.survival.survival[k], p.survival.lower[k], p.survival.upper[k]);
    d += fmt("%.9g %.9g %.9g %.9g\n\n\n", r.options.t_end,
             p.survival.survival.empty() ? 1.0 : p.survival.survival.back(),
             p.survival.lower.empty() ? 1.0 : p.survival.lower.back(), p.survival.upper.empty() ? 1.0 : p.survival.upper.back());
    plot_km += fmt("%s'scaling_survival.dat' index %zu using 1:2 with steps lw 2 title 'L = %s, {/Symbol r} = %s'",
                   block ? ", " : "", block, value_label(p.L).c_str(), value_label(p.rho).c_str());
    ++block;
  }
  write_text_file(dir + "/scaling_survival.dat", d);
  gnuplot_figure(dir, "scaling_survival", plot_km + "\n");
  // l(L) and h(L) with the fits.
  std::string g = "# L rho l l_error h h_error\n";
  for (const auto& p : r.points)
    if (std::isfinite(p.l)) g += fmt("%.9g %.9g %.9g %.9g %.9g %.9g\n", p.L, p.rho, p.l, p.l_error, p.h, p.h_error);
  write_text_file(dir + "/scaling_geometry.dat", g);
  bool any = false;
  for (const auto& p : r.points) any = any || std::isfinite(p.l);
  if (!any) {
    std::fprintf(stderr, "scaling-study: no run had a cluster: no l(L), h(L) figure\n");
    return;
  }
  std::string fl, fh;
  for (const auto& f : r.fits)
    if (f.fitted) {
      fl += fmt(", exp(%.9g)*x**%.9g with lines title 'l = a L^{%.3g} ({/Symbol r} = %s)'", f.length.log_prefactor,
                f.length.exponent, f.length.exponent, value_label(f.rho).c_str());
      fh += fmt(", exp(%.9g)*x**%.9g with lines title 'h = b L^{%.3g} ({/Symbol r} = %s)'", f.height.log_prefactor,
                f.height.exponent, f.height.exponent, value_label(f.rho).c_str());
    }
  const std::string body = "set multiplot layout 1,2\nset logscale xy\nset xlabel 'L'\nset key top left\n"
                           "set ylabel 'cluster length l'\nplot 'scaling_geometry.dat' using 1:3:4 with yerrorbars pt 7 title 'l', x with lines dashtype 2 title 'l = L'" +
                           fl + "\nset ylabel 'cluster height h'\nplot 'scaling_geometry.dat' using 1:5:6 with yerrorbars pt 7 title 'h'" + fh + "\n";
  gnuplot_figure(dir, "scaling_geometry", body, 1100, 450);
}

}  // namespace granflow::studies
