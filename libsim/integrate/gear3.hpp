#pragma once
#include "libsim/integrate/integrator.hpp"

namespace granflow::sim {

class Gear3 final : public Integrator {
 public:
  std::string_view name() const override { return "gear3"; }
  int nominal_order() const override { return 3; }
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
  std::vector<std::vector<double>> a_, j_;  // per channel: acceleration and its rate
};

}  // namespace granflow::sim
