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

// What a contact does to disk i; disk j (if it moves) gets -f and the same
// torque. T: double, or Lanes8 for eight contacts at once.
template <class T>
struct ContactForceOf {
  T fx{0.0};
  T fy{0.0};
  T torque{0.0};  // (d/2) F_t, on i and on j alike
  T F_n{0.0};
  T F_t{0.0};
  T overlap{0.0};  // d - |r_ij|
};
using ContactForce = ContactForceOf<double>;

// One contact, docs/model.md: rx, ry = r_j - r_i with r2 = |r_ij|^2 < d^2;
// dvx, dvy = v_j - v_i; omega_sum = omega_i + omega_j. u_t is this contact's
// history (ignored by a frictionless law). Written over the number type T
// (double, or Lanes8: the same operations lane by lane, so the same bits).
// Always inlined: the whole step of two disks (run/active_step.hpp) had GCC
// call it, and inlined fig2 ran 3% faster (its other callers inline it anyway).
template <class L, class T>
[[gnu::always_inline]] inline ContactForceOf<T> evaluate(const L& law, T rx, T ry, T r2, T dvx, T dvy, [[maybe_unused]] T omega_sum,
                                  [[maybe_unused]] T& u_t) {
  using std::sqrt, std::abs;
  ContactForceOf<T> f;
  const T r = sqrt(r2);  // the one sqrt, paid only by touching pairs
  const T inv_r = 1.0 / r;
  const T nx = rx * inv_r, ny = ry * inv_r;
  // v_n and v_t go to the laws as r_ij . dv and r_ij x dv beside 1 / |r_ij|
  // (normal.hpp, tangential.hpp): those products then leave the contact's
  // chain, and a contact's force is 22% quicker from r_ij to F (fig2 5% over
  // ten seeds, docs/performance.md). The rounding differs from dv . n and
  // dv . t (new bits for every run with contacts), the law does not.
  const T dot = dvx * rx + dvy * ry;
  f.overlap = kDiameter - r;
  f.F_n = L::normal_model::force(law.c, f.overlap, dot, inv_r);
  f.fx = f.F_n * nx;
  f.fy = f.F_n * ny;
  if constexpr (L::tangential_model::kFriction) {
    const T tx = -ny, ty = nx;            // t = (-n_y, n_x)
    const T cross = dvy * rx - dvx * ry;  // r_ij x dv: v_t = dv . t = cross / |r_ij| (less the spin)
    T w{0.0};  // the disks' spin at the contact, taken off v_t
    if constexpr (L::kSpin) w = kRadius * omega_sum;
    const T cap = law.c.mu * abs(f.F_n);
    f.F_t = L::tangential_model::force(law.c, cap, cross, inv_r, w, u_t, law.dt);
    f.fx = f.fx + f.F_t * tx;
    f.fy = f.fy + f.F_t * ty;
    f.torque = kRadius * f.F_t;
  }
  return f;
}

}  // namespace granflow::sim::contact
