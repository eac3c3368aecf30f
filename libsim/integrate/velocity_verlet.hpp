#pragma once
#include "libsim/integrate/integrator.hpp"

namespace granflow::sim {

// Velocity Verlet in the kick-drift-kick form LAMMPS uses: forces are evaluated
// at the new positions with the half-step velocity, which is the velocity the
// velocity-dependent (dashpot) terms see.
class VelocityVerlet final : public Integrator {
 public:
  std::string_view name() const override { return "verlet"; }
  int nominal_order() const override { return 2; }
  GRANFLOW_INTEGRATOR_OVERRIDES;
  bool fuses_steps() const override { return true; }
  void correct_wrap_predict(double dt, double L, double* x_corrected) override;

 private:
  std::vector<std::vector<double>> a_;  // acceleration of the previous step
};

}  // namespace granflow::sim
