// The cluster tracker on seeded synthetic rings whose truth is known: one
// broad body whose outline flickers and breaks into pieces (the fig. 4 case
// that the first tracker cut into 189 tracks) must be one track; two bodies
// two tracks; a body that forms and dissolves one track with its birth,
// death and lifetime; two bodies that run into each other one merger.

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <numbers>

#include <gtest/gtest.h>

#include "libanalysis/clusters/bodies.hpp"
#include "libanalysis/clusters/tracking.hpp"
#include "libanalysis/common/rng.hpp"
#include "synthetic.hpp"

using namespace granflow::analysis;
using namespace granflow::analysis::test;

namespace {

// The tracker as analyse_flow runs it: bodies with hysteresis, dense runs
// closer than 10 d merged.
ClusterTracks track(const DiskRun& r, double u, const TrackingOptions& o = {}) {
  std::vector<std::vector<Body>> bodies;
  std::vector<double> x(r.n), y(r.n, 0.0);
  for (const auto& xy : r.frames) {
    for (std::size_t i = 0; i < r.n; ++i) x[i] = xy[2 * i];
    bodies.push_back(find_bodies(x, y, r.L, ClusterOptions{}, 10.0, o.continue_fraction));
  }
  return track_clusters(r.frame_time, bodies, r.L, u, o);
}

std::size_t frames_with_more_than_one(const ClusterTracks& k) {
  std::size_t s = 0;
  for (std::size_t c : k.count) s += c > 1;
  return s;
}

// n_body disks confined to a band of width W around centre(t) (a wall
// pushing back at rate 1 outside it, free random walk inside), the rest a gas
// at v_gas with a 3 % speed spread. All disks diffuse with D = 0.5: inside
// the band the disks rearrange within tens of time units, so the smoothed
// density inside wanders around its mean of ~2.6 x n / L, against the
// cluster threshold of 2: the outline dips under it, breaks into pieces and
// joins again, as fig. 4's broad body does.
DiskRun banded_run(Rng& rng, double L, std::size_t n, std::size_t bands, std::size_t n_body, double W, double t1,
                   const std::function<double(std::size_t, double)>& centre, double v_gas, double frame_dt) {
  std::vector<double> X(n), gas_v(n);
  for (std::size_t i = 0; i < n; ++i) {
    gas_v[i] = v_gas * (1.0 + 0.03 * rng.normal());
    X[i] = i < bands * n_body ? centre(i / n_body, 0.0) + W * (rng.uniform() - 0.5) : L * rng.uniform();
  }
  const double h = 0.05;
  auto v = [=](std::size_t i, double x, double t) {
    if (i >= bands * n_body) return gas_v[i];
    const std::size_t b = i / n_body;
    const double vc = (centre(b, t + h) - centre(b, t)) / h;
    const double off = std::remainder(x - centre(b, t), L);
    const double out = std::fabs(off) - 0.5 * W;
    return vc - (out > 0.0 ? std::copysign(out, off) : 0.0);
  };
  return simulate_disks(rng, L, X, t1, h, frame_dt, 0.5, v);
}

}  // namespace

TEST(Tracking, ABodyThatBreaksIntoPiecesAndJoinsAgainIsOneTrack) {
  // L = 500: a body of two halves (50 disks in 25 d each) at speed 4 through
  // 400 gas disks at 5, the halves' centres s(t) = 25 + 15 (1 - cos(2 pi t /
  // 300)) apart: the gap between them opens from 0 to 30 d and closes again
  // every 300, so for part of each cycle the body is two runs farther apart
  // than merge_gap (fig. 4's broad cluster does this). 16 laps in t = 2000,
  // frames every 2, diffusion D = 0.5 rearranging the disks inside.
  Rng rng(41);
  const double L = 500.0, vc = 4.0, T = 2000.0;
  auto centre = [=](std::size_t half, double t) {
    const double s = 25.0 + 15.0 * (1.0 - std::cos(2.0 * std::numbers::pi * t / 300.0));
    return 50.0 + vc * t + (half == 0 ? -0.5 : 0.5) * s;
  };
  for (int rep = 0; rep < 3; ++rep) {
    const DiskRun r = banded_run(rng, L, 500, 2, 50, 25.0, T, centre, 5.0, 2.0);
    const ClusterTracks k = track(r, 4.8);
    ASSERT_EQ(k.clusters.size(), 1u) << rep;
    const TrackedCluster& c = k.clusters[0];
    EXPECT_TRUE(c.born_before);
    EXPECT_TRUE(c.alive_at_end);
    EXPECT_FALSE(c.dissolved());
    EXPECT_NEAR(c.speed, vc, 0.02 * vc);
    EXPECT_NEAR(c.laps, vc * T / L, 0.02 * vc * T / L);
    EXPECT_EQ(k.max_count, 1u);
    // The body was seen in two pieces for part of every cycle (else this test
    // would not exercise the piece handling), and not all the time.
    EXPECT_GT(c.frames_in_pieces, c.time.size() / 10) << rep;
    EXPECT_LT(c.frames_in_pieces, c.time.size()) << rep;
    std::printf("[ measured ] body in two halves, rep %d: %zu track(s), seen in pieces in %zu of %zu frames\n", rep,
                k.clusters.size(), c.frames_in_pieces, c.time.size());
  }
}

TEST(Tracking, TwoBodiesAreTwoTracks) {
  Rng rng(42);
  const double L = 500.0, vc = 4.0;
  for (int rep = 0; rep < 3; ++rep) {
    const DiskRun r = banded_run(rng, L, 500, 2, 80, 50.0, 2000.0,
                                 [=](std::size_t b, double t) { return 50.0 + 0.5 * L * static_cast<double>(b) + vc * t; },
                                 5.0, 2.0);
    const ClusterTracks k = track(r, 4.8);
    ASSERT_EQ(k.clusters.size(), 2u) << rep;
    for (const TrackedCluster& c : k.clusters) {
      EXPECT_NEAR(c.speed, vc, 0.02 * vc);
      EXPECT_TRUE(c.born_before && c.alive_at_end);
    }
    EXPECT_EQ(k.max_count, 2u);
    // Half a ring apart all along.
    const double apart = std::remainder(k.clusters[1].centre.back() - k.clusters[0].centre.back(), L);
    EXPECT_NEAR(std::fabs(apart), 0.5 * L, 0.1 * L);
  }
}

TEST(Tracking, ABodyThatFormsAndDissolvesHasItsBirthDeathAndLifetime) {
  // A trap (a band 60 wide moving at 4) opens at t = 500: each of the disks
  // 0..99 that is inside it stays (free diffusion between its walls); the
  // gas at 5 overtakes the band at ~1 per unit time, so members are caught
  // at 100 / L = 0.2 per unit time on top of the 12 inside at t = 500 (all
  // by t ~ 940). They pile up at the band's rear first (diffusion length
  // sqrt(2 D 300) ~ 17): density 2 x n / L over ~25 d needs ~28 caught
  // (t ~ 580), over the whole band ~66 (t ~ 770). At t = 1500 they are
  // released with speeds 5 +- 10 %.
  Rng rng(43);
  const double L = 500.0, vc = 4.0, D = 0.5, W = 60.0, release = 1500.0;
  // The released band (sd^2 = W^2 / 12 + (0.5 tau)^2 + 2 D tau) falls under
  // the tracker's lower level (1.5 x n / L, over the gas's ~0.8) when its
  // Gaussian peak 100 / (sqrt(2 pi) sd) drops under 0.7.
  double tau_star = 0.0;
  while (100.0 / (std::sqrt(2.0 * std::numbers::pi) *
                  std::sqrt(W * W / 12.0 + 0.25 * tau_star * tau_star + 2.0 * D * tau_star)) > 0.7)
    tau_star += 0.5;
  for (int rep = 0; rep < 3; ++rep) {
    std::vector<double> X(500), gas_v(500);
    for (std::size_t i = 0; i < 500; ++i) {
      X[i] = L * rng.uniform();
      gas_v[i] = 5.0 * (1.0 + (i < 100 ? 0.1 : 0.03) * rng.normal());
    }
    auto caught = std::make_shared<std::vector<char>>(100, 0);
    auto v = [=](std::size_t i, double x, double t) {
      if (i >= 100 || t < 500.0 || t >= release) return gas_v[i];
      const double off = std::remainder(x - (50.0 + vc * t), L);
      const double out = std::fabs(off) - 0.5 * W;
      if (!(*caught)[i]) {
        if (out > 0.0) return gas_v[i];
        (*caught)[i] = 1;
      }
      return vc - (out > 0.0 ? std::copysign(out, off) : 0.0);
    };
    const DiskRun run = simulate_disks(rng, L, X, 2500.0, 0.05, 2.0, D, v);
    const ClusterTracks k = track(run, 4.9);
    ASSERT_EQ(k.clusters.size(), 1u) << rep;
    const TrackedCluster& c = k.clusters[0];
    EXPECT_FALSE(c.born_before);
    EXPECT_FALSE(c.alive_at_end);
    EXPECT_FALSE(c.merged);
    EXPECT_TRUE(c.dissolved());
    EXPECT_GT(c.birth, 560.0);
    EXPECT_LT(c.birth, 800.0);
    EXPECT_GT(c.death, release);
    // Noise in the smoothed density (sd ~ 0.3 at this level over the
    // smoothing window) keeps a faint outline up to ~half as long again.
    EXPECT_LT(c.death, release + 1.5 * tau_star);
    EXPECT_NEAR(c.speed, vc, 0.05 * vc);  // includes its forming and spreading ends
    std::printf("[ measured ] forming and dissolving body, rep %d: birth %.1f, death %.1f (release + tau* = %.1f), "
                "lifetime %.1f\n", rep, c.birth, c.death, release + tau_star, c.death - c.birth);
  }
}

TEST(Tracking, TwoBodiesThatMeetMergeIntoOneTrack) {
  // Body 0 at speed 4 from x = 50, body 1 at 3 from x = 250: they meet at
  // t = 200 and go on together at 3.5.
  Rng rng(44);
  const double L = 500.0;
  auto centre = [](std::size_t b, double t) {
    if (t >= 200.0) return 850.0 + 3.5 * (t - 200.0);
    return b == 0 ? 50.0 + 4.0 * t : 250.0 + 3.0 * t;
  };
  for (int rep = 0; rep < 3; ++rep) {
    const DiskRun r = banded_run(rng, L, 500, 2, 80, 40.0, 1500.0, centre, 5.0, 2.0);
    const ClusterTracks k = track(r, 4.5);
    ASSERT_EQ(k.clusters.size(), 2u) << rep;
    std::size_t merged = 0, alive = 0;
    for (const TrackedCluster& c : k.clusters) {
      EXPECT_TRUE(c.born_before);
      EXPECT_FALSE(c.dissolved());
      if (c.merged) {
        ++merged;
        // The centres meet at t = 200, closing at 1 per unit time. The tracks
        // join when the outlines (40 wide, plus ~2 sigma = 4 each side at the
        // lower level) come within merge_gap = 10 (one detection) or the
        // predicted outlines touch: centres ~40 + 8 + 10 + 2 (speed margin)
        // = 60 apart, t ~ 140; never later than the meeting.
        EXPECT_GT(c.death, 120.0);
        EXPECT_LT(c.death, 200.0);
      }
      if (c.alive_at_end) {
        ++alive;
        EXPECT_NEAR(c.time.back(), 1500.0, 1e-9);
      }
    }
    EXPECT_EQ(merged, 1u);
    EXPECT_EQ(alive, 1u);
    EXPECT_EQ(k.count.back(), 1u);
    EXPECT_EQ(frames_with_more_than_one(k) > 0, true);  // two at once before they met
  }
}

TEST(Tracking, ABodyThatSplitsBecomesTwoTracks) {
  // Two halves (50 disks in 25 d each, centres 25 apart) travel together at 4
  // until t = 500; then the front half goes on at 4 and the rear one slows to
  // 3.6. They are one body while the gap is no longer than the pieces
  // (extent <= 2 x covered, ~2 x 29 at the lower level): centres ~87 apart,
  // at t ~ 500 + 62 / 0.4 ~ 655. By t = 1200 they are 305 apart (195 round
  // the other side): two bodies to the end.
  Rng rng(45);
  const double L = 500.0, T = 1200.0;
  auto centre = [](std::size_t half, double t) {
    const double tt = std::min(t, 500.0);
    return half == 1 ? 75.0 + 4.0 * t : 50.0 + 4.0 * tt + 3.6 * (t - tt);
  };
  for (int rep = 0; rep < 3; ++rep) {
    const DiskRun r = banded_run(rng, L, 500, 2, 50, 25.0, T, centre, 5.0, 2.0);
    const ClusterTracks k = track(r, 4.8);
    ASSERT_EQ(k.clusters.size(), 2u) << rep;
    const TrackedCluster& a = k.clusters[0];  // in order of birth
    const TrackedCluster& b = k.clusters[1];
    EXPECT_TRUE(a.born_before && a.alive_at_end && !a.merged);
    EXPECT_TRUE(!b.born_before && b.alive_at_end && !b.merged);
    EXPECT_GT(b.birth, 550.0);
    EXPECT_LT(b.birth, 800.0);
    // Each goes on with one half: over the last 400, one at 4, one at 3.6.
    auto late_speed = [](const TrackedCluster& c) {
      std::size_t i = 0;
      while (c.time[i] < 800.0) ++i;
      return (c.centre.back() - c.centre[i]) / (c.time.back() - c.time[i]);
    };
    const double va = late_speed(a), vb = late_speed(b);
    EXPECT_NEAR(std::max(va, vb), 4.0, 0.02 * 4.0);
    EXPECT_NEAR(std::min(va, vb), 3.6, 0.02 * 3.6);
    EXPECT_EQ(k.max_count, 2u);
    std::printf("[ measured ] splitting body, rep %d: second track born at %.1f; late speeds %.3f and %.3f\n", rep,
                b.birth, va, vb);
  }
}
