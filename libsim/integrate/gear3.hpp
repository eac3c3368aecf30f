#pragma once
#include "libsim/integrate/integrator.hpp"

namespace granflow::sim {

class Gear3 final : public Integrator {
 public:
  std::string_view name() const override { return "gear3"; }
  int nominal_order() const override { return 3; }
  GRANFLOW_INTEGRATOR_OVERRIDES;

 private:
  std::vector<std::vector<double>> a_, j_;  // per channel: acceleration and its rate
};

}  // namespace granflow::sim
