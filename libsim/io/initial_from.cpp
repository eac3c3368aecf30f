#include "libsim/io/initial_from.hpp"

#include <cmath>

#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"
#include "libsim/io/run_file.hpp"

namespace granflow::sim {

namespace {

double min_image(double dx, double L) { return dx - L * std::nearbyint(dx / L); }

// The deepest overlap d - |r| of the placed disks among themselves and with
// the glued ones, and who has it: a start the first step would blow apart.
struct Overlap {
  double depth = 0.0;
  std::string who;
};

Overlap deepest_overlap(const Scene& sc, const State& s) {
  Overlap o;
  const double L = sc.L();
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const double dx = min_image(s.x[j] - s.x[i], L), dy = s.y[j] - s.y[i];
      const double depth = kDiameter - std::sqrt(dx * dx + dy * dy);
      if (depth > o.depth) o = {depth, "disks " + std::to_string(j + 1) + " and " + std::to_string(i + 1)};
    }
  if (sc.effects.base) {
    const RoughBase b = sc.base();
    for (std::size_t i = 0; i < n; ++i)
      for (std::int64_t k = b.left_of(s.x[i]); k <= b.left_of(s.x[i]) + 1; ++k) {
        const double dx = s.x[i] - static_cast<double>(k) * b.spacing(), dy = s.y[i];
        const double depth = kDiameter - std::sqrt(dx * dx + dy * dy);
        if (depth > o.depth) o = {depth, "disk " + std::to_string(i + 1) + " and glued disk " + std::to_string(b.wrap(k))};
      }
  }
  return o;
}

}  // namespace

void place_from_run(const Scene& sc, State& s) {
  const std::string& path = sc.initial_from;
  RunData d;
  try {
    d = read_run_file(path);
  } catch (const InputError& e) {
    throw InputError(std::string("initial.from: ") + e.what());
  }
  auto refuse = [&](const std::string& why) { throw InputError("initial.from = " + path + ": " + why); };
  if (d.end == "failed") refuse("a failed run (" + d.failure + "); start from a good one");
  if (d.final_x.empty()) refuse("holds no final state (the run is unfinished: still running, or killed)");
  if (d.n != sc.n)
    refuse("the run has n = " + std::to_string(d.n) + " disks, this scene n = " + std::to_string(sc.n) +
           " (give scene.n = " + std::to_string(d.n) + ")");
  const std::size_t n = s.size();
  if (d.final_x.size() != n || d.final_y.size() != n || d.final_vx.size() != n || d.final_vy.size() != n)
    refuse("its final state does not hold n values per field (damaged run file)");
  const double L = sc.L(), scale = L / d.L;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(d.final_x[i] >= 0.0 && d.final_x[i] < d.L && std::isfinite(d.final_y[i]) && std::isfinite(d.final_vx[i]) &&
          std::isfinite(d.final_vy[i])))
      refuse("disk " + std::to_string(i + 1) + " has a final position outside [0, L) or a non-finite value (damaged run file)");
    const double x = d.L == L ? d.final_x[i] : d.final_x[i] * scale;
    s.x[i] = x < L ? x : 0.0;  // the product may round up to L itself, which is 0 on the circle
    s.y[i] = d.final_y[i];
    s.vx[i] = d.final_vx[i];
    s.vy[i] = d.final_vy[i];
  }
  if (s.has_spin() && d.final_omega.size() == n) s.omega = d.final_omega;
  // Disks resting on the base overlap it by a hair (the contact's own
  // compression); scaling x may push them deep into a glued disk or a neighbour.
  if (d.L != L) {
    const Overlap o = deepest_overlap(sc, s);
    if (o.depth > 0.01 * kDiameter)
      refuse("with x scaled by L / L_run = " + format_number(scale) + ", " + o.who + " overlap by " +
             format_4g(o.depth) + " d (more than 0.01 d); start from a more dilute run or keep its n_s");
  }
}

}  // namespace granflow::sim
