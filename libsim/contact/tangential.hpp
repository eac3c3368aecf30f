#pragma once
// The tangential sub-models: h_t = k_t u_t + eta_t v_t, F_t = min(|h_t|, mu|F_n|) sign(h_t)
// (the paper's eqs. 3-4). u_t is the per-contact history; it is advanced here
// by the rectangle rule, u_t += v_t dt, with v_t taken where the forces are
// evaluated (the predicted state of gear3, the half-step velocity of Verlet).
// A contact is born with u_t = 0 and its first step adds v_t dt, so u_t is the
// integral of v_t from the step of touch-down (docs/model.md). A new law is a
// struct here and a row of TangentialLaws (contact/law_list.hpp). The forces
// are written over a number type T, as the normal ones (contact/normal.hpp).
#include <cmath>
#include <string_view>

#include "libsim/core/lanes.hpp"

#include "libsim/contact/coefficients.hpp"
#include "libsim/contact/law_list.hpp"

namespace granflow::sim::contact {

// No friction: no history, no torque; the kernels compile this branch away.
// Not a choice of model.tangential: effects.friction = off selects it.
struct TangentialNone {
  static constexpr std::string_view name = "none";
  static constexpr bool kFriction = false;
};

// The step both laws below share: u_t advanced by v_t dt and the trial force
// h_t = k_t u_t + eta_t v_t at the advanced u_t. v_t comes in parts, v_t =
// cross inv_r - w (cross = r_ij x dv, inv_r = 1 / |r_ij|, w the disks' spin
// at the contact), and h_t is written k_t u_t(before) + (k_t dt + eta_t) v_t
// with ((k_t dt + eta_t) cross) inv_r formed beside the division: one product
// and one sum follow it on the contact's chain (normal.hpp), not four.
template <class T>
struct TangentialTrial {
  T h_t, v_t;
};
template <class T>
[[gnu::always_inline]] inline TangentialTrial<T> tangential_trial(const Coefficients& c, T cross, T inv_r, T w, T& u_t,
                                                                  double dt) {
  const double c1 = c.k_t * dt + c.eta_t;
  const T h_t = (c1 * cross) * inv_r + (c.k_t * u_t - c1 * w);
  const T v_t = cross * inv_r - w;
  u_t = u_t + v_t * dt;
  return {h_t, v_t};
}

// Each law's force is given the cap mu |F_n| and v_t in its parts; the
// four-argument form (F_n, v_t) is the same law for a caller holding v_t
// (inv_r = 1, w = 0: cross inv_r - w is v_t to the bit).

// As written: u_t keeps growing while the contact slides.
struct TangentialPaper {
  static constexpr std::string_view name = "paper";
  static constexpr std::string_view help = "u_t as written";
  static constexpr bool kFriction = true;
  static constexpr bool kNeedsStiffness = false;
  template <class T>
  [[gnu::always_inline]] static T force(const Coefficients& c, T cap, T cross, T inv_r, T w, T& u_t, double dt) {
    using std::abs, std::copysign;
    const T h_t = tangential_trial(c, cross, inv_r, w, u_t, dt).h_t;
    return pick(abs(h_t) <= cap, h_t, copysign(cap, h_t));
  }
  template <class T>
  [[gnu::always_inline]] static T force(const Coefficients& c, T F_n, T v_t, T& u_t, double dt) {
    using std::abs;
    return force(c, c.mu * abs(F_n), v_t, T(1.0), T(0.0), u_t, dt);
  }
};

// Luding's and LAMMPS's rule: when |h_t| exceeds mu|F_n|, u_t is reset so that
// |h_t| = mu|F_n| exactly.
struct TangentialCapped {
  static constexpr std::string_view name = "capped";
  static constexpr std::string_view help = "u_t reset to the Coulomb cap, as LAMMPS";
  static constexpr bool kFriction = true;
  static constexpr bool kNeedsStiffness = true;  // the reset divides by k_t: the scene refuses k_t = 0
  using Linear = TangentialPaper;                // a sticking contact never reaches the cap
  template <class T>
  [[gnu::always_inline]] static T force(const Coefficients& c, T cap, T cross, T inv_r, T w, T& u_t, double dt) {
    using std::abs, std::copysign;
    const auto [h_t, v_t] = tangential_trial(c, cross, inv_r, w, u_t, dt);
    const auto sticks = abs(h_t) <= cap;
    const T F_t = pick(sticks, h_t, copysign(cap, h_t));
    u_t = pick(sticks, u_t, (F_t - c.eta_t * v_t) / c.k_t);
    return F_t;
  }
  template <class T>
  [[gnu::always_inline]] static T force(const Coefficients& c, T F_n, T v_t, T& u_t, double dt) {
    using std::abs;
    return force(c, c.mu * abs(F_n), v_t, T(1.0), T(0.0), u_t, dt);
  }
};

// model.tangential (with effects.friction on): the first is the default.
using TangentialLaws = LawList<TangentialPaper, TangentialCapped>;

}  // namespace granflow::sim::contact
