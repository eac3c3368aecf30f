// Study 1: e_n and contact time against the analytic linear spring-dashpot,
// and the comparison with the paper's "around 0.7".
#include <gtest/gtest.h>

#include <ostream>

#include <cmath>

#include "studies/restitution.hpp"
#include "libsim/contact/analytic.hpp"
#include "quiet.hpp"

using namespace granflow::studies;
using granflow::test::quiet_study;

namespace {
RestitutionResult study(std::vector<double> dts) {
  RestitutionOptions o;
  o.speeds = {1.0, 3.0};
  o.dts = std::move(dts);
  o.study = quiet_study(1);
  return run_restitution(o);
}
}  // namespace

TEST(RestitutionStudy, AnalyticValuesOfPhysicsMd) {
  EXPECT_NEAR(granflow::sim::contact::analytic_collision({}, 0.5).e_n, 0.69995, 5e-6);
  EXPECT_NEAR(granflow::sim::contact::analytic_collision({}, 0.5).contact_time, 0.0100, 5e-5);
  EXPECT_NEAR(granflow::sim::contact::analytic_collision({}, 1.0).e_n, 0.77768, 1e-5);
  EXPECT_NEAR(granflow::sim::contact::analytic_collision({}, 1.0).contact_time, 0.0141, 5e-5);
}

struct DtCase {
  double dt, tolerance;
};
// ctest and gtest print a case by its values, not its bytes.
inline void PrintTo(const DtCase& c, std::ostream* os) { *os << "dt " << c.dt << ", tolerance " << c.tolerance; }
class RestitutionDt : public ::testing::TestWithParam<DtCase> {};

TEST_P(RestitutionDt, WithinToleranceOfAnalytic) {
  const auto [dt, tol] = GetParam();
  const RestitutionResult r = study({dt});
  ASSERT_EQ(r.rows.size(), 4u);  // 2 configurations x 2 speeds
  for (const auto& row : r.rows) {
    EXPECT_LT(std::abs(row.e_n_error), tol) << row.configuration << " speed " << row.speed << " e_n " << row.e_n;
    EXPECT_LT(std::abs(row.contact_time_error), 0.02) << row.configuration << " t_c " << row.contact_time;
    EXPECT_TRUE(row.within);
  }
  for (const auto& c : r.comparisons) {
    // The paper's "around 0.7" is judged at its own dt = 1e-4 only.
    const bool paper_dt = c.id != "restitution.e_n" || dt == 1e-4;
    EXPECT_EQ(c.verdict, paper_dt ? Verdict::agree : Verdict::not_measured) << c.id << ": " << c.measured;
  }
}

INSTANTIATE_TEST_SUITE_P(Dt, RestitutionDt, ::testing::Values(DtCase{1e-4, 0.01}, DtCase{1e-5, 0.001}),
                         [](const auto& p) { return p.param.dt == 1e-4 ? std::string("dt1e4") : std::string("dt1e5"); });

TEST(RestitutionStudy, ComparisonFlagsAResultThatDisagrees) {
  const Reference ref = Reference::load();
  ASSERT_TRUE(ref.loaded()) << ref.problem();
  RestitutionOptions o;
  auto row = [](const char* cfg, double e, double t) {
    RestitutionRow r;
    r.configuration = cfg;
    r.dt = 1e-4;
    r.speed = 1.0;
    r.e_n = e;
    r.contact_time = t;
    return r;
  };
  // Agreeing: the analytic values themselves.
  auto good = compare_restitution({row("free_pair", 0.69995, 0.0100), row("glued", 0.77768, 0.0141)}, o, ref);
  ASSERT_EQ(good.size(), 3u);
  for (const auto& c : good) EXPECT_EQ(c.verdict, Verdict::agree) << c.id;
  // A law with too much damping: e_n = 0.5 is neither "around 0.7" nor analytic.
  auto bad = compare_restitution({row("free_pair", 0.5, 0.0100), row("glued", 0.6, 0.0141)}, o, ref);
  for (const auto& c : bad) EXPECT_EQ(c.verdict, Verdict::disagree) << c.id;
  // Right e_n, wrong contact time: the analytic comparisons catch it.
  auto slow = compare_restitution({row("free_pair", 0.69995, 0.0120), row("glued", 0.77768, 0.0141)}, o, ref);
  EXPECT_EQ(slow[0].verdict, Verdict::agree);
  EXPECT_EQ(slow[1].verdict, Verdict::disagree);
  EXPECT_EQ(slow[2].verdict, Verdict::agree);
}
