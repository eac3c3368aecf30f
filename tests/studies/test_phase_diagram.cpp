// Study 3: the phase diagram's protocol on a tiny grid with short decisive runs.
#include <gtest/gtest.h>

#include "studies/phase_diagram.hpp"
#include "quiet.hpp"

using namespace granflow::studies;
using granflow::test::quiet_study;

TEST(PhaseDiagramStudy, AcceleratedAtRho05UniformAtRho1) {
  PhaseDiagramOptions o;
  o.sin_theta = {0.45};
  o.rho = {0.5, 1.0};
  o.trials = 3;
  // rho = 0.5 passes mean E = 500 at t = 848, 1113 and 2519 for these seeds
  // with jumps (at skin 0.3, the default before 2026-12-23: 755, 1147 and
  // 1455; stepped, at any skin: 893, 954 and 1025): when is chaos, not
  // physics; at rho = 1 mean E sits near 8.
  o.t_max = 4000.0;
  o.study = quiet_study(2);
  const PhaseDiagramResult r = run_phase_diagram(o);
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_EQ(r.points[0].cls, "accelerated");
  EXPECT_EQ(r.points[0].accelerated, 3);
  EXPECT_EQ(r.points[1].cls, "uniform");
  EXPECT_EQ(r.points[1].uniform, 3);
  EXPECT_GT(r.points[1].mean_E_uniform, 1.0);  // "of order 1 to 10"
  EXPECT_LT(r.points[1].mean_E_uniform, 30.0);
  for (const auto& x : r.runs) {
    if (x.rho == 0.5) {
      EXPECT_LT(x.t_end, o.t_max);  // stopped as soon as its class was known
    } else {
      EXPECT_DOUBLE_EQ(x.t_end, o.t_max);
    }
  }
  for (const auto& c : r.comparisons)
    if (c.id == "phase_diagram.fig2_accelerated" || c.id == "phase_diagram.fig2_uniform") {
      EXPECT_EQ(c.verdict, Verdict::agree) << c.id << ": " << c.measured;
    }
}

TEST(PhaseDiagramStudy, MajorityRule) {
  auto run = [](const char* cls) {
    PhaseRun r;
    r.sin_theta = 0.3;
    r.rho = 0.5;
    r.cls = cls;
    return r;
  };
  EXPECT_EQ(phase_points({run("uniform"), run("uniform"), run("static")})[0].cls, "uniform");
  EXPECT_EQ(phase_points({run("uniform"), run("accelerated")})[0].cls, "mixed");  // 50% is not more than half
  EXPECT_EQ(phase_points({run("static"), run("static"), run("accelerated"), run("uniform"), run("static")})[0].cls, "static");
}

// The trend classes beside the paper's: a run that reached t_max below 500
// while mean E still grew counts as uniform for the paper and accelerated
// (or undecided) for the growth test; the point reports both and the runs
// where they differ.
TEST(PhaseDiagramStudy, TrendClassesBesideThePapers) {
  auto run = [](const char* cls, const char* trend) {
    PhaseRun r;
    r.sin_theta = 0.45;
    r.rho = 0.65;
    r.cls = cls;
    r.trend_cls = trend;
    return r;
  };
  const auto p = phase_points({run("uniform", "accelerated"), run("uniform", "accelerated"), run("uniform", "uniform"),
                               run("accelerated", "accelerated")})[0];
  EXPECT_EQ(p.cls, "uniform");
  EXPECT_EQ(p.trend_cls, "accelerated");
  EXPECT_EQ(p.trend_accelerated, 3);
  EXPECT_EQ(p.trend_uniform, 1);
  EXPECT_EQ(p.disagree, 2);
  const auto q = phase_points({run("uniform", "undecided"), run("uniform", "undecided"), run("uniform", "uniform")})[0];
  EXPECT_EQ(q.trend_cls, "undecided");
  EXPECT_EQ(q.disagree, 2);
}

TEST(PhaseDiagramStudy, ComparisonFlagsADiagramThatDisagrees) {
  const Reference ref = Reference::load();
  ASSERT_TRUE(ref.loaded()) << ref.problem();
  auto point = [](double s, double rho, const char* cls) {
    PhasePoint p;
    p.sin_theta = s;
    p.rho = rho;
    p.cls = cls;
    p.runs = 10;
    return p;
  };
  const std::vector<PhasePoint> paper_like{point(0.45, 0.5, "accelerated"), point(0.45, 0.6, "accelerated"),
                                           point(0.45, 0.65, "uniform"), point(0.45, 1.0, "uniform"),
                                           point(0.1, 0.5, "static"), point(0.1, 1.0, "static")};
  for (const auto& c : compare_phase_diagram(paper_like, ref)) EXPECT_EQ(c.verdict, Verdict::agree) << c.id << ": " << c.measured;
  // Every point uniform: fig. 2's accelerated side, the static A/B region and the threshold all disagree.
  std::vector<PhasePoint> flat = paper_like;
  for (auto& p : flat) p.cls = "uniform";
  const auto cs = compare_phase_diagram(flat, ref);
  for (const auto& c : cs) {
    if (c.id == "phase_diagram.fig2_uniform") {
      EXPECT_EQ(c.verdict, Verdict::agree);
    } else if (c.id == "phase_diagram.threshold_rho_0.45") {
      EXPECT_EQ(c.verdict, Verdict::not_measured);
    } else {
      EXPECT_EQ(c.verdict, Verdict::disagree) << c.id;
    }
  }
  // The threshold on the wrong side: accelerated up to 0.9, uniform from 1.0.
  const auto t = compare_phase_diagram({point(0.45, 0.9, "accelerated"), point(0.45, 1.0, "uniform")}, ref);
  for (const auto& c : t)
    if (c.id == "phase_diagram.threshold_rho_0.45") {
      EXPECT_EQ(c.verdict, Verdict::disagree) << c.measured;
    }
}
