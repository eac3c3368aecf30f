#pragma once
// The bounds a free flight is scheduled by: when a parabola can first reach
// something. Each is a time before which the event cannot happen, never after
// it, so a disk woken then is stepped into its contact as without jumps.

namespace granflow::sim {

// The first t > 0 at which c + b t + a t^2 reaches zero, given c > 0 (the
// quantity is still positive now); infinity if it never does, 0 if c <= 0.
double first_root(double a, double b, double c);

// The first time at which a disk flying from (x, y) with velocity (vx, vy)
// under gravity (g_x, g_y) could touch a glued disk of the base (centres at
// x = k spacing, y = 0, spacing >= d), looked for up to t_cap; infinity if not
// before t_cap. Within a quarter step dt of a touch it answers that time.
double first_base_touch(double x, double y, double vx, double vy, double g_x, double g_y, double spacing,
                        double dt, double t_cap);

}  // namespace granflow::sim
