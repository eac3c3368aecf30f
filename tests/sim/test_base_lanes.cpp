// The base term's all-disk loop eight disks at a time (where the CPU has the
// lanes) gives every disk the bits the loop one disk at a time gives it: the
// accelerations, the two history slots of each disk and the counters, for
// every law, over states that put disks above, between and on the bumps, at
// both candidates at once, just outside the box and far out of it, and with
// history to carry.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <vector>

#include "libsim/core/lanes.hpp"
#include "libsim/core/random.hpp"
#include "libsim/forces/base_term.hpp"

using namespace granflow;

namespace {

template <class A>
bool same_bits(const std::vector<A>& a, const std::vector<A>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(A)) == 0);
}

// The history arrays a term checkpoints, as bytes by name.
std::vector<std::string> history_of(sim::ForceTerm& t) {
  std::vector<sim::NamedArray> arrays;
  t.collect_arrays(arrays, "");
  std::vector<std::string> out;
  for (const auto& a : arrays)
    std::visit([&](auto* v) { out.push_back(a.name + ":" + std::string(reinterpret_cast<const char*>(v->data()), v->size() * sizeof((*v)[0]))); },
               a.ref);
  return out;
}

template <class Law>
void check_law(bool capped_cap_matters) {
  const sim::RoughBase base{20, 0.001};
  const double L = base.length();
  sim::contact::Coefficients c;
  if (capped_cap_matters) c.mu = 0.05;  // slips often: the capped law's reset of u_t is exercised
  const Law law{c, 1e-4};
  for (const std::size_t n : {8u, 13u, 14u, 31u}) {  // last blocks: none, five disks one by one, six and seven masked
    sim::BaseTerm<Law> lanes(law, base, n), one(law, base, n);
    one.use_lanes(false);
    sim::State s;
    s.resize(n, Law::kSpin);
    sim::Random rng(1234 + n);
    auto in = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
    for (std::size_t i = 0; i < n; ++i) {
      s.x[i] = in(-0.05, L + 0.05);  // a predicted x may lie just outside [0, L)
      s.y[i] = in(0.2, 1.3);
    }
    int touching = 0, both = 0;
    for (std::int64_t step = 1; step <= 400; ++step) {
      // Small moves keep contacts (and their history) alive from step to step;
      // now and then a disk jumps to a new place, or onto a glued centre's line.
      for (std::size_t i = 0; i < n; ++i) {
        const double r = rng.uniform();
        if (r < 0.02) {
          s.x[i] = in(-0.05, L + 0.05);
          s.y[i] = in(0.2, 1.3);
        } else if (r < 0.0225) {  // far out of the box (never in a run): the scalar fold of its glued index
          s.x[i] = in(-3.0 * L, 4.0 * L);
          s.y[i] = in(0.2, 1.0);
        } else if (r < 0.025) {
          s.x[i] = (std::floor(in(0.0, 20.0)) + 0.5) * base.spacing();  // a groove: both candidates
          s.y[i] = in(0.5, 0.9);
        } else {
          s.x[i] += in(-2e-3, 2e-3);
          s.y[i] += in(-1e-3, 1e-3);
        }
        s.vx[i] = in(-3.0, 3.0);
        s.vy[i] = in(-3.0, 3.0);
        if (Law::kSpin) s.omega[i] = in(-10.0, 10.0);
        const double s_x = base.spacing(), k0 = std::floor(s.x[i] / s_x);
        int t = 0;
        for (int q = 0; q < 2; ++q) {
          const double rx = (k0 + q) * s_x - s.x[i];
          t += s.y[i] < 1.0 && rx * rx + s.y[i] * s.y[i] < 1.0;
        }
        touching += t > 0;
        both += t == 2;
      }
      sim::Accel a1, a2;
      a1.resize(n, Law::kSpin);
      a2.resize(n, Law::kSpin);
      for (std::size_t i = 0; i < n; ++i) a1.ay[i] = a2.ay[i] = -0.9;  // the sums start from gravity
      lanes.add(s, a1, step);
      one.add(s, a2, step);
      ASSERT_TRUE(same_bits(a1.ax, a2.ax)) << Law::name() << " n " << n << " step " << step;
      ASSERT_TRUE(same_bits(a1.ay, a2.ay)) << Law::name() << " n " << n << " step " << step;
      ASSERT_TRUE(same_bits(a1.alpha, a2.alpha)) << Law::name() << " n " << n << " step " << step;
      ASSERT_EQ(history_of(lanes), history_of(one)) << Law::name() << " n " << n << " step " << step;
      ASSERT_EQ(lanes.stats().contacts, one.stats().contacts);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(lanes.stats().max_overlap),
                std::bit_cast<std::uint64_t>(one.stats().max_overlap));
    }
    EXPECT_GT(touching, 100) << "the states put disks on the bumps";
    EXPECT_GT(both, 10) << "and some on both candidates at once";
    EXPECT_GT(one.stats().contacts, 0);
  }
}

}  // namespace

TEST(BaseLanes, EightAtATimeIsOneAtATimeToTheBit) {
  if (!GRANFLOW_LANES8) GTEST_SKIP() << "this CPU has no AVX-512 lanes: the base term runs one disk at a time";
  using namespace sim::contact;
  check_law<Law<NormalPaper, TangentialPaper, true>>(false);
  check_law<Law<NormalPaper, TangentialPaper, false>>(false);
  check_law<Law<NormalPaper, TangentialNone, false>>(false);
  check_law<Law<NormalRepulsive, TangentialPaper, true>>(false);
  check_law<Law<NormalRepulsive, TangentialCapped, true>>(true);
  check_law<Law<NormalPaper, TangentialCapped, false>>(true);
}
