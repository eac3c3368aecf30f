#pragma once
// A step of one or two active disks taken whole: gear3's predictor, the
// base's and the pair's contacts and the corrector on the disks' values held
// in registers, with the same operations in the same order as the separate
// passes of Run::step_active (so the same bits). One or two disks are 92% of
// fig2's stepped steps, and there each pass waited on the stores of the one
// before.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "libsim/base/rough_base.hpp"
#include "libsim/core/units.hpp"
#include "libsim/forces/base_term.hpp"
#include "libsim/forces/pair_term.hpp"
#include "libsim/integrate/gear3.hpp"
#include "libsim/state/state.hpp"

namespace granflow::sim {

class ActiveStep {
 public:
  virtual ~ActiveStep() = default;
  // Step `step` of the active disks `disks` (one or two; no other disk is
  // active): x_prev their x before, their sums (gravity g, then the base,
  // then the pair) left in a, touched whether they touched anything, their x
  // wrapped into [0, L).
  virtual void step(const std::uint32_t* disks, std::size_t count, std::int64_t step, double g_x, double g_y,
                    double L, Accel& a, double* x_prev, std::uint8_t* touched) = 0;
  // The integrator channels it steps (x, y, and the angle with spin).
  virtual std::size_t channels() const = 0;
};

template <class Law>
class Gear3ActiveStep final : public ActiveStep {
 public:
  // base or pairs may be null (a scene without them).
  Gear3ActiveStep(const Gear3& gear, BaseTerm<Law>* base, PairTerm<Law>* pairs, double dt, std::size_t n)
      : gear_(gear), base_(base), pairs_(pairs), k_(dt), n_(n) {}
  std::size_t channels() const override { return kChannels; }

  void step(const std::uint32_t* disks, std::size_t count, std::int64_t step, double g_x, double g_y, double L,
            Accel& acc, double* x_prev, std::uint8_t* touched) override {
    if (count == 1) return step_few<1>(disks, step, g_x, g_y, L, acc, x_prev, touched);
    step_few<2>(disks, step, g_x, g_y, L, acc, x_prev, touched);
  }

 private:
  static constexpr std::size_t kChannels = Law::kSpin ? 3 : 2;

  // One function per count: inlined into step(), the two made fig2 0.7%
  // slower, this way 5% faster than the passes.
  template <std::size_t K>
  [[gnu::noinline]] void step_few(const std::uint32_t* disks, std::int64_t step, double g_x, double g_y,
                                       double L, Accel& acc, double* x_prev, std::uint8_t* touched) {
    constexpr std::size_t NC = kChannels;
    const auto arrays = gear_.arrays();
    double q[K][NC], v[K][NC], a[K][NC], j[K][NC], an[K][NC];
    std::uint8_t t[K];
    for (std::size_t k = 0; k < K; ++k) {
      const std::size_t i = disks[k];
      for (std::size_t c = 0; c < NC; ++c) {
        const auto& m = arrays[c];
        q[k][c] = m.q[i];
        v[k][c] = m.v[i];
        a[k][c] = m.a[i];
        j[k][c] = m.j[i];
      }
      x_prev[i] = q[k][0];
      for (std::size_t c = 0; c < NC; ++c) gear3::predict_values(q[k][c], v[k][c], a[k][c], j[k][c], k_.dt, k_.h2, k_.h3);
      an[k][0] = g_x;
      an[k][1] = g_y;
      if constexpr (NC == 3) an[k][2] = 0.0;
      t[k] = 0;
    }
    if (base_)
      for (std::size_t k = 0; k < K; ++k) {
        if (!(q[k][1] < RoughBase::reach())) continue;
        double fx, fy, torque;
        if (base_->contact_of(q[k][0], q[k][1], v[k][0], v[k][1], NC == 3 ? v[k][NC - 1] : 0.0, step, disks[k], fx,
                              fy, torque)) {
          t[k] = 1;
          an[k][0] += fx / kMass;
          an[k][1] += fy / kMass;
          if constexpr (NC == 3) an[k][2] += torque * kInvInertia;
        }
      }
    if constexpr (K == 2)
      if (pairs_) add_pair(disks, step, L, q, v, an, t);
    for (std::size_t k = 0; k < K; ++k) {
      const std::size_t i = disks[k];
      touched[i] = t[k];
      acc.ax[i] = an[k][0];
      acc.ay[i] = an[k][1];
      if constexpr (NC == 3) acc.alpha[i] = an[k][2];
      for (std::size_t c = 0; c < NC; ++c)
        gear3::correct_values(q[k][c], v[k][c], a[k][c], j[k][c], an[k][c], k_.kq, k_.kv, k_.kj);
      q[k][0] = into_box(q[k][0], L);
      for (std::size_t c = 0; c < NC; ++c) {
        const auto& m = arrays[c];
        m.q[i] = q[k][c];
        m.v[i] = v[k][c];
        m.a[i] = a[k][c];
        m.j[i] = j[k][c];
      }
    }
  }

  // The pair of the two active disks, as PairTerm::add_on finds it: listed in
  // the row of its owner (i), r_ij = r_j - r_i folded into the box.
  [[gnu::always_inline]] void add_pair(const std::uint32_t* disks, std::int64_t step, double L,
                                       const double (&q)[2][kChannels], const double (&v)[2][kChannels],
                                       double (&an)[2][kChannels], std::uint8_t (&t)[2]) {
    const PairList& list = pairs_->list();
    if (list.rows() != n_) return;  // no list yet: only before the first build
    const std::uint32_t* row = list.row_start().data();
    const std::uint32_t* nbr = list.neighbour().data();
    std::size_t e = 0, oi = 2;  // the entry, and which of the two disks owns it
    for (std::size_t k = 0; k < 2 && oi == 2; ++k)
      for (std::uint32_t f = row[disks[k]]; f < row[disks[k] + 1]; ++f)
        if (nbr[f] == disks[1 - k]) {
          e = f;
          oi = k;
          break;
        }
    if (oi == 2) return;  // not listed together: they cannot touch
    const std::size_t oj = 1 - oi;
    const double half = 0.5 * L;
    const double rx = min_image_x(q[oj][0] - q[oi][0], half, L);
    const double ry = q[oj][1] - q[oi][1];
    const double r2 = rx * rx + ry * ry;
    if (r2 >= kDiameter * kDiameter) return;
    double omega_sum = 0.0;
    if constexpr (Law::kSpin) omega_sum = v[oi][kChannels - 1] + v[oj][kChannels - 1];
    const contact::ContactForce f =
        pairs_->contact_of(step, e, rx, ry, r2, v[oj][0] - v[oi][0], v[oj][1] - v[oi][1], omega_sum);
    PairTerm<Law>::add_to_sums(f, an[oi][0], an[oi][1], an[oj][0], an[oj][1], &an[oi][kChannels - 1],
                               &an[oj][kChannels - 1]);
    t[0] = t[1] = 1;
    pairs_->count_contacts(1, std::max(pairs_->stats().max_overlap, f.overlap));
  }

  const Gear3& gear_;
  BaseTerm<Law>* base_;
  PairTerm<Law>* pairs_;
  gear3::Steps k_;
  std::size_t n_;
};

}  // namespace granflow::sim
