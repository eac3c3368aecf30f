#pragma once
// Contacts of moving disks with the glued disks of the rough base, found by
// index arithmetic (RoughBase). Only the moving disk feels the force; the glued
// disk has zero velocity and spin.
#include <algorithm>
#include <cmath>
#include <vector>

#include "libsim/base/rough_base.hpp"
#include "libsim/contact/law.hpp"
#include "libsim/forces/force_term.hpp"

namespace granflow::sim {

template <class Law>
class BaseTerm final : public ForceTerm {
 public:
  BaseTerm(const Law& law, const RoughBase& base, std::size_t n) : law_(law), base_(base) {
    if constexpr (Law::kHistory) {
      key_.assign(2 * n, -1);
      u_t_.assign(2 * n, 0.0);
      last_.assign(2 * n, -2);
    }
  }
  std::string name() const override { return "base(" + Law::name() + ")"; }
  const ContactStats& stats() const override { return stats_; }
  void reset_stats() override { stats_.reset(); }
  void save_history() override { saved_ = {key_, u_t_, last_}; }
  void restore_history() override {
    key_ = saved_.key;
    u_t_ = saved_.u_t;
    last_ = saved_.last;
  }
  void set_stats(const ContactStats& s) override { stats_ = s; }
  void collect_arrays(std::vector<NamedArray>& out, const std::string& prefix) override {
    if constexpr (Law::kHistory) {  // two slots per disk
      out.push_back({prefix + "key", &key_});
      out.push_back({prefix + "u_t", &u_t_});
      out.push_back({prefix + "last_touch", &last_});
    }
  }

  // Most disks are in flight: the height test stays in the loop (one compare
  // per disk), the contact work is done only below the bumps' tops.
  void add(const State& s, Accel& a, std::int64_t step) override {
    const double* __restrict y = s.y.data();
    for (std::size_t i = 0, n = s.size(); i < n; ++i)
      if (y[i] < RoughBase::reach()) add_one(s, a, step, i, nullptr);
  }
  void add_on(const State& s, Accel& a, std::int64_t step, const ActiveDisks& active) override {
    active.disks.for_each([&](std::size_t i) {
      if (s.y[i] < RoughBase::reach()) add_one_called(s, a, step, i, active.touched);
    });
  }

 private:
  // Inlined into the all-disk loop (a dense flow calls it for most disks every
  // step: 10% fewer instructions there), called from the index loop (inlined
  // there, it made fig4 with jumps 5 to 10% slower).
  [[gnu::noinline]] void add_one_called(const State& s, Accel& a, std::int64_t step, std::size_t i,
                                        std::uint8_t* touched_mark) {
    add_one(s, a, step, i, touched_mark);
  }
  [[gnu::always_inline]] void add_one(const State& s, Accel& a, [[maybe_unused]] std::int64_t step, std::size_t i, std::uint8_t* touched_mark) {
    const double yi = s.y[i];
    const double spacing = spacing_;
    const double xi = s.x[i];
    // floor(x / s) by a product: off by one only where x sits on a glued
    // disk's centre to round-off, and then the candidates k0, k0 + 1 still
    // hold it and the other is s = (1 + 2 epsilon) d away: the same contacts
    // either way (the dense flow steps about 8% faster without the division).
    // The distances take the floor as a double (exact: |k0| < 2^53), so that
    // the chain from the predicted x to the force has no integer round trip;
    // the integer is for the history's key alone, off that chain. Same bits:
    // double(k0 + c) is k0d + c exactly.
    const double k0d = std::floor(xi * inv_spacing_);
    [[maybe_unused]] const std::int64_t k0 = static_cast<std::int64_t>(k0d);
    // Below the bumps' tops most disks still touch neither glued disk (a
    // dense flow hops over them): both distances first, and such a disk
    // costs only them and the history's reset.
    const double ry = -yi;
    double rxs[2], r2s[2];
    for (int c = 0; c < 2; ++c) {
      rxs[c] = (k0d + static_cast<double>(c)) * spacing - xi;  // r_ij = r_glued - r_i
      r2s[c] = rxs[c] * rxs[c] + ry * ry;
    }
    if (!(r2s[0] < kDiameter * kDiameter) && !(r2s[1] < kDiameter * kDiameter)) {
      if constexpr (Law::kHistory) key_[2 * i] = key_[2 * i + 1] = -1;
      return;  // nothing added: the sums stay as they are (x + 0 is x)
    }
    double fx = 0.0, fy = 0.0, torque = 0.0;
    [[maybe_unused]] double u_new[2] = {0.0, 0.0};
    [[maybe_unused]] bool touched[2] = {false, false};
    [[maybe_unused]] int keys[2] = {-1, -1};  // the glued disk of each touching candidate, folded
    bool any = false;
    for (int c = 0; c < 2; ++c) {
      const double rx = rxs[c], r2 = r2s[c];
      if (r2 >= kDiameter * kDiameter) continue;
      double u = 0.0;
      if constexpr (Law::kHistory) {
        const int key = keys[c] = base_.wrap(k0 + c);
        for (int slot = 0; slot < 2; ++slot)
          if (key_[2 * i + slot] == key && last_[2 * i + slot] == step - 1) u = u_t_[2 * i + slot];
      }
      double omega_sum = 0.0;
      if constexpr (Law::kSpin) omega_sum = s.omega[i];
      const contact::ContactForce f = contact::evaluate(law_, rx, ry, r2, -s.vx[i], -s.vy[i], omega_sum, u);
      fx += f.fx;
      fy += f.fy;
      torque += f.torque;
      any = true;
      ++stats_.contacts;
      stats_.max_overlap = std::max(stats_.max_overlap, f.overlap);
      if constexpr (Law::kHistory) {
        u_new[c] = u;
        touched[c] = true;
      }
    }
    if constexpr (Law::kHistory) {
      for (int c = 0; c < 2; ++c) {
        if (touched[c]) {
          key_[2 * i + c] = keys[c];
          u_t_[2 * i + c] = u_new[c];
          last_[2 * i + c] = step;
        } else {
          key_[2 * i + c] = -1;
        }
      }
    }
    if (any && touched_mark) touched_mark[i] = 1;
    a.ax[i] += fx / kMass;
    a.ay[i] += fy / kMass;
    if constexpr (Law::kSpin) a.alpha[i] += torque * kInvInertia;
  }

  Law law_;
  RoughBase base_;
  double spacing_ = base_.spacing();
  double inv_spacing_ = 1.0 / spacing_;
  ContactStats stats_;
  std::vector<std::int32_t> key_;   // glued disk of each of the two slots, -1 if none
  std::vector<double> u_t_;
  std::vector<std::int64_t> last_;  // step the slot's contact was last touched
  struct Saved {
    std::vector<std::int32_t> key;
    std::vector<double> u_t;
    std::vector<std::int64_t> last;
  } saved_;
};

}  // namespace granflow::sim
