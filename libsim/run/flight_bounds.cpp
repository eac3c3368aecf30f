#include "libsim/run/flight_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "libsim/core/units.hpp"

namespace granflow::sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

// Conservative advancement:
// for the distance f(t) from a glued centre, f'' = (|r'|^2 - f'^2) / f + (r / f).g >= -|g|,
// so f(t0 + h) >= f(t0) + f'(t0) h - |g| h^2 / 2 holds from any t0, and the
// first root of that bound is a time before which that glued disk cannot be
// touched. Above the envelope y = d no glued disk can be touched until the
// parabola comes back down to it. Each pass moves t to the earliest such
// bound over the four nearest glued disks (the others are 2 spacings away
// or more); passes stop once the bound is within a step of a touch.
double first_base_touch(double x, double y, double vx, double vy, double g_x, double g_y, double spacing,
                        double dt, double t_cap) {
  constexpr double kReach = kDiameter + 1e-9;  // contact distance with a little room for round-off
  const double g = std::sqrt(g_x * g_x + g_y * g_y);
  double t = 0.0;
  for (int pass = 0; pass < 48; ++pass) {
    double px = x + vx * t + 0.5 * g_x * t * t, py = y + vy * t + 0.5 * g_y * t * t;
    double ux = vx + g_x * t, uy = vy + g_y * t;
    if (py > kReach) {  // above every glued disk: not before it comes back down to y = d
      const double h = first_root(0.5 * g_y, uy, py - kReach);
      if (!(t + h < t_cap)) return kInf;
      t += h;  // then at the envelope, where the glued disks decide
      px = x + vx * t + 0.5 * g_x * t * t;
      py = y + vy * t + 0.5 * g_y * t * t;
      ux = vx + g_x * t;
      uy = vy + g_y * t;
    }
    const double k0 = std::floor(px / spacing);
    double h = first_root_falling(-0.5 * g, -std::sqrt(ux * ux + uy * uy), 2.0 * spacing - kReach);  // the far ones
    for (int c = -1; c <= 2; ++c) {
      const double rx = px - (k0 + c) * spacing, ry = py;
      const double f = std::sqrt(rx * rx + ry * ry);
      if (!(f > kReach)) return t;  // touching now
      h = std::min(h, first_root_falling(-0.5 * g, (rx * ux + ry * uy) / f, f - kReach));
    }
    if (h < 0.25 * dt) return t;  // a touch within a step
    t += h;
    if (!(t < t_cap)) return kInf;
  }
  return t;
}

}  // namespace granflow::sim
