#include "studies/restitution.hpp"

#include <cmath>
#include <numbers>

#include "studies/grid.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"
#include "libsim/run/run.hpp"
#include "libsim/contact/analytic.hpp"
#include "libsim/scene/scene.hpp"

namespace granflow::studies {

namespace {

struct Collision {
  double e_n, contact_time;
};

// The scenes: the user's --set first, then what makes the collision (these win).
sim::Scene free_pair_scene(const RestitutionOptions& o, double speed, double dt, double gap) {
  sim::Scene s = user_scene(o.study);
  s.n_given = 2;
  s.effects.gravity = false;
  s.effects.base = false;
  s.effects.friction = false;
  s.layout = sim::Layout::list;
  s.list_x = {5.0, 6.0 + gap};
  s.list_y = {5.0, 5.0};
  s.list_u = {0.5 * speed, -0.5 * speed};
  s.list_v = {0.0, 0.0};
  s.track = {1, 2};
  s.snapshot_every = 0.0;
  s.dt = dt;
  return validated(std::move(s), o.study);
}

sim::Scene glued_scene(const RestitutionOptions& o, double speed, double dt, double gap) {
  sim::Scene s = user_scene(o.study);
  s.n_given = 1;
  s.n_s = 20;
  s.effects.gravity = false;
  s.effects.friction = false;
  s.epsilon = 0.001;
  s.layout = sim::Layout::list;
  s.list_x = {5.0 * (1.0 + 2.0 * 0.001)};
  s.list_y = {1.0 + gap};
  s.list_u = {0.0};
  s.list_v = {-speed};
  s.snapshot_every = 0.0;
  s.dt = dt;
  return validated(std::move(s), o.study);
}

// One collision: steps until the contact has begun and ended; e_n from the
// normal velocities before and after, contact time = steps in contact x dt.
Collision collide(const sim::Scene& scene, bool pair, double speed) {
  sim::Run run(scene);
  const auto& st = run.state();
  const double v_before = pair ? st.vx[1] - st.vx[0] : st.vy[0];
  std::int64_t in_contact = 0;
  bool touched = false;
  const double gap = pair ? st.x[1] - st.x[0] - 1.0 : st.y[0] - 1.0;
  const std::int64_t limit = static_cast<std::int64_t>((gap / speed + 1.0) / scene.dt) + 10;
  for (std::int64_t k = 0; k < limit; ++k) {
    run.step();
    const bool touching = pair ? std::abs(st.x[1] - st.x[0]) < 1.0 : st.y[0] < 1.0;
    if (touching) {
      ++in_contact;
      touched = true;
    } else if (touched) {
      const double v_after = pair ? st.vx[1] - st.vx[0] : st.vy[0];
      return {-v_after / v_before, static_cast<double>(in_contact) * scene.dt};
    }
  }
  throw sim::RunFailure("the collision did not end within " + std::to_string(limit) + " steps");
}

}  // namespace

RestitutionResult run_restitution(const RestitutionOptions& o) {
  if (o.phases < 1) throw sim::InputError("--phases must be at least 1");
  for (double v : o.speeds)
    if (!(v > 0.0)) throw sim::InputError("--speeds: every impact speed must be positive");
  for (double dt : o.dts)
    if (!(dt > 0.0) || dt > 1e-3) throw sim::InputError("--dt: every time step must be in (0, 1e-3]");
  struct Spec {
    bool pair;
    double speed, dt;
  };
  std::vector<Spec> specs;
  std::vector<Task> tasks;
  for (int pair = 1; pair >= 0; --pair)
    for (double dt : o.dts)
      for (double v : o.speeds) {
        specs.push_back({pair == 1, v, dt});
        const std::string id = std::string(pair ? "pair" : "glued") + "_dt" + value_label(dt) + "_v" + value_label(v);
        const sim::Scene sc = pair ? free_pair_scene(o, v, dt, 0.01) : glued_scene(o, v, dt, 0.01);
        tasks.push_back({id, sim::scene_text(sc) + "\nphases = " + std::to_string(o.phases)});
      }
  RestitutionResult res;
  res.options = o;
  res.ensemble = run_study("restitution", o.study, tasks,
      [&](std::size_t i) {
        const Spec& sp = specs[i];
        double e_sum = 0.0, t_sum = 0.0, e_min = INFINITY, e_max = -INFINITY;
        for (int k = 0; k < o.phases; ++k) {
          const double gap = 0.01 + sp.speed * sp.dt * (k + 0.5) / o.phases;
          const sim::Scene sc = sp.pair ? free_pair_scene(o, sp.speed, sp.dt, gap) : glued_scene(o, sp.speed, sp.dt, gap);
          const Collision c = collide(sc, sp.pair, sp.speed);
          e_sum += c.e_n;
          t_sum += c.contact_time;
          e_min = std::min(e_min, c.e_n);
          e_max = std::max(e_max, c.e_n);
        }
        Record r;
        r.set("e_n", e_sum / o.phases);
        r.set("e_n_min", e_min);
        r.set("e_n_max", e_max);
        r.set("contact_time", t_sum / o.phases);
        return r;
      });
  if (!res.ensemble.root) return res;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const Spec& sp = specs[i];
    const Record& rec = res.ensemble.results[i];
    const sim::Scene sc = sp.pair ? free_pair_scene(o, sp.speed, sp.dt, 0.01) : glued_scene(o, sp.speed, sp.dt, 0.01);
    RestitutionRow row;
    row.configuration = sp.pair ? "free_pair" : "glued";
    row.m_eff = sp.pair ? 0.5 : 1.0;
    row.speed = sp.speed;
    row.dt = sp.dt;
    row.e_n = rec.real("e_n");
    row.e_n_min = rec.real("e_n_min");
    row.e_n_max = rec.real("e_n_max");
    row.contact_time = rec.real("contact_time");
    const sim::contact::AnalyticCollision a = sim::contact::analytic_collision(sc.coefficients, row.m_eff);
    row.e_n_analytic = a.e_n;
    row.contact_time_analytic = a.contact_time;
    row.e_n_error = row.e_n / a.e_n - 1.0;
    row.contact_time_error = row.contact_time / a.contact_time - 1.0;
    row.within = std::abs(row.e_n_error) <= o.tolerance_at_1e4 * (sp.dt / 1e-4) &&
                 std::abs(row.contact_time_error) <= o.contact_time_tolerance;
    res.rows.push_back(row);
  }
  res.comparisons = compare_restitution(res.rows, o, Reference::load(o.study.reference));
  return res;
}

std::vector<Comparison> compare_restitution(const std::vector<RestitutionRow>& rows, const RestitutionOptions& o,
                                            const Reference& ref) {
  std::vector<Comparison> out;
  // The paper's "around 0.7": the free pair at the paper's dt (1e-4), averaged over speeds.
  double sum = 0.0;
  int count = 0;
  for (const auto& r : rows)
    if (r.configuration == "free_pair" && std::abs(r.dt - 1e-4) < 1e-12) {
      sum += r.e_n;
      ++count;
    }
  out.push_back(compare_number(ref, "restitution.e_n", count ? sum / count : NAN,
                               count ? num(sum / count, 5) + " (free pair, dt = 1e-4, mean over " +
                                           std::to_string(count) + " speeds)"
                                     : ""));
  // The analytic values (docs/model.md, from Table I): every row within the tolerance of its dt.
  for (const char* cfg : {"free_pair", "glued"}) {
    const std::string id = std::string("restitution.analytic_") + cfg;
    Comparison c = describe(ref, id);
    if (c.verdict == Verdict::no_reference) {
      out.push_back(c);
      continue;
    }
    const ReferenceEntry& e = *ref.find(id);
    int n = 0, ok = 0;
    double worst = 0.0;
    for (const auto& r : rows) {
      if (r.configuration != cfg) continue;
      ++n;
      // Our value against the reference file's value (not only our own formula).
      const double ev = e.number("e_n"), tv = e.number("contact_time");
      const double err_e = r.e_n / ev - 1.0, err_t = r.contact_time / tv - 1.0;
      const double tol_e = o.tolerance_at_1e4 * (r.dt / 1e-4) + 0.5e-5 / ev;  // the file's rounding (5 digits)
      const double tol_t = o.contact_time_tolerance + 0.5e-4 / tv;
      worst = std::max(worst, std::abs(err_e) / (o.tolerance_at_1e4 * (r.dt / 1e-4)));
      if (std::abs(err_e) <= tol_e && std::abs(err_t) <= tol_t) ++ok;
    }
    c.measured = std::to_string(ok) + " of " + std::to_string(n) + " (speed, dt) rows within tolerance" +
                 (n ? "; worst |e_n error| = " + num(worst, 3) + " x its tolerance" : "");
    c.verdict = n == 0 ? Verdict::not_measured : (ok == n ? Verdict::agree : Verdict::disagree);
    c.note = "tolerance |e_n / e_n(ref) - 1| <= " + num(o.tolerance_at_1e4, 3) + " x dt / 1e-4; contact time within " +
             num(100 * o.contact_time_tolerance, 3) + "%";
    out.push_back(c);
  }
  return out;
}

std::string restitution_table(const RestitutionResult& r) {
  Table t({"configuration", "speed", "dt", "e_n", "e_n range over phases", "analytic", "error", "t_c", "analytic", "error",
           "ok"});
  for (const auto& row : r.rows)
    t.row({row.configuration, num(row.speed), num(row.dt, 3), fmt("%.6f", row.e_n),
           fmt("%.5f..%.5f", row.e_n_min, row.e_n_max), fmt("%.6f", row.e_n_analytic),
           fmt("%+.2e", row.e_n_error), fmt("%.5f", row.contact_time), fmt("%.5f", row.contact_time_analytic),
           fmt("%+.2e", row.contact_time_error), row.within ? "yes" : "NO"});
  return "Restitution: e_n averaged over " + std::to_string(r.options.phases) +
         " touch phases; free pair m_eff = 1/2, disk on glued disk m_eff = 1\n" + t.text() + "\n" +
         comparisons_text(r.comparisons);
}

Json restitution_json(const RestitutionResult& r) {
  const Json p = Json::object({{"speeds", Json(r.options.speeds)}, {"dt", Json(r.options.dts)},
                         {"phases", r.options.phases}, {"tolerance_at_dt_1e-4", r.options.tolerance_at_1e4},
                         {"contact_time_tolerance", r.options.contact_time_tolerance}});
  const Json rows = json_array(r.rows, [](const auto& row) {
    return Json::object({{"configuration", row.configuration}, {"m_eff", row.m_eff}, {"speed", row.speed},
                         {"dt", row.dt}, {"e_n", row.e_n}, {"e_n_min", row.e_n_min}, {"e_n_max", row.e_n_max},
                         {"e_n_analytic", row.e_n_analytic}, {"e_n_relative_error", row.e_n_error},
                         {"contact_time", row.contact_time}, {"contact_time_analytic", row.contact_time_analytic},
                         {"contact_time_relative_error", row.contact_time_error}, {"within_tolerance", row.within}});
  });
  return study_json("restitution", p, {{"rows", rows}}, r.comparisons, r.ensemble);
}

void restitution_plots(const RestitutionResult& r, const std::string& dir) {
  // One block per (configuration, dt): speed, e_n, its range over phases,
  // analytic, |relative error| of e_n and of the contact time.
  std::string data;
  std::vector<std::string> titles;
  for (const char* cfg : {"free_pair", "glued"})
    for (double dt : r.options.dts) {
      data += std::string("# ") + cfg + " dt = " + num(dt) + ": speed e_n e_min e_max analytic |err e_n| |err t_c|\n";
      for (const auto& row : r.rows)
        if (row.configuration == cfg && row.dt == dt)
          data += fmt("%.9g %.9g %.9g %.9g %.9g %.9g %.9g\n", row.speed, row.e_n, row.e_n_min, row.e_n_max,
                      row.e_n_analytic, std::max(std::abs(row.e_n_error), 1e-12),
                      std::max(std::abs(row.contact_time_error), 1e-12));
      data += "\n\n";
      titles.push_back(std::string(std::string(cfg) == "free_pair" ? "free pair" : "on glued disk") + ", dt = " + num(dt, 3));
    }
  write_text_file(dir + "/restitution.dat", data);
  auto series = [&](const char* using_, const char* style) {
    std::string p = "plot ";
    for (std::size_t k = 0; k < titles.size(); ++k)
      p += fmt("%s'restitution.dat' index %zu using %s with %s title '%s'", k ? ", " : "", k, using_, style, titles[k].c_str());
    return p;
  };
  std::string plot = "set multiplot layout 1,3\nset logscale x\nset xlabel 'impact speed'\nset key bottom right font ',8'\n";
  plot += "set title 'e_n (phase average; bars: range over touch phases)'\nset ylabel 'e_n'\nset yrange [0.65:0.8]\n";
  plot += series("1:2:3:4", "yerrorlines") +
          ", 0.69995 with lines dashtype 2 lc rgb 'black' title 'analytic, m_{eff} = 1/2', 0.77768 with lines dashtype 3 "
          "lc rgb 'black' title 'analytic, m_{eff} = 1', 0.7 with lines lc rgb 'gray' title 'paper: around 0.7'\n";
  plot += "set yrange [*:*]\nset logscale y\nset format y '10^{%L}'\n";
  plot += "set title '|e_n / e_n(analytic) - 1|'\nset ylabel 'relative error'\n" + series("1:6", "linespoints") + "\n";
  plot += "set title '|t_c / t_c(analytic) - 1|'\n" + series("1:7", "linespoints") + "\n";
  gnuplot_figure(dir, "restitution", plot, 1500, 480);
}

}  // namespace granflow::studies
