// Finding the cluster's period in the flux: synthetic crossing streams with
// a known period buried in Poisson noise, pure Poisson noise, and strongly
// autocorrelated AR(1) noise with no period at all.
//
// Stream: down-slope crossings at rate 5 (1 + a sin(2 pi t / T + phase)),
// up-slope ones at rate 0.5, Delta t = 10, 500 time units of transient
// then 1024 bins. Net flux per bin: mean 45, Poisson sd 7.4.
// Significance: verdict = red-noise surrogate p-value, alpha = 0.01, with 99
// surrogates here to keep the suite short (p resolution 0.01, exact level
// 1/100 for p <= 0.01 and 5/100 for p <= 0.05).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "libanalysis/flux/flux.hpp"
#include "libanalysis/flux/flux_spectrum.hpp"
#include "synthetic.hpp"

namespace ga = granflow::analysis;

namespace {

constexpr double kTransient = 500.0;
constexpr double kEnd = 500.0 + 10240.0;
constexpr double kL = 1002.0;

ga::PeriodicityOptions options() {
  ga::PeriodicityOptions o;
  o.surrogates = 99;
  return o;
}

ga::FluxPeriodicity analyse_stream(std::uint64_t seed, double a, double T) {
  ga::Rng rng(seed);
  const auto c = ga::test::poisson_crossings(rng, 0.0, kEnd, 5.0, a, T, 0.5);
  const auto f = ga::bin_flux({c.time, c.particle, c.direction}, 0.0, kEnd, 10.0);
  return ga::flux_periodicity(f, kTransient, kL, options());
}

struct Rates {
  unsigned red01 = 0, red05 = 0, chi01 = 0, chi05 = 0, white01 = 0, white05 = 0;
  void add(const ga::PeriodicityReport& r) {
    red01 += r.p_red <= 0.01;
    red05 += r.p_red <= 0.05;
    chi01 += r.p_red_chi_square <= 0.01;
    chi05 += r.p_red_chi_square <= 0.05;
    white01 += r.white.p_value <= 0.01;
    white05 += r.white.p_value <= 0.05;
  }
  void print(const char* what, unsigned trials) const {
    std::cout << "[ counts   ] " << what << ", " << trials << " series, p <= 0.01 / 0.05: red (surrogates) " << red01
              << " / " << red05 << ", red (chi-square) " << chi01 << " / " << chi05 << ", white (Fisher) "
              << white01 << " / " << white05 << "\n";
  }
};

void expect_in_band(unsigned count, double level, unsigned trials, const char* what) {
  const auto b = ga::test::binomial_band(level, trials);  // 99.9% two-sided
  EXPECT_GE(count, b.lo) << what << " at level " << level;
  EXPECT_LE(count, b.hi) << what << " at level " << level;
}

}  // namespace

TEST(Detection, PeriodRecoveredWithinTwoPercent) {
  // a = 0.3: the line is obvious; the test is of the period estimate.
  for (double T : {173.3, 311.7, 64.1}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const auto r = analyse_stream(ga::stream_seed(seed, 1), 0.3, T);
      EXPECT_TRUE(r.report.periodic) << "T " << T << " seed " << seed;
      EXPECT_LT(std::fabs(r.period - T) / T, 0.02) << "T " << T << " seed " << seed;
      EXPECT_NEAR(r.speed, kL / T, 0.02 * kL / T);
      EXPECT_DOUBLE_EQ(r.t_begin, kTransient);
      EXPECT_EQ(r.report.samples, 1024u);
    }
  }
}

TEST(Detection, PowerAtFivePercentModulation) {
  // a = 0.05: modulation amplitude 0.05 * 50 = 2.5 crossings per bin against
  // a Poisson sd of 7.4 (amplitude / sd = 0.34). Measured power 0.935 (187 of 200); require >= 0.9.
  unsigned detected = 0, period_ok = 0;
  const unsigned trials = 200;
  for (unsigned k = 0; k < trials; ++k) {
    const auto r = analyse_stream(ga::stream_seed(2, k), 0.05, 173.3);
    detected += r.report.periodic;
    period_ok += r.report.periodic && std::fabs(r.period - 173.3) / 173.3 < 0.02;
  }
  std::cout << "[ counts   ] a = 0.05: detected " << detected << " of " << trials << "\n";
  EXPECT_GE(detected, 180u);
  EXPECT_EQ(period_ok, detected);  // every detection is at the right period
}

TEST(Detection, FalseAlarmRateOnPoissonNoise) {
  const unsigned trials = 1000;
  Rates n;
  for (unsigned k = 0; k < trials; ++k) n.add(analyse_stream(ga::stream_seed(3, k), 0.0, 0.0).report);
  n.print("Poisson", trials);
  expect_in_band(n.red01, 0.01, trials, "red-noise verdict (surrogates)");
  expect_in_band(n.red05, 0.05, trials, "red-noise verdict (surrogates)");
  expect_in_band(n.chi01, 0.01, trials, "red-noise chi-square");
  expect_in_band(n.chi05, 0.05, trials, "red-noise chi-square");
  expect_in_band(n.white01, 0.01, trials, "Fisher g");
  expect_in_band(n.white05, 0.05, trials, "Fisher g");
}

TEST(Detection, FalseAlarmRateOnAr1NoiseAndWhiteTestContrast) {
  // phi = 0.9, no period: a red spectrum that rises 361-fold towards f = 0.
  // The red-noise verdict keeps its nominal level; Fisher's g, whose null is
  // white noise, calls almost every such series periodic (measured: all of
  // them): the reason the verdict does not use it.
  const unsigned trials = 1000;
  Rates n;
  for (unsigned k = 0; k < trials; ++k) {
    ga::Rng rng(ga::stream_seed(4, k));
    const auto x = ga::test::ar1_series(rng, 1024, 0.9, 50.0, 45.0);
    n.add(ga::analyse_periodicity(x, 10.0, options()));
  }
  n.print("AR(1) phi = 0.9", trials);
  expect_in_band(n.red01, 0.01, trials, "red-noise verdict (surrogates)");
  expect_in_band(n.red05, 0.05, trials, "red-noise verdict (surrogates)");
  expect_in_band(n.chi01, 0.01, trials, "red-noise chi-square");
  expect_in_band(n.chi05, 0.05, trials, "red-noise chi-square");
  EXPECT_GT(n.white01, 900u);
}

TEST(Detection, ReproducibleAndVerdictFollowsOptions) {
  ga::Rng rng(5);
  const auto x = ga::test::ar1_series(rng, 512, 0.5, 1.0);
  auto o = options();
  const auto a = ga::analyse_periodicity(x, 10.0, o);
  const auto b = ga::analyse_periodicity(x, 10.0, o);
  EXPECT_EQ(a.p_red_surrogate, b.p_red_surrogate);  // same data, same surrogates
  EXPECT_EQ(a.p_red, a.p_red_surrogate);
  o.verdict = ga::RedNoiseMethod::chi_square;
  const auto c = ga::analyse_periodicity(x, 10.0, o);
  EXPECT_EQ(c.p_red, c.p_red_chi_square);
  o.surrogates = 0;
  EXPECT_TRUE(std::isnan(ga::analyse_periodicity(x, 10.0, o).p_red_surrogate));
  // The band restricts the search.
  o.min_period = 100.0;
  o.max_period = 400.0;
  const auto d = ga::analyse_periodicity(x, 10.0, o);
  EXPECT_GE(d.period, 100.0 * 0.95);
  EXPECT_LE(d.period, 400.0 * 1.05);
}
