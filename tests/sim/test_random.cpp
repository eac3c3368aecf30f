// The project's random sequence is fixed by granflow's own code, so a seed
// gives the same initial condition on every machine and standard library.
#include <gtest/gtest.h>

#include <set>

#include "libsim/core/random.hpp"
#include "libsim/run/run.hpp"
#include "scenes.hpp"

using namespace granflow;

TEST(Random, SplitMix64MatchesItsPublishedReference) {
  std::uint64_t s = 1234567;  // Vigna's splitmix64.c reference seed
  EXPECT_EQ(sim::splitmix64(s), 6457827717110365317ULL);
  EXPECT_EQ(sim::splitmix64(s), 3203168211198807973ULL);
}

TEST(Random, TheSequenceOfSeed1IsFixed) {
  // Regression values: changing them changes every run's initial condition.
  sim::Random r(1);
  EXPECT_EQ(r.next(), 12966619160104079557ULL);
  EXPECT_EQ(r.next(), 9600361134598540522ULL);
  sim::Random u(1);
  EXPECT_EQ(u.uniform(), 0.70292183315885048);
}

// derive_seed is the one seed derivation of a study's tasks: a fixed value for
// a fixed (seed, id), or every stored study result and task file changes its
// meaning; and a distinct stream for every id and every study seed.
TEST(Random, DeriveSeedIsFixedAndDistinctPerId) {
  EXPECT_EQ(sim::derive_seed(1, 0), 9626026794937781409ULL);
  EXPECT_EQ(sim::derive_seed(1, 1), 17976013367585798959ULL);
  EXPECT_EQ(sim::derive_seed(2, 0), 12876462964746198488ULL);
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed : {0ULL, 1ULL, 2ULL, ~0ULL})
    for (std::uint64_t id = 0; id < 10000; ++id) seen.insert(sim::derive_seed(seed, id));
  EXPECT_EQ(seen.size(), 40000u);
  // Neighbouring ids give unrelated streams: their first draws differ.
  EXPECT_NE(sim::Random(sim::derive_seed(1, 0)).next(), sim::Random(sim::derive_seed(1, 1)).next());
}

TEST(Random, PaperInitialConditionFromTheSeed) {
  sim::Run run(test::scene({"scene.seed=1"}));
  const auto& s = run.state();
  const double L = run.scene().L();
  EXPECT_EQ(s.y[0], 1.002 + 3.0 * 0.70292183315885048);  // y_1(0) = (1 + 2 eps) d + alpha xi_1
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_DOUBLE_EQ(s.x[i], L / 20.0 * static_cast<double>(i));  // x_i(0) = (L/n)(i - 1)
    EXPECT_GE(s.y[i], 1.002);
    EXPECT_LT(s.y[i], 1.002 + 3.0);
    EXPECT_EQ(s.vx[i], 0.0);
  }
}

TEST(Random, DenseInitialConditionHasNoOverlaps) {
  // rho > 1: neighbours closer than d in x, so heights are redrawn until no overlap.
  sim::Run run(test::scene({"scene.rho=3", "scene.alpha=4"}));
  const auto& s = run.state();
  const double L = run.scene().L();
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      double dx = s.x[j] - s.x[i];
      dx -= L * std::nearbyint(dx / L);
      EXPECT_GE(dx * dx + (s.y[j] - s.y[i]) * (s.y[j] - s.y[i]), 1.0 - 1e-9) << i << " " << j;
    }
}
