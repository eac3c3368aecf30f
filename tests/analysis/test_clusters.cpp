// Cluster geometry from synthetic snapshots.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "libanalysis/clusters/cluster.hpp"
#include "libanalysis/clusters/density.hpp"
#include "synthetic.hpp"

namespace ga = granflow::analysis;

namespace {

struct Snapshot {
  std::vector<double> x, y;
};

// n_in particles uniform over [c - l/2, c + l/2) (wrapped) with y uniform in
// [0.5, top]; n_out uniform over the whole box with y uniform in [0.5, 2].
// The 90th percentile of y inside is then 0.5 + 0.9 (top - 0.5) (a few
// background particles inside pull it slightly down).
Snapshot clustered(ga::Rng& rng, double L, double c, double l, double top, int n_in, int n_out) {
  Snapshot s;
  for (int i = 0; i < n_in; ++i) {
    double x = c + (rng.uniform() - 0.5) * l;
    x = std::fmod(x + L, L);
    s.x.push_back(x);
    s.y.push_back(0.5 + (top - 0.5) * rng.uniform());
  }
  for (int i = 0; i < n_out; ++i) {
    s.x.push_back(L * rng.uniform());
    s.y.push_back(0.5 + 1.5 * rng.uniform());
  }
  return s;
}

}  // namespace

TEST(Density, ConservesParticlesAndSmoothsWithGivenWidth) {
  const double L = 200.4;
  std::vector<double> x(1, 100.3);  // one particle at the centre of a bin
  ga::DensityOptions o;
  o.bin_width = 0.5;
  o.smoothing = 3.0;
  const auto p = ga::coarse_density(x, L, o);
  EXPECT_EQ(p.bins(), 401u);  // round(200.4 / 0.5) = 401 bins of width 0.49975
  double mass = 0, m1 = 0, m2 = 0;
  for (std::size_t k = 0; k < p.bins(); ++k) mass += p.density[k] * p.bin_width;
  EXPECT_NEAR(mass, 1.0, 1e-12);
  for (std::size_t k = 0; k < p.bins(); ++k) m1 += p.density[k] * p.bin_width * p.bin_centre(k);
  for (std::size_t k = 0; k < p.bins(); ++k) m2 += p.density[k] * p.bin_width * std::pow(p.bin_centre(k) - m1, 2);
  EXPECT_NEAR(m1, p.bin_centre(ga::density_bin(100.3, L, p.bins())), 1e-9);
  // Variance: sigma^2 plus the bin's own w^2/12 is absent (a point per bin), so sigma^2.
  EXPECT_NEAR(std::sqrt(m2), 3.0, 0.01);
}

TEST(Clusters, KnownLengthAndHeightRecovered) {
  // L = 501 (n_s = 500 style), rho = 1: 350 particles in a cluster of
  // l = 40 straddling the periodic boundary (centre 490), 151 outside.
  // Tolerances: l (threshold run) within 10%: at this contrast (8.75
  // inside, 0.3 outside, threshold 2) the smoothing (sigma = 2) moves each
  // edge out by 0.86 sigma, +4.3% in all; core_length within 5%; h within
  // 5%; centre within 2 (the mean of 350 uniform positions over 40
  // scatters by 40 / sqrt(12 * 350) = 0.62).
  const double L = 501.0, l = 40.0, top = 8.0;
  const double h_true = 0.5 + 0.9 * (top - 0.5);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    ga::Rng rng(seed);
    const auto s = clustered(rng, L, 490.0, l, top, 350, 151);
    const auto c = ga::find_cluster(s.x, s.y, L);
    ASSERT_TRUE(c.found) << "seed " << seed;
    EXPECT_NEAR(c.length, l, 0.1 * l) << "seed " << seed;
    EXPECT_NEAR(c.core_length, l, 0.05 * l) << "seed " << seed;
    EXPECT_LT(c.p_uniform, 1e-30);
    EXPECT_NEAR(c.height, h_true, 0.05 * h_true) << "seed " << seed;
    EXPECT_LT(std::fabs(std::remainder(c.centre - 490.0, L)), 2.0) << "seed " << seed;
    EXPECT_GE(c.particles, 350u);
    EXPECT_LE(c.particles, 350u + 30u);
  }
}

TEST(Clusters, NoClusterInUniformRandomPositions) {
  // rho = 1 at L = 1002, rho = 0.75 at L = 501 and rho = 0.5 at L = 1002
  // (noisier: without the uniform-placement test about 1 in 8 of these
  // would show a run >= 10 above 2x mean): 100 snapshots each.
  for (auto [L, n] : {std::pair{1002.0, 1000}, std::pair{501.0, 376}, std::pair{1002.0, 501}}) {
    for (std::uint64_t seed = 1; seed <= 100; ++seed) {
      ga::Rng rng(1000 + seed);
      std::vector<double> x(static_cast<std::size_t>(n)), y(x.size());
      for (std::size_t i = 0; i < x.size(); ++i) {
        x[i] = L * rng.uniform();
        y[i] = 0.5 + 5.0 * rng.uniform();
      }
      EXPECT_FALSE(ga::find_cluster(x, y, L).found) << "L " << L << " seed " << seed;
    }
  }
}

TEST(Clusters, SummaryAndSpeedOfATravellingCluster) {
  // A cluster moving at v = 1.7 through L = 501, one snapshot every 40
  // (it moves 68 < L/2 between them), crossing the boundary several times.
  const double L = 501.0, v = 1.7, l = 50.0, top = 6.0;
  std::vector<ga::Cluster> cs;
  std::vector<double> t, centre;
  ga::Rng rng(77);
  for (int i = 0; i < 40; ++i) {
    const double ti = 3000.0 + 40.0 * i;
    const double c = std::fmod(100.0 + v * (ti - 3000.0), L);
    const auto s = clustered(rng, L, c, l, top, 400, 101);
    cs.push_back(ga::find_cluster(s.x, s.y, L));
    ASSERT_TRUE(cs.back().found);
    t.push_back(ti);
    centre.push_back(cs.back().centre);
  }
  const auto sum = ga::summarise_clusters(cs);
  EXPECT_EQ(sum.found, 40u);
  EXPECT_NEAR(sum.mean_length, l, 0.1 * l);
  EXPECT_GT(sum.length_error, 0.0);
  EXPECT_LT(sum.length_error, 2.0);
  EXPECT_NEAR(sum.mean_height, 0.5 + 0.9 * (top - 0.5), 0.2);
  const auto sp = ga::cluster_speed(t, centre, L);
  EXPECT_NEAR(sp.speed, v, 0.01 * v);
  EXPECT_LT(sp.speed_error, 0.005);
  EXPECT_GT(sp.unwrapped.back() - sp.unwrapped.front(), 2.0 * L);  // really unwrapped
}

TEST(ClusteredVerdict, FluxLineOrAClusterInMostSnapshotsAfterALocatedOnset) {
  ga::ClusterSummary s;
  s.snapshots = 10;
  s.found = 5;
  EXPECT_TRUE(ga::clustered_verdict(true, false, s).clustered());  // the flux line alone decides
  EXPECT_FALSE(ga::clustered_verdict(true, false, s).geometric);
  const auto half = ga::clustered_verdict(false, true, s);
  EXPECT_TRUE(half.geometric);
  EXPECT_TRUE(half.clustered());
  EXPECT_FALSE(half.flux_line);
  EXPECT_FALSE(ga::clustered_verdict(false, false, s).clustered());  // no onset: the geometry never decides alone
  s.found = 4;                                                        // fewer than half
  EXPECT_FALSE(ga::clustered_verdict(false, true, s).clustered());
  s.snapshots = 0;
  s.found = 0;
  EXPECT_FALSE(ga::clustered_verdict(false, true, s).clustered());
}
