#include "libsim/run/compose.hpp"

#include <type_traits>
#include <variant>

#include "libsim/contact/law.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/forces/base_term.hpp"
#include "libsim/forces/gravity_term.hpp"
#include "libsim/forces/pair_term.hpp"

namespace granflow::sim {

namespace {

using NormalChoice = std::variant<contact::NormalPaper, contact::NormalRepulsive>;
using TangentialChoice = std::variant<contact::TangentialNone, contact::TangentialPaper, contact::TangentialCapped>;
using SpinChoice = std::variant<std::false_type, std::true_type>;

NormalChoice normal_of(const Scene& s) {
  if (s.normal == NormalModel::repulsive) return contact::NormalRepulsive{};
  return contact::NormalPaper{};
}
TangentialChoice tangential_of(const Scene& s) {
  if (!s.effects.friction) return contact::TangentialNone{};
  if (s.tangential == TangentialModel::capped) return contact::TangentialCapped{};
  return contact::TangentialPaper{};
}
SpinChoice spin_of(const Scene& s) {
  if (s.effects.spin_active()) return std::true_type{};
  return std::false_type{};
}

}  // namespace

Composition compose(const Scene& scene) {
  Composition out;
  out.integrator = make_integrator(scene.integrator);
  if (!out.integrator) throw InputError("model.integrator = '" + scene.integrator + "': unknown integrator");
  const std::size_t n = static_cast<std::size_t>(scene.n);
  if (scene.effects.gravity) {  // first: the sums of the contact forces start from it
    auto g = std::make_unique<GravityTerm>(scene.sin_theta);
    out.gravity = g.get();
    out.terms.push_back(std::move(g));
  }
  std::visit(
      [&](auto normal, auto tangential, auto spin) {
        using L = contact::Law<decltype(normal), decltype(tangential), decltype(spin)::value>;
        const L law{scene.coefficients, scene.dt};
        out.law_name = L::name();
        if (scene.effects.base) {
          out.terms.push_back(std::make_unique<BaseTerm<L>>(law, scene.base(), n));
          out.base = out.terms.back().get();
        }
        if (scene.effects.pairs && n > 1) {
          auto p = std::make_unique<PairTerm<L>>(law, scene.L(), scene.skin);
          out.pair_list = &p->list();
          out.pairs = p.get();
          out.terms.push_back(std::move(p));
        }
      },
      normal_of(scene), tangential_of(scene), spin_of(scene));
  return out;
}

}  // namespace granflow::sim
