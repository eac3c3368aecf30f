#include "studies/accuracy.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <thread>

#include "libanalysis/present/figure.hpp"
#include "libanalysis/present/table.hpp"
#include "libsim/contact/analytic.hpp"
#include "libsim/contact/coefficients.hpp"
#include "libsim/core/cpu_time.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"
#include "libsim/core/version.hpp"
#include "libsim/integrate/integrator.hpp"
#include "libsim/integrate/stability.hpp"
#include "libsim/observe/energy.hpp"
#include "libsim/run/run.hpp"
#include "libsim/scene/scene.hpp"
#include "studies/common.hpp"
#include "studies/record.hpp"
#include "studies/runner.hpp"

namespace granflow::studies::accuracy {

using namespace granflow::sim;
using present::Json;
using present::num;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kSpacing = 1.002;  // glued disks at k (1 + 2 eps) d, eps = 0.001
enum MeasureIndex { kEnPair, kEnBase, kPosition, kVelocity, kEnergy, kMeanE };

std::string text(double x) { return format_number(x); }

// The study's scenes are built as values, from the built-in defaults; the
// free-flight mode is "step" or "jump" (checked by run_accuracy).
Scene base_scene(const std::string& integrator, double dt, const std::string& mode) {
  Scene s;
  s.integrator = integrator;
  s.dt = dt;
  s.free_flight = mode == "jump" ? FreeFlightMode::jump : FreeFlightMode::step;
  return s;
}

Scene validated(Scene s) {
  validate(s);
  return s;
}

// One head-on collision at unit approach speed in the engine, touching down a
// fraction of a step set by `gap`; returns e_n.
double collision(const std::string& integrator, double dt, double gap, bool on_base, const std::string& mode) {
  Scene scene = base_scene(integrator, dt, mode);
  scene.effects.gravity = false;
  scene.layout = Layout::list;
  if (on_base) {
    scene.n_given = 1;
    scene.list_x = {5 * kSpacing};
    scene.list_y = {1.0 + gap};
    scene.list_v = {-1.0};
  } else {
    scene.n_given = 2;
    scene.effects.base = false;
    scene.list_x = {5.0, 6.0 + gap};
    scene.list_y = {5.0, 5.0};
    scene.list_u = {1.0, 0.0};
  }
  Run run(validated(std::move(scene)));
  const State& s = run.state();
  bool touched = false;
  const std::int64_t max_steps = std::llround(1.0 / dt) + 1000;  // the collision is over by t ~ 0.03
  for (std::int64_t k = 0; k < max_steps; ++k) {
    run.step();
    const bool touching = on_base ? s.y[0] < 1.0 : s.x[1] - s.x[0] < 1.0;
    if (touching) touched = true;
    else if (touched) break;
  }
  return on_base ? s.vy[0] : s.vx[1] - s.vx[0];
}

double phase_averaged_e_n(const std::string& integrator, double dt, int phases, bool on_base, const std::string& mode) {
  double sum = 0.0;
  for (int k = 0; k < phases; ++k) sum += collision(integrator, dt, 0.01 + dt * (k + 0.5) / phases, on_base, mode);
  return sum / phases;
}

// One disk released on the slope; x is followed unwrapped.
SingleEnd single_disk(const AccuracyConfig& c, const std::string& integrator, double dt, const std::string& mode = "step") {
  Scene scene = base_scene(integrator, dt, mode);
  scene.n_given = 1;
  scene.sin_theta = c.sin_theta_single;
  scene.layout = Layout::list;
  scene.list_x = {c.x_single};
  scene.list_y = {c.y_single};
  scene.list_u = {c.u_single};
  scene.t_end = c.t_single;
  Run run(validated(std::move(scene)));
  const State& s = run.state();
  const double L = run.scene().L();
  double X = s.x[0];
  const std::int64_t steps = run.scene().total_steps();
  for (std::int64_t k = 0; k < steps; ++k) {
    const double before = s.x[0];
    run.step();
    X += s.x[0] - before - L * std::nearbyint((s.x[0] - before) / L);
  }
  return {X, s.y[0], std::hypot(s.vx[0], s.vy[0]), kinetic_energy(s, 0), std::hypot(X - c.x_single, s.y[0] - c.y_single)};
}

Scene flow_scene(const std::string& integrator, double dt, int seed, double t_end, const AccuracyConfig& c,
                 const std::string& mode) {
  Scene s = base_scene(integrator, dt, mode);
  s.n_s = 20;
  s.rho_given = 1.0;
  s.sin_theta = 0.45;
  s.seed = static_cast<std::uint64_t>(seed);
  s.t_end = t_end;
  s.energy_every = c.sample_every;
  s.snapshot_every = 0.0;
  s.stop_mean_E_above = 500.0;
  s.stop_mean_E_below = 1e-8;
  s.stop_below_after = std::min(c.t_warm, t_end);
  return validated(std::move(s));
}

// One seed of the flow: its time-averaged mean E after t_warm and how it ended
// (accelerated, stopped, uniform). Nothing timed: a task's record depends on
// the task alone (the cost is timed apart, time_points).
Record flow_seed(const AccuracyConfig& c, const std::string& integrator, double dt, int seed, double t_end,
                 const std::string& mode) {
  const Scene scene = flow_scene(integrator, dt, seed, t_end, c, mode);
  Run run(scene);
  RunEnd end = RunEnd::failed;
  try {
    end = run.run();
  } catch (const RunFailure&) {
    end = RunEnd::failed;
  }
  Record r;
  r.set("class", end == RunEnd::stopped_above || end == RunEnd::failed ? "accelerated"
                 : end == RunEnd::stopped_below                        ? "stopped"
                                                                       : "uniform");
  double sum = 0.0;
  int count = 0;
  const auto& e = run.energy();
  for (std::size_t k = 0; k < e.size(); ++k)
    if (e.time[k] >= c.t_warm) {
      sum += e.mean_E[k];
      ++count;
    }
  r.set("average", count ? sum / count : kNaN);
  return r;
}

// The seeds' records (in seed order) into the flow's statistics.
FlowResult combine_seeds(const std::vector<const Record*>& seeds) {
  FlowResult out;
  std::vector<double> averages;
  for (const Record* r : seeds) {
    const std::string& k = r->text("class");
    if (k == "accelerated") ++out.accelerated;
    else if (k == "stopped") ++out.stopped;
    else ++out.uniform;
    averages.push_back(r->real("average"));
  }
  double m = 0.0;
  for (double a : averages) m += a;
  m /= static_cast<double>(averages.size());
  double var = 0.0;
  for (double a : averages) var += (a - m) * (a - m);
  out.mean_E = m;
  out.se = averages.size() > 1 ? std::sqrt(var / static_cast<double>(averages.size() - 1) / static_cast<double>(averages.size())) : 0.0;
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// Cost of every stable point on the flow scene (seed 1), after a warm-up. The
// windows are interleaved, point after point, repeat after repeat, so a change
// in the machine's load falls on all points alike; each point takes the median
// of its windows. Every window is the same number of steps (the same work).
void time_points(const AccuracyConfig& c, std::vector<Point>& points) {
  std::vector<std::unique_ptr<Run>> runs(points.size());
  std::vector<std::vector<double>> wall(points.size()), cpu(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!points[k].stable) continue;
    const double dt = points[k].dt;
    const double t_end = c.timing_warmup + static_cast<double>(c.timing_steps * (c.timing_repeats + 1)) * dt;
    runs[k] = std::make_unique<Run>(flow_scene(points[k].integrator, dt, 1, t_end, c, points[k].free_flight));
    runs[k]->advance(std::llround(c.timing_warmup / dt));
  }
  // Every integrator evaluates the forces once per step on the disks it steps:
  // all of them, or with jumps the active ones, counted by the schedule.
  std::vector<double> evaluations(points.size(), 0.0);
  const auto stepped = [](const Run& run) {
    return run.free_flight() ? static_cast<double>(run.free_flight()->counters().active_disk_steps)
                             : static_cast<double>(run.scene().n) * static_cast<double>(run.state().step);
  };
  for (int rep = 0; rep < c.timing_repeats; ++rep)
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (!runs[k]) continue;
      const double before = stepped(*runs[k]);
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = sim::thread_cpu_seconds();
      runs[k]->advance(c.timing_steps);
      cpu[k].push_back(sim::thread_cpu_seconds() - c0);
      evaluations[k] += stepped(*runs[k]) - before;
      wall[k].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!runs[k]) continue;
    const double work = static_cast<double>(runs[k]->scene().n) * static_cast<double>(c.timing_steps);
    const double simulated = static_cast<double>(c.timing_steps) * points[k].dt;
    const double w = median(wall[k]), u = median(cpu[k]);
    points[k].wall_per_time = w / simulated;
    points[k].cpu_per_time = u / simulated;
    points[k].force_evaluations_per_time = evaluations[k] / (simulated * c.timing_repeats);
    points[k].particle_steps_per_s = work / w;
    points[k].cpu_particle_steps_per_s = work / u;
  }
}

void require_whole_steps(double t, double dt, const char* what) {
  const double steps = t / dt;
  if (std::abs(steps - std::nearbyint(steps)) > 1e-6 * steps)
    throw InputError(std::string("accuracy: dt = ") + text(dt) + " does not divide " + what + " = " + text(t) +
                     " into whole steps; the errors compare states at the same time");
}

std::string footer_text() {
  std::string cpu = "unknown CPU";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  std::string load;
  std::ifstream("/proc/loadavg") >> load;
  std::string flags;
#ifdef __OPTIMIZE__
  flags += "optimised";
#else
  flags += "not optimised";
#endif
#ifdef __AVX512F__
  flags += ", AVX-512";
#elif defined(__AVX2__)
  flags += ", AVX2";
#endif
#ifdef __FP_FAST_FMA
  flags += ", FMA available (contraction off: -ffp-contract=off)";
#endif
  return std::string("granflow ") + kVersion + ", commit " + kGitCommit + "; compiler " + __VERSION__ + " (" + flags +
         "); CPU " + cpu + ", " + std::to_string(std::thread::hardware_concurrency()) +
         " hardware threads, load average " + load + " at the start (timings are of one thread on a shared machine)";
}

double fit_slope(const std::vector<std::pair<double, double>>& xy) {
  const double n = static_cast<double>(xy.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (auto [x, y] : xy) {
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

std::string FlowResult::classes() const {
  std::string s;
  auto add = [&](int k, const char* name) {
    if (!k) return;
    if (!s.empty()) s += " ";
    s += std::to_string(k) + " " + name;
  };
  add(uniform, "uniform");
  add(accelerated, "accelerated");
  add(stopped, "static");
  return s;
}

std::vector<std::string> every_integrator() {
  std::vector<std::string> out;
  for (const IntegratorEntry& e : integrators()) out.emplace_back(e.name);
  return out;
}

AccuracyConfig default_config() { return AccuracyConfig{}; }

AccuracyConfig full_config() {
  AccuracyConfig c;
  c.dts = {1e-5, 2e-5, 5e-5, 1e-4, 2e-4, 5e-4, 1e-3, 2e-3};
  c.phases = 16;
  c.dt_ref_single = 2.5e-7;
  c.seeds = 8;
  c.t_flow = 400.0;
  c.t_warm = 20.0;
  c.timing_steps = 50000;
  c.timing_repeats = 15;
  return c;
}

bool Point::meets(double tol) const {
  if (!stable) return false;
  for (int m = 0; m < kMeasureCount; ++m) {
    if (std::isnan(error[m])) continue;
    if (m == kMeanE) {
      if (error[m] > tol + noise_mean_E || class_changed) return false;
    } else if (error[m] > tol) {
      return false;
    }
  }
  return true;
}

std::optional<Point> cheapest_meeting(const std::vector<Point>& points, double tol) {
  // A dt counts only if every smaller dt of the same integrator meets the
  // tolerance too: one trajectory can pass by luck at a dt between failing ones
  // (the single disk hops a bump or not), and that dt is not one to trust.
  auto trusted = [&](const Point& p) {
    if (!p.meets(tol)) return false;
    for (const Point& q : points)
      if (q.integrator == p.integrator && q.free_flight == p.free_flight && q.stable && q.dt < p.dt && !q.meets(tol))
        return false;
    return true;
  };
  std::optional<Point> best;
  for (const Point& p : points)
    if (p.cpu_per_time > 0.0 && trusted(p) && (!best || p.cpu_per_time < best->cpu_per_time)) best = p;
  return best;
}

// A point's name in the table: its integrator, "+jump" with free-flight jumps.
std::string label(const Point& p) { return p.free_flight == "step" ? p.integrator : p.integrator + "+jump"; }

std::vector<Order> observed_orders(const std::vector<Point>& points, double floor) {
  std::vector<Order> out;
  std::vector<std::string> names;
  for (const Point& p : points)
    if (std::find(names.begin(), names.end(), p.integrator) == names.end()) names.push_back(p.integrator);
  for (const std::string& name : names) {
    auto integ = make_integrator(name);
    for (int m = 0; m < kMeanE; ++m) {  // deterministic measures only
      // e_n is measured against the analytic value: only round-off below it.
      const double lowest = m == kEnPair || m == kEnBase ? 1e-12 : floor;
      std::vector<std::pair<double, double>> xy;
      for (const Point& p : points)
        if (p.integrator == name && p.free_flight == "step" && p.stable && p.error[m] > lowest && p.error[m] < 0.3)
          xy.emplace_back(std::log(p.dt), std::log(p.error[m]));
      Order o{name, kMeasures[m], integ ? integ->nominal_order() : 0, kNaN, static_cast<int>(xy.size())};
      if (xy.size() >= 3) o.observed = fit_slope(xy);
      out.push_back(o);
    }
  }
  return out;
}

AccuracyReport run_accuracy(const AccuracyConfig& c, const std::function<void(const std::string&)>& log) {
  auto say = [&](const std::string& s) {
    if (log) log(s);
  };
  for (const auto& name : c.integrators)
    if (!make_integrator(name)) throw InputError("accuracy: unknown integrator '" + name + "'");
  if (!make_integrator(c.ref_integrator))
    throw InputError("accuracy: unknown reference integrator '" + c.ref_integrator + "'");
  for (const auto& mode : c.free_flights)
    if (mode != "step" && mode != "jump") throw InputError("accuracy: free flight '" + mode + "': must be step or jump");
  for (double dt : c.dts) {
    if (!(dt > 0.0)) throw InputError("accuracy: dt = " + text(dt) + " must be positive");
    if (c.single) require_whole_steps(c.t_single, dt, "t_single");
    if (c.flow) require_whole_steps(c.t_flow, dt, "t_flow");
  }
  AccuracyReport r;
  r.config = c;
  r.footer = footer_text();
  const contact::Coefficients coeff;
  r.en_pair_analytic = contact::analytic_collision(coeff, 0.5).e_n;
  r.en_base_analytic = contact::analytic_collision(coeff, 1.0).e_n;

  // The error runs: one task each (a pair and a base collision over the touch
  // phases, the single disk, each seed of the flow), references first, on the
  // ensemble runner; each is a pure function of its task, so any --jobs gives
  // the same bits.
  struct Job {
    enum Kind { en, single, flow_seed } kind;
    std::string integrator;
    double dt;
    std::string mode;
    int seed;
  };
  std::vector<Job> jobs;
  std::vector<Task> tasks;
  std::map<std::string, std::size_t> index;
  const std::string settings = "phases " + std::to_string(c.phases) + "; single " + text(c.sin_theta_single) + " " +
                               text(c.t_single) + " " + text(c.x_single) + " " + text(c.y_single) + " " +
                               text(c.u_single) + "; flow " + text(c.t_flow) + " " + text(c.t_warm) + " " +
                               text(c.sample_every);
  auto add = [&](const Job& j, const std::string& id) {
    static const char* kinds[] = {"en", "single", "flow"};
    index[id] = tasks.size();
    tasks.push_back({id, std::string("accuracy ") + kinds[j.kind] + "; " + j.integrator + " dt " + text(j.dt) + " " +
                             j.mode + " seed " + std::to_string(j.seed) + "; " + settings});
    jobs.push_back(j);
  };
  auto point_id = [](const std::string& name, double dt, const std::string& mode) {
    return name + "_dt" + text(dt) + "_" + mode;
  };
  if (c.single) add({Job::single, c.ref_integrator, c.dt_ref_single, "step", 0}, "ref_single");
  if (c.flow)
    for (int seed = 1; seed <= c.seeds; ++seed)
      add({Job::flow_seed, c.ref_integrator, c.dt_ref_flow, "step", seed}, "ref_flow_s" + std::to_string(seed));
  std::vector<Point> points;
  for (const auto& name : c.integrators) {
    for (double dt : c.dts) {
     for (const auto& mode : c.free_flights) {
      Point p;
      p.integrator = name;
      p.dt = dt;
      p.free_flight = mode;
      for (double& e : p.error) e = kNaN;
      // Refused by check_dt() (the flow scene has every contact mode): not run.
      const Scene probe = validated(base_scene(name, dt, "step"));
      p.stable = check_dt(probe).verdict != DtVerdict::unstable;
      points.push_back(p);
      if (!p.stable) continue;
      const std::string id = point_id(name, dt, mode);
      if (c.restitution) add({Job::en, name, dt, mode, 0}, id + "_en");
      if (c.single) add({Job::single, name, dt, mode, 0}, id + "_single");
      if (c.flow)
        for (int seed = 1; seed <= c.seeds; ++seed)
          add({Job::flow_seed, name, dt, mode, seed}, id + "_flow_s" + std::to_string(seed));
     }
    }
  }
  say("references (one disk " + c.ref_integrator + " at dt = " + text(c.dt_ref_single) + "; uniform flow, " +
      std::to_string(c.seeds) + " seeds to t = " + text(c.t_flow) + " at dt = " + text(c.dt_ref_flow) + ") and " +
      std::to_string(tasks.size()) + " error runs on the ensemble runner");
  RunnerOptions ro;
  ro.label = "accuracy";
  ro.jobs = c.jobs;
  ro.dir = c.dir;
  ro.quiet = c.quiet;
  const EnsembleOutcome outcome = run_ensemble(
      tasks,
      [&](std::size_t i) {
        const Job& j = jobs[i];
        Record rec;
        if (j.kind == Job::en) {
          rec.set("en_pair", phase_averaged_e_n(j.integrator, j.dt, c.phases, false, j.mode));
          rec.set("en_base", phase_averaged_e_n(j.integrator, j.dt, c.phases, true, j.mode));
        } else if (j.kind == Job::single) {
          const SingleEnd e = single_disk(c, j.integrator, j.dt, j.mode);
          rec.set("x", e.x);
          rec.set("y", e.y);
          rec.set("speed", e.speed);
          rec.set("E", e.E);
          rec.set("travel", e.travel);
        } else {
          rec = flow_seed(c, j.integrator, j.dt, j.seed, c.t_flow, j.mode);
        }
        return rec;
      },
      ro);
  const auto& results = outcome.results;
  auto single_of = [&](const std::string& id) {
    const Record& rec = results[index.at(id)];
    return SingleEnd{rec.real("x"), rec.real("y"), rec.real("speed"), rec.real("E"), rec.real("travel")};
  };
  auto flow_of = [&](const std::string& prefix) {
    std::vector<const Record*> seeds;
    for (int seed = 1; seed <= c.seeds; ++seed) seeds.push_back(&results[index.at(prefix + std::to_string(seed))]);
    return combine_seeds(seeds);
  };
  if (c.single) r.ref = single_of("ref_single");
  if (c.flow) r.ref_flow = flow_of("ref_flow_s");
  for (Point& p : points) {
    if (!p.stable) {
      say(p.integrator + " dt = " + text(p.dt) + ": beyond the stability bound, not run");
      r.points.push_back(p);
      continue;
    }
    const std::string id = point_id(p.integrator, p.dt, p.free_flight);
    if (c.restitution) {
      const Record& rec = results[index.at(id + "_en")];
      p.en_pair = rec.real("en_pair");
      p.en_base = rec.real("en_base");
      p.error[kEnPair] = std::abs(p.en_pair - r.en_pair_analytic) / r.en_pair_analytic;
      p.error[kEnBase] = std::abs(p.en_base - r.en_base_analytic) / r.en_base_analytic;
    }
    if (c.single) {
      const SingleEnd e = single_of(id + "_single");
      p.error[kPosition] = std::hypot(e.x - r.ref.x, e.y - r.ref.y) / r.ref.travel;
      p.error[kVelocity] = std::abs(e.speed - r.ref.speed) / r.ref.speed;
      p.error[kEnergy] = std::abs(e.E - r.ref.E) / r.ref.E;
    }
    if (c.flow) {
      p.flow = flow_of(id + "_flow_s");
      p.error[kMeanE] = std::abs(p.flow.mean_E - r.ref_flow.mean_E) / r.ref_flow.mean_E;
      p.noise_mean_E = 2.0 * std::hypot(p.flow.se, r.ref_flow.se) / r.ref_flow.mean_E;
      p.class_changed = p.flow.uniform != r.ref_flow.uniform || p.flow.accelerated != r.ref_flow.accelerated ||
                        p.flow.stopped != r.ref_flow.stopped;
    }
    r.points.push_back(p);
  }
  say("timing every point on the flow scene (" + std::to_string(c.timing_repeats) + " interleaved windows of " +
      std::to_string(c.timing_steps) + " steps each)");
  time_points(c, r.points);

  // Orders, then the reference's own error from its order, then orders again
  // above ten times that floor.
  r.orders = observed_orders(r.points, 1e-13);
  if (c.single) {
    double p_ref = kNaN, err_min = kNaN, dt_min = 0.0;
    for (const Order& o : r.orders)
      if (o.integrator == c.ref_integrator && o.measure == std::string("position")) p_ref = o.observed;
    for (const Point& p : r.points)
      if (p.integrator == c.ref_integrator && p.stable && (dt_min == 0.0 || p.dt < dt_min)) {
        dt_min = p.dt;
        err_min = p.error[kPosition];
      }
    if (!std::isnan(p_ref) && !std::isnan(err_min) && p_ref > 0.0)
      r.ref_single_error = err_min * std::pow(c.dt_ref_single / dt_min, p_ref);
    if (r.ref_single_error > 0.0) r.orders = observed_orders(r.points, 10.0 * r.ref_single_error);
  }
  if (c.tolerance > 0.0) {
    r.recommended = cheapest_meeting(r.points, c.tolerance);
    for (const Point& p : r.points)
      if (r.recommended && p.integrator == "gear3" && p.free_flight == "step" && std::abs(p.dt - 1e-4) < 1e-12 && p.cpu_per_time > 0.0) {
        r.speedup_vs_gear3_1e4 = p.cpu_per_time / r.recommended->cpu_per_time;
        r.wall_speedup_vs_gear3_1e4 = p.wall_per_time / r.recommended->wall_per_time;
      }
  }
  return r;
}

// What the table shows of a number: three significant digits unless told.
std::string g(double x, int digits = 3) { return num(x, digits); }

std::string format_table(const AccuracyReport& r) {
  std::ostringstream o;
  const auto& c = r.config;
  o << "granflow accuracy: relative errors against references of the same model\n";
  if (c.restitution)
    o << "  en_pair, en_base: e_n over " << c.phases << " touch phases vs analytic " << g(r.en_pair_analytic, 6) << ", "
      << g(r.en_base_analytic, 6) << "\n";
  if (c.single)
    o << "  position, velocity, energy: one disk, sin theta " << g(c.sin_theta_single) << ", t = " << g(c.t_single)
      << ", vs " << c.ref_integrator << " at dt " << g(c.dt_ref_single) << " (travel " << g(r.ref.travel, 4)
      << "; the reference's own error, from its observed order: " << g(r.ref_single_error, 2) << ")\n";
  if (c.flow)
    o << "  mean_E: time average of mean E over [" << g(c.t_warm) << ", " << g(c.t_flow) << "], " << c.seeds
      << " seeds, uniform flow (sin theta 0.45, L 20.04, rho 1), vs " << c.ref_integrator << " at dt "
      << g(c.dt_ref_flow) << ": " << g(r.ref_flow.mean_E, 4) << " +- " << g(r.ref_flow.se, 2) << " ("
      << r.ref_flow.classes() << "); noise = 2 sigma of the difference\n";
  o << "  cost: the flow scene timed in runs of its own (median of " << c.timing_repeats << " windows of "
    << c.timing_steps << " steps, interleaved over the points): wall and CPU seconds per unit simulated time,\n"
    << "        million moving-particle-steps per wall second, disk force evaluations per unit simulated time\n\n";
  Table t = Table::fixed({"integ", "dt", "en_pair", "en_base", "position", "velocity", "energy", "mean_E (noise)", "classes",
                          "wall/time", "cpu/time", "Mps/s", "evals/time"},
                         {7, 8, 9, 9, 9, 9, 9, 17, 13, 10, 10, 7, 9});
  for (const Point& p : r.points) {
    if (!p.stable) {
      t.row({label(p), g(p.dt), "beyond the stability bound (refused by granflow run)"});
      continue;
    }
    const std::string stat = std::isnan(p.error[kMeanE]) ? "-" : g(p.error[kMeanE], 2) + " (" + g(p.noise_mean_E, 2) + ")";
    const std::string cls = c.flow ? p.flow.classes() + (p.class_changed ? " *" : "") : "-";
    t.row({label(p), g(p.dt), g(p.error[kEnPair], 2), g(p.error[kEnBase], 2), g(p.error[kPosition], 2),
           g(p.error[kVelocity], 2), g(p.error[kEnergy], 2), stat, cls, g(p.wall_per_time, 3), g(p.cpu_per_time, 3),
           g(p.particle_steps_per_s / 1e6, 3), g(p.force_evaluations_per_time, 3)});
  }
  o << t.text();
  o << "\n(* the class counts differ from the reference's)\n\nobserved order (nominal):\n";
  std::string current;
  for (const Order& ord : r.orders) {
    if (ord.integrator != current) {
      if (!current.empty()) o << "\n";
      current = ord.integrator;
      o << "  " << ord.integrator << " (nominal " << ord.nominal << "):";
    }
    o << "  " << ord.measure << " " << (std::isnan(ord.observed) ? std::string("-") : g(ord.observed, 2)) << " ["
      << ord.points << " pts]";
  }
  o << "\n";
  if (c.tolerance > 0.0) {
    o << "\ntolerance " << g(c.tolerance) << " on every measure: ";
    if (r.recommended)
      o << label(*r.recommended) << " at dt = " << g(r.recommended->dt) << " (" << g(r.recommended->cpu_per_time)
        << " CPU s per unit time; "
        << (r.speedup_vs_gear3_1e4 > 0 ? g(r.speedup_vs_gear3_1e4, 3) + "x" : std::string("-"))
        << " the speed of gear3 at dt 1e-4 in CPU time, "
        << (r.wall_speedup_vs_gear3_1e4 > 0 ? g(r.wall_speedup_vs_gear3_1e4, 3) + "x" : std::string("-"))
        << " in wall time)\n";
    else
      o << "no point of the study meets it\n";
    for (const auto& name : c.integrators) {
      std::vector<Point> own;
      for (const Point& p : r.points)
        if (p.integrator == name) own.push_back(p);
      const auto best = cheapest_meeting(own, c.tolerance);
      o << "  cheapest " << name << ": " << (best ? "dt = " + g(best->dt) + " (" + g(best->cpu_per_time) + " CPU s per unit time)" : std::string("none"))
        << "\n";
    }
  }
  o << "\n" << r.footer << "\n";
  return o.str();
}

Json to_json(const AccuracyReport& r) {
  const auto& c = r.config;
  Json j = Json::object();
  j["config"] = Json::object({{"integrators", Json(c.integrators)}, {"dts", Json(c.dts)}, {"phases", c.phases},
                              {"sin_theta_single", c.sin_theta_single}, {"t_single", c.t_single},
                              {"dt_ref_single", c.dt_ref_single}, {"ref_integrator", c.ref_integrator},
                              {"seeds", c.seeds}, {"t_flow", c.t_flow}, {"t_warm", c.t_warm},
                              {"dt_ref_flow", c.dt_ref_flow}, {"tolerance", c.tolerance}});
  j["reference"] = Json::object(
      {{"en_pair", r.en_pair_analytic}, {"en_base", r.en_base_analytic},
       {"single", Json::object({{"x", r.ref.x}, {"y", r.ref.y}, {"speed", r.ref.speed}, {"E", r.ref.E},
                                {"travel", r.ref.travel}, {"estimated_error", r.ref_single_error}})},
       {"flow", Json::object({{"mean_E", r.ref_flow.mean_E}, {"se", r.ref_flow.se}, {"classes", r.ref_flow.classes()}})}});
  Json points = Json::array();
  for (const Point& p : r.points) {
    Json errors = Json::object();
    for (int m = 0; m < kMeasureCount; ++m) errors[kMeasures[m]] = p.error[m];
    points.push(Json::object(
        {{"integrator", p.integrator}, {"dt", p.dt}, {"free_flight", p.free_flight}, {"stable", p.stable},
         {"en_pair", p.en_pair}, {"en_base", p.en_base}, {"errors", errors}, {"noise_mean_E", p.noise_mean_E},
         {"mean_E", p.flow.mean_E}, {"mean_E_se", p.flow.se}, {"classes", p.flow.classes()},
         {"class_changed", p.class_changed}, {"wall_per_unit_time", p.wall_per_time},
         {"cpu_per_unit_time", p.cpu_per_time}, {"force_evaluations_per_unit_time", p.force_evaluations_per_time},
         {"particle_steps_per_s", p.particle_steps_per_s}, {"cpu_particle_steps_per_s", p.cpu_particle_steps_per_s}}));
  }
  j["points"] = points;
  Json orders = Json::array();
  for (const Order& o : r.orders)
    orders.push(Json::object({{"integrator", o.integrator}, {"measure", o.measure}, {"nominal", o.nominal},
                              {"observed", o.observed}, {"points", o.points}}));
  j["orders"] = orders;
  if (r.recommended)
    j["recommended"] = Json::object({{"integrator", r.recommended->integrator}, {"dt", r.recommended->dt},
                                     {"free_flight", r.recommended->free_flight},
                                     {"cpu_per_unit_time", r.recommended->cpu_per_time},
                                     {"wall_per_unit_time", r.recommended->wall_per_time},
                                     {"speedup_vs_gear3_dt_1e-4", r.speedup_vs_gear3_1e4},
                                     {"wall_speedup_vs_gear3_dt_1e-4", r.wall_speedup_vs_gear3_1e4}});
  else
    j["recommended"] = nullptr;
  j["footer"] = r.footer;
  return j;
}

namespace {

// The accuracy figures' look: PNG only, the default font at 10.
std::string png_terminal(const std::string&, int width, int height) {
  return present::fmt("set terminal pngcairo size %d,%d font ',10'\n", width, height);
}

}  // namespace

std::string write_plots(const AccuracyReport& r, const std::string& dir) {
  std::string d = "# one block per integrator (gnuplot index); columns: dt, wall s per unit time, then relative errors\n"
                  "# dt wall en_pair en_base position velocity energy mean_E noise_mean_E cpu\n";
  for (const auto& name : r.config.integrators) {
    d += "# " + name + "\n";
    for (const Point& p : r.points) {
      if (p.integrator != name || !p.stable) continue;
      d += text(p.dt) + " " + text(p.wall_per_time);
      for (int m = 0; m < kMeasureCount; ++m) {  // ' ' then the value: GCC 12 warns (-Wrestrict, wrongly) on " " + a temporary
        d += ' ';
        d += std::isnan(p.error[m]) || p.error[m] <= 0 ? "NaN" : text(p.error[m]);
      }
      d += " " + text(p.noise_mean_E) + " " + text(p.cpu_per_time) + "\n";
    }
    d += "\n\n";
  }
  write_text_file(dir + "/accuracy.dat", d);  // creates DIR
  write_text_file(dir + "/accuracy.txt", format_table(r));  // the same study, whole, beside its figures
  write_text_file(dir + "/accuracy.json", to_json(r).dump());
  // Six panels, one per measure: every integrator's error against x (column xcol of accuracy.dat).
  auto panels = [&](const char* name, const char* xlabel, int xcol) {
    std::string body = "set multiplot layout 2,3 title 'granflow accuracy (" + std::to_string(r.config.seeds) +
                       " seeds, t_{flow} = " + g(r.config.t_flow) + ")'\n";
    for (int m = 0; m < kMeasureCount; ++m) {
      body += std::string("set title '") + kMeasures[m] + "' noenhanced\nset xlabel '" + xlabel +
              "'\nset ylabel 'relative error'\nplot ";
      for (std::size_t k = 0; k < r.config.integrators.size(); ++k)
        body += present::fmt("%s'accuracy.dat' index %zu using %d:%d with linespoints lw 2 title '%s'", k ? ", " : "", k,
                             xcol, 3 + m, r.config.integrators[k].c_str());
      if (m == kMeanE)
        for (std::size_t k = 0; k < r.config.integrators.size(); ++k)
          body += present::fmt(", 'accuracy.dat' index %zu using %d:9 with lines dt 2 lc %zu title '%s noise'", k, xcol,
                               k + 1, r.config.integrators[k].c_str());
      if (r.config.tolerance > 0) body += ", " + text(r.config.tolerance) + " with lines lc 'black' dt 3 title 'tolerance'";
      body += "\n";
    }
    return present::Figure{name, body + "unset multiplot\n", 1500, 950};
  };
  const std::vector<present::Figure> figures{panels("work_precision", "wall seconds per unit simulated time", 2),
                                             panels("work_precision_cpu", "CPU seconds per unit simulated time", 10),
                                             panels("error_vs_dt", "dt", 1)};
  const present::FigureLook look{{"png"}, &png_terminal, ""};
  write_text_file(dir + "/work_precision.gp",
                  present::gnuplot_script("# granflow accuracy: work-precision diagram (error against wall time) and error "
                                          "against dt.\n# Run: gnuplot work_precision.gp (in this directory).\n"
                                          "set datafile missing 'NaN'\nset logscale xy\nset format y '10^{%L}'\nset "
                                          "format x '10^{%L}'\nset key bottom left font ',9'\nset grid\n",
                                          figures, look));
  try {
    present::run_gnuplot("gnuplot", dir, "work_precision.gp", present::figure_files(figures, look));
  } catch (const present::FigureError& e) {
    return "wrote " + dir + "/accuracy.dat and work_precision.gp; no figures: " + e.what();
  }
  return "wrote " + dir + "/work_precision.png, work_precision_cpu.png and error_vs_dt.png (data accuracy.dat, script work_precision.gp; the table and JSON in accuracy.txt, accuracy.json)";
}

}  // namespace granflow::studies::accuracy
