#include <array>

#include "libsim/integrate/gear3.hpp"
#include "libsim/integrate/gear6.hpp"
#include "libsim/integrate/velocity_verlet.hpp"

namespace granflow::sim {

namespace {
template <class T>
std::unique_ptr<Integrator> make() {
  return std::make_unique<T>();
}
// One line per integrator.
const std::array kIntegrators{
    IntegratorEntry{"gear3", "4-value Gear predictor-corrector, the paper's (default)", &make<Gear3>},
    IntegratorEntry{"gear6", "6-value Gear predictor-corrector, c0 = 3/16 (velocity-dependent forces)", &make<Gear6>},
    IntegratorEntry{"verlet", "velocity Verlet (kick-drift-kick, as LAMMPS)", &make<VelocityVerlet>},
};
}  // namespace

std::span<const IntegratorEntry> integrators() { return kIntegrators; }

std::unique_ptr<Integrator> make_integrator(std::string_view name) {
  for (const auto& e : kIntegrators)
    if (e.name == name) return e.make();
  return nullptr;
}

}  // namespace granflow::sim

namespace granflow::sim {

void Integrator::advance_free(std::size_t i, std::int64_t k, double dt, std::span<const double> g) {
  const double tau = static_cast<double>(k) * dt;
  for (std::size_t c = 0; c < channels_.size(); ++c) parabola(channels_[c].q[i], channels_[c].v[i], g[c], tau);
}

}  // namespace granflow::sim
