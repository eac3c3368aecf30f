#pragma once
// A contact law composed from its parts, and the one evaluation of a contact
// that the base kernel and the pair kernel both call.
#include <cmath>
#include <string>

#include "libsim/contact/coefficients.hpp"
#include "libsim/contact/normal.hpp"
#include "libsim/contact/tangential.hpp"
#include "libsim/core/units.hpp"

namespace granflow::sim::contact {

template <class Normal, class Tangential, bool Spin>
struct Law {
  using normal_model = Normal;
  using tangential_model = Tangential;
  static constexpr bool kHistory = Tangential::kFriction;
  // Without friction nothing can torque a disk, so spin is dropped with it.
  static constexpr bool kSpin = Spin && Tangential::kFriction;

  Coefficients c;
  double dt;  // the scene's step, for u_t += v_t dt: compose() passes it (the one default is Scene::dt)

  static std::string name() {
    std::string s = "normal=" + std::string(Normal::name) + ",tangential=" + std::string(Tangential::name);
    s += kSpin ? ",spin" : ",no-spin";
    return s;
  }
};

// What a contact does to disk i; disk j (if it moves) gets -f and the same torque.
struct ContactForce {
  double fx = 0.0;
  double fy = 0.0;
  double torque = 0.0;  // (d/2) F_t, on i and on j alike
  double F_n = 0.0;
  double F_t = 0.0;
  double overlap = 0.0;  // d - |r_ij|
};

// One contact, docs/model.md: rx, ry = r_j - r_i with r2 = |r_ij|^2 < d^2;
// dvx, dvy = v_j - v_i; omega_sum = omega_i + omega_j. u_t is this contact's
// history (ignored by a frictionless law).
template <class L>
inline ContactForce evaluate(const L& law, double rx, double ry, double r2, double dvx, double dvy,
                             [[maybe_unused]] double omega_sum, [[maybe_unused]] double& u_t) {
  ContactForce f;
  const double r = std::sqrt(r2);  // the one sqrt, paid only by touching pairs
  const double inv_r = 1.0 / r;
  const double nx = rx * inv_r, ny = ry * inv_r;
  const double v_n = dvx * nx + dvy * ny;
  f.overlap = kDiameter - r;
  f.F_n = L::normal_model::force(law.c, f.overlap, v_n);
  f.fx = f.F_n * nx;
  f.fy = f.F_n * ny;
  if constexpr (L::tangential_model::kFriction) {
    const double tx = -ny, ty = nx;  // t = (-n_y, n_x)
    double v_t = dvx * tx + dvy * ty;
    if constexpr (L::kSpin) v_t -= kRadius * omega_sum;
    f.F_t = L::tangential_model::force(law.c, f.F_n, v_t, u_t, law.dt);
    f.fx += f.F_t * tx;
    f.fy += f.F_t * ty;
    f.torque = kRadius * f.F_t;
  }
  return f;
}

}  // namespace granflow::sim::contact
