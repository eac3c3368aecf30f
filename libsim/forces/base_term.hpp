#pragma once
// Contacts of moving disks with the glued disks of the rough base, found by
// index arithmetic (RoughBase). Only the moving disk feels the force; the glued
// disk has zero velocity and spin.
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <vector>

#include "libsim/base/rough_base.hpp"
#include "libsim/core/lanes.hpp"
#include "libsim/contact/law.hpp"
#include "libsim/forces/force_term.hpp"

namespace granflow::sim {

template <class Law>
class BaseTerm final : public ForceTerm {
 public:
  BaseTerm(const Law& law, const RoughBase& base, std::size_t n)
      : law_(law), base_(base), k0_seen_(n, std::numeric_limits<double>::quiet_NaN()) {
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

  // Every disk: eight at a time where the CPU has the lanes (a dense flow,
  // stepped whole, has most of its disks below the bumps' tops, and one at a
  // time its base contacts were half of its time), else one by one. Most
  // disks of a dilute flow are in flight: one height test per eight disks
  // (per disk one by one), the contact work only below the bumps' tops.
  void add(const State& s, Accel& a, std::int64_t step) override {
    const double* __restrict y = s.y.data();
    std::size_t i = 0;
    const std::size_t n = s.size();
#if GRANFLOW_LANES8
    // A block costs about what six disks one by one do (a dense flow of 30
    // disks ran as fast with 3 blocks and 6 disks as with 4 blocks): a short
    // last block is left to the scalar loop.
    if (lanes_) {
      for (; i + 8 <= n; i += 8) add_eight(s, a, step, i, 8);
      if (n - i >= 6) {
        add_eight(s, a, step, i, n - i);
        i = n;
      }
    }
#endif
    for (; i < n; ++i)
      if (y[i] < RoughBase::reach()) add_one(s, a, step, i, nullptr);
  }
  // For tests: the all-disk loop one disk at a time even where the lanes are
  // (the two give the same bits; a test compares them).
  void use_lanes(bool on) { lanes_ = on; }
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
  [[gnu::always_inline]] void add_one(const State& s, Accel& a, std::int64_t step, std::size_t i, std::uint8_t* touched_mark) {
    double omega_i = 0.0;
    if constexpr (Law::kSpin) omega_i = s.omega[i];
    double fx, fy, torque;
    if (!contact_of(s.x[i], s.y[i], s.vx[i], s.vy[i], omega_i, step, i, fx, fy, torque)) return;
    if (touched_mark) touched_mark[i] = 1;
    a.ax[i] += fx / kMass;
    a.ay[i] += fy / kMass;
    if constexpr (Law::kSpin) a.alpha[i] += torque * kInvInertia;
  }

 public:
  // Disk i's contacts with the base at (xi, yi), velocity (vxi, vyi), spin
  // omega_i: false if it touches no glued disk (its history reset), else
  // the sums of their forces and torques, and their histories kept. The one
  // body of every loop of this term, and of a listed disk's step taken whole
  // (run/active_step.hpp), so a disk gets the same bits from either.
  [[gnu::always_inline]] bool contact_of(double xi, double yi, double vxi, double vyi,
                                         [[maybe_unused]] double omega_i, [[maybe_unused]] std::int64_t step,
                                         std::size_t i, double& fx_sum, double& fy_sum, double& torque_sum) {
    const double spacing = spacing_;
    // floor(x / s) by a product: off by one only where x sits on a glued
    // disk's centre to round-off, and then the candidates k0, k0 + 1 still
    // hold it and the other is s = (1 + 2 epsilon) d away: the same contacts
    // either way (the dense flow steps about 8% faster without the division).
    // The distances take the floor as a double (exact: |k0| < 2^53), so that
    // the chain from the predicted x to the force has no integer round trip;
    // the integer is for the history's key alone, off that chain. Same bits:
    // double(k0 + c) is k0d + c exactly.
    //
    // The floor is kept per disk (a disk stays over the same two glued disks
    // for thousands of steps) and taken from there where it is unchanged: the
    // distances then wait on the predicted x alone, not on the product and the
    // floor, and the test is a branch the CPU predicts. The same value either way.
    double k0d = k0_seen_[i];
    if (const double k0_now = std::floor(xi * inv_spacing_); k0_now != k0d) [[unlikely]] {
      k0d = k0_now;
      k0_seen_[i] = k0_now;
    }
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
      return false;  // nothing added: the sums stay as they are (x + 0 is x)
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
      const contact::ContactForce f = contact::evaluate(law_, rx, ry, r2, -vxi, -vyi, omega_i, u);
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
    fx_sum = fx;
    fy_sum = fy;
    torque_sum = torque;
    return any;
  }

 private:

#if GRANFLOW_LANES8
  // add_one for the `disks` disks from i (eight, or six or seven at the end;
  // a block with at most kFewBelow of them below the bumps' tops calls
  // add_one itself), lane by lane the same operations: both
  // candidates evaluated in every lane and what does not touch dropped by
  // selects; each disk's two history slots read and written as the scalar
  // code does (a slot of a candidate that does not touch is cleared, the
  // slots of a disk above the bumps' tops are left as they are). The slots of
  // eight disks are sixteen contiguous entries: loads, permutes and stores,
  // no gathers.
  void add_eight(const State& s, Accel& a, [[maybe_unused]] std::int64_t step, std::size_t i, std::size_t disks) {
    const Mask8 live = first_lanes(disks);  // the last block may hold fewer than eight disks
    const Lanes8 y = Lanes8::load(s.y.data() + i, live);
    const Mask8 below = live & (y < RoughBase::reach());
    if (count(below) <= kFewBelow) return one_by_one(s, a, step, i, below);  // a dilute flow's block
    const Lanes8 x = Lanes8::load(s.x.data() + i, live);
    const Lanes8 k0d = floor(x * inv_spacing_);  // as add_one: by a product, the floor as a double
    const Lanes8 ry = -y;
    Lanes8 rx[2], r2[2];
    Mask8 touch[2];
    for (int c = 0; c < 2; ++c) {
      rx[c] = (k0d + static_cast<double>(c)) * spacing_ - x;
      r2[c] = rx[c] * rx[c] + ry * ry;
      touch[c] = below & (r2[c] < kDiameter * kDiameter);
    }
    const Mask8 touched = touch[0] | touch[1];
    // The block's history slots: 2 disks entries from 2 i, the first eight of
    // them (disks i .. i+3) in one register of last_ and u_t_, the rest in another.
    [[maybe_unused]] const auto slots = static_cast<__mmask16>((1u << (2 * disks)) - 1u);
    [[maybe_unused]] const auto first = static_cast<__mmask8>(slots & 0xff);
    [[maybe_unused]] const auto second = static_cast<__mmask8>(slots >> 8);
    [[maybe_unused]] __m256i keys[2];  // each candidate's glued disk, folded (as RoughBase::wrap)
    [[maybe_unused]] __m256i old_key[2];
    [[maybe_unused]] __m512i old_last[2];
    [[maybe_unused]] Lanes8 old_u[2];
    if constexpr (Law::kHistory) {
      const __m512i k0 = _mm512_cvtpd_epi64(k0d.v);  // exact: k0d is a whole number
      const __m512i n_s = _mm512_set1_epi64(base_.n_s);
      // One fold each way holds for -n_s <= k < 2 n_s; a disk that far out of
      // the box (never, in a run) is left to the scalar fold.
      const __mmask8 far = _mm512_cmplt_epi64_mask(k0, _mm512_sub_epi64(_mm512_setzero_si512(), n_s)) |
                           _mm512_cmpge_epi64_mask(_mm512_add_epi64(k0, _mm512_set1_epi64(1)),
                                                   _mm512_add_epi64(n_s, n_s));
      if (far & touched.m) return one_by_one(s, a, step, i, below);
      for (int c = 0; c < 2; ++c) {
        __m512i k = _mm512_add_epi64(k0, _mm512_set1_epi64(c));
        k = _mm512_mask_add_epi64(k, _mm512_cmplt_epi64_mask(k, _mm512_setzero_si512()), k, n_s);
        k = _mm512_mask_sub_epi64(k, _mm512_cmpge_epi64_mask(k, n_s), k, n_s);
        keys[c] = low_halves(k);
      }
      // Slot q of disk i + l is entry 2 (i + l) + q: the even entries are slot 0.
      const __m512i key16 = _mm512_maskz_loadu_epi32(slots, key_.data() + 2 * i);
      old_key[0] = low_halves(key16);
      old_key[1] = low_halves(high_to_low(key16));
      const __m512i even = _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14), odd = _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15);
      const __m512i la = _mm512_maskz_loadu_epi64(first, last_.data() + 2 * i);
      const __m512i lb = _mm512_maskz_loadu_epi64(second, last_.data() + 2 * i + 8);
      old_last[0] = _mm512_permutex2var_epi64(la, even, lb);
      old_last[1] = _mm512_permutex2var_epi64(la, odd, lb);
      const __m512d ua = _mm512_maskz_loadu_pd(first, u_t_.data() + 2 * i);
      const __m512d ub = _mm512_maskz_loadu_pd(second, u_t_.data() + 2 * i + 8);
      old_u[0] = _mm512_permutex2var_pd(ua, even, ub);
      old_u[1] = _mm512_permutex2var_pd(ua, odd, ub);
    }
    Lanes8 fx(0.0), fy(0.0), torque(0.0);
    [[maybe_unused]] Lanes8 u_new[2];
    Lanes8 omega_sum(0.0);
    if constexpr (Law::kSpin) omega_sum = Lanes8::load(s.omega.data() + i, live);
    const Lanes8 dvx = -Lanes8::load(s.vx.data() + i, live), dvy = -Lanes8::load(s.vy.data() + i, live);
    Lanes8 max_overlap(stats_.max_overlap);
    for (int c = 0; c < 2; ++c) {
      if constexpr (Law::kHistory) u_new[c] = old_u[c];
      if (!any(touch[c])) continue;
      Lanes8 u(0.0);
      if constexpr (Law::kHistory) {
        const __m512i before = _mm512_set1_epi64(step - 1);
        for (int slot = 0; slot < 2; ++slot) {  // in the scalar order: slot 1 last
          const __mmask8 same = _mm256_cmpeq_epi32_mask(old_key[slot], keys[c]) &
                                _mm512_cmpeq_epi64_mask(old_last[slot], before);
          u = pick(Mask8{same}, old_u[slot], u);
        }
      }
      const contact::ContactForceOf<Lanes8> f = contact::evaluate(law_, rx[c], ry, r2[c], dvx, dvy, omega_sum, u);
      fx = pick(touch[c], fx + f.fx, fx);
      fy = pick(touch[c], fy + f.fy, fy);
      torque = pick(touch[c], torque + f.torque, torque);
      max_overlap = pick(touch[c] & (max_overlap < f.overlap), f.overlap, max_overlap);  // std::max's rule
      stats_.contacts += count(touch[c]);
      if constexpr (Law::kHistory) u_new[c] = u;
    }
    if constexpr (Law::kHistory) {
      const __m512i lo = _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11), hi = _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15);
      __m256i key_out[2];
      __m512i last_out[2];
      Lanes8 u_out[2];
      for (int c = 0; c < 2; ++c) {
        // Below the tops: the candidate's key where it touches, else -1; above: as it was.
        const __m256i k = _mm256_mask_blend_epi32(touch[c].m, _mm256_set1_epi32(-1), keys[c]);
        key_out[c] = _mm256_mask_blend_epi32(below.m, old_key[c], k);
        last_out[c] = _mm512_mask_blend_epi64(touch[c].m, old_last[c], _mm512_set1_epi64(step));
        u_out[c] = pick(touch[c], u_new[c], old_u[c]);
      }
      const __m512i key16 = _mm512_or_si512(widen_unsigned(key_out[0]), low_to_high(widen_unsigned(key_out[1])));
      _mm512_mask_storeu_epi32(key_.data() + 2 * i, slots, key16);
      _mm512_mask_storeu_epi64(last_.data() + 2 * i, first, _mm512_permutex2var_epi64(last_out[0], lo, last_out[1]));
      _mm512_mask_storeu_epi64(last_.data() + 2 * i + 8, second, _mm512_permutex2var_epi64(last_out[0], hi, last_out[1]));
      _mm512_mask_storeu_pd(u_t_.data() + 2 * i, first, _mm512_permutex2var_pd(u_out[0].v, lo, u_out[1].v));
      _mm512_mask_storeu_pd(u_t_.data() + 2 * i + 8, second, _mm512_permutex2var_pd(u_out[0].v, hi, u_out[1].v));
    }
    if (!any(touched)) return;
    // The greatest overlap: order does not matter (every overlap is >= 0, none NaN enters).
    alignas(64) double m[8];
    max_overlap.store(m);
    for (double v : m) stats_.max_overlap = std::max(stats_.max_overlap, v);
    const Lanes8 ax = Lanes8::load(a.ax.data() + i, touched), ay = Lanes8::load(a.ay.data() + i, touched);
    (ax + fx / kMass).store(a.ax.data() + i, touched);
    (ay + fy / kMass).store(a.ay.data() + i, touched);
    if constexpr (Law::kSpin) {
      const Lanes8 al = Lanes8::load(a.alpha.data() + i, touched);
      (al + torque * kInvInertia).store(a.alpha.data() + i, touched);
    }
  }
#endif

#if GRANFLOW_LANES8
  // The block's disks of `which` (those below the bumps' tops) as add() one by one would take them.
  void one_by_one(const State& s, Accel& a, std::int64_t step, std::size_t i, Mask8 which) {
    for (unsigned m = which.m; m != 0; m &= m - 1) add_one(s, a, step, i + std::countr_zero(m), nullptr);
  }
  // A block with at most this many disks below the bumps' tops takes them one
  // by one: in a dilute flow stepped whole most blocks hold one such disk or
  // none, and evaluating eight lanes for one disk cost fig2 stepped 10%
  // (measured with 1 to 4: 1 was the fastest for fig2 and the dense flow).
  static constexpr int kFewBelow = 1;
#endif
  Law law_;
  RoughBase base_;
  bool lanes_ = true;
  double spacing_ = base_.spacing();
  double inv_spacing_ = 1.0 / spacing_;
  // Each disk's last floor(x / spacing) (NaN: none yet). A cache, not state:
  // any value gives the same contacts, so it is not checkpointed.
  std::vector<double> k0_seen_;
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
