// Onset of clustering: false alarms on uniform flux (white and red), power
// and location on synthetic onsets, against the AR(1) surrogate null.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "libanalysis/onset/onset.hpp"
#include "synthetic.hpp"

namespace ga = granflow::analysis;

namespace {
// Flux in bins of dt = 10 from t = 0 to 5000 (500 bins): mean 50 and sd 5 in
// uniform flow, white (phi = 0) or red (AR(1) with coefficient phi); from
// t_jump on, white noise of sd `extra` is added (the clustered flux's
// fluctuations that uniform flow does not have).
constexpr double red_phi = 0.97530991202833262;  // exp(-1/40): correlation time 40 bins
std::vector<double> flux(ga::Rng& rng, double phi, double t_jump, double extra) {
  std::vector<double> x = ga::test::ar1_series(rng, 500, phi, 25.0, 50.0);
  for (std::size_t k = 0; k < x.size(); ++k)
    if (10.0 * static_cast<double>(k) >= t_jump) x[k] += extra * rng.normal();
  return x;
}
ga::OnsetOptions options() {
  ga::OnsetOptions o;
  o.reference_begin = 300.0;
  o.reference_end = 1000.0;
  o.window = 200.0;
  return o;
}
unsigned false_alarms(double phi, double alpha, std::size_t surrogates, unsigned series, std::uint64_t base) {
  auto o = options();
  o.alpha = alpha;
  o.surrogates = surrogates;
  unsigned fired = 0;
  for (unsigned i = 0; i < series; ++i) {
    ga::Rng rng(ga::stream_seed(base, i));
    const auto r = ga::detect_onset(flux(rng, phi, 1e9, 0.0), 0.0, 10.0, o);
    fired += !r.censored;
    if (r.censored) {
      EXPECT_TRUE(std::isnan(r.t_onset));
    }
  }
  return fired;
}
}  // namespace

// False alarms on uniform flow: the count of series that fire must sit in the
// binomial band of the nominal alpha (99.9%). The case is the red
// noise of correlation time 40 bins: with the F test on raw bins 7 of 20 such
// series fired.
struct FalseAlarmCase {
  const char* name;
  double phi;  // AR(1) coefficient of the flux: 0 white
  double alpha;
  std::size_t surrogates;
  unsigned series;
  std::uint64_t seed;
};
void PrintTo(const FalseAlarmCase& c, std::ostream* os) {
  *os << c.name << " (phi " << c.phi << ", alpha " << c.alpha << ", " << c.surrogates << " surrogates, " << c.series
      << " series, seed " << c.seed << ")";
}
class OnsetFalseAlarms : public ::testing::TestWithParam<FalseAlarmCase> {};

TEST_P(OnsetFalseAlarms, RateIsNominal) {
  const FalseAlarmCase& c = GetParam();
  const unsigned fired = false_alarms(c.phi, c.alpha, c.surrogates, c.series, c.seed);
  const auto band = ga::test::binomial_band(c.alpha, c.series);
  EXPECT_GE(fired, band.lo);
  EXPECT_LE(fired, band.hi);
  std::printf("[measured] %s, alpha %g: %u of %u fired (band [%u, %u])\n", c.name, c.alpha, fired, c.series, band.lo,
              band.hi);
}

INSTANTIATE_TEST_SUITE_P(
    Onset, OnsetFalseAlarms,
    ::testing::Values(FalseAlarmCase{"RedNoise", red_phi, 0.05, 99, 600, 11},
                      FalseAlarmCase{"WhiteNoise", 0.0, 0.05, 99, 600, 12},
                      FalseAlarmCase{"RedNoiseAtDefaultAlpha", red_phi, ga::OnsetOptions{}.alpha,
                                     ga::OnsetOptions{}.surrogates, 400, 13}),
    [](const ::testing::TestParamInfo<FalseAlarmCase>& row) { return std::string(row.param.name); });

TEST(Onset, VarianceJumpOnWhiteNoiseLocated) {
  // sd 5 -> sqrt(5^2 + 14^2) ~ 15 at t = 2000. Every series detected; located
  // within 5 bins in at least 90 of 100, never further than one window;
  // detection confirmed after the jump and within 3 windows of it.
  unsigned close = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    ga::Rng rng(seed);
    const auto r = ga::detect_onset(flux(rng, 0.0, 2000.0, 14.0), 0.0, 10.0, options());
    ASSERT_FALSE(r.censored) << "seed " << seed;
    EXPECT_LE(r.p_value, 0.01);
    EXPECT_LE(std::fabs(r.t_onset - 2000.0), 200.0) << "seed " << seed;
    close += std::fabs(r.t_onset - 2000.0) <= 50.0;
    EXPECT_GE(r.t_detect, 2000.0);
    EXPECT_LE(r.t_detect, 2600.0);
    EXPECT_DOUBLE_EQ(r.t_end, 5000.0);
    const auto life = ga::uniform_flow_lifetime(r, 300.0);
    EXPECT_EQ(life.observed, 1);
    EXPECT_DOUBLE_EQ(life.time, r.t_onset - 300.0);
  }
  EXPECT_GE(close, 90u);
  std::printf("[measured] white noise, sd 5 -> 15 at t = 2000: %u of 100 within 50\n", close);
}

// Power on red uniform flux: added white noise of sd 2.5 (half the flux sd,
// a quarter more raw variance; ~10 x the innovation variance the
// prewhitening leaves). Detected in at least 95 of 100 series, located
// within 5 bins in at least 90.
TEST(Onset, SmallJumpOnRedNoiseDetectedAndLocated) {
  unsigned found = 0, close = 0;
  double worst = 0.0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    ga::Rng rng(ga::stream_seed(77, seed));
    const auto r = ga::detect_onset(flux(rng, red_phi, 2000.0, 2.5), 0.0, 10.0, options());
    if (r.censored) continue;
    ++found;
    close += std::fabs(r.t_onset - 2000.0) <= 50.0;
    worst = std::max(worst, std::fabs(r.t_onset - 2000.0));
    EXPECT_GE(r.t_detect, 2000.0);
  }
  EXPECT_GE(found, 95u);
  EXPECT_GE(close, 90u);
  std::printf("[measured] red noise + white sd 2.5 at t = 2000: %u of 100 detected, %u within 50, worst %g\n", found,
              close, worst);
}

TEST(Onset, ThresholdFloorAndCurve) {
  ga::Rng rng(9);
  const auto x = flux(rng, 0.0, 1e9, 0.0);
  auto o = options();
  const auto r = ga::detect_onset(x, 0.0, 10.0, o);
  EXPECT_GT(r.threshold, 1.0);  // surrogate quantile of a persistent maximum of variance ratios
  EXPECT_NEAR(r.phi, 0.0, 0.3);
  o.min_ratio = 40.0;
  EXPECT_DOUBLE_EQ(ga::detect_onset(x, 0.0, 10.0, o).threshold, 40.0);
  EXPECT_EQ(r.ratio.size(), r.window_end.size());
  EXPECT_DOUBLE_EQ(r.window_end.front(), 500.0);  // first window [300, 500)
  // Same input, same answer (the surrogates are seeded by the data).
  const auto again = ga::detect_onset(x, 0.0, 10.0, options());
  EXPECT_EQ(again.p_value, r.p_value);
  EXPECT_EQ(again.threshold, r.threshold);
  o.alpha = 0.001;
  o.surrogates = 99;
  EXPECT_THROW((void)ga::detect_onset(x, 0.0, 10.0, o), std::invalid_argument);
}
