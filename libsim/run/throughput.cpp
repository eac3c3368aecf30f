#include "libsim/run/throughput.hpp"

#include <algorithm>
#include <chrono>

#include "libsim/core/cpu_time.hpp"
#include "libsim/run/run.hpp"

namespace granflow::sim {

namespace {
double median_of(std::vector<double> r) {
  if (r.empty()) return 0.0;
  std::sort(r.begin(), r.end());
  const std::size_t m = r.size() / 2;
  return r.size() % 2 ? r[m] : 0.5 * (r[m - 1] + r[m]);
}
}  // namespace

double Throughput::median() const { return median_of(rates); }
double Throughput::cpu_median() const { return median_of(cpu_rates); }

namespace {
Throughput start_record(const Run& run, const Scene& scene, std::int64_t steps) {
  Throughput out;
  out.scene = scene.name;
  out.n = scene.n;
  out.steps_per_repeat = steps;
  out.composition = run.description();
  out.free_flight = std::string(to_string(scene.free_flight));
  return out;
}

std::int64_t contacts_so_far(const Run& run) {
  std::int64_t c = 0;
  for (const auto& t : run.composition().terms) c += t->stats().contacts;
  return c;
}

void time_one_window(Run& run, const Scene& scene, std::int64_t steps, Throughput& out) {
  const std::int64_t contacts0 = contacts_so_far(run);
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = thread_cpu_seconds();
  run.advance(steps);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double c = thread_cpu_seconds() - c0;
  const double work = static_cast<double>(scene.n) * static_cast<double>(steps);
  out.rates.push_back(work / s);
  out.cpu_rates.push_back(work / c);
  // a running mean over the windows timed so far
  const double k = static_cast<double>(out.rates.size());
  out.contacts_per_disk_step += (static_cast<double>(contacts_so_far(run) - contacts0) / work - out.contacts_per_disk_step) / k;
}

// The schedule's counters over the windows (their difference from `before`).
void add_shares(const Run& run, const FlightCounters& before, std::int64_t steps_timed, Throughput& out) {
  const FreeFlight* f = run.free_flight();
  if (!f) return;
  const FlightCounters& now = f->counters();
  const double all = static_cast<double>(out.n) * static_cast<double>(steps_timed);
  out.stepped_share = static_cast<double>(now.active_disk_steps - before.active_disk_steps) / all;
  out.contact_share = now.contact_disk_steps_since(before) / all;
  const auto active_steps = static_cast<double>(now.active_steps - before.active_steps);
  out.active_step_share = active_steps / static_cast<double>(steps_timed);
  out.disks_per_active_step =
      active_steps > 0 ? static_cast<double>(now.active_disk_steps - before.active_disk_steps) / active_steps : 0.0;
  const double time = static_cast<double>(steps_timed) * run.scene().dt;
  out.events_per_time = static_cast<double>(now.frees + now.wakes - before.frees - before.wakes) / time;
  out.wakes_by_per_time.clear();
  for (std::size_t c = 0; c < std::size(now.wakes_by); ++c)
    out.wakes_by_per_time.push_back(static_cast<double>(now.wakes_by[c] - before.wakes_by[c]) / time);
  const auto tries = static_cast<double>(now.tries - before.tries);
  out.tries_per_time = tries / time;
  out.tries_blocked_share = tries > 0 ? static_cast<double>(now.tries_blocked - before.tries_blocked) / tries : 0.0;
  out.tries_short_share = tries > 0 ? static_cast<double>(now.tries_short - before.tries_short) / tries : 0.0;
  out.list_builds_per_time = static_cast<double>(now.list_builds - before.list_builds) / time;
  out.list_moves_per_time = static_cast<double>(now.list_moves - before.list_moves) / time;
}

Throughput time_windows(Run& run, const Scene& scene, std::int64_t steps, int repeats) {
  Throughput out = start_record(run, scene, steps);
  const FlightCounters before = run.free_flight() ? run.free_flight()->counters() : FlightCounters{};
  for (int r = 0; r < repeats; ++r) time_one_window(run, scene, steps, out);
  add_shares(run, before, steps * repeats, out);
  return out;
}
}  // namespace

std::pair<Throughput, Throughput> measure_step_and_jump(Scene scene, const State& start, std::int64_t steps,
                                                        int repeats) {
  scene.free_flight = FreeFlightMode::step;
  Run stepped(scene);
  stepped.adopt(start);
  Scene jumping_scene = scene;
  jumping_scene.free_flight = FreeFlightMode::jump;
  Run jumping(jumping_scene);
  jumping.adopt(start);
  Throughput a = start_record(stepped, scene, steps), b = start_record(jumping, jumping_scene, steps);
  const FlightCounters before = jumping.free_flight()->counters();
  for (int r = 0; r < repeats; ++r) {
    time_one_window(stepped, scene, steps, a);
    time_one_window(jumping, jumping_scene, steps, b);
  }
  add_shares(jumping, before, steps * repeats, b);
  a.warmup_time = b.warmup_time = static_cast<double>(start.step) * scene.dt;
  return {a, b};
}

Throughput measure_throughput_from(const Scene& scene, const State& start, std::int64_t steps, int repeats) {
  Run run(scene);
  run.adopt(start);
  Throughput out = time_windows(run, scene, steps, repeats);
  out.warmup_time = static_cast<double>(start.step) * scene.dt;
  return out;
}
}  // namespace granflow::sim
