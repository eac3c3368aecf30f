#pragma once
// The normal sub-models. F_n is the force on i along n = r_ij/|r_ij| (n points
// from i to j), so a repulsive force is negative. docs/model.md, "Particles and
// contacts"; the paper's eq. (2). A new law is a struct here and a row of
// NormalLaws (contact/law_list.hpp says what the struct gives). Each force is
// written over a number type T: double, or Lanes8 for eight contacts at once
// (core/lanes.hpp), the same operations in both.
#include <algorithm>
#include <string_view>

#include "libsim/core/lanes.hpp"

#include "libsim/contact/coefficients.hpp"
#include "libsim/contact/law_list.hpp"

namespace granflow::sim::contact {

// Each force is given v_n = (r_ij . dv) / |r_ij| in two parts, dot = r_ij . dv
// and inv_r = 1 / |r_ij|: (eta_n dot) inv_r is formed while the square root
// and the division run, so that one product and one sum follow the division
// on the contact's chain of dependent operations (F_n, then the Coulomb cap
// and F_t, then the step's corrector), not three products and two sums. The
// three-argument form is the same law at a given v_n (inv_r = 1: the bits of
// -k_n overlap + eta_n v_n).

// As written: spring plus dashpot. Near the end of a contact the dashpot can
// outweigh the spring and F_n turns attractive; the paper keeps that.
struct NormalPaper {
  static constexpr std::string_view name = "paper";
  static constexpr std::string_view help = "F_n as written, may pull";
  template <class T>
  [[gnu::always_inline]] static T force(const Coefficients& c, T overlap, T dot, T inv_r) {
    return -c.k_n * overlap + (c.eta_n * dot) * inv_r;  // FLOPS: 4
  }
  template <class T>
  [[gnu::always_inline]] static T force(const Coefficients& c, T overlap, T v_n) {
    return force(c, overlap, v_n, T(1.0));
  }
};

// The same, clamped so the contact never pulls (F_n <= 0).
struct NormalRepulsive {
  static constexpr std::string_view name = "repulsive";
  static constexpr std::string_view help = "F_n clamped to push only";
  using Linear = NormalPaper;  // the clamp acts only where the contact ends
  template <class T>
  [[gnu::always_inline]] static T force(const Coefficients& c, T overlap, T dot, T inv_r) {
    return min_of(NormalPaper::force(c, overlap, dot, inv_r), 0.0);
  }
  template <class T>
  [[gnu::always_inline]] static T force(const Coefficients& c, T overlap, T v_n) {
    return force(c, overlap, v_n, T(1.0));
  }
};

// model.normal: the first is the default.
using NormalLaws = LawList<NormalPaper, NormalRepulsive>;

}  // namespace granflow::sim::contact
