// Calibration of the crossing spectrum, the space-time spectrum, the
// cluster tracker and the class verdict on synthetic ensembles whose truth is
// known: false-alarm rates inside their binomial bands, power as measured,
// periods and speeds within 2 %.

#include <cmath>
#include <cstdio>
#include <numbers>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "libanalysis/classify/flow_analysis.hpp"
#include "libanalysis/common/rng.hpp"
#include "synthetic.hpp"

using namespace granflow::analysis;
using namespace granflow::analysis::test;

namespace {

CrossingEvents events(const Crossings& c) { return {c.time, c.particle, c.direction}; }

FlowAnalysis analyse(const DiskRun& r, double t0, const FlowAnalysisOptions& o = {}) {
  auto loader = [&r](std::size_t k) { return r.frames[k]; };
  return analyse_flow(events(r.crossings), t0, r.frame_time.back(), r.n, r.L, r.frame_time, loader, o);
}

constexpr double two_pi = 2.0 * std::numbers::pi;

}  // namespace

TEST(RatioOrderStatistic, MatchesMonteCarloOfItsOwnNull) {
  // P(E0 >= r X_(j)) for E0 and w further Exp(1): the closed form against 200000 draws.
  Rng rng(11);
  const std::size_t w = 16, j = 8;
  const double r = 3.0;
  unsigned hits = 0;
  const unsigned N = 200000;
  std::vector<double> e(w);
  for (unsigned k = 0; k < N; ++k) {
    for (double& v : e) v = gsl_ran_exponential(rng.gsl(), 1.0);
    std::nth_element(e.begin(), e.begin() + (j - 1), e.end());
    if (gsl_ran_exponential(rng.gsl(), 1.0) >= r * e[j - 1]) ++hits;
  }
  const double p = ratio_to_order_statistic_p(r, w, j);
  EXPECT_NEAR(static_cast<double>(hits) / N, p, 4.0 * std::sqrt(p * (1 - p) / N));
}

TEST(CrossingSpectrum, FalseAlarmRateOfPoissonAndRenewalCrossings) {
  // 400 Poisson records (rate 2 down, 0.5 up) and 400 Gamma(4)-renewal records
  // (more regular than Poisson: a broad bump at the rate), T = 2000 each.
  Rng rng(2024);
  const unsigned N = 400;
  CrossingSpectrumOptions o;
  o.f_max = 0.25;  // 500 ordinates: the ids are random, so no lap frequency sets the band
  unsigned pois1 = 0, pois5 = 0, ren1 = 0, ren5 = 0;
  // The two ends of the background window: h = 8 for the Poisson records,
  // h = 64 for the renewal ones.
  CrossingSpectrumOptions o64 = o;
  o.neighbours = 8;
  o64.neighbours = 64;
  for (unsigned i = 0; i < N; ++i) {
    const Crossings a = poisson_crossings(rng, 0.0, 2000.0, 2.0, 0.0, 0.0, 0.5);
    const double pa = crossing_spectrum(events(a), 0.0, 2000.0, 0, o).p_value;
    pois1 += pa <= 0.01;
    pois5 += pa <= 0.05;
    const Crossings b = renewal_crossings(rng, 0.0, 2000.0, 2.0, 4.0);
    const double pb = crossing_spectrum(events(b), 0.0, 2000.0, 0, o64).p_value;
    ren1 += pb <= 0.01;
    ren5 += pb <= 0.05;
  }
  std::printf("[ measured ] false alarms in %u: Poisson (h = 8) %u (1%%) %u (5%%); Gamma(4) renewal (h = 64) %u (1%%) %u (5%%)\n", N,
              pois1, pois5, ren1, ren5);
  const CountBand b1 = binomial_band(0.01, N), b5 = binomial_band(0.05, N);
  EXPECT_GE(pois1, b1.lo);
  EXPECT_LE(pois1, b1.hi);
  EXPECT_GE(pois5, b5.lo);
  EXPECT_LE(pois5, b5.hi);
  EXPECT_GE(ren1, b1.lo);
  EXPECT_LE(ren1, b1.hi);
  EXPECT_GE(ren5, b5.lo);
  EXPECT_LE(ren5, b5.hi);
}

TEST(CrossingSpectrum, PowerAndPeriodOfAModulatedRate) {
  // Rate 3 (1 + 0.1 sin(2 pi t / 40)) over T = 4000: 100 periods. Power at
  // alpha = 0.01 as measured (every detection's period within 2 %).
  Rng rng(77);
  const unsigned N = 200;
  CrossingSpectrumOptions o;
  o.f_max = 0.25;  // 1000 ordinates
  unsigned hit = 0, within = 0;
  for (unsigned i = 0; i < N; ++i) {
    const Crossings c = poisson_crossings(rng, 0.0, 4000.0, 3.0, 0.1, 40.0, 0.0);
    const CrossingSpectrum s = crossing_spectrum(events(c), 0.0, 4000.0, 0, o);
    if (!s.significant) continue;
    ++hit;
    within += std::fabs(s.period - 40.0) <= 0.02 * 40.0;
  }
  std::printf("[ measured ] power %u of %u, periods within 2%%: %u\n", hit, N, within);
  // The measured power (README) must stay in the 99.9% band of that rate; a
  // detection elsewhere is a false alarm (alpha of the series at most).
  EXPECT_GE(hit, binomial_band(130.0 / 200.0, N).lo);
  EXPECT_GE(within + binomial_band(0.01, N).hi, hit);
}

TEST(CrossingSpectrum, LapLineOfFastDisksIsNotAliased) {
  // 20 disks at 3.2 on L = 20.04 (the fig. 2 box): the line must sit at the
  // lap frequency 0.16, which 10-unit flux bins alias to 0.04.
  Rng rng(5);
  std::vector<double> X = uniform_positions(rng, 20, 20.04);
  const DiskRun r = simulate_disks(rng, 20.04, X, 2000.0, 0.02, 0.0, 0.02,
                                   [](std::size_t, double, double) { return 3.2; });
  const CrossingSpectrum s = crossing_spectrum(events(r.crossings), 0.0, 2000.0, 20);
  EXPECT_TRUE(s.significant);
  EXPECT_NEAR(s.frequency_refined, 3.2 / 20.04, 0.02 * 3.2 / 20.04);
  EXPECT_NEAR(s.lap_frequency * 20.04, 3.2, 0.02 * 3.2);
}

TEST(SpaceTime, PhaseSpeedAndGrowthRateOfAGrowingWave) {
  // Density 1 + A(t) cos(k x - omega t), mode m = 3, c = 2, A = 0.2 e^{sigma t},
  // sigma = ln 4 / 1000: frames drawn independently (rejection sampling).
  Rng rng(9);
  const double L = 200.0, c = 2.0, sigma = std::log(4.0) / 1000.0;
  const std::size_t m = 3, n = 4000;
  DensityField f;
  f.L = L;
  f.bins = 200;
  f.dt = 2.0;
  for (int k = 0; k < 500; ++k) {
    const double t = f.dt * k, A = 0.2 * std::exp(sigma * t), q = two_pi * m / L;
    std::vector<double> x;
    while (x.size() < n) {
      const double xi = L * rng.uniform();
      if (rng.uniform() * (1.0 + A) <= 1.0 + A * std::cos(q * (xi - c * t))) x.push_back(xi);
    }
    add_frame(f, x);
  }
  const SpaceTime st = space_time(f, 2.0);
  ASSERT_LT(st.dominant, st.modes.size());
  const ModeSummary& d = st.modes[st.dominant];
  EXPECT_EQ(d.m, m);
  EXPECT_NEAR(d.phase_speed, c, 0.02 * c);
  EXPECT_NEAR(d.growth_rate, sigma, 0.02 * sigma);
  // Modes without signal: no growth beyond their error.
  for (const ModeSummary& o : st.modes)
    if (o.m != m && o.m <= 10) {
      EXPECT_LT(std::fabs(o.growth_rate), 4.0 * o.growth_error + 1e-9) << "mode " << o.m;
    }
}

namespace {

// n_c disks held in a body of length 12 around each centre (a spring of rate
// 0.5 to their place), the centres moving at v(t); the rest a gas at v_gas
// with a 3 % speed spread.
DiskRun cluster_run(Rng& rng, double L, std::size_t n, std::size_t clusters, std::size_t n_c, double t1,
                    std::function<double(double)> centre, double v_gas, double frame_dt) {
  std::vector<double> X(n), offset(n), gas_v(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (i < clusters * n_c) {
      offset[i] = (static_cast<double>(i / n_c) * L / static_cast<double>(clusters)) + 12.0 * (rng.uniform() - 0.5);
      X[i] = centre(0.0) + offset[i];
    } else {
      X[i] = L * rng.uniform();
      gas_v[i] = v_gas * (1.0 + 0.03 * rng.normal());
    }
  }
  const double h = 0.05;
  auto v = [=](std::size_t i, double x, double t) {
    if (i < clusters * n_c) {
      const double target = centre(t) + offset[i];
      const double vc = (centre(t + h) - centre(t)) / h;
      return vc - 0.5 * std::remainder(x - target, L);
    }
    return gas_v[i];
  };
  return simulate_disks(rng, L, X, t1, h, frame_dt, 0.02, v);
}

}  // namespace

// k clusters riding at one speed vc: a cluster verdict with k clusters, each
// at vc (two clusters neither double the speed nor flip its sign), and k
// passages per lap, so the flux line at k vc / L and the cross-check says so.
struct RidingClusters {
  const char* name;
  std::uint64_t seed;
  std::size_t clusters;
  std::size_t disks_each;
  double start;  // x of the first cluster at t = 0
};
void PrintTo(const RidingClusters& c, std::ostream* os) {
  *os << c.name << " (" << c.clusters << " of " << c.disks_each << " disks from x = " << c.start << ", seed " << c.seed
      << ")";
}
class FlowClassesRiding : public ::testing::TestWithParam<RidingClusters> {};

TEST_P(FlowClassesRiding, AreClustersWithTheirSpeedAndPeriod) {
  const RidingClusters& p = GetParam();
  Rng rng(p.seed);
  for (int rep = 0; rep < 5; ++rep) {
    const double L = 300.0, vc = 3.0, x0 = p.start;
    const DiskRun r =
        cluster_run(rng, L, 300, p.clusters, p.disks_each, 3000.0, [=](double t) { return x0 + vc * t; }, 5.0, 5.0);
    const FlowAnalysis a = analyse(r, 0.0);
    EXPECT_EQ(a.classification.verdict, FlowClass::cluster) << rep;
    EXPECT_EQ(a.typical_clusters, p.clusters);
    EXPECT_NEAR(a.cluster_speed, vc, 0.02 * vc);
    ASSERT_GE(a.tracks.clusters.size(), p.clusters);
    for (const TrackedCluster& c : a.tracks.clusters) EXPECT_NEAR(c.speed, vc, 0.02 * vc);
    const double k = static_cast<double>(p.clusters);
    EXPECT_NEAR(a.crossing.period, L / (k * vc), 0.02 * L / (k * vc));
    EXPECT_TRUE(a.classification.flux_matches_clusters);
  }
}

INSTANTIATE_TEST_SUITE_P(FlowClasses, FlowClassesRiding,
                         ::testing::Values(RidingClusters{"OneCluster", 31, 1, 100, 50.0},
                                           RidingClusters{"TwoClusters", 32, 2, 60, 20.0}),
                         [](const ::testing::TestParamInfo<RidingClusters>& row) { return std::string(row.param.name); });

TEST(FlowClasses, AWanderingSpeedIsReportedAsItsMeanWithAnInterval) {
  // v(t) = 3 (1 + 0.1 sin(2 pi t / 1000)) over three of its periods: mean 3.
  Rng rng(33);
  unsigned covered = 0;
  const int reps = 5;
  for (int rep = 0; rep < reps; ++rep) {
    const double L = 300.0, T = 1000.0;
    auto centre = [=](double t) { return 50.0 + 3.0 * t - 0.3 * T / two_pi * std::cos(two_pi * t / T); };
    const DiskRun r = cluster_run(rng, L, 300, 1, 100, 3000.0, centre, 5.0, 5.0);
    const FlowAnalysis a = analyse(r, 0.0);
    ASSERT_EQ(a.tracks.clusters.size(), 1u);
    const TrackedCluster& c = a.tracks.clusters[0];
    EXPECT_NEAR(c.speed, 3.0, 0.02 * 3.0);
    EXPECT_NEAR(c.laps, 3.0 * (c.death - c.birth) / L, 0.02 * c.laps);
    EXPECT_GT(c.speed_sd, 0.1);  // the wander is seen: sd of a 10 % sine is 0.21
    covered += c.speed_low <= 3.0 && 3.0 <= c.speed_high;
  }
  EXPECT_GE(covered, 4u);
}

TEST(FlowClasses, ADissolvingClusterHasItsDeathTime) {
  // Members released at t = 1500: they join the gas's speed and spread.
  Rng rng(34);
  const double L = 300.0;
  std::vector<double> X(300), off(300), gv(300);
  for (std::size_t i = 0; i < 300; ++i) {
    off[i] = i < 100 ? 12.0 * (rng.uniform() - 0.5) : 0.0;
    X[i] = i < 100 ? 50.0 + off[i] : L * rng.uniform();
    gv[i] = 5.0 * (1.0 + 0.1 * rng.normal());
  }
  auto v = [=](std::size_t i, double x, double t) {
    if (i < 100 && t < 1500.0) return 3.0 - 0.5 * std::remainder(x - (50.0 + 3.0 * t + off[i]), L);
    return gv[i];
  };
  const DiskRun r = simulate_disks(rng, L, X, 3000.0, 0.05, 5.0, 0.02, v);
  const FlowAnalysis a = analyse(r, 0.0);
  ASSERT_GE(a.tracks.clusters.size(), 1u);
  const TrackedCluster& c = a.tracks.clusters[0];
  EXPECT_TRUE(c.born_before);
  EXPECT_FALSE(c.alive_at_end);
  // Released disks spread at speed differences ~0.5: the body falls under
  // threshold within some tens of time units.
  EXPECT_GT(c.death, 1500.0);
  EXPECT_LT(c.death, 1600.0);
}

TEST(FlowClasses, LappingDisksInASmallBoxAreLapping) {
  Rng rng(35);
  for (int rep = 0; rep < 10; ++rep) {
    const double L = 20.04;
    std::vector<double> X = uniform_positions(rng, 20, L), v(20);
    for (double& vi : v) vi = 3.2 * (1.0 + 0.03 * rng.normal());
    const DiskRun r = simulate_disks(rng, L, X, 2000.0, 0.02, 1.0, 0.05,
                                     [&v](std::size_t i, double, double) { return v[i]; });
    const FlowAnalysis a = analyse(r, 0.0);
    EXPECT_EQ(a.classification.verdict, FlowClass::lapping) << rep;
    EXPECT_EQ(a.classification.lap_harmonic, 1u);
  }
}

TEST(FlowClasses, AKinematicWaveIsADensityWaveWithItsPhaseSpeed) {
  // Disks slowed where the wave is dense: v = 4 (1 + 0.3 cos(k (x - c t))),
  // c = 1, mode 2. The disks pass through it (their mean velocity ~3.5).
  Rng rng(36);
  for (int rep = 0; rep < 3; ++rep) {
    const double L = 300.0, c = 1.0, q = two_pi * 2.0 / L;
    const DiskRun r = simulate_disks(rng, L, uniform_positions(rng, 300, L), 3000.0, 0.05, 2.0, 0.02,
                                     [=](std::size_t, double x, double t) { return 4.0 * (1.0 + 0.3 * std::cos(q * (x - c * t))); });
    const FlowAnalysis a = analyse(r, 500.0);
    EXPECT_EQ(a.classification.verdict, FlowClass::density_wave) << rep;
    ASSERT_TRUE(a.spacetime_available);
    const ModeSummary& d = a.spacetime.modes[a.spacetime.dominant];
    EXPECT_EQ(d.m, 2u);
    EXPECT_NEAR(d.phase_speed, c, 0.02 * c);
    EXPECT_GT(std::fabs(d.phase_speed - a.mean_velocity), 0.5 * a.mean_velocity);
  }
}

TEST(FlowClasses, FalseAlarmRateOfTheVerdictOnNoise) {
  // Poisson crossings and frames of independent uniform disks: anything but
  // "noise" is a false alarm; its rate is the crossing test's alpha = 0.01.
  Rng rng(37);
  const unsigned N = 200;
  unsigned alarms = 0;
  const double L = 300.0;
  for (unsigned i = 0; i < N; ++i) {
    DiskRun r;
    r.L = L;
    r.n = 300;
    r.crossings = poisson_crossings(rng, 0.0, 990.0, 4.0, 0.0, 0.0, 0.0, 300);
    for (int k = 0; k < 100; ++k) {
      r.frame_time.push_back(10.0 * k);
      std::vector<double> xy(600, 0.0);
      for (std::size_t j = 0; j < 300; ++j) xy[2 * j] = L * rng.uniform();
      r.frames.push_back(std::move(xy));
    }
    const FlowAnalysis a = analyse(r, 0.0);
    alarms += a.classification.verdict != FlowClass::noise;
  }
  std::printf("[ measured ] verdict not noise on noise: %u of %u\n", alarms, N);
  const CountBand b = binomial_band(0.01, N);
  EXPECT_GE(alarms, b.lo);
  EXPECT_LE(alarms, b.hi);
}
