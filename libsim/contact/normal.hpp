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

// As written: spring plus dashpot. Near the end of a contact the dashpot can
// outweigh the spring and F_n turns attractive; the paper keeps that.
struct NormalPaper {
  static constexpr std::string_view name = "paper";
  static constexpr std::string_view help = "F_n as written, may pull";
  template <class T>
  [[gnu::always_inline]] static T force(const Coefficients& c, T overlap, T v_n) {
    return -c.k_n * overlap + c.eta_n * v_n;  // FLOPS: 3
  }
};

// The same, clamped so the contact never pulls (F_n <= 0).
struct NormalRepulsive {
  static constexpr std::string_view name = "repulsive";
  static constexpr std::string_view help = "F_n clamped to push only";
  using Linear = NormalPaper;  // the clamp acts only where the contact ends
  template <class T>
  [[gnu::always_inline]] static T force(const Coefficients& c, T overlap, T v_n) {
    return min_of(-c.k_n * overlap + c.eta_n * v_n, 0.0);
  }
};

// model.normal: the first is the default.
using NormalLaws = LawList<NormalPaper, NormalRepulsive>;

}  // namespace granflow::sim::contact
