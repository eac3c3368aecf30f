#pragma once
#include "libsim/integrate/integrator.hpp"

namespace granflow::sim {

class Gear3 final : public Integrator {
 public:
  std::string_view name() const override { return "gear3"; }
  int nominal_order() const override { return 3; }
  GRANFLOW_INTEGRATOR_OVERRIDES;
  bool fuses_steps() const override { return true; }
  void correct_wrap_predict(double dt, double L, double* x_corrected) override;

 private:
  std::vector<std::vector<double>> a_, j_;  // per channel: acceleration and its rate
  // Each channel's arrays, for the loops (kept from bind(), which rebinds after a restore).
  struct Arrays {
    double *q, *v, *a, *j;
    const double* a_new;
  };
  std::vector<Arrays> arrays_;
  template <std::size_t NC>
  void predict_listed(double dt, const DiskRange& disks);
  template <std::size_t NC>
  void correct_listed(double dt, const DiskRange& disks);
};

}  // namespace granflow::sim
