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
  // The arrays of each channel side by side, for the index loops: a few disks
  // are stepped disk by disk, every channel of one disk in turn, so the loop's
  // set-up is paid once per call rather than once per channel.
  struct Arrays {
    double *q, *v, *a, *j;
    const double* a_new;
  };
  static constexpr std::size_t kMaxChannels = 3;  // x, y and the rotation angle
  Arrays arrays_[kMaxChannels] = {};
  template <std::size_t NC>
  void predict_listed(double dt, const DiskRange& disks);
  template <std::size_t NC>
  void correct_listed(double dt, const DiskRange& disks);
};

}  // namespace granflow::sim
