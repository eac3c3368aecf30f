#include "libanalysis/report/run_memory.hpp"

#include <algorithm>
#include <memory>
#include <numeric>

#include "libanalysis/report/read_run.hpp"
#include "libsim/io/run_file.hpp"

namespace granflow::analysis::report {

void FrameStore::snapshot(const sim::State& s, double t) {
  if (t < from_ - 1e-9) return;
  std::vector<double> xy(2 * s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    xy[2 * i] = s.x[i];
    xy[2 * i + 1] = s.y[i];
  }
  time.push_back(t);
  frames.push_back(std::move(xy));
}

RunInput memory_run_input(const std::string& path, const sim::Scene& sc, const sim::Run& run, const std::string& end,
                          const std::string& failure, FrameStore&& frames) {
  RunInput r;
  r.path = path;
  r.name = sc.name;
  r.n = sc.n;
  r.n_s = sc.n_s;
  r.L = sc.L();
  r.sin_theta = sc.sin_theta;
  r.t_end = sc.t_end;
  r.stop_mean_E_below = sc.stop_mean_E_below;
  r.end = end;
  r.failure = failure;
  r.completed = end == "completed";
  sim::RunData flags_of;  // run_flags reads only how the run ended
  flags_of.completed = r.completed;
  flags_of.end = end;
  flags_of.failure = failure;
  r.flags = run_flags(flags_of);

  const sim::EnergySeries& en = run.energy();
  // A failed run's record ends before its first non-finite sample (read_run's rule).
  std::size_t finite = 0;
  while (finite < en.mean_E.size() && std::isfinite(en.mean_E[finite])) ++finite;
  r.energy_time.assign(en.time.begin(), en.time.begin() + static_cast<std::ptrdiff_t>(finite));
  r.mean_E.assign(en.mean_E.begin(), en.mean_E.begin() + static_cast<std::ptrdiff_t>(finite));
  if (!r.energy_time.empty()) r.t_reached = r.energy_time.back();
  const std::size_t k = en.tracked.size();
  if (k > 0 && en.E_tracked.size() >= k * finite) {
    const auto one = std::find(en.tracked.begin(), en.tracked.end(), std::int64_t{1});
    const std::size_t col = one != en.tracked.end() ? static_cast<std::size_t>(one - en.tracked.begin()) : 0;
    r.tracked_particle = en.tracked[col];
    r.E_tracked.resize(finite);
    for (std::size_t i = 0; i < finite; ++i) r.E_tracked[i] = en.E_tracked[i * k + col];
  }

  const sim::CrossingLog& c = run.crossings();
  r.flux_x = c.x_f;
  std::vector<std::size_t> order(c.time.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.time[a] < c.time[b]; });
  for (std::size_t i : order) {
    r.crossing_time.push_back(c.time[i]);
    r.crossing_particle.push_back(c.particle[i]);
    r.crossing_direction.push_back(c.direction[i]);
  }

  r.snapshot_time = std::move(frames.time);
  auto kept = std::make_shared<std::vector<std::vector<double>>>(std::move(frames.frames));
  r.snapshot_positions = [kept](std::size_t i) { return kept->at(i); };
  return r;
}

}  // namespace granflow::analysis::report
