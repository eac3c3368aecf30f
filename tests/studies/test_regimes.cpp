// Study 2: the single particle's regimes on short decisive runs.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "studies/regimes.hpp"
#include "quiet.hpp"

using namespace granflow::studies;
using granflow::test::quiet_study;

namespace {
RegimesOptions options(double sin_theta, std::vector<double> u0, int repeats, double t_max) {
  RegimesOptions o;
  o.sin_theta = {sin_theta};
  o.u0 = std::move(u0);
  o.repeats = repeats;
  o.t_max = t_max;
  o.study = quiet_study(1);
  return o;
}

RegimesResult study(double sin_theta, std::vector<double> u0, int repeats, double t_max) {
  return run_regimes(options(sin_theta, std::move(u0), repeats, t_max));
}

// The boundaries compare_regimes checks against the paper, as a grid might
// have found them; the others keep their defaults.
RegimeBoundaries found(double A_B, double B_high, double first_accelerated, double last_steady, double C_from,
                       bool band_depends_on_start, int points_with_two_steady, int points_same_velocity) {
  RegimeBoundaries b;
  b.A_B = A_B;
  b.B_high = B_high;
  b.first_accelerated = first_accelerated;
  b.last_steady = last_steady;
  b.C_from = C_from;
  b.band_depends_on_start = band_depends_on_start;
  b.points_with_two_steady = points_with_two_steady;
  b.points_same_velocity = points_same_velocity;
  return b;
}
}  // namespace

TEST(RegimesStudy, StopsAtSinTheta008) {
  const RegimesResult r = study(0.08, {0.5, 1.0, 2.0, 4.0}, 1, 200.0);
  ASSERT_EQ(r.runs.size(), 4u);
  for (const auto& x : r.runs) EXPECT_EQ(x.outcome, Outcome::stopped) << "u0 " << x.u0;
  EXPECT_EQ(r.points.at(0).label, "A");
}

TEST(RegimesStudy, SameMeanVelocityFromDifferentStartsAtSinTheta0125) {
  // t_max 500: at 300 one start (u0 = 2, with jumps) still settles in the final window.
  const RegimesResult r = study(0.125, {0.5, 1.0, 2.0, 4.0}, 3, 500.0);
  std::set<double> speeds;
  std::vector<double> u;
  for (const auto& x : r.runs)
    if (x.outcome == Outcome::steady) {
      speeds.insert(x.u0);
      u.push_back(x.mean_u);
      // Steady: the two halves of the final window agree.
      EXPECT_NEAR(x.mean_u_first / x.mean_u_second, 1.0, 0.05) << "u0 " << x.u0;
    }
  ASSERT_GE(speeds.size(), 2u) << "fewer than two initial speeds reached a steady state";
  for (double v : u) {
    EXPECT_GT(v, 0.1);
    EXPECT_NEAR(v / u.front(), 1.0, 0.03);  // the same mean velocity, whatever the start
  }
  EXPECT_EQ(r.points.at(0).label, "B");
}

TEST(RegimesStudy, AcceleratesAtSinTheta030) {
  const RegimesResult r = study(0.30, {1.0, 2.0}, 1, 300.0);
  for (const auto& x : r.runs) EXPECT_EQ(x.outcome, Outcome::accelerated) << "u0 " << x.u0;
  EXPECT_EQ(r.points.at(0).label, "C");
}

TEST(RegimesStudy, BoundariesFromFractions) {
  // Made-up runs: an isolated steady start at 0.07, A up to 0.11, B at
  // 0.12-0.13, both outcomes at 0.14-0.15, C from 0.16.
  RegimesOptions o;
  std::vector<RegimeRun> runs;
  auto add = [&](double s, Outcome out, double u0, double u = 0.2) {
    RegimeRun x;
    x.sin_theta = s;
    x.outcome = out;
    x.u0 = u0;
    x.mean_u = u;
    runs.push_back(x);
  };
  add(0.07, Outcome::steady, 4.0, 1.0), add(0.07, Outcome::stopped, 1.0);
  for (double s : {0.10, 0.11}) add(s, Outcome::stopped, 1.0), add(s, Outcome::stopped, 4.0);
  for (double s : {0.12, 0.13})
    add(s, Outcome::steady, 1.0, 0.2), add(s, Outcome::steady, 4.0, 0.202), add(s, Outcome::stopped, 1.0);
  for (double s : {0.14, 0.15}) add(s, Outcome::steady, 1.0), add(s, Outcome::accelerated, 4.0);
  for (double s : {0.16, 0.17}) add(s, Outcome::accelerated, 4.0), add(s, Outcome::stopped, 1.0);
  const auto pts = regime_points(runs, o);
  const auto b = regime_boundaries(pts, runs, o);
  EXPECT_DOUBLE_EQ(b.B_low, 0.12);
  EXPECT_DOUBLE_EQ(b.B_high, 0.15);
  EXPECT_DOUBLE_EQ(b.below_B, 0.11);
  EXPECT_NEAR(b.A_B, 0.115, 1e-12);
  ASSERT_EQ(b.isolated_steady.size(), 1u);
  EXPECT_DOUBLE_EQ(b.isolated_steady[0], 0.07);
  EXPECT_DOUBLE_EQ(b.first_moving, 0.07);
  EXPECT_DOUBLE_EQ(b.first_accelerated, 0.14);
  EXPECT_DOUBLE_EQ(b.last_steady, 0.15);
  EXPECT_DOUBLE_EQ(b.C_from, 0.16);
  EXPECT_TRUE(b.band_depends_on_start);
  EXPECT_EQ(b.points_with_two_steady, 2);
  EXPECT_EQ(b.points_same_velocity, 2);
  ASSERT_EQ(b.u0.size(), 2u);  // u0 = 1 stops in a third of its B runs and in all its C runs
  EXPECT_NEAR(b.stopped_in_B[0], 2.0 / 6.0, 1e-12);
  EXPECT_NEAR(b.stopped_in_C[0], 1.0, 1e-12);
  EXPECT_NEAR(b.stopped_in_B[1], 0.0, 1e-12);
  EXPECT_NEAR(b.stopped_in_C[1], 0.0, 1e-12);
  EXPECT_EQ(pts[1].label, "A");
  EXPECT_EQ(pts[3].label, "B");
  EXPECT_EQ(pts[5].label, "B|C");
  EXPECT_EQ(pts[7].label, "C");
  // A grid that starts inside B does not bracket A/B: not measured, not its first point.
  std::vector<RegimeRun> from_B(runs.begin() + 6, runs.end());  // from sin theta = 0.12
  const auto pts_B = regime_points(from_B, o);
  const auto b_B = regime_boundaries(pts_B, from_B, o);
  EXPECT_DOUBLE_EQ(b_B.B_low, 0.12);
  EXPECT_TRUE(std::isnan(b_B.A_B));
  const Reference ref = Reference::load();
  for (const auto& c : compare_regimes(b_B, ref))
    if (c.id == "regimes.A_B") {
      EXPECT_EQ(c.verdict, Verdict::not_measured);
      EXPECT_EQ(c.measured, "below the grid: steady starts from its first point, 0.12");
    }
}

TEST(RegimesStudy, ComparisonFlagsBoundariesThatDisagree) {
  const Reference ref = Reference::load();
  ASSERT_TRUE(ref.loaded()) << ref.problem();
  const RegimeBoundaries good = found(0.115, 0.145, 0.145, 0.15, 0.16, true, 3, 3);
  for (const auto& c : compare_regimes(good, ref)) EXPECT_EQ(c.verdict, Verdict::agree) << c.id << " " << c.measured;
  // Every start stopped between 0.22 and 0.30: the band does not depend on the start.
  const RegimeBoundaries bad = found(0.20, 0.22, 0.30, 0.22, 0.30, false, 3, 1);
  for (const auto& c : compare_regimes(bad, ref)) EXPECT_EQ(c.verdict, Verdict::disagree) << c.id << " " << c.measured;
  RegimeBoundaries none;  // nothing seen on the grid
  for (const auto& c : compare_regimes(none, ref)) EXPECT_EQ(c.verdict, Verdict::not_measured) << c.id;
}

// The case: at sin theta = 0.3 with no threshold in reach (1e30) a
// disk whose E grows a hundredfold by t_max was called "steady". The growth
// test over the final window never calls it steady: accelerated where the
// window holds 32 correlation times of E, else undecided at t_max (E of a
// disk in long flights has a correlation time of ~30 here). The
// threshold-only class stays beside it, and the two are counted as differing.
TEST(RegimesStudy, GrowingWithoutThresholdIsNeverSteady) {
  RegimesOptions o = options(0.30, {3.0}, 3, 1000.0);
  o.accelerated_above = 1e30;
  const RegimesResult r = run_regimes(o);
  ASSERT_EQ(r.runs.size(), 3u);
  for (const auto& x : r.runs) {
    EXPECT_EQ(x.threshold_outcome, Outcome::steady);
    EXPECT_TRUE(x.outcome == Outcome::accelerated || x.outcome == Outcome::undecided) << x.growth;
    EXPECT_GT(x.max_E, 1000.0);
  }
  EXPECT_EQ(r.points.at(0).steady, 0);
  EXPECT_EQ(r.points.at(0).disagree, 3);
}
