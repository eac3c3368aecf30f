#pragma once
#include "libsim/integrate/integrator.hpp"

namespace granflow::sim {

// The 6-value Gear predictor-corrector for second-order equations (q and its
// first five time derivatives); see gear6.cpp for the coefficients and why c0 = 3/16.
class Gear6 final : public Integrator {
 public:
  // c0 = 3/16 (velocity-dependent forces, the registry's gear6); 3/20 is the
  // position-only value, kept for the tests that compare the two.
  static constexpr double kC0Velocity = 3.0 / 16.0, kC0Position = 3.0 / 20.0;
  explicit Gear6(double c0 = kC0Velocity) : c0_(c0) {}
  std::string_view name() const override { return "gear6"; }
  int nominal_order() const override { return 5; }
  GRANFLOW_INTEGRATOR_OVERRIDES;
  bool fuses_steps() const override { return true; }
  void correct_wrap_predict(double dt, double L, double* x_corrected) override;

 private:
  double c0_;
  // Per channel: acceleration and its first three time derivatives.
  std::vector<std::vector<double>> a_, b_, c_, e_;
};

}  // namespace granflow::sim
