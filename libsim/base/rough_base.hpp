#pragma once
// The rough slope: n_s glued disks at y = 0, x_k = k (1 + 2 eps) d, periodic
// with L = (1 + 2 eps) d n_s. Because the spacing exceeds d, a moving disk at x
// can touch only glued disks k0 = floor(x / s) and k0 + 1: index arithmetic, no
// search.
#include <cmath>
#include <cstdint>

#include "libsim/core/units.hpp"

namespace granflow::sim {

// Made from a scene (Scene::base()), whose n_s and epsilon hold the defaults.
struct RoughBase {
  int n_s;
  double epsilon;

  double spacing() const { return (1.0 + 2.0 * epsilon) * kDiameter; }
  double length() const { return spacing() * n_s; }
  // The glued disk left of x (unwrapped index: may be -1 or n_s for x just outside [0, L)).
  std::int64_t left_of(double x) const { return static_cast<std::int64_t>(std::floor(x / spacing())); }
  // Glued index k folded into 0 .. n_s-1: the identity of a base contact.
  int wrap(std::int64_t k) const {
    if (k >= 0 && k < n_s) return static_cast<int>(k);  // the usual case, without a division per contact
    if (k == -1 || k == n_s) return k < 0 ? n_s - 1 : 0;
    const std::int64_t m = k % n_s;
    return static_cast<int>(m < 0 ? m + n_s : m);
  }
  // Above this height a disk touches no glued disk (their centres are at y = 0).
  static constexpr double reach() { return kDiameter; }
};

}  // namespace granflow::sim
