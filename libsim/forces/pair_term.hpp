#pragma once
// Contacts between moving disks over the Verlet list. Pairs that do not touch
// cost a subtraction, a min-image fold and a compare: no square root.
#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "libsim/contact/law.hpp"
#include "libsim/forces/force_term.hpp"
#include "libsim/neighbor/close_pairs.hpp"
#include "libsim/neighbor/pair_list.hpp"

namespace granflow::sim {

// The tangential history of the listed pairs, one entry per list entry: u_t and
// the step it was last touched. The pair term owns it; the list tells it at
// each rebuild which pairs carry on.
struct PairHistory final : PairStore {
  std::vector<double> u_t;
  std::vector<std::int64_t> last;  // -2: never touched
  void carry(const std::vector<std::int64_t>& from) override {
    spare_u_.assign(from.size(), 0.0);
    spare_last_.assign(from.size(), -2);
    for (std::size_t e = 0; e < from.size(); ++e)
      if (from[e] >= 0) {
        spare_u_[e] = u_t[static_cast<std::size_t>(from[e])];
        spare_last_[e] = last[static_cast<std::size_t>(from[e])];
      }
    u_t.swap(spare_u_);  // a warm rebuild allocates nothing
    last.swap(spare_last_);
  }

 private:
  std::vector<double> spare_u_;
  std::vector<std::int64_t> spare_last_;
};
struct NoPairHistory {};  // a law without history (frictionless) keeps nothing per pair

// The skin of the pairs the all-disk pass reads (ClosePairs), so a dense
// flow stepped whole costs the same whatever numerics.skin: 0.3, the list
// skin the densest phase-diagram point was measured fastest with (against
// 0.6 and 1); 0.2 and 0.45 here ran it within 2% of 0.3 (docs/performance.md).
inline constexpr double kCloseSkin = 0.3;

template <class Law>
class PairTerm final : public ForceTerm {
 public:
  PairTerm(const Law& law, double L, double skin) : law_(law), list_(L, skin) {
    if constexpr (Law::kHistory) list_.attach(&history_);
  }
  PairTerm(const PairTerm&) = delete;  // the list points at history_
  PairTerm& operator=(const PairTerm&) = delete;
  std::string name() const override { return "pairs(" + Law::name() + ")"; }
  const ContactStats& stats() const override { return stats_; }
  void reset_stats() override { stats_.reset(); }
  void save_history() override {
    if constexpr (Law::kHistory) {
      saved_u_ = history_.u_t;
      saved_last_ = history_.last;
    }
  }
  void restore_history() override {
    if constexpr (Law::kHistory) {
      history_.u_t = saved_u_;
      history_.last = saved_last_;
    }
  }
  PairList& list() { return list_; }
  void set_stats(const ContactStats& s) override { stats_ = s; }
  void collect_arrays(std::vector<NamedArray>& out, const std::string& prefix) override {
    list_.collect_arrays(out, prefix);
    if constexpr (Law::kHistory) {
      out.push_back({prefix + "u_t", &history_.u_t});
      out.push_back({prefix + "last_touch", &history_.last});
    }
  }
  std::int64_t counter() const override { return list_.builds(); }
  void set_counter(std::int64_t c) override { list_.set_builds(c); }

  void add(const State& s, Accel& a, [[maybe_unused]] std::int64_t step) override {
    if (close_.narrower_than(list_)) {
      close_.update(list_, s);
      pass<true>(s, a, step, close_.owner().data(), close_.neighbour().data(), close_.entry().data(), close_.entry().size());
    } else {
      if (list_.needs_rebuild(s)) list_.build(s);
      pass<false>(s, a, step, list_.owner().data(), list_.neighbour().data(), nullptr, list_.neighbour().size());
    }
  }

  // Pairs with both disks active, row by row of the active disks (owner order,
  // then the row's increasing j: a fixed order). The list is brought up to date
  // by the free-flight schedule, which alone knows every disk's position.
  void add_on(const State& s, Accel& a, [[maybe_unused]] std::int64_t step, const ActiveDisks& active) override {
    const double L = list_.L(), half = 0.5 * L;
    const std::uint32_t* __restrict row = list_.row_start().data();
    const std::uint32_t* __restrict nbr = list_.neighbour().data();
    const double* __restrict x = s.x.data();
    const double* __restrict y = s.y.data();
    double max_overlap = stats_.max_overlap;
    std::int64_t contacts = 0;
    if (list_.rows() != s.size()) return;  // no list yet: only before the first build
    // A pair needs two active disks (a free one touches nothing: the schedule
    // wakes it first). A lone active disk is 43% of fig2's stepped steps.
    if (active.disks.count < 2) return;
    active.disks.for_each([&](std::size_t i) {
      for (std::uint32_t e = row[i]; e < row[i + 1]; ++e) {
        const std::uint32_t j = nbr[e];
        if (!active.is_active[j]) continue;
        const double rx = min_image_x(x[j] - x[i], half, L);
        const double ry = y[j] - y[i];
        const double r2 = rx * rx + ry * ry;
        if (r2 >= kDiameter * kDiameter) continue;
        touch(s, a, step, e, static_cast<std::uint32_t>(i), j, rx, ry, r2, max_overlap);
        active.touched[i] = 1;
        active.touched[j] = 1;
        ++contacts;
      }
    });
    stats_.contacts += contacts;
    stats_.max_overlap = max_overlap;
  }

  // The contact of the touching pair of list entry e at step `step` (r_ij =
  // (rx, ry), r2 = |r_ij|^2, dv = v_j - v_i, omega_sum = omega_i + omega_j),
  // its history kept: the one body of every loop of this term, and of a few
  // listed disks' step taken whole (run/active_step.hpp).
  [[gnu::always_inline]] contact::ContactForce contact_of([[maybe_unused]] std::int64_t step,
                                                          [[maybe_unused]] std::size_t e, double rx, double ry,
                                                          double r2, double dvx, double dvy, double omega_sum) {
    double u = 0.0;
    if constexpr (Law::kHistory) u = (history_.last[e] == step - 1) ? history_.u_t[e] : 0.0;
    const contact::ContactForce f = contact::evaluate(law_, rx, ry, r2, dvx, dvy, omega_sum, u);
    if constexpr (Law::kHistory) {
      history_.u_t[e] = u;
      history_.last[e] = step;
    }
    return f;
  }
  // A touching pair's force on the sums of its two disks: +f on i, -f on j,
  // and the same torque on both (docs/model.md); alpha_i, alpha_j are read
  // only by a law with spin. The whole step's (run/active_step.hpp) and, on
  // the arrays, touch()'s.
  [[gnu::always_inline]] static void add_to_sums(const contact::ContactForce& f, double& ax_i, double& ay_i,
                                                 double& ax_j, double& ay_j, [[maybe_unused]] double* alpha_i,
                                                 [[maybe_unused]] double* alpha_j) {
    ax_i += f.fx / kMass;
    ay_i += f.fy / kMass;
    ax_j -= f.fx / kMass;
    ay_j -= f.fy / kMass;
    if constexpr (Law::kSpin) {
      *alpha_i += f.torque * kInvInertia;
      *alpha_j += f.torque * kInvInertia;
    }
  }
  void count_contacts(std::int64_t contacts, double max_overlap) {
    stats_.contacts += contacts;
    stats_.max_overlap = max_overlap;
  }

 private:
  // Every pair of (owner, nbr) that touches, in their order; entry[k] is the
  // list entry of pair k (its history) for the close pairs, k itself for the list's.
  template <bool kClose>
  void pass(const State& s, Accel& a, std::int64_t step, const std::uint32_t* __restrict owner,
            const std::uint32_t* __restrict nbr, const std::uint32_t* entry, std::size_t pairs) {
    const double L = list_.L(), half = 0.5 * L;
    const double* __restrict x = s.x.data();
    const double* __restrict y = s.y.data();
    // Pass 1, over every pair: squared distance only, branch-free; most pairs
    // do not touch and cost only this. (GCC 12 keeps it scalar:
    // -fopt-info-vec-missed.)
    r2_.resize(pairs);
    double* __restrict r2 = r2_.data();
    for (std::size_t k = 0; k < pairs; ++k) {  // FLOPS: 5
      const double rx = min_image_x(x[nbr[k]] - x[owner[k]], half, L);
      const double ry = y[nbr[k]] - y[owner[k]];
      r2[k] = rx * rx + ry * ry;
    }
    // Pass 2: the touching pairs, in order (so the sums have a fixed order).
    double max_overlap = stats_.max_overlap;
    std::int64_t contacts = 0;
    for (std::size_t k = 0; k < pairs; ++k) {
      if (r2[k] >= kDiameter * kDiameter) continue;
      const std::uint32_t i = owner[k], j = nbr[k];
      const double rx = min_image_x(x[j] - x[i], half, L);
      const double ry = y[j] - y[i];
      touch(s, a, step, kClose ? entry[k] : k, i, j, rx, ry, r2[k], max_overlap);
      ++contacts;
    }
    stats_.contacts += contacts;
    stats_.max_overlap = max_overlap;
  }

  // One touching pair (entry e, i < j, r_ij = (rx, ry)): the law, its history, both disks' sums.
  void touch(const State& s, Accel& a, std::int64_t step, std::size_t e, std::uint32_t i, std::uint32_t j,
             double rx, double ry, double r2, double& max_overlap) {
    double omega_sum = 0.0;
    if constexpr (Law::kSpin) omega_sum = s.omega[i] + s.omega[j];
    const contact::ContactForce f = contact_of(step, e, rx, ry, r2, s.vx[j] - s.vx[i], s.vy[j] - s.vy[i], omega_sum);
    // add_to_sums' sums, written on the arrays themselves: through its
    // references fig4 ran 1.8% slower (seeds 1 and 2, two rounds on each
    // core, docs/performance.md); the same operations in the same order.
    a.ax[i] += f.fx / kMass;
    a.ay[i] += f.fy / kMass;
    a.ax[j] -= f.fx / kMass;
    a.ay[j] -= f.fy / kMass;
    if constexpr (Law::kSpin) {
      a.alpha[i] += f.torque * kInvInertia;
      a.alpha[j] += f.torque * kInvInertia;  // same sign on both disks (docs/model.md)
    }
    max_overlap = std::max(max_overlap, f.overlap);
  }

  Law law_;
  [[no_unique_address]] std::conditional_t<Law::kHistory, PairHistory, NoPairHistory> history_;
  PairList list_;  // after history_: it holds a pointer to it
  // The all-disk pass's pairs when the list's skin exceeds kCloseSkin.
  ClosePairs close_{kCloseSkin};
  ContactStats stats_;
  std::vector<double> saved_u_;
  std::vector<std::int64_t> saved_last_;
  std::vector<double> r2_;  // scratch of pass 1
};

}  // namespace granflow::sim
