#pragma once
// What `granflow analyze` needs from one run, as plain arrays. The report
// code (analyze, text, JSON, plots) sees only this; read_run.hpp fills it from
// a granflow run file, and another source (a LAMMPS dump, an experiment)
// would only need a second filler.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace granflow::analysis::report {

struct RunInput {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::string path;  ///< where it came from (for messages)
  std::string name;  ///< scene.name, else the file name
  // Scene.
  std::int64_t n = 0;
  std::int64_t n_s = 0;
  double L = 0.0;
  double sin_theta = nan;
  double t_end = nan;          ///< the scene's requested end
  double t_reached = 0.0;      ///< last recorded time
  double stop_mean_E_below = 0.0;  ///< the run's own static threshold (0: none set)
  // How the run ended.
  bool completed = false;
  std::string end;      ///< completed | stopped: ... | failed | running
  std::string failure;  ///< why a failed run failed
  /// What makes this not a good, finished run (incomplete, failed): shown in
  /// every output, never dropped.
  std::vector<std::string> flags;
  // mean E(t).
  std::vector<double> energy_time, mean_E;
  // One tracked particle's E_i(t) on energy_time (E_1 when particle 1 is tracked); 0: none.
  std::int64_t tracked_particle = 0;
  std::vector<double> E_tracked;
  // Crossings of the flux plane x_f (direction +1 down the slope, -1 up).
  double flux_x = nan;
  std::vector<double> crossing_time;
  std::vector<int> crossing_particle, crossing_direction;
  // Snapshots: their times, and a loader for frame k's positions (x, y
  // interleaved, n pairs). Empty loader: no frames can be read.
  std::vector<double> snapshot_time;
  std::function<std::vector<double>(std::size_t)> snapshot_positions;

  [[nodiscard]] double rho() const { return L > 0.0 ? static_cast<double>(n) / L : nan; }
};

}  // namespace granflow::analysis::report
