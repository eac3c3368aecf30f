#include "studies/phase_diagram.hpp"

#include <algorithm>
#include <cmath>

#include "studies/grid.hpp"
#include "libanalysis/energy/trend.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"
#include "libsim/run/run.hpp"
#include "libsim/scene/scene.hpp"

namespace granflow::studies {

PhaseDiagramOptions quick_phase_diagram() {
  PhaseDiagramOptions o;
  o.sin_theta = {0.3, 0.4, 0.45, 0.5};
  o.rho = {0.5, 0.65, 1.0};
  o.trials = 3;
  o.t_max = 5000.0;
  return o;
}

std::vector<double> default_phase_sin_theta() { return parse_values("0.1:0.5:0.05", "--sin-theta"); }
std::vector<double> default_phase_rho() { return parse_values("0.25:1.5:0.25", "--rho"); }

namespace {

struct Spec {
  double sin_theta, rho;
  int trial;
};

std::string task_id(const Spec& s) {
  return fmt("s%s_rho%s_t%d", value_label(s.sin_theta).c_str(), value_label(s.rho).c_str(), s.trial);
}

sim::Scene point_scene(const PhaseDiagramOptions& o, const Spec& sp, std::uint64_t seed) {
  sim::Scene s = paper_scene(o.study, o.n_s, sp.sin_theta, o.alpha, seed, o.t_max);
  s.rho_given = sp.rho;
  s.u0 = 0.0;
  s.v0 = 0.0;
  s.energy_every = 1.0;
  s.snapshot_every = 0.0;
  s.track.clear();
  s.stop_mean_E_above = o.accelerated_above;
  s.stop_mean_E_below = o.static_below;
  s.stop_below_after = o.below_after;
  return validated(std::move(s), o.study);
}

bool near(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

}  // namespace

PhaseDiagramResult run_phase_diagram(const PhaseDiagramOptions& in) {
  PhaseDiagramOptions o = in;
  if (o.sin_theta.empty()) o.sin_theta = default_phase_sin_theta();
  if (o.rho.empty()) o.rho = default_phase_rho();
  if (o.trials < 1) throw sim::InputError("--trials must be at least 1");
  if (!(o.t_max > o.below_after)) throw sim::InputError("--t-max must exceed --below-after");
  std::vector<Spec> specs;
  std::vector<Task> tasks;
  for (double s : o.sin_theta)
    for (double r : o.rho)
      for (int k = 0; k < o.trials; ++k) {
        const Spec sp{s, r, k};
        specs.push_back(sp);
        const std::string id = task_id(sp);
        const sim::Scene scene = point_scene(o, sp, task_seed(o.study.seed, id));
        tasks.push_back({id, sim::scene_text(scene) +
                                 fmt("\n[phase_diagram]\ntrend_alpha = %.17g\ntrend_block_taus = %.17g\ntrend_blocks = %zu..%zu\n"
                                     "trend_tolerance = %.17g\n",
                                     o.trend_alpha, analysis::class_trend_options().block_taus, analysis::class_trend_options().min_blocks,
                                     analysis::class_trend_options().max_blocks, analysis::class_trend_options().tolerance),
                         disk_steps(scene)});
      }
  PhaseDiagramResult res;
  res.options = o;
  res.ensemble = run_study("phase-diagram", o.study, tasks,
      [&](std::size_t i) {
        const sim::Scene sc = point_scene(o, specs[i], task_seed(o.study.seed, tasks[i].id));
        sim::Run run(sc);
        Record r;
        std::string cls;
        try {
          const sim::RunEnd end = run.run();
          cls = end == sim::RunEnd::stopped_above ? "accelerated" : end == sim::RunEnd::stopped_below ? "static" : "uniform";
        } catch (const sim::RunFailure& e) {
          cls = "failed";
          r.set("failure", std::string(e.what()));
        }
        const auto& en = run.energy();
        r.set("class", cls);
        r.set("n", static_cast<std::int64_t>(sc.n));
        r.set("t_end", run.time());
        r.set("final_E", en.mean_E.empty() ? NAN : en.mean_E.back());
        double mx = 0.0, late = 0.0;
        std::size_t k = 0;
        for (std::size_t j = 0; j < en.mean_E.size(); ++j) {
          mx = std::max(mx, en.mean_E[j]);
          if (en.time[j] >= 0.5 * run.time()) {
            late += en.mean_E[j];
            ++k;
          }
        }
        r.set("max_E", mx);
        r.set("mean_E_late", k ? late / static_cast<double>(k) : NAN);
        // A run that reached t_max below 500 is uniform only if mean E has
        // stopped changing over its second half.
        std::string trend_cls = cls;
        double slope = NAN, slope_error = NAN, p = NAN;
        if (cls == "uniform") {
          std::vector<double> tt, ee;
          for (std::size_t j = 0; j < en.mean_E.size(); ++j)
            if (en.time[j] >= 0.5 * run.time()) {
              tt.push_back(en.time[j]);
              ee.push_back(en.mean_E[j]);
            }
          analysis::TrendOptions to = analysis::class_trend_options();
          to.alpha = o.trend_alpha;
          const analysis::GrowthResult g = analysis::growth_test(tt, ee, to);
          trend_cls = g.verdict == analysis::Growth::stationary ? "uniform"
                      : g.verdict == analysis::Growth::growing  ? "accelerated"
                                                                : "undecided";
          slope = g.whole.slope;
          slope_error = g.whole.slope_error;
          p = g.whole.p_value;
        }
        r.set("trend_class", trend_cls);
        r.set("E_slope", slope);
        r.set("E_slope_error", slope_error);
        r.set("E_trend_p", p);
        return r;
      });
  if (!res.ensemble.root) return res;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const Record& rec = res.ensemble.results[i];
    PhaseRun pr;
    pr.sin_theta = specs[i].sin_theta;
    pr.rho = specs[i].rho;
    pr.trial = specs[i].trial;
    pr.n = rec.integer("n");
    pr.cls = rec.text("class");
    pr.t_end = rec.real("t_end");
    pr.final_E = rec.real("final_E");
    pr.max_E = rec.real("max_E");
    pr.mean_E_late = rec.real("mean_E_late");
    pr.trend_cls = rec.text("trend_class");
    pr.E_slope = rec.real("E_slope");
    pr.E_slope_error = rec.real("E_slope_error");
    pr.E_trend_p = rec.real("E_trend_p");
    res.runs.push_back(pr);
  }
  res.points = phase_points(res.runs);
  res.comparisons = compare_phase_diagram(res.points, Reference::load(o.study.reference));
  return res;
}

std::vector<PhasePoint> phase_points(const std::vector<PhaseRun>& runs) {
  std::vector<PhasePoint> pts;
  for (const auto& r : runs) {
    bool created = false;
    PhasePoint* p = &find_or_add(
        pts, [&](const PhasePoint& q) { return near(q.sin_theta, r.sin_theta) && near(q.rho, r.rho); }, created);
    if (created) {
      p->sin_theta = r.sin_theta;
      p->rho = r.rho;
      p->n = r.n;
    }
    ++p->runs;
    if (r.cls == "accelerated") ++p->accelerated;
    else if (r.cls == "uniform") ++p->uniform;
    else if (r.cls == "static") ++p->static_;
    else ++p->failed;
    p->trend_accelerated += r.trend_cls == "accelerated";
    p->trend_uniform += r.trend_cls == "uniform";
    p->trend_undecided += r.trend_cls == "undecided";
    p->disagree += r.trend_cls != r.cls;
  }
  for (auto& p : pts) {
    // "more than 50% of the trials" (the paper, Fig. 3).
    p.cls = 2 * p.accelerated > p.runs ? "accelerated"
            : 2 * p.uniform > p.runs   ? "uniform"
            : 2 * p.static_ > p.runs   ? "static"
                                       : "mixed";
    p.trend_cls = 2 * p.trend_accelerated > p.runs ? "accelerated"
                  : 2 * p.trend_uniform > p.runs   ? "uniform"
                  : 2 * p.static_ > p.runs         ? "static"
                  : 2 * p.trend_undecided > p.runs ? "undecided"
                                                   : "mixed";
    double sum = 0.0;
    int k = 0;
    for (const auto& r : runs)
      if (near(r.sin_theta, p.sin_theta) && near(r.rho, p.rho) && r.cls == "uniform") {
        sum += r.mean_E_late;
        ++k;
      }
    p.mean_E_uniform = k ? sum / k : NAN;
  }
  return pts;
}

std::vector<Comparison> compare_phase_diagram(const std::vector<PhasePoint>& points, const Reference& ref) {
  std::vector<Comparison> out;
  // Point by point where the paper states the class: fig. 2 at sin theta = 0.45
  // (accelerated for rho <= 0.60, bounded for rho >= 0.65) and the statement
  // that every finite density stops in regimes A and B.
  for (const char* id : {"phase_diagram.fig2_accelerated", "phase_diagram.fig2_uniform", "phase_diagram.static_in_A_B"}) {
    const ReferenceEntry* e = ref.find(id);
    if (!e) {
      out.push_back(describe(ref, id));
      continue;
    }
    const auto in = [&](const char* key, double v, bool upper) {
      if (!e->has(key)) return true;
      const double b = e->number(key);
      return upper ? v <= b + 1e-9 : v >= b - 1e-9;
    };
    int n = 0, ok = 0;
    std::string bad;
    for (const auto& p : points) {
      if (!(in("sin_theta_min", p.sin_theta, false) && in("sin_theta_max", p.sin_theta, true) &&
            in("rho_min", p.rho, false) && in("rho_max", p.rho, true)))
        continue;
      ++n;
      if (p.cls == e->text("class")) ++ok;
      else bad += (bad.empty() ? "" : ", ") + fmt("(%s, %s): %s", value_label(p.sin_theta).c_str(), value_label(p.rho).c_str(), p.cls.c_str());
    }
    Comparison c = describe(ref, id);
    c.measured = n ? std::to_string(ok) + " of " + std::to_string(n) + " grid points are " + e->text("class") +
                         (bad.empty() ? "" : "; not: " + bad)
                   : "no grid point in its range";
    c.verdict = n == 0 ? Verdict::not_measured : ok == n ? Verdict::agree : Verdict::disagree;
    out.push_back(c);
  }
  // The density below which sin theta = 0.45 accelerates: between the highest
  // accelerated rho and the lowest uniform rho above it.
  double hi_acc = NAN, lo_uni = NAN;
  for (const auto& p : points)
    if (near(p.sin_theta, 0.45) && p.cls == "accelerated" && !(hi_acc >= p.rho)) hi_acc = p.rho;
  for (const auto& p : points)
    if (near(p.sin_theta, 0.45) && p.cls == "uniform" && p.rho > hi_acc && !(lo_uni <= p.rho)) lo_uni = p.rho;
  // Agreement: the bracket [highest accelerated, lowest uniform] overlaps the
  // paper's interval (a coarse grid can only be consistent, not precise).
  Comparison c = describe(ref, "phase_diagram.threshold_rho_0.45");
  if (c.verdict != Verdict::no_reference) {
    if (std::isnan(hi_acc) || std::isnan(lo_uni)) {
      c.verdict = Verdict::not_measured;
      c.measured = "not bracketed by the grid (needs an accelerated and a uniform point at sin theta = 0.45)";
    } else {
      const ReferenceEntry& e = *ref.find(c.id);
      const double low = e.number("low"), high = e.number("high");
      c.measured = "between " + value_label(hi_acc) + " (accelerated) and " + value_label(lo_uni) + " (uniform)";
      c.verdict = (hi_acc <= high && lo_uni >= low) ? Verdict::agree : Verdict::disagree;
      if (c.verdict == Verdict::agree && (lo_uni - hi_acc) > (high - low))
        c.note = "consistent only: the grid step at sin theta = 0.45 is wider than the paper's interval";
    }
  }
  out.push_back(c);
  return out;
}

std::string phase_diagram_table(const PhaseDiagramResult& r) {
  const auto& o = r.options;
  std::string out = fmt("Phase diagram, L = %.5g: %d runs per point; accelerated: mean E > %g by t = %g; static: mean E < %g "
                        "(from t = %g); uniform otherwise; a point takes the class of > 50%% of its runs\n",
                        1.002 * o.n_s, o.trials, o.accelerated_above, o.t_max, o.static_below, o.below_after);
  out += fmt("trend class: a run that reached t_max is uniform when mean E is stationary over its second half, accelerated "
             "when it is still growing there (not slowing), undecided otherwise (growth test, alpha %g); differ: runs whose "
             "two classes differ\n",
             o.trend_alpha);
  Table t({"sin theta", "rho", "n", "accel.", "uniform", "static", "failed", "class", "mean E (uniform runs)",
           "trend acc./uni./undec.", "trend class", "differ"});
  for (const auto& p : r.points)
    t.row({value_label(p.sin_theta), value_label(p.rho), std::to_string(p.n), std::to_string(p.accelerated),
           std::to_string(p.uniform), std::to_string(p.static_), std::to_string(p.failed), p.cls, num(p.mean_E_uniform, 3),
           fmt("%d/%d/%d", p.trend_accelerated, p.trend_uniform, p.trend_undecided), p.trend_cls,
           std::to_string(p.disagree)});
  out += t.text();
  // The map: a letter per point, rho down the rows as in a plot.
  std::vector<double> ss, rs;
  for (const auto& p : r.points) {
    if (std::find_if(ss.begin(), ss.end(), [&](double v) { return near(v, p.sin_theta); }) == ss.end()) ss.push_back(p.sin_theta);
    if (std::find_if(rs.begin(), rs.end(), [&](double v) { return near(v, p.rho); }) == rs.end()) rs.push_back(p.rho);
  }
  std::sort(ss.begin(), ss.end());
  std::sort(rs.begin(), rs.end(), std::greater<>());
  out += "\nMap (A accelerated, U uniform, S static, ? mixed, - failed):\n";
  out += fmt("%10s", "rho \\ sin");
  for (double s : ss) out += fmt(" %5s", value_label(s).c_str());
  out += "\n";
  for (double rr : rs) {
    out += fmt("%10s", value_label(rr).c_str());
    for (double s : ss) {
      const char* c = " ";
      for (const auto& p : r.points)
        if (near(p.sin_theta, s) && near(p.rho, rr))
          c = p.cls == "accelerated" ? "A" : p.cls == "uniform" ? "U" : p.cls == "static" ? "S" : p.cls == "mixed" ? "?" : "-";
      out += fmt(" %5s", c);
    }
    out += "\n";
  }
  out += "\n" + comparisons_text(r.comparisons);
  return out;
}

Json phase_diagram_json(const PhaseDiagramResult& r) {
  const auto& o = r.options;
  const Json p = Json::object({{"sin_theta", Json(o.sin_theta)}, {"rho", Json(o.rho)}, {"trials", o.trials},
                         {"t_max", o.t_max}, {"accelerated_above", o.accelerated_above},
                         {"static_below", o.static_below}, {"below_after", o.below_after}, {"n_s", o.n_s},
                         {"L", 1.002 * o.n_s}, {"alpha", o.alpha}, {"trend_alpha", o.trend_alpha},
                         {"seed", static_cast<std::int64_t>(o.study.seed)}});
  const Json pts = json_array(r.points, [](const auto& q) {
    return Json::object({{"sin_theta", q.sin_theta}, {"rho", q.rho}, {"n", q.n}, {"runs", q.runs},
                         {"accelerated", q.accelerated}, {"uniform", q.uniform}, {"static", q.static_},
                         {"failed", q.failed}, {"class", q.cls}, {"mean_E_uniform", q.mean_E_uniform},
                         {"trend_accelerated", q.trend_accelerated}, {"trend_uniform", q.trend_uniform},
                         {"trend_undecided", q.trend_undecided}, {"trend_class", q.trend_cls},
                         {"disagree", q.disagree}});
  });
  const Json runs = json_array(r.runs, [](const auto& x) {
    return Json::object({{"sin_theta", x.sin_theta}, {"rho", x.rho}, {"trial", x.trial}, {"class", x.cls},
                         {"t_end", x.t_end}, {"final_E", x.final_E}, {"max_E", x.max_E},
                         {"mean_E_late", x.mean_E_late}, {"trend_class", x.trend_cls}, {"E_slope", x.E_slope},
                         {"E_slope_error", x.E_slope_error}, {"E_trend_p", x.E_trend_p}});
  });
  return study_json("phase-diagram", p, {{"points", pts}, {"runs", runs}}, r.comparisons, r.ensemble);
}

void phase_diagram_plots(const PhaseDiagramResult& r, const std::string& dir) {
  std::string d = "# sin_theta rho f_accelerated f_uniform f_static class(0 acc,1 uni,2 static,3 mixed)\n";
  for (const auto& p : r.points)
    d += fmt("%.9g %.9g %.6g %.6g %.6g %d\n", p.sin_theta, p.rho, double(p.accelerated) / p.runs,
             double(p.uniform) / p.runs, double(p.static_) / p.runs,
             p.cls == "accelerated" ? 0 : p.cls == "uniform" ? 1 : p.cls == "static" ? 2 : 3);
  write_text_file(dir + "/phase_diagram.dat", d);
  double ds = 0.05, dr = 0.25;
  {
    std::vector<double> ss, rs;
    for (const auto& p : r.points) {
      ss.push_back(p.sin_theta);
      rs.push_back(p.rho);
    }
    std::sort(ss.begin(), ss.end());
    std::sort(rs.begin(), rs.end());
    for (std::size_t k = 1; k < ss.size(); ++k)
      if (ss[k] - ss[k - 1] > 1e-9) ds = std::min(ds, ss[k] - ss[k - 1]);
    for (std::size_t k = 1; k < rs.size(); ++k)
      if (rs[k] - rs[k - 1] > 1e-9) dr = std::min(dr, rs[k] - rs[k - 1]);
  }
  // Left: the paper's symbols for the majority class (open box accelerated,
  // filled box uniform, plus static) with the class fractions beside each
  // point. Right: the fraction of each class as three bars per point.
  std::string body = fmt(
      "set multiplot layout 1,2\n"
      "set xlabel 'sin {/Symbol q}'\nset ylabel '{/Symbol r}'\nset key outside bottom center horizontal\n"
      "set offsets %g, %g, %g, %g\n"
      "set title 'phase diagram, L = %.5g (majority of %d runs)'\n"
      "plot 'phase_diagram.dat' using 1:($6 == 0 ? $2 : 1/0) with points pt 4 ps 2 lc rgb 'black' title 'accelerated', "
      "'' using 1:($6 == 1 ? $2 : 1/0) with points pt 5 ps 2 lc rgb 'black' title 'uniform', "
      "'' using 1:($6 == 2 ? $2 : 1/0) with points pt 1 ps 2.5 lw 2 lc rgb 'black' title 'static', "
      "'' using 1:($6 == 3 ? $2 : 1/0) with points pt 6 ps 2 lc rgb 'gray' title 'no majority', "
      "'' using 1:2:(sprintf('%%.0f/%%.0f/%%.0f', $3*%d, $4*%d, $5*%d)) with labels offset 0,-1.6 font ',7' notitle\n"
      "set title 'fraction of runs: accelerated (red), uniform (blue), static (gray)'\n"
      "set style fill solid 0.9 noborder\n"
      "plot 'phase_diagram.dat' using ($1-%g):($2-%g+%g*$3/2):(%g):(%g*$3/2) with boxxyerror lc rgb '#d62728' notitle, "
      "'' using ($1):($2-%g+%g*$4/2):(%g):(%g*$4/2) with boxxyerror lc rgb '#1f77b4' notitle, "
      "'' using ($1+%g):($2-%g+%g*$5/2):(%g):(%g*$5/2) with boxxyerror lc rgb '#7f7f7f' notitle\n",
      ds, ds, dr, dr, 1.002 * r.options.n_s, r.options.trials, r.options.trials, r.options.trials, r.options.trials,
      0.25 * ds, 0.4 * dr, 0.8 * dr, 0.1 * ds, 0.8 * dr,  // accelerated bars
      0.4 * dr, 0.8 * dr, 0.1 * ds, 0.8 * dr,             // uniform
      0.25 * ds, 0.4 * dr, 0.8 * dr, 0.1 * ds, 0.8 * dr);  // static
  gnuplot_figure(dir, "phase_diagram", body, 1200, 550);
}

}  // namespace granflow::studies
