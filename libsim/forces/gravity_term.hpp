#pragma once
// Gravity along the slope: g sin(theta) down it (x), g cos(theta) into it (-y),
// with g = 1. A term like the contacts, so a scene without gravity has none and
// the free-flight schedule reads the constant acceleration of a free disk here.
#include <algorithm>
#include <cmath>

#include "libsim/forces/force_term.hpp"

namespace granflow::sim {

class GravityTerm final : public ForceTerm {
 public:
  explicit GravityTerm(double sin_theta) : g_x_(sin_theta), g_y_(-std::sqrt(1.0 - sin_theta * sin_theta)) {}
  double g_x() const { return g_x_; }
  double g_y() const { return g_y_; }

  std::string name() const override { return "gravity"; }
  // The sums of a step start from gravity: the engine sets the accelerations
  // to it in one pass instead of zeroing them and adding it.
  void assign(Accel& a) const {
    std::fill(a.ax.begin(), a.ax.end(), g_x_);
    std::fill(a.ay.begin(), a.ay.end(), g_y_);
  }
  void add(const State& s, Accel& a, std::int64_t) override {
    for (std::size_t i = 0, n = s.size(); i < n; ++i) {
      a.ax[i] += g_x_;
      a.ay[i] += g_y_;
    }
  }
  void add_on(const State&, Accel& a, std::int64_t, const ActiveDisks& active) override {
    active.disks.for_each([&](std::size_t i) {
      a.ax[i] += g_x_;
      a.ay[i] += g_y_;
    });
  }
  const ContactStats& stats() const override { return stats_; }  // no contacts
  void reset_stats() override {}
  void save_history() override {}
  void restore_history() override {}
  void collect_arrays(std::vector<NamedArray>&, const std::string&) override {}
  void set_stats(const ContactStats&) override {}

 private:
  double g_x_, g_y_;
  ContactStats stats_;
};

}  // namespace granflow::sim
