#pragma once
#include "libsim/integrate/integrator.hpp"

namespace granflow::sim {

namespace gear3 {
constexpr double c0 = 1.0 / 6.0, c1 = 5.0 / 6.0, c3 = 1.0 / 3.0;  // c2 = 1

// One disk's predictor and corrector on one channel: the one body every loop
// below calls, so a disk gets the same bits whichever loop steps it.
[[gnu::always_inline]] inline void predict_values(double& q, double& v, double& a, double j, double dt, double h2,
                                                  double h3) {  // Taylor (Pascal-triangle) predictor; FLOPS: 10
  q += dt * v + h2 * a + h3 * j;
  v += dt * a + h2 * j;
  a += dt * j;
}
[[gnu::always_inline]] inline void correct_values(double& q, double& v, double& a, double& j, double a_new, double kq,
                                                  double kv, double kj) {  // FLOPS: 7
  const double da = a_new - a;
  q += kq * da;
  v += kv * da;
  a = a_new;
  j += kj * da;
}
// The step's constants: the predictor's Taylor terms, the corrector's gains.
struct Steps {
  double dt, h2, h3, kq, kv, kj;
  explicit Steps(double dt_)
      : dt(dt_), h2(dt_ * dt_ / 2.0), h3(dt_ * dt_ * dt_ / 6.0), kq(c0 * dt_ * dt_ / 2.0), kv(c1 * dt_ / 2.0),
        kj(c3 * 3.0 / dt_) {}
};
}  // namespace gear3

class Gear3 final : public Integrator {
 public:
  std::string_view name() const override { return "gear3"; }
  int nominal_order() const override { return 3; }
  GRANFLOW_INTEGRATOR_OVERRIDES;
  bool fuses_steps() const override { return true; }
  void correct_wrap_predict(double dt, double L, double* x_corrected) override;

  // Each channel's arrays, for the loops (kept from bind(), which rebinds after a restore).
  struct Arrays {
    double *q, *v, *a, *j;
    const double* a_new;
  };
  std::span<const Arrays> arrays() const { return arrays_; }

 private:
  std::vector<std::vector<double>> a_, j_;  // per channel: acceleration and its rate
  std::vector<Arrays> arrays_;
  template <std::size_t NC>
  void predict_listed(double dt, const DiskRange& disks);
  template <std::size_t NC>
  void correct_listed(double dt, const DiskRange& disks);
};

}  // namespace granflow::sim
