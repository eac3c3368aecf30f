// What analyze refuses (exit 2 through sim::InputError) and what it flags in
// every output, on run data built here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>
#include <string>

#include "libanalysis/report/analyze.hpp"
#include "libanalysis/report/json.hpp"
#include "libanalysis/report/read_run.hpp"
#include "libanalysis/report/text.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/io/run_file.hpp"

namespace rep = granflow::analysis::report;
using granflow::sim::InputError;
using granflow::sim::RunData;

namespace {
// 20 disks on n_s = 20, epsilon = 0.001 (L = 20.04), mean E = 5 sampled to
// t = 100, a crossing every 0.5 alternating between particles 1..20.
RunData good() {
  RunData d;
  d.path = "made-up.h5";
  d.scene = {{"scene.n_s", "20"}, {"model.epsilon", "0.001"}, {"scene.t_end", "100"}, {"scene.sin_theta", "0.45"}};
  d.completed = true;
  d.end = "completed";
  d.L = 20.04;
  d.n = 20;
  for (int k = 0; k <= 100; ++k) {
    d.energy_time.push_back(k);
    d.mean_E.push_back(5.0 + 0.1 * ((k * 7) % 5));
  }
  for (int k = 1; k < 200; ++k) {
    d.crossing_time.push_back(0.5 * k);
    d.crossing_particle.push_back(1 + k % 20);
    d.crossing_direction.push_back(1);
  }
  return d;
}
std::string refusal(RunData d) {
  try {
    (void)rep::run_input(std::move(d));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(RunInput, GoodRunHasNoFlags) {
  const rep::RunInput in = rep::run_input(good());
  EXPECT_TRUE(in.flags.empty());
  const auto s = rep::analyze_run(in).summary;
  EXPECT_EQ(rep::format_run(s).find("WARNING"), std::string::npos);
  EXPECT_NE(rep::report_json(std::span(&s, 1), nullptr).find("\"good_run\": true"), std::string::npos);
}

TEST(RunInput, UnsortedCrossingsRefusedNamingThem) {
  RunData d = good();
  std::swap(d.crossing_time[10], d.crossing_time[11]);
  const std::string m = refusal(d);
  EXPECT_NE(m.find("crossing 11"), std::string::npos) << m;
  EXPECT_NE(m.find("not sorted"), std::string::npos) << m;
  EXPECT_NE(m.find("made-up.h5"), std::string::npos) << m;
}

TEST(RunInput, BadDirectionsAndParticlesRefused) {
  RunData d = good();
  d.crossing_direction[3] = 2;
  EXPECT_NE(refusal(d).find("direction 2, not +1 or -1"), std::string::npos) << refusal(d);
  d = good();
  d.crossing_direction[3] = (std::int64_t{1} << 32) + 1;  // would narrow to 1
  EXPECT_NE(refusal(d).find("direction 4294967297"), std::string::npos) << refusal(d);
  d = good();
  d.crossing_particle[5] = 0;
  EXPECT_NE(refusal(d).find("particle 0, not one of 1..20"), std::string::npos) << refusal(d);
  d = good();
  d.crossing_particle.pop_back();
  EXPECT_NE(refusal(d).find("differ in length"), std::string::npos) << refusal(d);
}

TEST(RunInput, LengthInconsistentWithBaseRefused) {
  RunData d = good();
  d.L = 20.5;
  const std::string m = refusal(d);
  EXPECT_NE(m.find("L = 20.5 is not (1 + 2 epsilon) n_s = 20.04"), std::string::npos) << m;
  EXPECT_THROW(rep::check_run_geometry(d), InputError);
}

TEST(RunInput, IncompleteAndFailedRunsFlaggedInEveryOutput) {
  for (const char* end : {"running", "failed"}) {
    RunData d = good();
    d.completed = false;
    d.end = end;
    if (std::string(end) == "failed") d.failure = "non-finite position of particle 3";
    const rep::RunInput in = rep::run_input(d);
    ASSERT_EQ(in.flags.size(), 1u) << end;
    const auto s = rep::analyze_run(in).summary;
    const std::string text = rep::format_run(s);
    const std::string json = rep::report_json(std::span(&s, 1), nullptr);
    const std::string want = std::string(end) == "failed" ? "FAILED RUN: non-finite position" : "INCOMPLETE RUN";
    EXPECT_NE(text.find("WARNING     " + want), std::string::npos) << text;
    EXPECT_NE(json.find("\"good_run\": false"), std::string::npos) << json;
    EXPECT_NE(json.find(want), std::string::npos) << json;
  }
  // A failed run gets no flow state and no class, whatever its series look like.
  {
    RunData d = good();
    d.completed = false;
    d.end = "failed";
    d.failure = "the state holds NaN or inf at t = 120";
    const auto s = rep::analyze_run(rep::run_input(d)).summary;
    EXPECT_EQ(s.flow.state, "failed");
    EXPECT_FALSE(s.flow_class.available);
    EXPECT_FALSE(s.clustering.clustered);
    const std::string text = rep::format_run(s);
    EXPECT_NE(text.find("[missing: no flow class from a failed run (the run failed: the state holds NaN or inf at t = "
                        "120)]"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("failed: the run failed: the state holds NaN or inf at t = 120 (no flow state from a failed "
                        "run)"),
              std::string::npos)
        << text;
    for (const char* cls : {"accelerated", "uniform", "static"})
      EXPECT_EQ(text.find(std::string("flow        ") + cls), std::string::npos) << text;
  }
  // A run that stopped on its own criterion is a finished run.
  RunData d = good();
  d.completed = false;
  d.end = "stopped: mean E above 500";
  EXPECT_TRUE(rep::run_flags(d).empty());
}

// A cluster that forms at t = 500 and dissolves at t = 1400 in a record to
// t = 1990 (it lives 45% of the record after the transient, less than the
// half the old geometric rule needed): analyze reports one episode, dissolved,
// born at its first snapshot and ended at the first snapshot without it.
TEST(AnalyzeInput, ClusterThatFormsAndDissolvesIsReportedDissolved) {
  RunData d = good();
  d.n = 200;
  d.L = 200.0 * (1.0 + 2.0 * 0.001);
  d.scene["scene.n_s"] = "200";
  d.crossing_time.clear();
  d.crossing_particle.clear();
  d.crossing_direction.clear();
  d.energy_time.clear();
  d.mean_E.clear();
  for (int k = 0; k <= 1990; ++k) {
    d.energy_time.push_back(k);
    d.mean_E.push_back(5.0);
  }
  // Every disk moves at 0.3 (3 per frame of 10): its crossings of L/2 from
  // the even layout, so the tracker has the disks' mean velocity.
  {
    std::vector<std::pair<double, int>> c;
    for (int i = 0; i < 200; ++i) {
      const double x0 = d.L * (i + 0.5) / 200.0;
      for (double t = std::fmod(1.5 * d.L - x0, d.L) / 0.3; t < 1990.0; t += d.L / 0.3) c.emplace_back(t, i + 1);
    }
    std::sort(c.begin(), c.end());
    for (const auto& [t, i] : c) {
      d.crossing_time.push_back(t);
      d.crossing_particle.push_back(i);
      d.crossing_direction.push_back(1);
    }
  }
  rep::RunInput in = rep::run_input(d);
  for (int k = 0; k < 200; ++k) in.snapshot_time.push_back(10.0 * k);
  const double L = in.L;
  in.snapshot_positions = [L](std::size_t frame) {
    // Evenly spread disks (no cluster), or half of them packed into 10 d.
    const bool clustered = frame >= 50 && frame < 140;
    std::vector<double> xy;
    for (int i = 0; i < 200; ++i) {
      const double x = clustered && i < 100 ? 80.0 + 0.1 * i : L * (i + 0.5) / 200.0;
      xy.push_back(std::fmod(x + 3.0 * static_cast<double>(frame), L));
      xy.push_back(1.0 + 0.01 * (i % 7));
    }
    return xy;
  };
  const auto s = rep::analyze_run(in).summary;
  ASSERT_TRUE(s.cluster_episodes.available) << s.cluster_episodes.missing;
  ASSERT_EQ(s.cluster_episodes.episodes.size(), 1u);
  const auto& e = s.cluster_episodes.episodes[0];
  EXPECT_TRUE(e.dissolved);
  EXPECT_DOUBLE_EQ(e.birth, 500.0);
  EXPECT_DOUBLE_EQ(e.end, 1400.0);
  EXPECT_EQ(s.cluster_episodes.dissolved, 1u);
  EXPECT_NE(rep::format_run(s).find("t = 500 .. 1400 dissolved"), std::string::npos) << rep::format_run(s);
  // The tracker: one cluster, born in the first frame with it (t = 500),
  // last seen in frame 139 (t = 1390): dissolved after 890, in the text and
  // the JSON.
  ASSERT_TRUE(s.flow_class.tracks_available) << s.flow_class.tracks_missing << s.flow_class.missing;
  ASSERT_EQ(s.flow_class.clusters.size(), 1u);
  const auto& k = s.flow_class.clusters[0];
  EXPECT_DOUBLE_EQ(k.birth, 500.0);
  EXPECT_DOUBLE_EQ(k.death, 1390.0);
  EXPECT_TRUE(k.dissolved());
  EXPECT_EQ(s.flow_class.dissolved, 1u);
  EXPECT_EQ(s.flow_class.alive_at_end, 0u);
  const std::string text = rep::format_run(s);
  EXPECT_NE(text.find("t = 500 .. 1390 (dissolved, lifetime 890)"), std::string::npos) << text;
  EXPECT_NE(text.find("1 tracked cluster: 1 dissolved, 0 merged into another, 0 alive at the end"), std::string::npos)
      << text;
  const std::string json = rep::report_json(std::span(&s, 1), nullptr);
  EXPECT_NE(json.find("\"dissolved\": true"), std::string::npos) << json;
  EXPECT_NE(json.find("\"lifetime\": 890,"), std::string::npos) << json;
  // Two such runs: the ensemble's cluster survival has two dissolved episodes of 900.
  const std::vector<rep::RunSummary> two{s, s};
  const auto ens = rep::analyze_ensemble(two);
  ASSERT_TRUE(ens.cluster_life.available);
  EXPECT_EQ(ens.cluster_times, (std::vector<double>{900.0, 900.0}));
  EXPECT_EQ(ens.cluster_observed, (std::vector<int>{1, 1}));
  EXPECT_DOUBLE_EQ(ens.cluster_median.median, 900.0);
  // And from the tracker: two dissolved clusters of 890.
  ASSERT_TRUE(ens.tracked_life.available) << ens.tracked_life.missing;
  EXPECT_EQ(ens.tracked_times, (std::vector<double>{890.0, 890.0}));
  EXPECT_EQ(ens.tracked_observed, (std::vector<int>{1, 1}));
  EXPECT_DOUBLE_EQ(ens.tracked_median.median, 890.0);
  const std::string etext = rep::format_ensemble(ens);
  EXPECT_NE(etext.find("2 tracked clusters: 2 dissolved, 0 censored"), std::string::npos) << etext;
}

// A state still changing has no class yet: with mean E rising steadily the
// class verdict is "transient" and the run is not called clustered, whatever
// the density structure would say.
TEST(AnalyzeInput, StillRisingMeanEGivesTheClassTransient) {
  RunData d = good();
  d.energy_time.clear();
  d.mean_E.clear();
  d.crossing_time.clear();
  d.crossing_particle.clear();
  d.crossing_direction.clear();
  for (int k = 0; k <= 4000; ++k) {
    d.energy_time.push_back(k);
    d.mean_E.push_back(5.0 + 0.01 * k + 0.2 * ((k * 7) % 5));  // +40 over the run, noise of 0.3
  }
  for (int k = 1; k < 8000; ++k) {  // a crossing every 0.5, particles 1..20 in turn
    d.crossing_time.push_back(0.5 * k);
    d.crossing_particle.push_back(1 + k % 20);
    d.crossing_direction.push_back(1);
  }
  d.scene["scene.t_end"] = "4000";
  const auto s = rep::analyze_run(rep::run_input(d)).summary;
  ASSERT_TRUE(s.flow.available) << s.flow.missing;
  EXPECT_EQ(s.flow.state, "transient") << s.flow.why;
  ASSERT_TRUE(s.flow_class.available) << s.flow_class.missing;
  EXPECT_EQ(s.flow_class.verdict, "transient");
  ASSERT_FALSE(s.flow_class.evidence.empty());
  EXPECT_EQ(s.flow_class.evidence[0].rfind("the class would be ", 0), 0u) << s.flow_class.evidence[0];
  EXPECT_FALSE(s.clustering.clustered);
}

// A real run's log: two disks crossing in the same step are logged in disk
// order at their interpolated times, which may run backwards (the demo's
// fig. 2 run at rho = 1 has such pairs). Accepted and put in time order;
// times that run backwards across steps are still refused.
TEST(RunInput, CrossingsOutOfOrderWithinOneStepAreSortedAcrossStepsRefused) {
  RunData d = good();
  d.crossing_step.clear();
  for (double t : d.crossing_time) d.crossing_step.push_back(std::llround(t / 1e-4));
  std::swap(d.crossing_time[10], d.crossing_time[11]);  // 5.5 before 6.0 ...
  d.crossing_step[10] = d.crossing_step[11];           // ... both logged at the same step
  const auto particle_at_6 = d.crossing_particle[10];
  const rep::RunInput in = rep::run_input(d);
  EXPECT_TRUE(std::is_sorted(in.crossing_time.begin(), in.crossing_time.end()));
  EXPECT_EQ(in.crossing_time[11], 6.0);
  EXPECT_EQ(in.crossing_particle[11], particle_at_6);  // the particle moved with its time
  d.crossing_step[10] = d.crossing_step[11] - 1;       // across steps: damaged
  EXPECT_NE(refusal(d).find("crossing times are not sorted"), std::string::npos) << refusal(d);
}
