#pragma once
// The moving disks, one array per field (structure of arrays) for the hot loops.
// Spin arrays exist only when the scene simulates spin.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace granflow::sim {

struct State {
  std::vector<double> x, y;      // centre, x down the slope, wrapped to [0, L) after each step
  std::vector<double> vx, vy;    // velocity (the paper's u_i, v_i)
  std::vector<double> phi;       // rotation angle (spin only)
  std::vector<double> omega;     // spin (spin only), counter-clockwise positive
  std::int64_t step = 0;         // time is step * dt, never a running sum

  std::size_t size() const { return x.size(); }
  bool has_spin() const { return !omega.empty(); }
  void resize(std::size_t n, bool spin) {
    x.assign(n, 0.0);
    y.assign(n, 0.0);
    vx.assign(n, 0.0);
    vy.assign(n, 0.0);
    phi.assign(spin ? n : 0, 0.0);
    omega.assign(spin ? n : 0, 0.0);
  }
};

// Accelerations from the force terms (m = 1, so a = F; alpha = torque / I).
struct Accel {
  std::vector<double> ax, ay, alpha;
  void resize(std::size_t n, bool spin) {
    ax.assign(n, 0.0);
    ay.assign(n, 0.0);
    alpha.assign(spin ? n : 0, 0.0);
  }
};

// x put back into [0, L) after a step (a step moves a disk far less than L).
// Written once: the engine's wrap pass and an integrator's fused pass
// (Integrator::correct_wrap_predict) must give the same bits.
[[gnu::always_inline]] inline double into_box(double x, double L) {
  x += x < 0.0 ? L : 0.0;
  x -= x >= L ? L : 0.0;
  return x;
}

}  // namespace granflow::sim
