// Study 4: the ensemble statistics (survival, fits) and the comparison, on made-up runs.
#include <gtest/gtest.h>

#include <cmath>

#include "studies/scaling.hpp"
#include "libanalysis/report/read_run.hpp"
#include "libsim/scene/scene.hpp"
#include "shell.hpp"

using namespace granflow::studies;

namespace {
ScalingRun run(double L, double rho, bool clustered, double lifetime, bool onset, double l, double h) {
  ScalingRun r;
  r.L = L;
  r.rho = rho;
  r.clustered = clustered;
  r.lifetime = lifetime;
  r.lifetime_observed = onset ? 1 : 0;
  r.onset_censored = !onset;
  r.l = l;
  r.h = h;
  r.l_error = 0.05 * l;
  r.h_error = 0.05 * h;
  return r;
}
}  // namespace

TEST(ScalingStudy, FitsRecoverAPowerLaw) {
  // l = 2 L^0.6 and h = 0.5 L^0.4 exactly, two runs per size: beta = 0.6, beta' = 0.4, L_c = 2^(1/0.4).
  std::vector<ScalingRun> runs;
  for (double L : {250.5, 501.0, 1002.0, 2004.0})
    for (int k = 0; k < 2; ++k)
      runs.push_back(run(L, 1.0, true, 2000.0 + 100 * k, true, 2.0 * std::pow(L, 0.6) * (1 + 0.01 * (2 * k - 1)),
                         0.5 * std::pow(L, 0.4) * (1 + 0.01 * (2 * k - 1))));
  const auto pts = scaling_points(runs, 0.95);
  ASSERT_EQ(pts.size(), 4u);
  EXPECT_EQ(pts[0].verdict, "clustered");
  EXPECT_EQ(pts[0].onsets, 2);
  EXPECT_NEAR(pts[0].median.median, 2050.0, 1e-9);  // S = 1/2 on [2000, 2100): the midpoint
  const auto fits = scaling_fits(pts, 0.95);
  ASSERT_EQ(fits.size(), 1u);
  ASSERT_TRUE(fits[0].fitted);
  EXPECT_NEAR(fits[0].length.exponent, 0.6, 1e-3);
  EXPECT_NEAR(fits[0].height.exponent, 0.4, 1e-3);
  EXPECT_TRUE(fits[0].sum.consistent);
  ASSERT_TRUE(fits[0].L_c.defined);
  EXPECT_NEAR(fits[0].L_c.L_c, std::pow(2.0, 1.0 / 0.4), 0.05);
}

TEST(ScalingStudy, ComparisonFlagsResultsThatDisagree) {
  const Reference ref = Reference::load();
  ASSERT_TRUE(ref.loaded()) << ref.problem();
  // As the paper: no cluster at 250.5 and 501 (rho 1), one at 1002 with onset 2500; beta 0.6 from 1002 up.
  std::vector<ScalingRun> like;
  for (int k = 0; k < 3; ++k) {
    like.push_back(run(250.5, 1.0, false, 3000.0, false, NAN, NAN));
    like.push_back(run(501.0, 1.0, false, 3000.0, false, NAN, NAN));
    for (double f : {1.0, 2.0, 4.0})
      like.push_back(run(1002.0 * f, 1.0, true, f == 1.0 ? 2400.0 + 100 * k : 2000.0, true,
                         40.0 * std::pow(f, 0.6) * (1 + 0.01 * k), 12.0 * std::pow(f, 0.4)));
  }
  const auto pts = scaling_points(like, 0.95);
  const auto fits = scaling_fits(pts, 0.95);
  for (const auto& c : compare_scaling(pts, fits, ref)) {
    if (c.id == "scaling.L501_rho2" || c.id == "scaling.L501_rho0.75") {
      EXPECT_EQ(c.verdict, Verdict::not_measured) << c.id;
    } else if (c.id == "scaling.L_c") {
      EXPECT_EQ(c.verdict, Verdict::disagree) << c.measured;  // l = L at L far below 250
    } else {
      EXPECT_EQ(c.verdict, Verdict::agree) << c.id << ": " << c.measured;
    }
  }
  // The opposite: clusters everywhere, a late onset, l growing faster than L.
  std::vector<ScalingRun> unlike;
  for (int k = 0; k < 3; ++k)
    for (double L : {250.5, 501.0, 1002.0})
      unlike.push_back(run(L, 1.0, true, 6000.0, true, 0.01 * std::pow(L, 1.5) * (1 + 0.01 * k), 3.0 * std::pow(L, 0.9)));
  const auto p2 = scaling_points(unlike, 0.95);
  const auto f2 = scaling_fits(p2, 0.95);
  for (const auto& c : compare_scaling(p2, f2, ref)) {
    if (c.id == "scaling.L501_rho2" || c.id == "scaling.L501_rho0.75") continue;
    if (c.id == "scaling.L1002_rho1") {
      EXPECT_EQ(c.verdict, Verdict::agree);
    } else if (c.id == "scaling.L_c") {
      EXPECT_EQ(c.verdict, Verdict::not_measured) << c.measured;  // beta >= 1: undefined
    } else {
      EXPECT_EQ(c.verdict, Verdict::disagree) << c.id << ": " << c.measured;
    }
  }
}

// The study and `granflow analyze` judge a run the same way: the study's
// record of a run in memory against analyze_run on the file `granflow run`
// writes for the same scene (same bits: the engine is deterministic).
TEST(ScalingStudy, ARunIsJudgedAsGranflowAnalyzeJudgesItsFile) {
  namespace report = granflow::analysis::report;
  ScalingOptions o;
  o.t_end = 1000.0;
  o.transient = 200.0;
  o.snapshot_every = 1.0;
  const granflow::sim::Scene sc = scaling_scene(o, 20.04, 1.0, 7);
  const Record rec = scaling_task(o, sc);
  const std::string dir = granflow::test::temp_dir("scaling-agree");
  {
    std::ofstream f(dir + "/scene.ini");
    f << granflow::sim::scene_text(sc);
  }
  const auto r = granflow::test::shell(granflow::test::kGranflow + " run " + dir + "/scene.ini -q -o " + dir + "/run.h5");
  ASSERT_EQ(r.code, 0) << r.out;
  const report::RunSummary s = report::analyze_run(report::read_run(dir + "/run.h5"), scaling_analyze_options(o)).summary;
  ASSERT_TRUE(s.flow_class.available) << s.flow_class.missing;
  EXPECT_EQ(rec.text("class"), s.flow_class.verdict);
  EXPECT_EQ(rec.flag("clustered"), s.clustering.available && s.clustering.clustered);
  EXPECT_EQ(rec.flag("periodic"), s.clustering.flux_line);
  EXPECT_EQ(rec.flag("geometric"), s.clustering.geometric);
  EXPECT_EQ(rec.real("p_red"), s.clustering.p_red);
  EXPECT_EQ(rec.flag("onset_censored"), s.onset.censored);
  EXPECT_EQ(rec.integer("found"), static_cast<std::int64_t>(s.cluster.found));
  EXPECT_EQ(rec.integer("snapshots"), static_cast<std::int64_t>(s.cluster.snapshots));
  EXPECT_EQ(rec.real("E_before"), s.energy.before.stats.mean);
  std::printf("[ measured ] scaling-study run L = 20.04, rho = 1, t = 1000: class %s, p_red %g (analyze: %s, %g)\n",
              rec.text("class").c_str(), rec.real("p_red"), s.flow_class.verdict.c_str(), s.clustering.p_red);
  std::system(("rm -rf " + dir).c_str());
}
