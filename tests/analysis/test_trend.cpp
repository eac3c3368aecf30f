// Stationarity before a plateau: false trends on stationary red and white
// noise at the nominal alpha, power on ramps, undecided when too short.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "libanalysis/energy/trend.hpp"
#include "synthetic.hpp"

namespace ga = granflow::analysis;

namespace {
std::vector<double> times(std::size_t n, double dt = 1.0) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = dt * static_cast<double>(i);
  return t;
}
struct Counts {
  unsigned rising = 0, falling = 0, stationary = 0, undecided = 0;
};
// n samples of AR(1) (phi, sd 1, mean 10) plus a ramp of `rise` over the record.
Counts classify(double phi, std::size_t n, double rise, unsigned series, std::uint64_t base, const ga::TrendOptions& o) {
  const auto t = times(n);
  Counts c;
  for (unsigned i = 0; i < series; ++i) {
    ga::Rng rng(ga::stream_seed(base, i));
    auto x = ga::test::ar1_series(rng, n, phi, 1.0, 10.0);
    for (std::size_t k = 0; k < n; ++k) x[k] += rise * t[k] / t.back();
    const auto r = ga::trend_test(t, x, o);
    switch (r.verdict) {
      case ga::Trend::rising: ++c.rising; break;
      case ga::Trend::falling: ++c.falling; break;
      case ga::Trend::stationary: ++c.stationary; break;
      case ga::Trend::undecided: ++c.undecided; break;
    }
  }
  return c;
}
void expect_in_band(unsigned count, double p, unsigned n) {
  const auto b = ga::test::binomial_band(p, n);
  EXPECT_GE(count, b.lo) << "of " << n << " at p = " << p;
  EXPECT_LE(count, b.hi) << "of " << n << " at p = " << p;
}
}  // namespace

// False trends on stationary AR(1) noise, 1000 series each: rising + falling
// must sit in the band of alpha. Red noise (phi = 0.975: correlation time 40
// samples, tau_int ~ 80) over 4000 samples is the hard case: a slope test on
// raw samples would call most such series trending. On white noise nothing
// hides behind the tolerance: every non-trend is a plateau (none undecided).
struct FalseTrendCase {
  const char* name;
  double phi;
  std::size_t samples;
  double alpha;
  std::uint64_t seed;
  unsigned max_undecided;   // of the 1000
  unsigned min_stationary;  // of the 1000
};
void PrintTo(const FalseTrendCase& c, std::ostream* os) {
  *os << c.name << " (phi " << c.phi << ", " << c.samples << " samples, alpha " << c.alpha << ", seed " << c.seed
      << ")";
}
class TrendFalseTrends : public ::testing::TestWithParam<FalseTrendCase> {};

TEST_P(TrendFalseTrends, RateIsNominal) {
  const FalseTrendCase& p = GetParam();
  ga::TrendOptions o;
  o.alpha = p.alpha;
  const unsigned n = 1000;
  const Counts c = classify(p.phi, p.samples, 0.0, n, p.seed, o);
  expect_in_band(c.rising + c.falling, p.alpha, n);
  EXPECT_LE(c.undecided, p.max_undecided);
  EXPECT_GE(c.stationary, p.min_stationary);
  std::printf("[measured] %s, alpha %g: %u of %u trending, %u stationary, %u undecided\n", p.name, p.alpha,
              c.rising + c.falling, n, c.stationary, c.undecided);
}

INSTANTIATE_TEST_SUITE_P(
    Trend, TrendFalseTrends,
    ::testing::Values(FalseTrendCase{"RedNoise", 0.975, 4000, 0.05, 21, 1000, 0},
                      FalseTrendCase{"WhiteNoise", 0.0, 1000, 0.05, 22, 0, 0},
                      FalseTrendCase{"AR1AtDefaultAlpha", 0.9, 2000, ga::TrendOptions{}.alpha, 23, 1000, 950}),
    [](const ::testing::TestParamInfo<FalseTrendCase>& row) { return std::string(row.param.name); });

// Power: a rise of 1 sd of the noise (10% of the mean) over 4000 samples of
// red noise (about 50 independent samples: measured 41 of 200 rising); of
// 3 sd over the same record (measured 196 of 200).
TEST(Trend, RampOnRedNoiseIsRising) {
  const Counts small = classify(0.975, 4000, 1.0, 200, 24, {});
  EXPECT_EQ(small.falling, 0u);
  EXPECT_GE(small.rising, 25u);
  const Counts big = classify(0.975, 4000, 3.0, 200, 25, {});
  EXPECT_GE(big.rising, 190u);
  EXPECT_EQ(big.stationary, 0u);
  std::printf("[measured] ramp 1 sd: %u rising of 200; 3 sd: %u\n", small.rising, big.rising);
}

TEST(Trend, NoiselessRampHasItsSlope) {
  const auto t = times(200, 0.5);
  std::vector<double> x(t.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 3.0 + 0.25 * t[i];
  const auto r = ga::trend_test(t, x);
  EXPECT_EQ(r.verdict, ga::Trend::rising);
  EXPECT_NEAR(r.slope, 0.25, 1e-12);
  EXPECT_NEAR(r.change, 0.25 * (t.back() - t.front()), 1e-9);
  std::vector<double> c(t.size(), 4.0);
  EXPECT_EQ(ga::trend_test(t, c).verdict, ga::Trend::stationary);
}

// fig4-like: E relaxing as 8.5 - 4 exp(-t / 100) from t = 75 to 300 with
// correlated scatter: never a plateau; rising in about half the series
// (measured 55 of 100; 71 before the short-record correction, when the test
// was liberal at this length), the rest too short for their correlation
// time (undecided).
TEST(Trend, SaturatingTransientIsRising) {
  unsigned rising = 0, stationary = 0;
  for (std::uint64_t s = 0; s < 100; ++s) {
    ga::Rng rng(ga::stream_seed(26, s));
    const auto t = times(226);
    auto x = ga::test::ar1_series(rng, t.size(), 0.8, 0.25, 0.0);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] += 8.5 - 4.0 * std::exp(-(75.0 + t[i]) / 100.0);
    const auto v = ga::trend_test(t, x).verdict;
    rising += v == ga::Trend::rising;
    stationary += v == ga::Trend::stationary;
  }
  EXPECT_EQ(stationary, 0u);
  EXPECT_GE(rising, 40u);
}

// Short records (20 to 100 samples) of stationary AR(1): Sokal's tau comes
// out low there and the blocks it sizes are correlated; before the AR(1)
// floor and the block-correlation widening, phi 0.7 over 30 samples gave
// 13% false trends and phi 0.9 26% at nominal 5%. Now at most alpha: the
// count stays under the binomial band's top (shorter or redder records are
// mostly undecided, which is no false alarm).
TEST(Trend, FalseTrendRateOnShortRedRecordsIsAtMostNominal) {
  ga::TrendOptions o;
  o.alpha = 0.05;
  const unsigned N = 1000;
  const auto b = ga::test::binomial_band(0.05, N);
  struct Case {
    double phi;
    std::size_t n;
  };
  std::uint64_t base = 70;
  for (const Case c : {Case{0.0, 20}, Case{0.5, 30}, Case{0.7, 30}, Case{0.9, 30}, Case{0.5, 50}, Case{0.7, 50},
                       Case{0.3, 100}, Case{0.7, 100}, Case{0.9, 100}}) {
    const Counts k = classify(c.phi, c.n, 0.0, N, ++base, o);
    std::printf("[measured] short AR(1) phi %.1f, %zu samples, alpha 0.05: %u of %u trending, %u undecided\n", c.phi,
                c.n, k.rising + k.falling, N, k.undecided);
    EXPECT_LE(k.rising + k.falling, b.hi) << "phi " << c.phi << ", " << c.n << " samples";
  }
  // Power: a ramp of 2 sd over 100 samples of phi 0.5 (about 33 independent
  // samples) is found rising in most (measured 1601 of 2000 in the
  // calibration, 80 %).
  const Counts ramp = classify(0.5, 100, 2.0, N, 90, o);
  std::printf("[measured] ramp 2 sd, phi 0.5, 100 samples: %u of %u rising\n", ramp.rising, N);
  EXPECT_GE(ramp.rising, 700u);
}

TEST(Trend, TooShortIsUndecidedWithReason) {
  const auto t = times(10);
  std::vector<double> x(10, 1.0);
  const auto r = ga::trend_test(t, x);
  EXPECT_EQ(r.verdict, ga::Trend::undecided);
  EXPECT_NE(r.why.find("too short"), std::string::npos);
  ga::Rng rng(3);
  const auto t2 = times(300);
  const auto y = ga::test::ar1_series(rng, 300, 0.99, 1.0, 5.0);  // tau ~ 200 samples > 300 / 6 / 4
  const auto r2 = ga::trend_test(t2, y);
  EXPECT_EQ(r2.verdict, ga::Trend::undecided);
  EXPECT_LT(r2.blocks, 6u);
}

TEST(Trend, WindowSelectsSamples) {
  ga::Rng rng(4);
  const auto t = times(2000);
  auto x = ga::test::ar1_series(rng, t.size(), 0.0, 1.0, 50.0);
  for (std::size_t i = 0; i < 1000; ++i) x[i] += 0.02 * (t[i] - 1000.0);
  const auto r = ga::window_trend(t, x, 1000.0, 1e9);
  EXPECT_EQ(r.n, 1000u);
  EXPECT_EQ(r.verdict, ga::Trend::stationary);
  EXPECT_EQ(ga::window_trend(t, x, 0.0, 1000.0).verdict, ga::Trend::rising);
}

namespace {
struct GrowthCounts {
  unsigned growing = 0, slowing = 0, stationary = 0, other = 0;
};
// 2000 samples, AR(1) noise (phi 0.9, sd `sd`), plus shape(t / 2000).
template <class F>
GrowthCounts growth(unsigned series, std::uint64_t base, double sd, F shape) {
  const auto t = times(2000);
  GrowthCounts c;
  for (unsigned i = 0; i < series; ++i) {
    ga::Rng rng(ga::stream_seed(base, i));
    auto x = ga::test::ar1_series(rng, t.size(), 0.9, sd * sd, 0.0);
    for (std::size_t k = 0; k < x.size(); ++k) x[k] += shape(t[k] / t.back());
    switch (ga::growth_test(t, x).verdict) {
      case ga::Growth::growing: ++c.growing; break;
      case ga::Growth::slowing: ++c.slowing; break;
      case ga::Growth::stationary: ++c.stationary; break;
      default: ++c.other; break;
    }
  }
  return c;
}
}  // namespace

// A disk under constant mean acceleration: E ~ (u0 + a t)^2. Growing in
// every series; stationary noise is called growing at most at the rate of
// a one-sided rise (alpha / 2), inside its binomial band.
TEST(Growth, AcceleratingIsGrowingAndNoiseIsNot) {
  const GrowthCounts acc = growth(200, 41, 2.0, [](double s) { return 20.0 * (1.0 + 3.0 * s) * (1.0 + 3.0 * s); });
  EXPECT_GE(acc.growing, 195u);
  const unsigned n = 1000;
  const GrowthCounts noise = growth(n, 42, 1.0, [](double) { return 10.0; });
  const auto band = ga::test::binomial_band(0.5 * ga::TrendOptions{}.alpha, n);
  EXPECT_LE(noise.growing, band.hi);
  EXPECT_GE(noise.stationary, 950u);
  std::printf("[measured] growth: accelerating %u of 200 growing; noise %u of %u growing, %u stationary\n", acc.growing,
              noise.growing, n, noise.stationary);
}

// A transient settling (E = 10 - 5 exp(-8 s)): rising over the record, but
// not growing: its slope collapses from the first half to the second
// (slowing), or the curvature leaves the halves too short to compare
// (undecided). Never a plateau; growing in at most 5 of 200 (measured 2).
TEST(Growth, SettlingTransientIsNotGrowing) {
  const GrowthCounts c = growth(200, 43, 0.5, [](double s) { return 10.0 - 5.0 * std::exp(-8.0 * s); });
  EXPECT_LE(c.growing, 5u);
  EXPECT_EQ(c.stationary, 0u);
  std::printf("[measured] settling: %u slowing, %u growing, %u other of 200\n", c.slowing, c.growing, c.other);
}
