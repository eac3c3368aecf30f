// The accuracy study on a tiny configuration, and the rules it decides by.
#include <gtest/gtest.h>

#include <unistd.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "shell.hpp"
#include "studies/accuracy.hpp"

using namespace granflow;
using studies::accuracy::AccuracyConfig;
using studies::accuracy::Point;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
enum { kEnPair, kEnBase, kPosition, kVelocity, kEnergy, kMeanE };

AccuracyConfig tiny() {
  AccuracyConfig c;
  c.integrators = studies::accuracy::every_integrator();
  c.dts = {1e-4, 2e-4, 4e-4, 8e-4, 2e-3};
  c.t_single = 2.0;
  c.dt_ref_single = 1e-5;
  c.seeds = 2;
  c.t_flow = 2.0;
  c.t_warm = 0.5;
  c.dt_ref_flow = 5e-5;
  c.timing_steps = 2000;
  c.timing_repeats = 3;
  c.timing_warmup = 0.2;
  c.tolerance = 2e-2;
  return c;
}

const studies::accuracy::AccuracyReport& tiny_report() {
  static const studies::accuracy::AccuracyReport r = studies::accuracy::run_accuracy(tiny());
  return r;
}

Point synthetic(const std::string& integ, double dt, double err, double wall) {
  Point p;
  p.integrator = integ;
  p.dt = dt;
  for (double& e : p.error) e = err;
  p.error[kMeanE] = kNaN;
  p.wall_per_time = p.cpu_per_time = wall;
  return p;
}

}  // namespace

TEST(Accuracy, TinyStudyRunsEveryPointAndSkipsTheUnstableOne) {
  const auto& r = tiny_report();
  ASSERT_EQ(r.points.size(), 15u);
  for (const Point& p : r.points) {
    const bool gear6_beyond = p.integrator == "gear6" && p.dt == 2e-3;  // gear6's bound is 1.23e-3
    EXPECT_EQ(p.stable, !gear6_beyond) << p.integrator << " " << p.dt;
    if (!p.stable) continue;
    for (int m = 0; m < studies::accuracy::kMeasureCount; ++m) EXPECT_TRUE(std::isfinite(p.error[m])) << m;
    EXPECT_GT(p.wall_per_time, 0.0);
    EXPECT_GT(p.cpu_per_time, 0.0);
    EXPECT_GT(p.particle_steps_per_s, 1e5);
    // Stepped, every disk's forces are evaluated once per step: n / dt (n = 20).
    EXPECT_NEAR(p.force_evaluations_per_time, 20.0 / p.dt, 1e-9 * 20.0 / p.dt) << p.integrator << " " << p.dt;
  }
}

// The free-flight axis: the same point with jumps evaluates forces on fewer
// disk-steps, and its deterministic measures (contacts integrated the same
// way) are the stepped ones to round-off.
TEST(Accuracy, JumpPointsEvaluateFewerForcesWithTheSameContacts) {
  studies::accuracy::AccuracyConfig c = tiny();
  c.integrators = {"gear3"};
  c.dts = {1e-4};
  c.free_flights = {"step", "jump"};
  const auto r = studies::accuracy::run_accuracy(c);
  ASSERT_EQ(r.points.size(), 2u);
  const Point &step = r.points[0], &jump = r.points[1];
  EXPECT_EQ(step.free_flight, "step");
  EXPECT_EQ(jump.free_flight, "jump");
  EXPECT_LT(jump.force_evaluations_per_time, 0.5 * step.force_evaluations_per_time);
  EXPECT_NEAR(jump.en_pair, step.en_pair, 1e-12);
  EXPECT_NEAR(jump.en_base, step.en_base, 1e-12);
  EXPECT_NEAR(jump.error[kPosition], step.error[kPosition], 1e-8);
}

// The error runs go through the ensemble runner: one thread or two give the
// same bits, and a rerun on the same DIR reuses every run's file.
TEST(Accuracy, TheErrorRunsAreRunnerTasksWithTheSameBitsOnAnyJobs) {
  studies::accuracy::AccuracyConfig c = tiny();
  c.integrators = {"gear3", "verlet"};
  c.dts = {2e-4, 8e-4};
  c.tolerance = 0.0;
  const auto dir = std::filesystem::temp_directory_path() / ("granflow-acc-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  c.jobs = 1;
  const auto one = studies::accuracy::run_accuracy(c);
  c.jobs = 2;
  c.dir = dir.string();
  const auto two = studies::accuracy::run_accuracy(c);
  // 1 reference disk + 2 reference seeds + 4 points x (e_n, disk, 2 seeds).
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "tasks")) files += e.path().extension() == ".txt";
  EXPECT_EQ(files, 3u + 4u * 4u);
  const auto again = studies::accuracy::run_accuracy(c);  // read back from DIR
  ASSERT_EQ(one.points.size(), two.points.size());
  for (std::size_t k = 0; k < one.points.size(); ++k)
    for (int m = 0; m < studies::accuracy::kMeasureCount; ++m) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(one.points[k].error[m]), std::bit_cast<std::uint64_t>(two.points[k].error[m]))
          << k << " " << m;
      EXPECT_EQ(std::bit_cast<std::uint64_t>(one.points[k].error[m]), std::bit_cast<std::uint64_t>(again.points[k].error[m]))
          << k << " " << m;
    }
  EXPECT_EQ(one.ref_flow.mean_E, again.ref_flow.mean_E);
  std::filesystem::remove_all(dir);
}

TEST(Accuracy, RestitutionErrorIsFirstOrderForEveryIntegrator) {
  // The dashpot switches on with a jump at touch-down: whatever the integrator's
  // nominal order, the phase-averaged e_n converges at first order.
  for (const auto& o : tiny_report().orders) {
    if (o.measure != std::string("en_pair") && o.measure != std::string("en_base")) continue;
    ASSERT_GE(o.points, 3) << o.integrator << " " << o.measure;
    EXPECT_GT(o.observed, 0.5) << o.integrator << " " << o.measure;
    EXPECT_LT(o.observed, 1.6) << o.integrator << " " << o.measure;
  }
}

TEST(Accuracy, RecommendationMeetsTheToleranceAndIsTheCheapestThatDoes) {
  const auto& r = tiny_report();
  ASSERT_TRUE(r.recommended.has_value());
  const Point& best = *r.recommended;
  for (int m = 0; m < kMeanE; ++m) EXPECT_LE(best.error[m], r.config.tolerance) << studies::accuracy::kMeasures[m];
  EXPECT_LE(best.error[kMeanE], r.config.tolerance + best.noise_mean_E);
  EXPECT_FALSE(best.class_changed);
  for (const Point& p : r.points)
    if (p.meets(r.config.tolerance)) {
      EXPECT_GE(p.cpu_per_time, best.cpu_per_time);
    }
  EXPECT_GT(r.speedup_vs_gear3_1e4, 0.0);
}

TEST(Accuracy, CheapestMeetingDecidesByEveryMeasureNoiseAndClass) {
  std::vector<Point> pts{synthetic("gear3", 1e-4, 1e-3, 1.0), synthetic("verlet", 4e-4, 5e-3, 0.2),
                         synthetic("gear3", 1e-3, 3e-2, 0.05)};
  EXPECT_EQ(studies::accuracy::cheapest_meeting(pts, 1e-2)->dt, 4e-4);
  pts[1].error[kEnergy] = 2e-2;  // one measure over: out
  EXPECT_EQ(studies::accuracy::cheapest_meeting(pts, 1e-2)->dt, 1e-4);
  pts[0].error[kMeanE] = 0.05;  // the statistical measure: within tolerance + noise passes
  pts[0].noise_mean_E = 0.05;
  EXPECT_EQ(studies::accuracy::cheapest_meeting(pts, 1e-2)->dt, 1e-4);
  pts[0].class_changed = true;  // but not if the run class changed
  EXPECT_FALSE(studies::accuracy::cheapest_meeting(pts, 1e-2).has_value());
  pts[2].stable = false;  // the cheapest at a loose tolerance, but beyond the stability bound
  EXPECT_EQ(studies::accuracy::cheapest_meeting(pts, 1.0)->dt, 4e-4);
  EXPECT_FALSE(studies::accuracy::cheapest_meeting(pts, 1e-9).has_value());
}

TEST(Accuracy, ALuckyDtBetweenFailingOnesIsNotRecommended) {
  // verlet passes at 2e-3 but fails at 5e-4 (as the single disk does in --full): 2e-3 is not trusted.
  std::vector<Point> pts{synthetic("verlet", 1e-4, 1e-3, 1.0), synthetic("verlet", 5e-4, 0.3, 0.2),
                         synthetic("verlet", 2e-3, 5e-3, 0.05), synthetic("gear3", 1e-4, 5e-3, 2.0)};
  EXPECT_EQ(studies::accuracy::cheapest_meeting(pts, 1e-2)->dt, 1e-4);
  EXPECT_EQ(studies::accuracy::cheapest_meeting(pts, 1e-2)->integrator, "verlet");
  pts[1].error[kVelocity] = 1e-3;
  pts[1].error[kEnergy] = pts[1].error[kPosition] = pts[1].error[kEnPair] = pts[1].error[kEnBase] = 1e-3;
  EXPECT_EQ(studies::accuracy::cheapest_meeting(pts, 1e-2)->dt, 2e-3);
}

TEST(Accuracy, ObservedOrderFitsTheSlopeInsideItsWindow) {
  std::vector<Point> pts;
  for (double dt : {1e-5, 2e-5, 4e-5, 8e-5, 1.6e-4}) pts.push_back(synthetic("gear3", dt, 3e4 * dt * dt, 1.0));
  pts.push_back(synthetic("gear3", 1e-2, 0.9, 1.0));  // saturated: outside the window
  const auto orders = studies::accuracy::observed_orders(pts, 1e-13);
  ASSERT_FALSE(orders.empty());
  EXPECT_EQ(orders[0].points, 5);
  EXPECT_NEAR(orders[0].observed, 2.0, 1e-9);
  EXPECT_EQ(orders[0].nominal, 3);
}

TEST(Accuracy, TableJsonAndPlots) {
  const auto& r = tiny_report();
  const std::string table = studies::accuracy::format_table(r);
  EXPECT_NE(table.find("observed order (nominal):"), std::string::npos);
  EXPECT_NE(table.find("gear6   0.002    beyond the stability bound"), std::string::npos) << table;
  EXPECT_NE(table.find("tolerance 0.02 on every measure: "), std::string::npos);
  const std::string json = studies::accuracy::to_json(r).dump();
  EXPECT_NE(json.find("\"points\": ["), std::string::npos);
  EXPECT_NE(json.find("\"recommended\": {"), std::string::npos);
  const std::string dir = test::temp_dir("accuracy");
  const std::string what = studies::accuracy::write_plots(r, dir + "/plots");
  EXPECT_TRUE(std::filesystem::exists(dir + "/plots/accuracy.dat"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/plots/work_precision.gp"));
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/plots/work_precision.png")) << what;
    EXPECT_TRUE(std::filesystem::exists(dir + "/plots/error_vs_dt.png")) << what;
  }
}

TEST(Accuracy, CommandLine) {
  const auto ok = test::shell(test::kGranflow + " accuracy --integrators verlet --dt 2e-4,4e-4 --seeds 2 --t-flow 1 -q --json 2>&1");
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("\"integrator\": \"verlet\",\n      \"dt\": 4e-04"), std::string::npos) << ok.out;
  // --dt is a list as the studies read it; a bad item is named.
  const auto bad_item = test::shell(test::kGranflow + " accuracy --dt 1e-4,abc -q 2>&1");
  EXPECT_EQ(bad_item.code, 2);
  EXPECT_NE(bad_item.out.find("--dt 1e-4,abc: 'abc' is not a number"), std::string::npos) << bad_item.out;
  const auto bad = test::shell(test::kGranflow + " accuracy --dt 3e-4 -q 2>&1");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("granflow accuracy: error: accuracy: dt = 3e-04 does not divide t_single = 10 into whole "
                            "steps; the errors compare states at the same time"),
            std::string::npos)
      << bad.out;
}
