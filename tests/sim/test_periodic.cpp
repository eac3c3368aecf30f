// Periodic x: minimum-image pairs, the pair list against brute force, crossings of L/2.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "libsim/core/random.hpp"
#include "libsim/forces/pair_term.hpp"
#include "libsim/neighbor/close_pairs.hpp"
#include "libsim/neighbor/pair_list.hpp"
#include "libsim/run/free_flight.hpp"
#include "libsim/run/run.hpp"
#include "scenes.hpp"

using namespace granflow;

TEST(Periodic, PairAcrossTheBoundaryFeelsTheSameForceAsInside) {
  // The same approach inside the box and straddling x = 0; compare once in contact.
  auto accel_of = [](double x1, double x2) {
    sim::Run run(test::scene({"scene.n=2", "effects.gravity=off", "effects.base=off", "initial.layout=list",
                              "initial.x=" + std::to_string(x1) + "," + std::to_string(x2), "initial.y=3,3.2",
                              "initial.u=1,-1", "initial.v=0,0.1"}));
    run.advance(150);  // |r| = d near step 100; the contact lasts about 100 steps
    return std::array{run.accel().ax[0], run.accel().ay[0], run.accel().ax[1], run.accel().ay[1],
                      run.state().omega[0]};
  };
  const double L = 20.04;
  const auto inside = accel_of(10.0 - 0.5, 10.0 + 0.5);
  const auto across = accel_of(L - 0.5, 0.5);
  ASSERT_LT(inside[0], -1.0);  // they touch and push apart
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(across[k], inside[k], 1e-9 * std::abs(inside[0])) << k;
}

namespace {

using Pairs = std::set<std::pair<std::uint32_t, std::uint32_t>>;

// The list's pairs, checking its layout on the way: each pair once, under
// its smaller index, rows in increasing j, each entry's owner its row.
Pairs listed_pairs(const sim::PairList& list) {
  Pairs got;
  for (std::uint32_t i = 0; i + 1 < list.row_start().size(); ++i)
    for (std::uint32_t e = list.row_start()[i]; e < list.row_start()[i + 1]; ++e) {
      const std::uint32_t j = list.neighbour()[e];
      EXPECT_LT(i, j);
      EXPECT_EQ(list.owner()[e], i);
      if (e > list.row_start()[i]) {
        EXPECT_LT(list.neighbour()[e - 1], j) << "row " << i << " out of order";
      }
      EXPECT_TRUE(got.insert({i, j}).second) << "pair listed twice";
    }
  return got;
}

// Every pair closer than rc, to the nearest image in x.
Pairs brute_force_pairs(const sim::State& s, double L, double rc) {
  Pairs want;
  for (std::uint32_t i = 0; i < s.size(); ++i)
    for (std::uint32_t j = i + 1; j < s.size(); ++j) {
      double dx = s.x[j] - s.x[i];
      dx -= L * std::nearbyint(dx / L);
      if (dx * dx + (s.y[j] - s.y[i]) * (s.y[j] - s.y[i]) < rc * rc) want.insert({i, j});
    }
  return want;
}

// n disks placed by place(i, rng, x, y), from a random stream of this seed.
template <class Place>
sim::State disks(std::size_t n, std::uint64_t seed, Place place) {
  sim::State s;
  s.resize(n, false);
  sim::Random rng(seed);
  for (std::size_t i = 0; i < n; ++i) place(i, rng, s.x[i], s.y[i]);
  return s;
}

}  // namespace

TEST(PairList, MatchesBruteForceWithDisksFarAboveTheBase) {
  const double L = 50.1, skin = 0.3, rc = 1.3;
  const sim::State s = disks(400, 3, [&](std::size_t i, sim::Random& rng, double& x, double& y) {
    x = L * rng.uniform();
    // Most near the base, some leaping to 1e4, a few stacked far up together.
    y = i % 10 == 0 ? 1e4 + 3 * rng.uniform() : 1 + 6 * rng.uniform();
  });
  sim::PairList list(L, skin);
  list.build(s);
  EXPECT_EQ(listed_pairs(list), brute_force_pairs(s, L, rc));
  // Memory does not grow with height: the columns are fixed by L alone.
  EXPECT_EQ(list.columns(), static_cast<int>(std::floor(L / rc)));
  EXPECT_LE(list.neighbour().size(), 10 * s.size());
}

// A crowd: columns of more than 16 disks (sorted by std::sort, the others by
// insertion) and rows of more than 16 neighbours (likewise), beside lone
// disks, with ties in height broken by index.
TEST(PairList, MatchesBruteForceInACrowd) {
  const double L = 40.08, skin = 0.3, rc = 1.3;
  const sim::State s = disks(500, 9, [&](std::size_t i, sim::Random& rng, double& x, double& y) {
    const bool crowd = i % 2 == 0;
    x = crowd ? 10.0 + 2.0 * rng.uniform() : L * rng.uniform();
    y = i % 7 == 0 ? 2.0 : crowd ? 1.0 + 2.0 * rng.uniform() : 1.0 + 20.0 * rng.uniform();
  });
  sim::PairList list(L, skin);
  list.build(s);
  std::size_t longest_row = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    longest_row = std::max<std::size_t>(longest_row, list.row_start()[i + 1] - list.row_start()[i]);
  const Pairs got = listed_pairs(list);
  EXPECT_GT(longest_row, 16u);  // the crowd is one
  EXPECT_EQ(got.size(), list.neighbour().size());
  EXPECT_EQ(got, brute_force_pairs(s, L, rc));
}

// The references near a point (what the schedule asks before it moves a
// disk's reference instead of rebuilding) hold every disk whose reference
// lies within the cutoff, to the nearest image, after the build, after
// references have moved (some twice, some across x = 0 or L, some into a
// crowded column) and after a checkpoint's arrays were written back.
TEST(PairList, TheReferencesNearAPointHoldEveryReferenceWithinTheCutoff) {
  const double L = 30.06, skin = 0.3, rc = 1.3;
  const sim::State s = disks(300, 5, [&](std::size_t i, sim::Random& r, double& x, double& y) {
    x = i < 40 ? 7.0 + 0.5 * r.uniform() : L * r.uniform();  // a crowded column at x = 7
    y = 1 + 8 * r.uniform();
  });
  sim::Random rng(6);  // the points asked about and the moves
  sim::PairList list(L, skin);
  list.build(s);
  ASSERT_TRUE(list.indexes_refs());  // enough disks for the columns (fewer are scanned whole)
  auto check = [&](const char* when) {
    int within = 0;
    for (int q = 0; q < 400; ++q) {
      const double x = q < 40 ? 7.2 : q < 80 ? L * (1.0 - 1e-3 * rng.uniform()) : L * rng.uniform();
      const double y = q == 0 ? 5.0 : 1 + 8 * rng.uniform();
      std::set<std::uint32_t> seen;
      list.for_each_ref_near(x, [&](std::uint32_t j) { EXPECT_TRUE(seen.insert(j).second) << when << ": " << j << " twice"; });
      for (std::uint32_t j = 0; j < s.size(); ++j) {
        const double dx = sim::FreeFlight::wrap_dx(x - list.x_ref()[j], L), dy = y - list.y_ref()[j];
        if (dx * dx + dy * dy < rc * rc) {
          ++within;
          EXPECT_TRUE(seen.count(j)) << when << ": reference " << j << " within the cutoff of (" << x << ", " << y
                                     << ") was not visited";
        }
      }
    }
    EXPECT_GT(within, 400) << when;  // the test looked at many
  };
  check("after the build");
  for (int m = 0; m < 200; ++m) {
    const auto i = static_cast<std::size_t>(rng.uniform() * static_cast<double>(s.size()));
    double x = list.x_ref()[i] + 0.3 * (rng.uniform() - 0.5);
    x -= L * std::floor(x / L);
    const double y = m % 3 == 0 ? 7.0 : list.y_ref()[i];
    list.move_ref(i, m % 5 == 0 ? 7.1 : x, y);
  }
  check("after moves");
  std::vector<sim::NamedArray> arrays;
  list.collect_arrays(arrays, "");
  std::size_t far = 0;  // a disk whose reference is far from x = 7.2
  while (std::abs(sim::FreeFlight::wrap_dx(list.x_ref()[far] - 7.2, L)) <= 2 * rc) ++far;
  for (auto& a : arrays) {  // as a restore writes them: its reference at (7.2, 5)
    if (a.name == "x_ref") std::get<std::vector<double>*>(a.ref)->at(far) = 7.2;
    if (a.name == "y_ref") std::get<std::vector<double>*>(a.ref)->at(far) = 5.0;
  }
  check("after a restore");
}

// The list is due a rebuild when, and only when, some disk has moved more than skin/2
// from where it was built, whichever disk it is (the first, one in the middle
// of a vector's lanes, the last of a ragged tail), with a move across the
// periodic boundary counted by its short way round.
TEST(PairList, DueARebuildExactlyWhenADiskHasMovedMoreThanHalfTheSkin) {
  const double L = 30.06, skin = 0.3, half_skin = 0.5 * skin;
  for (const std::size_t n : {std::size_t{1}, std::size_t{13}, std::size_t{29}}) {
    sim::State s;
    s.resize(n, false);
    for (std::size_t i = 0; i < n; ++i) {
      s.x[i] = 0.05 + 2.0 * static_cast<double>(i);
      s.y[i] = 1.0 + 0.1 * static_cast<double>(i % 3);
    }
    sim::PairList list(L, skin);
    list.build(s);
    for (const std::size_t i : {std::size_t{0}, n / 2, n - 1}) {
      const double x0 = s.x[i], y0 = s.y[i];
      s.y[i] = y0 + 0.99 * half_skin;  // just within: still valid
      EXPECT_FALSE(list.needs_rebuild(s)) << "n " << n << ", disk " << i << " at 0.99 skin/2";
      s.y[i] = y0 + 1.01 * half_skin;
      EXPECT_TRUE(list.needs_rebuild(s)) << "n " << n << ", disk " << i << " at 1.01 skin/2";
      s.y[i] = y0;
      s.x[i] = x0 - 0.1;  // across x = 0 for disk 0 (x = 0.05 -> L - 0.05): 0.1, not L - 0.1
      if (s.x[i] < 0.0) s.x[i] += L;
      EXPECT_FALSE(list.needs_rebuild(s)) << "n " << n << ", disk " << i << " moved 0.1 (across 0 if first)";
      s.x[i] = x0 - 0.2;
      if (s.x[i] < 0.0) s.x[i] += L;
      EXPECT_TRUE(list.needs_rebuild(s)) << "n " << n << ", disk " << i << " moved 0.2 (across 0 if first)";
      s.x[i] = x0;
      EXPECT_FALSE(list.needs_rebuild(s)) << "n " << n << ", every disk back where it was built";
    }
  }
}

// The close pairs of a list with a larger skin, as the all-disk pass uses
// them (brought up to date every step): every touching pair is among them at
// every step, in the list's order; each refresh holds exactly the pairs then
// within d + 0.3; and the list is rebuilt by its own rule, at the steps it
// would be without them (some disks drift fast, so it is).
TEST(ClosePairs, HoldEveryTouchingPairInTheListsOrderWhileTheDisksWander) {
  const double L = 40.08, close_skin = 0.3;
  sim::State s = disks(300, 17, [&](std::size_t, sim::Random& rng, double& x, double& y) {
    x = L * rng.uniform();
    y = 0.5 + 6.0 * rng.uniform();
  });
  sim::Random rng(5);
  std::vector<double> drift(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) drift[i] = i % 10 == 0 ? 0.01 * (rng.uniform() - 0.5) : 0.0;
  for (const double skin : {1.0, 0.6}) {
    sim::PairList list(L, skin);
    sim::ClosePairs close(close_skin);
    ASSERT_TRUE(close.narrower_than(list));
    std::int64_t refreshes = 0, checked = 0;
    for (int k = 0; k < 3000; ++k) {
      for (std::size_t i = 0; i < s.size(); ++i) {
        s.x[i] += drift[i] + 0.004 * (rng.uniform() - 0.5);
        s.x[i] -= L * std::floor(s.x[i] / L);
        s.y[i] = std::max(0.5, s.y[i] + 0.004 * (rng.uniform() - 0.5));
      }
      const bool due = list.needs_rebuild(s);
      const std::int64_t builds = list.builds();
      if (close.update(list, s)) ++refreshes;
      // The list by its own rule alone: rebuilt when (and only when) a disk moved skin/2.
      ASSERT_EQ(list.builds() - builds, due ? 1 : 0) << "step " << k << ", skin " << skin;
      Pairs got;
      for (std::size_t m = 0; m < close.entry().size(); ++m) {
        const std::uint32_t e = close.entry()[m];
        if (m > 0) {
          ASSERT_LT(close.entry()[m - 1], e) << "out of the list's order";
        }
        ASSERT_EQ(close.owner()[m], list.owner()[e]);
        ASSERT_EQ(close.neighbour()[m], list.neighbour()[e]);
        got.insert({close.owner()[m], close.neighbour()[m]});
      }
      if (refreshes != checked) {  // just refreshed: exactly the pairs within d + 0.3
        ASSERT_EQ(got, brute_force_pairs(s, L, 1.0 + close_skin)) << "step " << k << ", skin " << skin;
        checked = refreshes;
      }
      for (const auto& p : brute_force_pairs(s, L, 1.0))
        ASSERT_TRUE(got.count(p)) << "touching pair " << p.first << ", " << p.second << " missed at step " << k;
    }
    EXPECT_GT(refreshes, 20) << "skin " << skin;  // the disks moved past 0.15 many times
    EXPECT_GT(list.builds(), 3) << "skin " << skin;    // and past skin/2
    EXPECT_LE(2 * list.builds(), refreshes) << "skin " << skin;  // a refresh per 0.15 moved, a build per skin/2
  }
}

// Stepped, the list's skin changes no bit: the all-disk pass adds the same
// touching pairs in the same order, whichever pairs the list holds beyond them.
TEST(ClosePairs, ASteppedDenseFlowIsTheSameBitsAtAnySkin) {
  auto run_with = [](const std::string& skin) {
    sim::Run run(test::scene({"scene.n=30", "scene.n_s=20", "scene.sin_theta=0.35", "numerics.free_flight=step",
                              "numerics.skin=" + skin}));
    run.advance(200000);  // t = 20: the disks settle into a dense layer, touching
    return std::pair{run.state(), run.composition().pairs->stats().contacts};
  };
  const auto [a, contacts_a] = run_with("0.3");
  for (const std::string skin : {"0.6", "1.5"}) {
    const auto [b, contacts_b] = run_with(skin);
    EXPECT_EQ(contacts_b, contacts_a) << "skin " << skin;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a.x[i], b.x[i]) << "disk " << i << ", skin " << skin;
      ASSERT_EQ(a.y[i], b.y[i]) << "disk " << i << ", skin " << skin;
      ASSERT_EQ(a.vx[i], b.vx[i]) << "disk " << i << ", skin " << skin;
      ASSERT_EQ(a.omega[i], b.omega[i]) << "disk " << i << ", skin " << skin;
    }
  }
  EXPECT_GT(contacts_a, 100000);  // a dense flow: pairs touch all the time
}

TEST(Crossings, OneDiskThroughTheMiddleIsCountedOnceAtTheRightTime) {
  // No gravity, no base: x(t) = L/2 - 0.5 + t; it reaches L/2 at t = 0.5, and
  // wraps through x = 0 later, which is no crossing of L/2.
  const double L = 20.04;
  sim::Run run(test::scene({"scene.n=1", "effects.gravity=off", "effects.base=off", "initial.layout=list",
                            "initial.x=" + std::to_string(L / 2 - 0.5), "initial.y=5", "initial.u=1",
                            "scene.t_end=12"}));
  run.run();
  const auto& c = run.crossings();
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.direction[0], 1);
  EXPECT_EQ(c.particle[0], 1);
  EXPECT_NEAR(c.time[0], 0.5, 1e-9);
}

TEST(Crossings, NetCountEqualsNetDisplacementInAFlowingRun) {
  sim::Run run(test::scene({"scene.rho=0.6", "scene.t_end=60", "scene.seed=4"}));
  const auto& s = run.state();
  const double L = run.scene().L(), xf = run.scene().flux_plane();
  std::vector<double> X(s.x);  // unwrapped positions
  const std::vector<double> X0 = X;
  for (std::int64_t k = 0; k < run.scene().total_steps(); ++k) {
    const std::vector<double> before = s.x;
    run.step();
    for (std::size_t i = 0; i < s.size(); ++i) X[i] += s.x[i] - before[i] - L * std::nearbyint((s.x[i] - before[i]) / L);
  }
  std::int64_t expected = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    expected += static_cast<std::int64_t>(std::floor((X[i] - xf) / L) - std::floor((X0[i] - xf) / L));
  EXPECT_GT(run.crossings().size(), 50u);  // the flow moved
  EXPECT_EQ(run.crossings().net(), expected);
}

// The pair term owns the tangential history; the list only says, at each
// rebuild, which old entry a new one continues. A pair that stays listed keeps
// its u_t and last touch, a pair that leaves takes them nowhere, and a new pair
// starts untouched.
// A list rebuilt along a moving flow (its sort starting from the last
// build's order, its pairs found eight candidates at a time where the CPU
// has the lanes) is the list a fresh one builds one candidate at a time, and
// brute force's pairs: build after build, with each surviving pair's history
// carried to its new entry and none to a new pair. The flow drifts across
// x = L, a crowd holds columns of far more than eight disks in reach (runs
// longer than a block), and one build reshuffles every disk (the sort then
// starts afresh).
TEST(PairList, ARebuildAlongAFlowIsTheListBuiltAfresh) {
  const double L = 40.08, skin = 1.0;
  sim::State s = disks(600, 21, [&](std::size_t i, sim::Random& rng, double& x, double& y) {
    const bool crowd = i % 3 == 0;
    x = crowd ? 20.0 + 3.0 * rng.uniform() : L * rng.uniform();
    y = crowd ? 1.0 + 4.0 * rng.uniform() : 1.0 + 30.0 * rng.uniform();
  });
  sim::PairList along(L, skin);
  sim::PairHistory history;
  along.attach(&history);
  sim::Random rng(5);
  const auto code = [](std::uint32_t i, std::uint32_t j) { return 1000.0 * i + j; };
  std::size_t carried = 0, fresh_pairs = 0, longest_row = 0;
  for (int b = 0; b < 30; ++b) {
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (b == 15) {
        s.x[i] = L * rng.uniform();
        s.y[i] = 1.0 + 30.0 * rng.uniform();
        continue;
      }
      s.x[i] = std::fmod(s.x[i] + 0.7 + 0.8 * (rng.uniform() - 0.5), L);
      s.y[i] = std::max(1.0, s.y[i] + 0.8 * (rng.uniform() - 0.5));
    }
    along.build(s);
    sim::PairList fresh(L, skin);
    fresh.use_lanes(false);
    fresh.build(s);
    ASSERT_EQ(along.row_start(), fresh.row_start()) << "build " << b;
    ASSERT_EQ(along.neighbour(), fresh.neighbour()) << "build " << b;
    ASSERT_EQ(along.owner(), fresh.owner()) << "build " << b;
    ASSERT_EQ(listed_pairs(along), brute_force_pairs(s, L, 1.0 + skin)) << "build " << b;
    for (std::size_t e = 0; e < along.neighbour().size(); ++e) {
      const std::uint32_t i = along.owner()[e], j = along.neighbour()[e];
      if (b > 0 && along.continued_from()[e] >= 0) {
        ++carried;
        ASSERT_EQ(history.u_t[e], code(i, j)) << "build " << b << ", pair " << i << "-" << j;
        ASSERT_EQ(history.last[e], b - 1);
      } else {
        ++fresh_pairs;
        ASSERT_EQ(history.u_t[e], 0.0);
        ASSERT_EQ(history.last[e], -2);
      }
      history.u_t[e] = code(i, j);
      history.last[e] = b;
    }
    for (std::size_t i = 0; i < s.size(); ++i)
      longest_row = std::max<std::size_t>(longest_row, along.row_start()[i + 1] - along.row_start()[i]);
  }
  EXPECT_GT(carried, 10u * fresh_pairs / 100);  // most pairs carry on from build to build, some are new
  EXPECT_GT(fresh_pairs, 1000u);
  EXPECT_GT(longest_row, 16u);  // the crowd's runs span blocks
}

TEST(PairList, ARebuildCarriesEachSurvivingPairsHistoryToItsNewEntry) {
  const double L = 20.04, skin = 0.3;
  sim::State s;
  s.resize(4, false);
  s.x = {1.0, 2.1, 8.0, 15.0};  // 0-1 listed; 2 and 3 alone
  s.y = {1.5, 1.5, 1.5, 1.5};
  sim::PairList list(L, skin);
  sim::PairHistory history;
  list.attach(&history);
  list.build(s);
  ASSERT_EQ(list.neighbour().size(), 1u);
  ASSERT_EQ(history.u_t.size(), 1u);
  EXPECT_EQ(history.last[0], -2);  // new: never touched
  history.u_t[0] = 0.125;
  history.last[0] = 41;
  // Disk 2 comes next to disk 1 (entry 1-2 is new, listed after 0-1 under its owners).
  s.x[2] = 3.2;
  list.build(s);
  ASSERT_EQ(list.neighbour().size(), 2u);
  EXPECT_EQ(list.owner()[0], 0u);
  EXPECT_EQ(list.neighbour()[0], 1u);
  EXPECT_EQ(history.u_t[0], 0.125);
  EXPECT_EQ(history.last[0], 41);
  EXPECT_EQ(list.owner()[1], 1u);
  EXPECT_EQ(history.u_t[1], 0.0);
  EXPECT_EQ(history.last[1], -2);
  // Disk 0 leaves: its pair's history goes with it.
  s.x[0] = 12.0;
  list.build(s);
  ASSERT_EQ(list.neighbour().size(), 1u);
  EXPECT_EQ(list.owner()[0], 1u);
  EXPECT_EQ(history.u_t[0], 0.0);
}
