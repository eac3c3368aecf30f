// Restitution from a collision record and time averages with correlated samples.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "libanalysis/energy/restitution.hpp"
#include "libanalysis/energy/series_stats.hpp"
#include "synthetic.hpp"

namespace ga = granflow::analysis;

namespace {
// The linear spring-dashpot collision, exactly: overlap
// delta = (v0/w) e^{-g s} sin(w s) for 0 <= s <= pi/w (s from touch-down),
// free flight before and after; g = eta_n/(2 m), w = sqrt(k_n/m - g^2).
struct Record {
  std::vector<double> t, v_n, overlap;
};
Record spring_dashpot(double m_eff, double v0, double step) {
  const double k = 5e4, eta = 35.68;
  const double g = eta / (2 * m_eff), w = std::sqrt(k / m_eff - g * g), tc = std::numbers::pi / w;
  const double v_out = v0 * std::exp(-g * tc);
  Record r;
  const double t_touch = 0.0012345;  // not on the sampling grid
  for (double t = 0.0; t < 0.03; t += step) {
    const double s = t - t_touch;
    double d, dd;  // overlap and its rate
    if (s < 0) { d = v0 * s; dd = v0; }
    else if (s <= tc) {
      d = v0 / w * std::exp(-g * s) * std::sin(w * s);
      dd = v0 * std::exp(-g * s) * (std::cos(w * s) - g / w * std::sin(w * s));
    } else { d = -v_out * (s - tc); dd = -v_out; }
    r.t.push_back(t);
    r.overlap.push_back(d);
    r.v_n.push_back(-dd);  // v_n = v_ij . n = -d(overlap)/dt: negative while approaching
  }
  return r;
}
}  // namespace

TEST(Restitution, SpringDashpotMatchesPhysicsTable) {
  // docs/model.md, result 1: free pair (m_eff = 1/2) e_n = 0.69995, contact 0.0100;
  // disk on a glued disk (m_eff = 1) e_n = 0.77768, contact 0.0141.
  const double step = 1e-6;
  const auto a = spring_dashpot(0.5, 1.3, step);
  const auto ra = ga::restitution_from_series(a.t, a.v_n, a.overlap);
  EXPECT_NEAR(ra.e_n, 0.69995, 1e-5);
  EXPECT_NEAR(ra.contact_time, 0.0100, 5e-5);
  EXPECT_DOUBLE_EQ(ra.v_pre, -1.3);
  const auto b = spring_dashpot(1.0, 0.4, step);
  const auto rb = ga::restitution_from_series(b.t, b.v_n, b.overlap);
  EXPECT_NEAR(rb.e_n, 0.77768, 1e-5);
  EXPECT_NEAR(rb.contact_time, 0.0141, 5e-5);
}

TEST(Restitution, RejectsIncompleteContact) {
  const std::vector<double> t{0, 1, 2}, v{-1, -1, -1}, in_contact{-1, 0.1, 0.2};
  EXPECT_THROW((void)ga::restitution_from_series(t, v, in_contact), std::invalid_argument);
}

TEST(SeriesStats, WindowSelectsHalfOpenRange) {
  std::vector<double> t, x;
  for (int i = 0; i < 100; ++i) {
    t.push_back(i * 0.5);
    x.push_back(i);
  }
  const auto s = ga::window_stats(t, x, 10.0, 20.0);  // t = 10.0 .. 19.5: x = 20..39
  EXPECT_EQ(s.n, 20u);
  EXPECT_DOUBLE_EQ(s.mean, 29.5);
  EXPECT_NEAR(s.stddev, std::sqrt(35.0), 1e-12);  // var of 20 consecutive integers = 20*21/12
}

TEST(SeriesStats, StandardErrorAccountsForCorrelation) {
  // AR(1) with phi = 0.9: tau_int = 19, so the naive error sd/sqrt(n) is
  // sqrt(19) too small. The reported error must match the actual scatter
  // of the means over realisations.
  ga::Rng rng(41);
  const int reps = 300;
  const std::size_t n = 4000;
  double sum_m = 0, sum_m2 = 0, sum_se = 0, sum_tau = 0;
  for (int r = 0; r < reps; ++r) {
    const auto x = ga::test::ar1_series(rng, n, 0.9, 1.0, 5.0);
    const auto s = ga::series_stats(x);
    sum_m += s.mean;
    sum_m2 += s.mean * s.mean;
    sum_se += s.standard_error;
    sum_tau += s.tau_int;
  }
  const double sd_means = std::sqrt(sum_m2 / reps - (sum_m / reps) * (sum_m / reps));
  const double mean_se = sum_se / reps;
  EXPECT_NEAR(sum_tau / reps, 19.0, 2.0);
  EXPECT_NEAR(mean_se / sd_means, 1.0, 0.15);
  // True standard error of the mean: sqrt(tau / n) = 0.0689.
  EXPECT_NEAR(sd_means, std::sqrt(19.0 / static_cast<double>(n)), 0.012);
}
