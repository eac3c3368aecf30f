#include "libanalysis/report/read_dump.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numeric>

#include "libsim/core/errors.hpp"
#include "libsim/io/lammps_dump.hpp"

namespace granflow::analysis::report {

namespace {

struct Columns {
  int id = -1, type = -1, x = -1, y = -1, vx = -1, vy = -1, omega = -1, ix = -1, mass = -1, radius = -1;
};

}  // namespace

RunInput read_lammps_run(const std::string& path, const DumpReading& how) {
  const std::vector<sim::DumpFrame> frames = sim::read_lammps_dump(path);
  auto refuse = [&](const std::string& what) { return sim::InputError("'" + path + "': " + what); };
  const sim::DumpFrame& first = frames.front();
  Columns c;
  c.id = first.column("id");
  c.type = first.column("type");
  c.x = first.column("x");
  c.y = first.column("y");
  c.vx = first.column("vx");
  c.vy = first.column("vy");
  c.omega = first.column("omegaz");
  c.ix = first.column("ix");
  c.mass = first.column("mass");
  c.radius = first.column("radius");
  for (auto [name, col] : {std::pair{"id", c.id}, {"x", c.x}, {"y", c.y}, {"vx", c.vx}, {"vy", c.vy}})
    if (col < 0) throw refuse(std::string("the dump has no column '") + name + "' (analyze needs id, x, y, vx, vy)");
  if (how.base_type != 0 && c.type < 0) throw refuse("--base-type given, but the dump has no column 'type'");
  if (first.boundary[0] != "pp") throw refuse("x is not periodic (BOX BOUNDS " + first.boundary[0] + "): the slope's x must be");
  const double xlo = first.lo[0], L = first.hi[0] - first.lo[0];
  if (!(L > 0.0)) throw refuse("the box has no length along x");
  if (!first.time && !(how.dt > 0.0))
    throw refuse("the dump has no ITEM: TIME: give the time per timestep with --dt");

  // The moving disks, by id; the base's mean height is y = 0 in granflow.
  auto is_base = [&](const sim::DumpFrame& f, std::size_t a) {
    return how.base_type != 0 && std::lround(f.at(a, c.type)) == how.base_type;
  };
  std::vector<double> ids;
  double base_y = 0.0;
  std::size_t n_base = 0;
  for (std::size_t a = 0; a < first.atoms; ++a) {
    if (is_base(first, a)) {
      base_y += first.at(a, c.y);
      ++n_base;
    } else {
      ids.push_back(first.at(a, c.id));
    }
  }
  if (n_base) base_y /= static_cast<double>(n_base);
  std::sort(ids.begin(), ids.end());
  if (ids.empty()) throw refuse("the first frame has no moving atom");
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) throw refuse("the first frame lists an atom id twice");
  const std::size_t n = ids.size();

  RunInput r;
  r.path = path;
  r.name = std::filesystem::path(path).stem().string();
  r.n = static_cast<std::int64_t>(n);
  r.n_s = static_cast<std::int64_t>(n_base);
  r.L = L;
  r.sin_theta = how.sin_theta;
  r.completed = true;
  r.end = "completed";
  r.flux_x = 0.5 * L;
  r.tracked_particle = 1;

  // Per frame: positions (x in [0, L), y above the base), unwrapped x, energy.
  auto frames_xy = std::make_shared<std::vector<std::vector<double>>>();
  std::vector<std::vector<double>> X(frames.size());  // unwrapped, or wrapped without ix
  std::vector<std::size_t> order(first.atoms);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const sim::DumpFrame& f = frames[k];
    const std::string where = "frame " + std::to_string(k + 1) + " (timestep " + std::to_string(f.timestep) + ")";
    if (f.columns != first.columns) throw refuse(where + " has other columns than the first frame");
    if (std::abs(f.hi[0] - f.lo[0] - L) > 1e-9 * L || f.lo[0] != xlo) throw refuse(where + " has another box along x");
    if (first.time.has_value() != f.time.has_value()) throw refuse(where + ": ITEM: TIME in some frames only");
    const double t = f.time ? *f.time : static_cast<double>(f.timestep) * how.dt;
    if (k > 0 && !(t > r.snapshot_time.back())) throw refuse(where + ": time does not increase");
    // Moving atoms in id order.
    std::vector<std::size_t> moving;
    for (std::size_t a = 0; a < f.atoms; ++a)
      if (!is_base(f, a)) moving.push_back(a);
    std::sort(moving.begin(), moving.end(), [&](std::size_t a, std::size_t b) { return f.at(a, c.id) < f.at(b, c.id); });
    if (moving.size() != n) throw refuse(where + " has " + std::to_string(moving.size()) + " moving atoms, the first " + std::to_string(n));
    std::vector<double> xy(2 * n);
    X[k].resize(n);
    double E = 0.0, E1 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t a = moving[i];
      if (f.at(a, c.id) != ids[i]) throw refuse(where + ": atom ids differ from the first frame's");
      double x = f.at(a, c.x) - xlo;
      const double wrapped = x - L * std::floor(x / L);
      xy[2 * i] = wrapped < L ? wrapped : 0.0;
      xy[2 * i + 1] = f.at(a, c.y) - base_y;
      X[k][i] = c.ix >= 0 ? xy[2 * i] + L * (std::floor(x / L) + f.at(a, c.ix)) : xy[2 * i];
      const double m = c.mass >= 0 ? f.at(a, c.mass) : 1.0;
      const double rad = c.radius >= 0 ? f.at(a, c.radius) : 0.5;
      const double vx = f.at(a, c.vx), vy = f.at(a, c.vy), w = c.omega >= 0 ? f.at(a, c.omega) : 0.0;
      const double Ei = 0.5 * m * (vx * vx + vy * vy) + 0.5 * (0.5 * m * rad * rad) * w * w;  // a disk: I = m r^2 / 2
      E += Ei;
      if (i == 0) E1 = Ei;
    }
    r.energy_time.push_back(t);
    r.mean_E.push_back(E / static_cast<double>(n));
    r.E_tracked.push_back(E1);
    r.snapshot_time.push_back(t);
    frames_xy->push_back(std::move(xy));
  }
  r.t_end = r.t_reached = r.snapshot_time.back();

  // Crossings of x_f + k L between consecutive frames, at linearly
  // interpolated times; the plane is half-open as in granflow's own log.
  const double x_f = r.flux_x;
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const double t0 = r.snapshot_time[k - 1], t1 = r.snapshot_time[k];
    for (std::size_t i = 0; i < n; ++i) {
      const double a = X[k - 1][i];
      double dx = X[k][i] - a;
      if (c.ix < 0) dx -= L * std::round(dx / L);  // the shorter way round
      if (dx == 0.0) continue;
      // A disk has passed plane p when it went from one side (X < p, X >= p)
      // to the other: down or up, the planes in (lo, hi].
      const double lo = std::min(a, a + dx), hi = std::max(a, a + dx);
      double p = x_f + L * std::floor((lo - x_f) / L);
      while (p <= lo) p += L;
      for (; p <= hi; p += L) {
        r.crossing_time.push_back(t0 + (p - a) / dx * (t1 - t0));
        r.crossing_particle.push_back(static_cast<int>(i + 1));
        r.crossing_direction.push_back(dx > 0 ? 1 : -1);
      }
    }
  }
  // Crossings in time order, as granflow's log has them.
  std::vector<std::size_t> idx(r.crossing_time.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t p, std::size_t q) { return r.crossing_time[p] < r.crossing_time[q]; });
  auto permute = [&](auto& v) {
    auto w = v;
    for (std::size_t j = 0; j < idx.size(); ++j) w[j] = v[idx[j]];
    v = std::move(w);
  };
  permute(r.crossing_time);
  permute(r.crossing_particle);
  permute(r.crossing_direction);

  r.snapshot_positions = [frames_xy](std::size_t k) { return frames_xy->at(k); };
  return r;
}

}  // namespace granflow::analysis::report
