// The generator behind every surrogate: its sequence is part of the
// project's reproducibility promise, so it is pinned to reference outputs.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <gsl/gsl_randist.h>

#include "libanalysis/common/rng.hpp"

namespace ga = granflow::analysis;

TEST(Rng, Splitmix64MatchesReferenceOutputs) {
  // Reference: splitmix64 from state 0 (Vigna's splitmix64.c).
  std::uint64_t s = 0;
  EXPECT_EQ(ga::splitmix64(s), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(ga::splitmix64(s), 0x6e789e6aa1b965f4ULL);
}

TEST(Rng, XoshiroMatchesHandComputedSteps) {
  // State {1,2,3,4}: first output rotl(2*5, 7)*9 = 11520; after one update
  // s[1] = 0, so the second is 0.
  auto r = ga::Rng::from_state({1, 2, 3, 4});
  EXPECT_EQ(r.next(), 11520u);
  EXPECT_EQ(r.next(), 0u);
}

TEST(Rng, SameSeedSameSequenceAndCopiesContinue) {
  ga::Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.next(), b.next());
  EXPECT_NE(a.next(), c.next());
  ga::Rng d = a;  // the copy's GSL view must draw from the copy's own state
  const double na = gsl_ran_gaussian_ziggurat(a.gsl(), 1.0);
  const double nd = gsl_ran_gaussian_ziggurat(d.gsl(), 1.0);
  EXPECT_EQ(na, nd);
  EXPECT_EQ(a.next(), d.next());
}

TEST(Rng, UniformInUnitIntervalWithRightMoments) {
  ga::Rng r(7);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  EXPECT_NEAR(sum / n, 0.5, 4 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 1.0 / 12.0, 1e-3);
}

// stream_seed's values are what the suite's bands and the README's
// calibration figures were measured on: fixed, distinct per stream, and not
// sim::derive_seed's (rng.hpp says why both exist).
TEST(Rng, StreamSeedsAreFixedAndDistinct) {
  EXPECT_EQ(ga::stream_seed(999, 0), 856510895548947240ULL);   // calibrate_analysis's first trend series
  EXPECT_EQ(ga::stream_seed(999, 1), 16419702593371288092ULL);
  EXPECT_EQ(ga::stream_seed(31, 0), 8859840035076272302ULL);
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed : {0ULL, 1ULL, 2ULL, 999ULL})
    for (std::uint64_t stream = 0; stream < 10000; ++stream) seen.insert(ga::stream_seed(seed, stream));
  EXPECT_EQ(seen.size(), 40000u);
  EXPECT_NE(ga::stream_seed(1, 0), granflow::sim::derive_seed(1, 0));
}

// Rng is a thin user of the engine's generator (libsim/core/random.hpp): one
// seed, one sequence, in both, and that sequence is the engine's pinned one
// (tests/sim/test_random.cpp), so neither can drift from the other.
TEST(Rng, IsTheEnginesSequence) {
  ga::Rng r(1);
  granflow::sim::Random e(1);
  EXPECT_EQ(r.next(), 12966619160104079557ULL);
  EXPECT_EQ(e.next(), 12966619160104079557ULL);
  for (std::uint64_t seed : {0ULL, 7ULL, ~0ULL}) {
    ga::Rng a(seed);
    granflow::sim::Random b(seed);
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next(), b.next()) << "seed " << seed << " draw " << i;
    EXPECT_EQ(a.uniform(), b.uniform());
  }
}
