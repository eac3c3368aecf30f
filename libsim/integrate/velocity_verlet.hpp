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
  void bind(std::span<const Channel> channels, std::size_t n) override;
  void start() override;
  void predict(double dt) override;
  void correct(double dt) override;
  void predict(double dt, const DiskRange& disks) override;
  void correct(double dt, const DiskRange& disks) override;
  bool in_free_flight(std::size_t i, std::span<const double> g, double dt) const override;
  void enter_free_flight(std::size_t i) override;
  std::vector<std::pair<std::string, std::vector<double>*>> own_arrays() override;

 private:
  std::vector<std::vector<double>> a_;  // acceleration of the previous step
};

}  // namespace granflow::sim
