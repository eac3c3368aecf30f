#pragma once
// The bounds a free flight is scheduled by: when a parabola can first reach
// something. Each is a time before which the event cannot happen, never after
// it, so a disk woken then is stepped into its contact as without jumps.

#include <algorithm>
#include <cmath>
#include <limits>

namespace granflow::sim {

// The first t > 0 at which c + b t + a t^2 reaches zero, given c > 0 (the
// quantity is still positive now); infinity if it never does, 0 if c <= 0.
// Inline: the schedule solves one per listed pair of every flight it plans,
// and most of those pairs separate (a, b >= 0: no root, no square root).
inline double first_root(double a, double b, double c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!(c > 0.0)) return 0.0;
  if (a >= 0.0 && b >= 0.0) return kInf;  // growing from c > 0: what the general case finds too
  if (a == 0.0) return -c / b;            // b < 0 here
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return kInf;  // a > 0 here: a minimum above zero
  // The two roots from the form that does not cancel (q = -(b + sign(b) sqrt(disc)) / 2).
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  double t = kInf;
  const double r1 = q / a;
  if (r1 > 0.0) t = std::min(t, r1);
  if (q != 0.0) {
    const double r2 = c / q;
    if (r2 > 0.0) t = std::min(t, r2);
  }
  return t;
}

// first_root for a <= 0 (a falling distance: the bound of first_base_touch),
// the same value to the bit: with c > 0 the roots have opposite signs, so
// the one positive root is q / a or c / q, whichever the sign of q gives,
// one division where first_root takes two.
inline double first_root_falling(double a, double b, double c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!(c > 0.0)) return 0.0;
  if (a == 0.0) return b >= 0.0 ? kInf : -c / b;  // no gravity: first_root's linear case
  const double disc = b * b - 4.0 * a * c;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  const double t = q < 0.0 ? q / a : c / q;  // NaN q: NaN t, never > 0
  return t > 0.0 ? t : kInf;
}

// The first time at which a disk flying from (x, y) with velocity (vx, vy)
// under gravity (g_x, g_y) could touch a glued disk of the base (centres at
// x = k spacing, y = 0, spacing >= d), looked for up to t_cap; infinity if not
// before t_cap. Within a quarter step dt of a touch it answers that time.
double first_base_touch(double x, double y, double vx, double vy, double g_x, double g_y, double spacing,
                        double dt, double t_cap);

}  // namespace granflow::sim
