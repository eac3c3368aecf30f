// Free flight in one jump (numerics.free_flight = jump): what it must keep.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "libsim/core/errors.hpp"
#include "libsim/io/checkpoint.hpp"
#include "libsim/observe/energy.hpp"
#include "libsim/core/random.hpp"
#include "libsim/run/flight_bounds.hpp"
#include "libsim/run/run.hpp"
#include "libsim/run/throughput.hpp"
#include "libsim/state/disk_range.hpp"
#include "scenes.hpp"

using namespace granflow;

namespace {

sim::Scene with_mode(std::vector<std::string> sets, const char* mode) {
  sets.push_back(std::string("numerics.free_flight=") + mode);
  return sim::parse_scene_text("", "test", sets);
}

// The scene run to its end stepped and with jumps, each from the same start.
struct BothModes {
  sim::Run step, jump;
  explicit BothModes(const std::vector<std::string>& sets)
      : step(with_mode(sets, "step")), jump(with_mode(sets, "jump")) {
    step.run(nullptr, {});
    jump.run(nullptr, {});
  }
};

bool same_bits(const sim::State& a, const sim::State& b) {
  return a.step == b.step && a.x == b.x && a.y == b.y && a.vx == b.vx && a.vy == b.vy && a.phi == b.phi &&
         a.omega == b.omega;
}

// Twenty disks at rho = 1 on the slope of fig. 2: bounces, collisions and free flight.
const std::vector<std::string> kFlow{"scene.n=20", "scene.t_end=30"};

}  // namespace

// A disk thrown high flies on its parabola in one jump: the same path as
// stepping to round-off, for a small fraction of the work.
TEST(FreeFlight, ALongFlightIsTheSteppedParabolaForAFewPercentOfTheSteps) {
  const std::vector<std::string> thrown{"scene.n=1", "initial.layout=list", "initial.x=3", "initial.y=40",
                                        "initial.u=0.5", "initial.v=2", "scene.t_end=5"};
  BothModes both(thrown);
  sim::Run &step = both.step, &jump = both.jump;
  const sim::State &a = step.state(), &b = jump.state();
  ASSERT_EQ(a.step, b.step);
  // Still in the air at t = 5 (y = 40 + 2 t - cos(theta) t^2 / 2 > 20).
  EXPECT_GT(b.y[0], 20.0);
  EXPECT_NEAR(b.y[0], a.y[0], 1e-10);
  EXPECT_NEAR(b.x[0], a.x[0], 1e-10);
  EXPECT_NEAR(b.vx[0], a.vx[0], 1e-11);
  EXPECT_NEAR(b.vy[0], a.vy[0], 1e-11);
  // Against the exact parabola too: the jump's own error is round-off.
  const double t = 5.0, c = std::sqrt(1.0 - 0.45 * 0.45);
  EXPECT_NEAR(b.y[0], 40.0 + 2.0 * t - 0.5 * c * t * t, 1e-10);
  const auto& counters = jump.free_flight()->counters();
  EXPECT_LT(counters.active_disk_steps, b.step / 20);  // stepped for under 5 % of the steps
  EXPECT_EQ(counters.contact_disk_steps, 0);
}

// The bounces are the stepped ones: a disk dropped onto the base lands, and the
// contacts are integrated by the same integrator, so the rebound speed agrees
// with stepping to round-off (the flight before it differs only by round-off).
TEST(FreeFlight, ABounceOnTheBaseReboundsAsWhenStepped) {
  const std::vector<std::string> drop{"scene.n=1", "initial.layout=list", "initial.x=5.3", "initial.y=6",
                                      "scene.sin_theta=0", "scene.t_end=4", "output.energy_every=0.01"};
  BothModes both(drop);
  sim::Run &step = both.step, &jump = both.jump;
  const auto &es = step.energy(), &ej = jump.energy();
  ASSERT_EQ(es.size(), ej.size());
  double worst = 0.0, peak = 0.0;
  for (std::size_t k = 0; k < es.size(); ++k) {
    worst = std::max(worst, std::abs(es.mean_E[k] - ej.mean_E[k]));
    peak = std::max(peak, es.mean_E[k]);
  }
  EXPECT_GT(jump.free_flight()->counters().contact_disk_steps, 0);  // it did land
  EXPECT_LT(worst, 1e-9 * peak);
}

TEST(FreeFlight, SameSceneSameBits) {
  sim::Run a(with_mode(kFlow, "jump")), b(with_mode(kFlow, "jump"));
  a.run(nullptr, {});
  b.run(nullptr, {});
  EXPECT_TRUE(same_bits(a.state(), b.state()));
  EXPECT_EQ(a.crossings().time, b.crossings().time);
  EXPECT_GT(a.crossings().size(), 0u);
  EXPECT_GT(a.free_flight()->counters().frees, 100);  // the jumps were taken
}

// A checkpoint holds the schedule (who is free, since when, until when): a run
// restored from it ends with the same bits as the run that went straight on.
TEST(FreeFlight, CheckpointAndRestoreGiveTheSameBits) {
  const auto dir = std::filesystem::temp_directory_path() / ("granflow-ff-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "c.ckpt").string();
  sim::Run straight(with_mode(kFlow, "jump"));
  straight.run(nullptr, {});

  std::vector<std::string> half = kFlow;
  half.push_back("scene.t_end=30");
  sim::Run first(with_mode(half, "jump"));
  first.advance(123457);  // mid-flight for many disks
  ASSERT_GT(first.free_flight()->free_count(), 0u);
  sim::write_checkpoint(path, first, 0);
  sim::Run second(with_mode(half, "jump"));
  sim::restore_checkpoint(path, second);
  EXPECT_TRUE(same_bits(second.state(), first.state()));
  second.run(nullptr, {});
  EXPECT_TRUE(same_bits(second.state(), straight.state()));
  std::filesystem::remove_all(dir);
}

// What the schedule is for: in a dilute flow most disk-steps are not stepped.
TEST(FreeFlight, InDiluteFlowFewDiskStepsAreStepped) {
  sim::Run run(with_mode(kFlow, "jump"));
  run.run(nullptr, {});
  const auto& c = run.free_flight()->counters();
  const double all = 20.0 * static_cast<double>(run.state().step);
  EXPECT_LT(static_cast<double>(c.active_disk_steps), 0.25 * all);
  EXPECT_LE(c.contact_disk_steps, c.active_disk_steps);
  // What the bench reads off the counters: every step the clock did not jump
  // over stepped between one and all 20 disks, and every try either freed
  // its disk or failed for one of the two reasons counted.
  EXPECT_GT(c.active_steps, 0);
  EXPECT_LT(c.active_steps, run.state().step);
  EXPECT_GE(c.active_disk_steps, c.active_steps);
  EXPECT_LE(c.active_disk_steps, 20 * c.active_steps);
  EXPECT_GT(c.tries_blocked + c.tries_short, 0);
  EXPECT_EQ(c.tries, c.frees + c.tries_blocked + c.tries_short);
}

// The run loop takes the steps up to the next sample in one call, in either
// mode: the same steps, in the same order, as stepping one at a time, and
// the samples at their steps.
TEST(FreeFlight, TheRunLoopsChunksAreTheStepsOneByOne) {
  for (const char* mode : {"step", "jump"}) {
    std::vector<std::string> sets = kFlow;
    sets.push_back("output.energy_every=0.7");
    sim::Run chunked(with_mode(sets, mode)), one_by_one(with_mode(sets, mode));
    chunked.run(nullptr, {});
    while (one_by_one.state().step < chunked.state().step) one_by_one.step();
    EXPECT_TRUE(same_bits(chunked.state(), one_by_one.state())) << mode;
    EXPECT_EQ(chunked.crossings().step, one_by_one.crossings().step) << mode;
    EXPECT_EQ(chunked.crossings().particle, one_by_one.crossings().particle) << mode;
    if (std::string(mode) == "jump") {
      // A chunk steps the active disks for as long as the schedule keeps the
      // same ones (Run::step_active): the same steps, frees and wakes as one call a step.
      const sim::FlightCounters &a = chunked.free_flight()->counters(), &b = one_by_one.free_flight()->counters();
      EXPECT_GT(a.frees, 50) << mode;
      EXPECT_EQ(a.active_steps, b.active_steps);
      EXPECT_EQ(a.active_disk_steps, b.active_disk_steps);
      EXPECT_EQ(a.contact_disk_steps, b.contact_disk_steps);
      EXPECT_EQ(a.frees, b.frees);
      EXPECT_EQ(a.wakes, b.wakes);
    }
    const auto& steps = chunked.energy().step;
    ASSERT_EQ(steps.size(), 44u) << mode;  // t = 0, 0.7, ..., 29.4, and the end at 30
    for (std::size_t k = 0; k + 1 < steps.size(); ++k) EXPECT_EQ(steps[k], static_cast<std::int64_t>(7000 * k)) << mode;
    EXPECT_EQ(steps.back(), 300000) << mode;
  }
}

// The bench's shares are the counters' ratios over its timed windows: the
// disk-steps stepped are the steps with a disk stepped times the disks in
// each, and the failed tries a part of all tries.
TEST(FreeFlight, TheBenchSharesAreTheCountersOverItsWindows) {
  sim::Run warm(with_mode(kFlow, "step"));
  warm.advance(100000);
  const auto [a, b] = sim::measure_step_and_jump(warm.scene(), warm.state(), 50000, 2);
  EXPECT_EQ(a.stepped_share, 1.0);  // stepping: every disk, every step
  EXPECT_GT(b.active_step_share, 0.0);
  EXPECT_LT(b.active_step_share, 1.0);
  EXPECT_GE(b.disks_per_active_step, 1.0);
  EXPECT_LE(b.disks_per_active_step, 20.0);
  EXPECT_NEAR(b.stepped_share, b.active_step_share * b.disks_per_active_step / 20.0, 1e-12);
  EXPECT_LE(b.contact_share, b.stepped_share);
  EXPECT_GT(b.tries_per_time, 0.0);
  EXPECT_GE(b.tries_blocked_share, 0.0);
  EXPECT_GE(b.tries_short_share, 0.0);
  EXPECT_LT(b.tries_blocked_share + b.tries_short_share, 1.0);  // some tries freed their disk
}

namespace {

// The error restoring a checkpoint of the dilute flow (jump mode, step 50000)
// gives once `damage` has changed the run's arrays; empty if it restores.
std::string refusal_after(const std::function<void(sim::Run&)>& damage) {
  const auto dir = std::filesystem::temp_directory_path() / ("granflow-ff2-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "c.ckpt").string();
  sim::Run first(with_mode(kFlow, "jump"));
  first.advance(50000);
  damage(first);
  sim::write_checkpoint(path, first, 0);
  sim::Run second(with_mode(kFlow, "jump"));
  std::string message;
  try {
    sim::restore_checkpoint(path, second);
  } catch (const sim::InputError& e) {
    message = e.what();
  }
  std::filesystem::remove_all(dir);
  return message;
}

template <class T>
T& array_of(sim::Run& run, const std::string& name, std::size_t k) {
  for (auto& a : run.checkpoint_arrays())
    if (a.name == name) return (*std::get<std::vector<T>*>(a.ref))[k];
  throw std::runtime_error("no array " + name);
}

}  // namespace

// A damaged checkpoint cannot send a disk back in time.
TEST(FreeFlight, ACheckpointWithAFutureFreeStepIsRefused) {
  std::size_t k = 0;
  const std::string message = refusal_after([&](sim::Run& run) {
    while (k < 20 && !run.free_flight()->is_free(k)) ++k;
    ASSERT_LT(k, 20u);
    array_of<std::int64_t>(run, "flight/since", k) = 50000 + 7;
  });
  EXPECT_NE(message.find("flight/since or flight/wake of disk " + std::to_string(k + 1) +
                         " lies outside the run's present (damaged checkpoint)"),
            std::string::npos)
      << message;
}

// A free disk's pairs' least limit cannot come before its wake (a rebuild
// would otherwise keep a limit the flight was never planned against).
TEST(FreeFlight, ACheckpointWithAPairLimitBeforeTheWakeIsRefused) {
  std::size_t k = 0;
  const std::string message = refusal_after([&](sim::Run& run) {
    while (k < 20 && !run.free_flight()->is_free(k)) ++k;
    ASSERT_LT(k, 20u);
    array_of<std::int64_t>(run, "flight/pair_wake", k) = array_of<std::int64_t>(run, "flight/wake", k) - 1;
  });
  EXPECT_NE(message.find("flight/pair_wake of disk " + std::to_string(k + 1) + " is before its wake (damaged checkpoint)"),
            std::string::npos)
      << message;
}

// The pair list's frame drifts with the mean velocity: a row of disks flying
// together, fast, keeps its list for long (what invalidates a list is disks
// moving relative to one another), where a list at rest would be rebuilt
// every skin / (2 u) of time; and the flight is the stepped one.
TEST(FreeFlight, AListDriftsWithTheFlowSoARowFlyingTogetherKeepsIt) {
  const std::vector<std::string> row{"scene.n=6", "scene.n_s=40", "initial.layout=list",
                                     "initial.x=3,4.5,6,7.5,9,10.5", "initial.y=60,60,60,60,60,60",
                                     "initial.u=6,6,6,6,6,6", "initial.v=1,1,1,1,1,1", "scene.t_end=3",
                                     "numerics.skin=0.3"};  // the figures below are of skin 0.3
  BothModes both(row);
  sim::Run &step = both.step, &jump = both.jump;
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(jump.state().x[i], step.state().x[i], 1e-9);
    EXPECT_NEAR(jump.state().y[i], step.state().y[i], 1e-9);
  }
  // At rest the list would last 0.15 / 6 = 0.025 of time: 120 builds in t = 3.
  // Drifting, only the fall's common g t^2 / 2 moves the row off its frame.
  EXPECT_LE(jump.free_flight()->counters().list_builds, 12);
  EXPECT_GE(jump.free_flight()->counters().list_builds, 1);  // the list is kept by the schedule, not the pair term
}

// A damaged list frame in a checkpoint is refused by name.
TEST(FreeFlight, ACheckpointWithADamagedListFrameIsRefused) {
  const std::string message =
      refusal_after([](sim::Run& run) { array_of<std::int64_t>(run, "flight/frame_step", 0) = 50000 + 3; });
  EXPECT_NE(message.find("flight/frame or flight/frame_step is not a drift velocity and a past step (damaged checkpoint)"),
            std::string::npos)
      << message;
}

// An active disk skips its check of the free neighbours only while its guard
// proves the check would wake none: audited at every step of a collisional
// flow (200 disks on L = 200), where guards hold for most active disk-steps.
TEST(FreeFlight, AGuardSkipsOnlyChecksThatWouldWakeNothing) {
  sim::Run run(with_mode({"scene.n=200", "scene.n_s=200", "scene.t_end=10"}, "jump"));
  run.advance(20000);  // past the drop: bouncing, collisions, free flight
  std::size_t held = 0, missed = 0, active = 0;
  for (int k = 0; k < 20000; ++k) {
    run.advance(1);
    const auto audit = run.free_flight()->audit_guards();
    held += audit.held;
    missed += audit.missed;
    active += run.free_flight()->active().size();
  }
  EXPECT_EQ(missed, 0u);
  EXPECT_GT(held, active / 2) << "guards held for " << held << " of " << active << " active disk-steps";
}

// Two disks flying apart fast, high above the base: no common drift fits
// both, so each reaches the list's reach every 0.025 of time (about 120 times
// in t = 3), and each time its reference alone moves, with no rebuild (no
// disk is near). The paths are the stepped ones.
TEST(FreeFlight, ADiskAtTheListsReachInEmptySpaceMovesItsReferenceNotTheList) {
  const std::vector<std::string> apart{"scene.n=2", "scene.n_s=200", "initial.layout=list", "initial.x=90,110",
                                       "initial.y=60,60", "initial.u=-6,6", "initial.v=1,1", "scene.t_end=3",
                                       "numerics.skin=0.3"};  // the reach every 0.15 / 6 of time
  BothModes both(apart);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(both.jump.state().x[i], both.step.state().x[i], 1e-9);
    EXPECT_NEAR(both.jump.state().y[i], both.step.state().y[i], 1e-9);
  }
  const auto& c = both.jump.free_flight()->counters();
  EXPECT_GE(c.list_moves, 100);
  EXPECT_LE(c.list_builds, 2);
}

// What keeps a Verlet list valid, checked at every step of a collisional
// flow while references move: every unlisted pair's references are at least
// d + skin apart (with every disk within skin/2 of its own, kept by the
// schedule's list events, no unlisted pair can touch).
TEST(FreeFlight, MovedReferencesKeepEveryUnlistedPairAtLeastTheCutoffApart) {
  sim::Run run(with_mode({"scene.n=200", "scene.n_s=200", "scene.t_end=10",
                          "numerics.skin=0.3"}, "jump"));  // skin 0.3: list events come often
  run.advance(20000);
  const sim::PairList* list = run.composition().pair_list;
  ASSERT_NE(list, nullptr);
  const std::int64_t moves0 = run.free_flight()->counters().list_moves;
  std::int64_t too_close = 0;
  for (int k = 0; k < 40; ++k) {
    run.advance(250);
    const auto &X = list->x_ref(), &Y = list->y_ref();
    const auto &row = list->row_start(), &nbr = list->neighbour();
    const double L = list->L(), c2 = list->cutoff() * list->cutoff();
    for (std::size_t i = 0; i < X.size(); ++i)
      for (std::size_t j = i + 1; j < X.size(); ++j) {
        double dx = X[j] - X[i];
        dx -= L * std::nearbyint(dx / L);
        const double dy = Y[j] - Y[i];
        if (dx * dx + dy * dy >= c2) continue;
        const bool listed = std::find(nbr.begin() + row[i], nbr.begin() + row[i + 1], j) != nbr.begin() + row[i + 1];
        too_close += !listed;
      }
  }
  EXPECT_EQ(too_close, 0);
  EXPECT_GT(run.free_flight()->counters().list_moves - moves0, 50);  // references did move
}

// A rebuild of the pair list moves most free disks' wakes later (their list
// limit starts afresh). The queue is then refilled, one event per free disk,
// rather than each stale event being popped and pushed back when it comes up:
// that was ten re-arms per event pushed in the clustered fig4 state.
TEST(FreeFlight, AListRebuildRefillsTheWakeQueueRatherThanReArmingEachEvent) {
  sim::Run run(with_mode({"scene.n=200", "scene.n_s=200", "scene.t_end=10"}, "jump"));
  run.advance(20000);
  const sim::FreeFlight& f = *run.free_flight();
  const sim::FlightCounters before = f.counters();
  run.advance(50000);
  const sim::FlightCounters& c = f.counters();
  const std::int64_t builds = c.list_builds - before.list_builds;
  const std::int64_t pushes = c.queue_pushes - before.queue_pushes, rearms = c.queue_rearms - before.queue_rearms;
  ASSERT_GE(builds, 10);  // the case in question: rebuilds with most disks free
  EXPECT_LT(rearms, pushes / 4);  // 387 against 12 234 (20 258 against 32 105 before the refill)
  EXPECT_GE(f.queued(), f.free_count());  // every free disk has its event
}

// What the schedule's pair limits promise, audited over every pair of free
// disks (listed or not) through a collisional flow with list rebuilds and
// reference moves: none can touch on its parabolas before one of the two is
// woken. A rebuild solves only the pairs new to the list, so this is also
// the test that the limits it keeps still hold.
TEST(FreeFlight, NoTwoFreeDisksCanTouchBeforeEitherWakes) {
  sim::Run run(with_mode({"scene.n=200", "scene.n_s=200", "scene.t_end=10",
                          "numerics.skin=0.3"}, "jump"));  // skin 0.3: list events come often
  run.advance(20000);
  const auto& c = run.free_flight()->counters();
  const std::int64_t builds0 = c.list_builds;
  std::size_t bad = 0;
  for (int k = 0; k < 400; ++k) {
    run.advance(50);
    bad += run.free_flight()->audit_free_pairs();
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_GT(c.list_builds - builds0, 5);  // the limits kept through rebuilds were audited
}

// A dense flow (the phase diagram's n = 25 on L = 20.04 at sin theta 0.35) has
// most disks active, where the schedule costs more than it saves: when more
// than a third are active every disk is woken, and none is freed again before
// the next multiple of kDenseSteps.
TEST(FreeFlight, ADenseFlowIsSteppedWholeUntilTheNextMultipleOfItsWindow) {
  const std::vector<std::string> dense{"scene.n=25", "scene.sin_theta=0.35", "scene.t_end=100"};
  sim::Run run(with_mode(dense, "jump"));
  const auto* f = run.free_flight();
  const auto dense_wakes = [&] { return f->counters().wakes_by[static_cast<std::size_t>(sim::WakeCause::dense)]; };
  std::int64_t windows = 0, window_end = -1, frees_in_windows = 0, bad_share = 0;
  for (std::int64_t k = 0; k < 100000; ++k) {
    const std::int64_t before = dense_wakes(), frees = f->counters().frees;
    run.advance(1);
    const std::int64_t s = run.state().step;
    if (s < window_end) frees_in_windows += f->counters().frees - frees;
    if (dense_wakes() > before) {
      ++windows;
      window_end = (s / sim::FreeFlight::kDenseSteps + 1) * sim::FreeFlight::kDenseSteps;
      EXPECT_EQ(f->free_count(), 0u) << "step " << s;
    }
    if (f->free_count() > 0 && 3 * f->active().size() > 25) ++bad_share;
  }
  EXPECT_GT(windows, 0);
  EXPECT_EQ(frees_in_windows, 0);
  EXPECT_EQ(bad_share, 0);
}

// A dense window's steps are taken in one go, fused where the integrator
// can (Run::step_all_until), as are a stepped run's: the same bits and the
// same crossings as the same steps taken one call at a time (each unfused).
TEST(FreeFlight, FusedStepsInsideADenseWindowAreTheStepsOneByOne) {
  const std::vector<std::string> dense{"scene.n=25", "scene.sin_theta=0.35", "scene.t_end=40"};
  for (const char* mode : {"step", "jump"}) {
    sim::Run chunked(with_mode(dense, mode)), one_by_one(with_mode(dense, mode));
    chunked.run(nullptr, {});
    while (one_by_one.state().step < chunked.state().step) one_by_one.step();
    EXPECT_TRUE(same_bits(chunked.state(), one_by_one.state())) << mode;
    EXPECT_GT(chunked.crossings().step.size(), 10u) << mode;
    EXPECT_EQ(chunked.crossings().step, one_by_one.crossings().step) << mode;
    EXPECT_EQ(chunked.crossings().time, one_by_one.crossings().time) << mode;
    EXPECT_EQ(chunked.crossings().particle, one_by_one.crossings().particle) << mode;
    EXPECT_EQ(chunked.crossings().direction, one_by_one.crossings().direction) << mode;
    if (std::string(mode) == "jump") {
      EXPECT_GT(chunked.free_flight()->counters().window_disk_steps, chunked.free_flight()->counters().active_disk_steps / 2);
      EXPECT_EQ(chunked.free_flight()->counters().window_disk_steps, one_by_one.free_flight()->counters().window_disk_steps);
    }
  }
}

// So are a dense pile's steps with jumps (every disk touching something: the
// schedule reads no position between them): the same bits one call at a time.
TEST(FreeFlight, FusedStepsOfADensePileAreTheStepsOneByOne) {
  const std::vector<std::string> pile{"scene.n_s=5", "scene.rho=5", "scene.alpha=10", "scene.sin_theta=0",
                                      "scene.t_end=100"};
  sim::Run chunked(with_mode(pile, "jump")), one_by_one(with_mode(pile, "jump"));
  chunked.run(nullptr, {});
  while (one_by_one.state().step < chunked.state().step) one_by_one.step();
  EXPECT_TRUE(same_bits(chunked.state(), one_by_one.state()));
  const sim::FlightCounters& c = chunked.free_flight()->counters();
  // Once it has settled every disk is stepped and touching something: most of
  // the run went fused. The pile settles in about t = 50 (89.8% of the
  // disk-steps by then were in contact, 95% by t = 100).
  EXPECT_GT(c.active_disk_steps, 25 * chunked.state().step * 9 / 10);
  EXPECT_GT(c.contact_disk_steps, c.active_disk_steps * 9 / 10);
  EXPECT_EQ(c.contact_disk_steps, one_by_one.free_flight()->counters().contact_disk_steps);
}

// A checkpoint taken inside such a window resumes it: the same bits as the
// run that went straight on (the window lives in flight/retry).
TEST(FreeFlight, ACheckpointInsideADenseWindowGivesTheSameBits) {
  const std::vector<std::string> dense{"scene.n=25", "scene.sin_theta=0.35", "scene.t_end=12"};
  const auto dir = std::filesystem::temp_directory_path() / ("granflow-ff3-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "c.ckpt").string();
  sim::Run straight(with_mode(dense, "jump"));
  straight.run(nullptr, {});
  sim::Run first(with_mode(dense, "jump"));
  // To a step inside a window: every disk active, and none may be tried yet.
  std::int64_t guard = 0;
  do first.advance(97);
  while (!(first.free_flight()->counters().wakes_by[static_cast<std::size_t>(sim::WakeCause::dense)] > 0 &&
           first.free_flight()->free_count() == 0 && first.state().step % sim::FreeFlight::kDenseSteps > 200) &&
         ++guard < 1000);
  ASSERT_LT(guard, 1000) << "no dense window reached";
  sim::write_checkpoint(path, first, 0);
  sim::Run second(with_mode(dense, "jump"));
  sim::restore_checkpoint(path, second);
  second.run(nullptr, {});
  EXPECT_TRUE(same_bits(second.state(), straight.state()));
  std::filesystem::remove_all(dir);
}

// Inside a dense window nothing reads which disks touched something, so they
// are marked only on a sample of its steps: the state cannot depend on the
// sampling, and the bench's contact share estimated from the sample is the
// one counted on every step.
TEST(FreeFlight, InsideADenseWindowContactIsSampledWithoutChangingTheRun) {
  const std::vector<std::string> dense{"scene.n=25", "scene.sin_theta=0.35", "scene.t_end=100"};
  sim::Run sampled(with_mode(dense, "jump")), every(with_mode(dense, "jump"));
  every.set_window_contact_every(1);
  sampled.run(nullptr, {});
  every.run(nullptr, {});
  EXPECT_TRUE(same_bits(sampled.state(), every.state()));
  const sim::FlightCounters &a = sampled.free_flight()->counters(), &b = every.free_flight()->counters(), none{};
  EXPECT_GT(a.window_disk_steps, a.active_disk_steps / 2);  // the windows are most of this flow
  EXPECT_EQ(a.window_disk_steps, b.window_disk_steps);
  EXPECT_EQ(b.window_sampled_disk_steps, b.window_disk_steps);  // k = 1: every step counted
  EXPECT_NEAR(static_cast<double>(a.window_sampled_disk_steps * sim::Run::kWindowContactEvery) /
                  static_cast<double>(a.window_disk_steps), 1.0, 0.02);  // one step in k
  const double counted = b.contact_disk_steps_since(none), estimated = a.contact_disk_steps_since(none);
  EXPECT_GT(counted, 0.2 * static_cast<double>(b.active_disk_steps));
  EXPECT_NEAR(estimated / counted, 1.0, 0.02);
  EXPECT_LE(estimated, static_cast<double>(a.active_disk_steps));
  try {
    every.set_window_contact_every(0);
    ADD_FAILURE() << "k = 0 accepted";
  } catch (const sim::InputError& e) {
    EXPECT_STREQ(e.what(), "window contact sampling: every 0 steps is not a positive count");
  }
}

namespace {

// The first time the parabola from (x, y, vx, vy) comes within d of a glued
// centre, by marching in steps of `h` (infinity if not before t_cap).
double marched_base_touch(double x, double y, double vx, double vy, double g_x, double g_y, double spacing,
                          double t_cap, double h) {
  for (double t = 0.0; t < t_cap; t += h) {
    const double px = x + vx * t + 0.5 * g_x * t * t, py = y + vy * t + 0.5 * g_y * t * t;
    const double k0 = std::floor(px / spacing);
    for (int c = -1; c <= 2; ++c) {
      const double rx = px - (k0 + c) * spacing;
      if (rx * rx + py * py < 1.0) return t;
    }
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

// first_root: the first positive root of c + b t + a t^2 with c > 0.
TEST(FlightBounds, FirstRootIsTheEarliestPositiveRoot) {
  EXPECT_DOUBLE_EQ(sim::first_root(-0.5, 0.0, 2.0), 2.0);          // 2 - t^2/2: t = 2
  EXPECT_DOUBLE_EQ(sim::first_root(1.0, -3.0, 2.0), 1.0);          // (t - 1)(t - 2)
  EXPECT_DOUBLE_EQ(sim::first_root(0.0, -4.0, 2.0), 0.5);          // linear
  EXPECT_TRUE(std::isinf(sim::first_root(1.0, 1.0, 2.0)));         // never reaches zero
  EXPECT_TRUE(std::isinf(sim::first_root(1.0, -1.0, 1.0)));        // minimum 3/4 above zero
  EXPECT_EQ(sim::first_root(1.0, 1.0, -1.0), 0.0);                 // already there
  EXPECT_NEAR(sim::first_root(1e-12, -1.0, 1e-3), 1e-3, 1e-15);    // no cancellation at small a
}

// The falling form gives first_root's value to the bit for a < 0 (the base
// bound's distances fall under |g|), at the signs and zeros where the two
// take different branches too; a = -0 (no gravity) as first_root's linear case.
TEST(FlightBounds, FirstRootFallingIsFirstRootToTheBit) {
  sim::Random rng(11);
  auto in = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
  auto same = [](double a, double b, double c) {
    const double u = sim::first_root(a, b, c), v = sim::first_root_falling(a, b, c);
    EXPECT_TRUE(u == v || (std::isnan(u) && std::isnan(v))) << a << " " << b << " " << c << ": " << u << " vs " << v;
  };
  for (int k = 0; k < 200000; ++k) {
    const double a = -std::pow(10.0, in(-12.0, 3.0));
    const double b = (rng.uniform() < 0.5 ? -1.0 : 1.0) * std::pow(10.0, in(-12.0, 3.0));
    const double c = std::pow(10.0, in(-12.0, 3.0));
    same(a, b, c);
    same(a, b, -c);
  }
  for (double a : {-0.5, -1e-300, -0.0})
    for (double b : {0.0, -0.0, 1.0, -1.0, 1e-200, -1e-200})
      for (double c : {0.0, 1.0, 1e-300, -1.0}) same(a, b, c);
  same(-0.5, std::numeric_limits<double>::quiet_NaN(), 1.0);
  EXPECT_DOUBLE_EQ(sim::first_root_falling(-0.5, 0.0, 2.0), 2.0);  // 2 - t^2/2: t = 2
  EXPECT_DOUBLE_EQ(sim::first_root_falling(-1.0, 1.0, 2.0), 2.0);  // (2 - t)(1 + t)
}

// The base's search looked for up to a time (a try the pairs already make
// short asks it only up to two steps) finds the touch the search without a
// limit finds, to the bit, wherever that comes before the limit, and none
// (infinity) wherever it does not: the limit only ends the search.
TEST(FlightBounds, TheBaseTouchLookedForUpToATimeIsTheSameTouchOrNone) {
  sim::Random rng(13);
  const double dt = 1e-4, g_x = 0.35, g_y = -std::sqrt(1.0 - 0.35 * 0.35), spacing = 1.002;
  int before = 0, after = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double x = 10.0 * rng.uniform(), vx = 6.0 * rng.uniform() - 2.0, vy = 4.0 * rng.uniform() - 2.0;
    const double y = 1.0 + 1e-6 + (trial % 4 == 0 ? 1e-4 : 1.5) * rng.uniform();
    const double unlimited = sim::first_base_touch(x, y, vx, vy, g_x, g_y, spacing, dt, 1e9);
    for (const double cap : {2.0 * dt, 50.0 * dt, 0.3}) {
      const double limited = sim::first_base_touch(x, y, vx, vy, g_x, g_y, spacing, dt, cap);
      if (unlimited < cap) {
        ++before;
        ASSERT_EQ(limited, unlimited) << trial << " cap " << cap;
      } else {
        ++after;
        ASSERT_EQ(limited, std::numeric_limits<double>::infinity()) << trial << " cap " << cap;
      }
    }
  }
  EXPECT_GT(before, 1000);  // both sides of the limit are met often
  EXPECT_GT(after, 1000);
}

// The base bound is never late: over random flights near the base (hops,
// grazing runs between bumps, fast skims, bumps far apart), the predicted
// touch is never after the first marched touch, and it is tight: for most
// flights that touch it is within a few steps of it.
TEST(FlightBounds, TheBaseTouchIsNeverLateAndRarelyEarly) {
  sim::Random rng(7);
  const double dt = 1e-4, h = 1e-5;
  for (const double spacing : {1.002, 1.3}) {
    int touched = 0, tight = 0;
    for (int trial = 0; trial < 400; ++trial) {
      const double sin_t = 0.1 + 0.4 * rng.uniform(), g_x = sin_t, g_y = -std::sqrt(1.0 - sin_t * sin_t);
      const double x = 10.0 * rng.uniform(), vx = 8.0 * rng.uniform() - 2.0, vy = 4.0 * rng.uniform() - 2.0;
      // Start clear of the bumps: above the envelope or between two of them.
      double y = 0.9 + 2.0 * rng.uniform();
      const double k0 = std::floor(x / spacing);
      for (int c = -1; c <= 2; ++c) {
        const double rx = x - (k0 + c) * spacing;
        if (rx * rx + y * y < 1.0 + 1e-6) y = std::sqrt(1.0 + 1e-6 - rx * rx) + 1e-3;
      }
      const double t_cap = 3.0;
      const double predicted = sim::first_base_touch(x, y, vx, vy, g_x, g_y, spacing, dt, t_cap);
      const double marched = marched_base_touch(x, y, vx, vy, g_x, g_y, spacing, t_cap, h);
      ASSERT_LE(predicted, marched + h) << "trial " << trial << ": x " << x << " y " << y << " v " << vx << ", " << vy;
      if (std::isfinite(marched) && marched < t_cap - 0.1) {
        ++touched;
        tight += marched - predicted < 5.0 * dt;
      }
    }
    EXPECT_GT(touched, 100) << "spacing " << spacing;
    EXPECT_GT(tight, 0.9 * touched) << "spacing " << spacing << ": " << tight << " of " << touched;
  }
}

// A stage's disks: every disk in order, whichever loop the range takes (a
// few disks go through the index loop, more through the plain one), and an
// index list in its own order.
TEST(DiskRange, VisitsEveryDiskOnceInOrderOnEitherSideOfTheFewDisksLoop) {
  for (std::size_t n = 0; n <= 2 * sim::DiskRange::kFew + 1; ++n) {
    std::vector<std::size_t> seen;
    sim::DiskRange::all(n).for_each([&](std::size_t i) { seen.push_back(i); });
    ASSERT_EQ(seen.size(), n);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(seen[i], i) << "n " << n;
  }
  const std::vector<std::uint32_t> list{7, 2, 9};
  std::vector<std::size_t> seen;
  sim::DiskRange::of(list).for_each([&](std::size_t i) { seen.push_back(i); });
  EXPECT_EQ(seen, (std::vector<std::size_t>{7, 2, 9}));
}

// listed(): what the integrators' index loops step. A list is itself, a plain
// range of few disks is 0 .. n-1 in order, and a plain range of many is left
// to the vectorised loops (false).
TEST(DiskRange, ListsAListAndAFewDisksAndLeavesManyToThePlainLoop) {
  for (std::size_t n = 0; n <= 2 * sim::DiskRange::kFew + 1; ++n) {
    sim::DiskRange list;
    const bool listed = sim::DiskRange::all(n).listed(list);
    ASSERT_EQ(listed, n < sim::DiskRange::kFew) << "n " << n;
    if (!listed) continue;
    ASSERT_EQ(list.count, n);
    for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(list.index[k], k) << "n " << n;
  }
  const std::vector<std::uint32_t> disks{7, 2, 9, 11, 3, 4, 5, 6, 8, 1};  // more than kFew: still a list
  sim::DiskRange list;
  ASSERT_TRUE(sim::DiskRange::of(disks).listed(list));
  EXPECT_EQ(list.index, disks.data());
  EXPECT_EQ(list.count, disks.size());
}
