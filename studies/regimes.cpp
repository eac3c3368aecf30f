#include "studies/regimes.hpp"

#include <algorithm>
#include <cmath>

#include "studies/grid.hpp"
#include "libanalysis/energy/trend.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"
#include "libsim/observe/energy.hpp"
#include "libsim/run/run.hpp"
#include "libsim/scene/scene.hpp"

namespace granflow::studies {

std::string to_string(Outcome o) {
  switch (o) {
    case Outcome::stopped: return "stopped";
    case Outcome::steady: return "steady";
    case Outcome::accelerated: return "accelerated";
    case Outcome::undecided: return "undecided";
    case Outcome::failed: return "failed";
  }
  return "?";
}

namespace {

Outcome outcome_from(const std::string& s) {
  if (s == "stopped") return Outcome::stopped;
  if (s == "steady") return Outcome::steady;
  if (s == "accelerated") return Outcome::accelerated;
  if (s == "undecided") return Outcome::undecided;
  return Outcome::failed;
}

struct Start {
  double sin_theta, u0, v0;
  int repeat;
};

std::string task_id(const Start& s) {
  return fmt("s%s_u%s_v%s_r%d", value_label(s.sin_theta).c_str(), value_label(s.u0).c_str(), value_label(s.v0).c_str(),
             s.repeat);
}

sim::Scene start_scene(const RegimesOptions& o, const Start& st, std::uint64_t seed) {
  sim::Scene s = paper_scene(o.study, o.n_s, st.sin_theta, o.alpha, seed, o.t_max);
  s.n_given = 1;
  s.u0 = st.u0;
  s.v0 = st.v0;
  s.snapshot_every = 0.0;
  return validated(std::move(s), o.study);
}

// One start, followed in chunks of 0.01 time: E, and x unwrapped across the
// periodic boundary (a chunk moves the disk far less than L/2 below the
// acceleration threshold).
Record single_particle(const RegimesOptions& o, const sim::Scene& sc) {
  sim::Run run(sc);
  const auto& s = run.state();
  const double dt = sc.dt, L = sc.L();
  const std::int64_t chunk = std::max<std::int64_t>(1, std::llround(0.01 / dt));
  const std::int64_t total = sc.total_steps();
  const double t_w = o.t_max * (1.0 - o.window), t_mid = 0.5 * (t_w + o.t_max);
  const double x_start = s.x[0];
  double x_unwrapped = s.x[0], x_prev = s.x[0];
  double x_at_w = NAN, x_at_mid = NAN, E_sum = 0.0, max_E = 0.0, below_since = -1.0;
  std::int64_t E_count = 0;
  std::vector<double> wt, wE;  // E in the final window, every sample_every
  const std::int64_t sample_chunks = std::max<std::int64_t>(1, std::llround(o.sample_every / (static_cast<double>(chunk) * dt)));
  std::int64_t chunks_in_window = 0;
  Outcome outcome = Outcome::steady;
  double t = 0.0;
  for (std::int64_t done = 0; done < total;) {
    const std::int64_t k = std::min(chunk, total - done);
    const double t_before = run.time();
    run.advance(k);
    done += k;
    t = run.time();
    double dx = s.x[0] - x_prev;
    dx -= L * std::nearbyint(dx / L);
    x_unwrapped += dx;
    x_prev = s.x[0];
    const double E = sim::kinetic_energy(s, 0);
    if (!std::isfinite(E) || !std::isfinite(s.y[0])) {
      outcome = Outcome::failed;
      break;
    }
    max_E = std::max(max_E, E);
    if (t_before < t_w && t >= t_w) x_at_w = x_unwrapped;
    if (t_before < t_mid && t >= t_mid) x_at_mid = x_unwrapped;
    if (t >= t_w) {
      E_sum += E;
      ++E_count;
      if (chunks_in_window++ % sample_chunks == 0) {
        wt.push_back(t);
        wE.push_back(E);
      }
    }
    if (E > o.accelerated_above) {
      outcome = Outcome::accelerated;
      break;
    }
    if (E < o.stop_below) {
      if (below_since < 0.0) below_since = t_before;
      if (t - below_since >= o.stop_confirm - 1e-9) {
        outcome = Outcome::stopped;
        break;
      }
    } else {
      below_since = -1.0;
    }
  }
  // Below the thresholds at t_max is not yet steady: E must have stopped
  // changing over the final window.
  const Outcome by_threshold = outcome;
  std::string growth;
  double slope = NAN, slope_error = NAN, trend_p = NAN;
  if (outcome == Outcome::steady) {
    analysis::TrendOptions to = analysis::class_trend_options();
    to.alpha = o.trend_alpha;
    const analysis::GrowthResult g = analysis::growth_test(wt, wE, to);
    growth = analysis::to_string(g.verdict) + ": " + g.why;
    slope = g.whole.slope;
    slope_error = g.whole.slope_error;
    trend_p = g.whole.p_value;
    outcome = g.verdict == analysis::Growth::stationary ? Outcome::steady
              : g.verdict == analysis::Growth::growing  ? Outcome::accelerated
                                                        : Outcome::undecided;
  }
  Record r;
  r.set("outcome", to_string(outcome));
  r.set("threshold_outcome", to_string(by_threshold));
  r.set("growth", growth);
  r.set("E_slope", slope);
  r.set("E_slope_error", slope_error);
  r.set("E_trend_p", trend_p);
  r.set("t_end", t);
  if (by_threshold == Outcome::steady) {
    const double span = o.t_max - t_w;
    r.set("mean_u", (x_unwrapped - x_at_w) / span);
    r.set("mean_u_first", (x_at_mid - x_at_w) / (0.5 * span));
    r.set("mean_u_second", (x_unwrapped - x_at_mid) / (0.5 * span));
    r.set("mean_E", E_count ? E_sum / static_cast<double>(E_count) : NAN);
  } else {
    r.set("mean_u", t > 0 ? (x_unwrapped - x_start) / t : NAN);  // over the whole run
    r.set("mean_u_first", NAN);
    r.set("mean_u_second", NAN);
    r.set("mean_E", NAN);
  }
  r.set("max_E", max_E);
  if (outcome == Outcome::stopped) r.set("t_stop", below_since);
  return r;
}

bool near(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

// In the task text, so that stored results of other trend settings are not reused.
std::string trend_settings() {
  const analysis::TrendOptions t = analysis::class_trend_options();
  return fmt("trend_block_taus = %.17g\ntrend_blocks = %zu..%zu\ntrend_tolerance = %.17g\n", t.block_taus, t.min_blocks,
             t.max_blocks, t.tolerance);
}

}  // namespace

std::vector<double> default_regimes_grid() { return parse_values("0.05:0.25:0.005", "--sin-theta"); }

RegimesResult run_regimes(const RegimesOptions& in) {
  RegimesOptions o = in;
  if (o.sin_theta.empty()) o.sin_theta = default_regimes_grid();
  if (o.repeats < 1) throw sim::InputError("--repeats must be at least 1");
  if (!(o.t_max > 0.0)) throw sim::InputError("--t-max must be positive");
  if (!(o.window > 0.0 && o.window <= 1.0)) throw sim::InputError("--window must be in (0, 1]");
  if (!(o.accelerated_above > 0.0)) throw sim::InputError("--accelerated-above must be positive");
  if (!(o.sample_every > 0.0)) throw sim::InputError("--sample-every must be positive");
  if (!(o.trend_alpha > 0.0 && o.trend_alpha < 1.0)) throw sim::InputError("--trend-alpha must be in (0, 1)");
  if (o.u0.empty() || o.v0.empty()) throw sim::InputError("--u0 and --v0 need at least one value each");
  for (double u : o.u0)
    for (double v : o.v0)
      if (0.5 * (u * u + v * v) >= o.accelerated_above)
        throw sim::InputError("a start with u0 = " + value_label(u) + ", v0 = " + value_label(v) +
                              " already holds E above --accelerated-above = " + value_label(o.accelerated_above));
  std::vector<Start> starts;
  std::vector<Task> tasks;
  for (double s : o.sin_theta)
    for (double u : o.u0)
      for (double v : o.v0)
        for (int r = 0; r < o.repeats; ++r) {
          const Start st{s, u, v, r};
          starts.push_back(st);
          const std::string id = task_id(st);
          const sim::Scene sc = start_scene(o, st, task_seed(o.study.seed, id));
          tasks.push_back({id, sim::scene_text(sc) + fmt("\n[regimes]\nwindow = %.17g\nstop_below = %.17g\nstop_confirm = %.17g\naccelerated_above = %.17g\nsample_every = %.17g\ntrend_alpha = %.17g\n%s",
                                                         o.window, o.stop_below, o.stop_confirm, o.accelerated_above, o.sample_every, o.trend_alpha,
                                                         trend_settings().c_str())});
        }
  RegimesResult res;
  res.options = o;
  res.ensemble = run_study("regimes", o.study, tasks,
      [&](std::size_t i) {
        const Start& st = starts[i];
        return single_particle(o, start_scene(o, st, task_seed(o.study.seed, tasks[i].id)));
      });
  if (!res.ensemble.root) return res;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const Record& rec = res.ensemble.results[i];
    RegimeRun run;
    run.sin_theta = starts[i].sin_theta;
    run.u0 = starts[i].u0;
    run.v0 = starts[i].v0;
    run.repeat = starts[i].repeat;
    run.outcome = outcome_from(rec.text("outcome"));
    run.t_end = rec.real("t_end");
    run.mean_u = rec.real("mean_u");
    run.mean_u_first = rec.real("mean_u_first");
    run.mean_u_second = rec.real("mean_u_second");
    run.mean_E = rec.real("mean_E");
    run.max_E = rec.real("max_E");
    run.threshold_outcome = outcome_from(rec.text("threshold_outcome"));
    run.growth = rec.text("growth");
    run.E_slope = rec.real("E_slope");
    run.E_slope_error = rec.real("E_slope_error");
    run.E_trend_p = rec.real("E_trend_p");
    res.runs.push_back(run);
  }
  res.points = regime_points(res.runs, o);
  res.boundaries = regime_boundaries(res.points, res.runs, o);
  res.comparisons = compare_regimes(res.boundaries, Reference::load(o.study.reference));
  return res;
}

std::vector<RegimePoint> regime_points(const std::vector<RegimeRun>& runs, const RegimesOptions& o) {
  std::vector<RegimePoint> pts;
  for (const auto& r : runs) {
    RegimePoint* p = nullptr;
    for (auto& q : pts)
      if (near(q.sin_theta, r.sin_theta)) p = &q;
    if (!p) {
      pts.push_back({});
      p = &pts.back();
      p->sin_theta = r.sin_theta;
    }
    ++p->runs;
    switch (r.outcome) {
      case Outcome::stopped: ++p->stopped; break;
      case Outcome::steady: ++p->steady; break;
      case Outcome::accelerated: ++p->accelerated; break;
      case Outcome::undecided: ++p->undecided; break;
      case Outcome::failed: ++p->failed; break;
    }
    p->threshold_steady += r.threshold_outcome == Outcome::steady;
    p->threshold_accelerated += r.threshold_outcome == Outcome::accelerated;
    p->disagree += r.threshold_outcome != r.outcome;
  }
  for (auto& p : pts) {
    double sum = 0.0, sum2 = 0.0;
    int k = 0;
    for (const auto& r : runs)
      if (near(r.sin_theta, p.sin_theta) && r.outcome == Outcome::steady) {
        sum += r.mean_u;
        ++k;
      }
    p.mean_u = k ? sum / k : NAN;
    for (const auto& r : runs)
      if (near(r.sin_theta, p.sin_theta) && r.outcome == Outcome::steady) sum2 += (r.mean_u - p.mean_u) * (r.mean_u - p.mean_u);
    p.sd_u = k > 1 ? std::sqrt(sum2 / (k - 1)) : NAN;
    p.spread = k > 1 && p.mean_u != 0.0 ? p.sd_u / std::abs(p.mean_u) : NAN;
    if (p.failed == p.runs) p.label = "-";
    else if (p.stopped + p.failed == p.runs) p.label = "A";
    else if (p.accelerated == 0 && p.steady == 0) p.label = "?";
    else if (p.accelerated == 0) p.label = "B";
    else if (p.steady == 0) p.label = "C";
    else p.label = "B|C";
    // Some starts still undecided at t_max: the label is provisional.
    if (p.undecided > 0 && p.label != "?") p.label += "?";
  }
  (void)o;
  return pts;
}

RegimeBoundaries regime_boundaries(const std::vector<RegimePoint>& in, const std::vector<RegimeRun>& runs,
                                   const RegimesOptions& o) {
  std::vector<RegimePoint> pts = in;
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.sin_theta < b.sin_theta; });
  RegimeBoundaries b;
  // Regime B: the longest run of consecutive grid points with a steady start
  // (ties: the higher run). A point in it where every start stopped would cut
  // it: with 16 starts and a quarter of them steady that happens about once in
  // a hundred points. Steady starts elsewhere are listed apart.
  std::size_t best_from = 0, best_len = 0;
  for (std::size_t k = 0; k < pts.size();) {
    if (pts[k].steady == 0) {
      ++k;
      continue;
    }
    std::size_t j = k;
    while (j < pts.size() && pts[j].steady > 0) ++j;
    if (j - k >= best_len) {
      best_from = k;
      best_len = j - k;
    }
    k = j;
  }
  if (best_len > 0) {
    b.B_low = pts[best_from].sin_theta;
    b.B_high = pts[best_from + best_len - 1].sin_theta;
    if (best_from > 0) {
      b.below_B = pts[best_from - 1].sin_theta;
      b.A_B = 0.5 * (b.below_B + b.B_low);
    }  // else B starts at the grid's first point: A/B lies below the grid, not measured (NaN)
  }
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const auto& p = pts[k];
    if (p.steady > 0 && (k < best_from || k >= best_from + best_len)) b.isolated_steady.push_back(p.sin_theta);
    if (std::isnan(b.first_moving) && p.steady + p.accelerated > 0) b.first_moving = p.sin_theta;
    if (std::isnan(b.first_accelerated) && p.accelerated > 0) b.first_accelerated = p.sin_theta;
    if (p.steady > 0) b.last_steady = p.sin_theta;
  }
  for (const auto& p : pts)
    if ((std::isnan(b.last_steady) || p.sin_theta > b.last_steady + 1e-12) && p.accelerated > 0) {
      b.C_from = p.sin_theta;
      break;
    }
  b.band_depends_on_start = !std::isnan(b.first_accelerated) && !std::isnan(b.last_steady) &&
                            b.first_accelerated <= b.last_steady + 1e-12;
  for (const auto& p : pts) {
    if (std::isnan(b.B_low) || p.sin_theta < b.B_low - 1e-12 || p.sin_theta > b.B_high + 1e-12) continue;
    if (p.steady >= 2) {
      ++b.points_with_two_steady;
      if (p.spread <= o.same_velocity_tolerance) ++b.points_same_velocity;
      if (std::isnan(b.max_spread_B) || p.spread > b.max_spread_B) b.max_spread_B = p.spread;
    }
  }
  // Stopping by initial speed.
  for (const auto& r : runs)
    if (std::find_if(b.u0.begin(), b.u0.end(), [&](double u) { return near(u, r.u0); }) == b.u0.end()) b.u0.push_back(r.u0);
  std::sort(b.u0.begin(), b.u0.end());
  for (double u : b.u0) {
    int nb = 0, sb = 0, nc = 0, sc = 0;
    for (const auto& r : runs) {
      if (!near(r.u0, u)) continue;
      const bool in_B = !std::isnan(b.B_low) && r.sin_theta >= b.B_low - 1e-12 && r.sin_theta <= b.B_high + 1e-12;
      const bool in_C = !std::isnan(b.C_from) && r.sin_theta >= b.C_from - 1e-12;
      if (in_B) ++nb, sb += r.outcome == Outcome::stopped;
      if (in_C) ++nc, sc += r.outcome == Outcome::stopped;
    }
    b.stopped_in_B.push_back(nb ? double(sb) / nb : NAN);
    b.stopped_in_C.push_back(nc ? double(sc) / nc : NAN);
  }
  return b;
}

std::vector<Comparison> compare_regimes(const RegimeBoundaries& b, const Reference& ref) {
  std::vector<Comparison> out;
  std::string isolated;
  for (double s : b.isolated_steady) isolated += (isolated.empty() ? "" : ", ") + value_label(s);
  out.push_back(compare_number(ref, "regimes.A_B", b.A_B,
                               (std::isnan(b.A_B) && !std::isnan(b.B_low)
                                    ? "below the grid: steady starts from its first point, " + num(b.B_low, 4)
                                    : num(b.A_B, 4) + " (steady starts at every grid point from " + num(b.B_low, 4) +
                                          "; none at " + num(b.below_B, 4) + ")") +
                                   (isolated.empty() ? "" : "; isolated steady starts also at " + isolated)));
  out.push_back(compare_number(ref, "regimes.B_upper", b.B_high,
                               num(b.B_high, 4) + " (the highest point of that run of steady points)"));
  out.push_back(compare_number(ref, "regimes.C_from", b.C_from,
                               num(b.C_from, 4) + " (accelerating starts, and no steady one from here on; the last steady start at " +
                                   num(b.last_steady, 4) + ")"));
  {
    std::string measured;
    std::string cls;
    if (!std::isnan(b.first_accelerated) && !std::isnan(b.last_steady)) {
      cls = b.band_depends_on_start ? "depends_on_start" : "stops_between";
      measured = b.band_depends_on_start
                     ? "steady or accelerating depending on the start in [" + value_label(b.first_accelerated) + ", " +
                           value_label(b.last_steady) + "]"
                     : "no overlap: the last steady start at " + value_label(b.last_steady) + ", the first accelerating at " +
                           value_label(b.first_accelerated) + "; in between every start stopped";
    }
    out.push_back(compare_class(ref, "regimes.B_C_band", cls, measured));
  }
  Comparison c = describe(ref, "regimes.B_independent");
  if (c.verdict != Verdict::no_reference) {
    c.measured = b.points_with_two_steady
                     ? std::to_string(b.points_same_velocity) + " of " + std::to_string(b.points_with_two_steady) +
                           " points of regime B with >= 2 steady starts agree within the tolerance; largest sd/mean " +
                           num(b.max_spread_B, 3)
                     : "no point of regime B with two steady starts";
    c.verdict = b.points_with_two_steady == 0 ? Verdict::not_measured
                : b.points_same_velocity == b.points_with_two_steady ? Verdict::agree : Verdict::disagree;
  }
  out.push_back(c);
  return out;
}

std::string regimes_table(const RegimesResult& r) {
  const auto& o = r.options;
  Table t({"sin theta", "runs", "stopped", "steady", "accel.", "undec.", "fail", "mean u (steady)", "sd/mean", "regime",
           "thr. steady", "thr. accel.", "differ"});
  for (const auto& p : r.points)
    t.row({value_label(p.sin_theta), std::to_string(p.runs), fmt("%.2f", double(p.stopped) / p.runs),
           fmt("%.2f", double(p.steady) / p.runs), fmt("%.2f", double(p.accelerated) / p.runs),
           fmt("%.2f", double(p.undecided) / p.runs), std::to_string(p.failed), num(p.mean_u, 4), num(p.spread, 2),
           p.label, fmt("%.2f", double(p.threshold_steady) / p.runs), fmt("%.2f", double(p.threshold_accelerated) / p.runs),
           std::to_string(p.disagree)});
  const auto& b = r.boundaries;
  std::string out = fmt("Single particle (n = 1, L = %.5g): %zu sin theta x %zu starts (u0 in {", 1.002 * o.n_s,
                        o.sin_theta.size(), o.u0.size() * o.v0.size() * static_cast<std::size_t>(o.repeats));
  for (std::size_t k = 0; k < o.u0.size(); ++k) out += (k ? "," : "") + value_label(o.u0[k]);
  out += "}, v0 in {";
  for (std::size_t k = 0; k < o.v0.size(); ++k) out += (k ? "," : "") + value_label(o.v0[k]);
  out += fmt("}, %d drop heights each), t_max = %g\n", o.repeats, o.t_max);
  out += fmt("stopped: E < %g for %g; accelerated: E > %g, or E still growing over the last %g%% of t_max (trend of block "
             "means, alpha %g, not slowing); steady: E stationary there (mean u over it); undecided: neither at t_max\n"
             "thr. steady / thr. accel.: the thresholds alone (steady = E stayed below %g); differ: runs the two call differently\n",
             o.stop_below, o.stop_confirm, o.accelerated_above, 100 * o.window, o.trend_alpha, o.accelerated_above);
  out += t.text();
  std::string isolated;
  for (double s : b.isolated_steady) isolated += (isolated.empty() ? "" : ", ") + value_label(s);
  out += "\nBoundaries (from the fractions above; the paper: A < ~0.11 < B < ~0.14, C > ~0.16)\n";
  out += "  B:   steady starts at every grid point in [" + num(b.B_low) + ", " + num(b.B_high) + "]" +
         (std::isnan(b.below_B) ? std::string("; it starts at the grid's first point -> A/B below the grid")
                                : "; none at " + num(b.below_B) + "  -> A/B ~ " + num(b.A_B)) +
         "\n";
  if (!isolated.empty()) out += "       isolated steady starts outside it, at sin theta = " + isolated + "\n";
  out += "  C:   accelerating starts from " + num(b.first_accelerated) + "; no steady start from " + num(b.C_from) +
         " on (the last at " + num(b.last_steady) + ")\n";
  out += b.band_depends_on_start
             ? "  B/C: the outcome depends on the start in [" + num(b.first_accelerated) + ", " + num(b.last_steady) + "]\n"
             : "  B/C: no band where steady and accelerating starts meet: every start stopped between " + num(b.last_steady) +
                   " and " + num(b.first_accelerated) + "\n";
  if (!b.u0.empty()) {
    out += "  stopped, by initial speed u0:";
    for (std::size_t k = 0; k < b.u0.size(); ++k)
      out += "  u0 = " + value_label(b.u0[k]) + ": " + num(b.stopped_in_B[k], 2) + " in B, " + num(b.stopped_in_C[k], 2) + " in C;";
    out += "\n";
  }
  out += "\n";
  out += comparisons_text(r.comparisons);
  return out;
}

Json regimes_json(const RegimesResult& r) {
  const auto& o = r.options;
  const Json p = Json::object({{"sin_theta", Json(o.sin_theta)}, {"u0", Json(o.u0)}, {"v0", Json(o.v0)},
                         {"repeats", o.repeats}, {"alpha", o.alpha}, {"t_max", o.t_max}, {"window", o.window},
                         {"stop_below", o.stop_below}, {"stop_confirm", o.stop_confirm},
                         {"accelerated_above", o.accelerated_above}, {"sample_every", o.sample_every},
                         {"trend_alpha", o.trend_alpha}, {"same_velocity_tolerance", o.same_velocity_tolerance},
                         {"n_s", o.n_s}, {"seed", static_cast<std::int64_t>(o.study.seed)}});
  const Json pts = json_array(r.points, [](const auto& q) {
    return Json::object({{"sin_theta", q.sin_theta}, {"runs", q.runs}, {"stopped", q.stopped}, {"steady", q.steady},
                         {"accelerated", q.accelerated}, {"failed", q.failed}, {"undecided", q.undecided},
                         {"threshold_steady", q.threshold_steady},
                         {"threshold_accelerated", q.threshold_accelerated}, {"disagree", q.disagree},
                         {"mean_u_steady", q.mean_u}, {"sd_u_steady", q.sd_u}, {"regime", q.label}});
  });
  const auto& b = r.boundaries;
  Json bj = Json::object({{"B_low", b.B_low}, {"B_high", b.B_high}, {"below_B", b.below_B}, {"A_B", b.A_B},
                          {"isolated_steady", Json(b.isolated_steady)}, {"first_moving", b.first_moving},
                          {"first_accelerated", b.first_accelerated}, {"last_steady", b.last_steady},
                          {"C_from", b.C_from}, {"band_depends_on_start", b.band_depends_on_start},
                          {"max_spread_B", b.max_spread_B}, {"u0", Json(b.u0)},
                          {"stopped_in_B", Json(b.stopped_in_B)}, {"stopped_in_C", Json(b.stopped_in_C)}});
  const Json runs = json_array(r.runs, [](const auto& x) {
    return Json::object({{"sin_theta", x.sin_theta}, {"u0", x.u0}, {"v0", x.v0}, {"repeat", x.repeat},
                         {"outcome", to_string(x.outcome)}, {"t_end", x.t_end}, {"mean_u", x.mean_u},
                         {"mean_u_first_half", x.mean_u_first}, {"mean_u_second_half", x.mean_u_second},
                         {"mean_E", x.mean_E}, {"max_E", x.max_E},
                         {"threshold_outcome", to_string(x.threshold_outcome)}, {"growth", x.growth},
                         {"E_slope", x.E_slope}, {"E_slope_error", x.E_slope_error}, {"E_trend_p", x.E_trend_p}});
  });
  return study_json("regimes", p, {{"points", pts}, {"boundaries", bj}, {"runs", runs}}, r.comparisons, r.ensemble);
}

void regimes_plots(const RegimesResult& r, const std::string& dir) {
  std::string d = "# sin_theta f_stopped f_steady f_accelerated mean_u_steady sd_u\n";
  for (const auto& p : r.points)
    d += fmt("%.9g %.6g %.6g %.6g %.9g %.9g\n", p.sin_theta, double(p.stopped) / p.runs, double(p.steady) / p.runs,
             double(p.accelerated) / p.runs, std::isnan(p.mean_u) ? -1.0 : p.mean_u, std::isnan(p.sd_u) ? 0.0 : p.sd_u);
  write_text_file(dir + "/regimes_fractions.dat", d);
  std::string runs = "# sin_theta u0 mean_u (steady runs)\n";
  for (const auto& x : r.runs)
    if (x.outcome == Outcome::steady) runs += fmt("%.9g %.9g %.9g\n", x.sin_theta, x.u0, x.mean_u);
  write_text_file(dir + "/regimes_steady.dat", runs);
  const double step = r.points.size() > 1 ? std::abs(r.points[1].sin_theta - r.points[0].sin_theta) : 0.005;
  std::string body = fmt(
      "set multiplot layout 2,1\n"
      "set xlabel 'sin {/Symbol q}'\nset ylabel 'fraction of starts'\nset yrange [0:1.05]\n"
      "set style fill solid 0.8 noborder\nset boxwidth %g absolute\nset key outside right\n"
      "set arrow from 0.11, graph 0 to 0.11, graph 1 nohead front dashtype 2 lw 2 lc rgb 'black'\n"
      "set arrow from 0.14, graph 0 to 0.14, graph 1 nohead front dashtype 2 lw 2 lc rgb 'black'\n"
      "set arrow from 0.16, graph 0 to 0.16, graph 1 nohead front dashtype 2 lw 2 lc rgb 'black'\n"
      "set title 'single particle: outcome of each start (dashed lines: the paper, 0.11, 0.14, 0.16)'\n"
      "plot 'regimes_fractions.dat' using 1:($2+$3+$4) with boxes lc rgb '#d62728' title 'accelerated (C)', "
      "'' using 1:($2+$3) with boxes lc rgb '#2ca02c' title 'steady (B)', "
      "'' using 1:2 with boxes lc rgb '#7f7f7f' title 'stopped (A)'\n"
      "unset arrow\nset yrange [*:*]\nset ylabel 'mean velocity down the slope'\n"
      "set title 'steady runs: mean u over the final window, each start'\n"
      "plot 'regimes_steady.dat' using 1:3 with points pt 7 ps 0.6 title 'one start', "
      "'regimes_fractions.dat' using 1:($5 < 0 ? 1/0 : $5):6 with yerrorbars pt 5 lc rgb 'black' title 'mean +- sd'\n",
      0.8 * step);
  gnuplot_figure(dir, "regimes", body, 900, 800);
}

}  // namespace granflow::studies
