#pragma once
// The one place that turns a scene's choices into types: the contact law
// (normal x tangential x spin) becomes a template argument of the base and
// pair terms, chosen once here, never per contact. A term the scene does not
// call for is not built at all (no pair search without pairs).
#include <memory>
#include <string>
#include <vector>

#include "libsim/forces/force_term.hpp"
#include "libsim/integrate/integrator.hpp"
#include "libsim/scene/scene.hpp"

namespace granflow::sim {

class ActiveStep;
class GravityTerm;
class PairList;

struct Composition {
  std::vector<std::unique_ptr<ForceTerm>> terms;
  GravityTerm* gravity = nullptr;  // null without gravity; also the free acceleration of a disk in flight
  ForceTerm* base = nullptr;   // null without the base effect
  ForceTerm* pairs = nullptr;  // null without pair contacts
  PairList* pair_list = nullptr;
  std::unique_ptr<Integrator> integrator;
  std::string law_name;        // e.g. "normal=paper,tangential=paper,spin"
  // The step of one or two active disks taken whole (gear3; else null).
  std::unique_ptr<ActiveStep> active_step;
  Composition();
  Composition(Composition&&) noexcept;
  Composition& operator=(Composition&&) noexcept;
  ~Composition();
};

Composition compose(const Scene& scene);

}  // namespace granflow::sim
