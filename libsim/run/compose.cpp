#include "libsim/run/compose.hpp"

#include <type_traits>

#include "libsim/contact/law.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/forces/base_term.hpp"
#include "libsim/forces/gravity_term.hpp"
#include "libsim/forces/pair_term.hpp"
#include "libsim/integrate/gear3.hpp"
#include "libsim/run/active_step.hpp"

namespace granflow::sim {

namespace {

// f(law) with the scene's contact law: normal x tangential x spin, each read
// off its list (contact/law_list.hpp), so a new law is instantiated here with
// no edit. Without friction the tangential law is TangentialNone (no history).
template <class F>
void with_law(const Scene& s, F&& f) {
  contact::NormalLaws::visit(s.normal.index, [&](auto normal) {
    auto with_tangential = [&](auto tangential) {
      using N = decltype(normal);
      using T = decltype(tangential);
      if (s.effects.spin_active()) f(contact::Law<N, T, true>{s.coefficients, s.dt});
      else f(contact::Law<N, T, false>{s.coefficients, s.dt});
    };
    if (!s.effects.friction) with_tangential(contact::TangentialNone{});
    else contact::TangentialLaws::visit(s.tangential.index, with_tangential);
  });
}

}  // namespace

Composition::Composition() = default;
Composition::Composition(Composition&&) noexcept = default;
Composition& Composition::operator=(Composition&&) noexcept = default;
Composition::~Composition() = default;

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
  with_law(scene, [&](const auto& law) {
    using L = std::decay_t<decltype(law)>;
    out.law_name = L::name();
    BaseTerm<L>* base = nullptr;
    PairTerm<L>* pairs = nullptr;
    if (scene.effects.base) {
      auto b = std::make_unique<BaseTerm<L>>(law, scene.base(), n);
      out.base = base = b.get();
      out.terms.push_back(std::move(b));
    }
    if (scene.effects.pairs && n > 1) {
      auto p = std::make_unique<PairTerm<L>>(law, scene.L(), scene.skin);
      out.pair_list = &p->list();
      out.pairs = pairs = p.get();
      out.terms.push_back(std::move(p));
    }
    // The few-disk step is composed from these very terms and gear3's own
    // per-disk functions; other integrators step through the passes.
    if (const auto* gear = dynamic_cast<const Gear3*>(out.integrator.get()))
      out.active_step = std::make_unique<Gear3ActiveStep<L>>(*gear, base, pairs, scene.dt, n);
  });
  return out;
}

}  // namespace granflow::sim
