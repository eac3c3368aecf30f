// Cluster lifetimes from presence in snapshots: episodes by hand, and the
// survival of synthetic clusters with known exponential lifetimes.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <gsl/gsl_randist.h>

#include "libanalysis/lifetimes/episodes.hpp"
#include "libanalysis/lifetimes/exponential.hpp"
#include "libanalysis/lifetimes/kaplan_meier.hpp"
#include "synthetic.hpp"

namespace ga = granflow::analysis;

TEST(Episodes, HandExample) {
  // t = 0..12: . X X . X X X . . X X X X
  // First: born 1, the one-frame miss at 3 bridged, dissolved at 7 (first
  // frame of the 2-frame absence), 5 frames. Second: born 9, censored at 12.
  std::vector<double> t;
  for (int k = 0; k <= 12; ++k) t.push_back(k);
  const std::vector<std::uint8_t> p{0, 1, 1, 0, 1, 1, 1, 0, 0, 1, 1, 1, 1};
  const auto e = ga::presence_episodes(t, p);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_DOUBLE_EQ(e[0].birth, 1.0);
  EXPECT_DOUBLE_EQ(e[0].end, 7.0);
  EXPECT_TRUE(e[0].dissolved);
  EXPECT_EQ(e[0].frames, 5u);
  EXPECT_DOUBLE_EQ(e[1].birth, 9.0);
  EXPECT_DOUBLE_EQ(e[1].end, 12.0);
  EXPECT_FALSE(e[1].dissolved);
  const auto d = ga::episode_durations(e);
  EXPECT_EQ(d.time, (std::vector<double>{6.0, 3.0}));
  EXPECT_EQ(d.observed, (std::vector<int>{1, 0}));
  // No bridging: the first splits into 1..3 (2 frames: dropped) and 4..7.
  ga::EpisodeOptions strict;
  strict.bridge = 0;
  const auto s = ga::presence_episodes(t, p, strict);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].birth, 4.0);
}

// The case the "half the snapshots" rule missed: a cluster that lives for
// 45% of the record and then dissolves is one dissolved episode.
TEST(Episodes, ClusterThatDissolvesBeforeHalfTheRun) {
  std::vector<double> t;
  std::vector<std::uint8_t> p;
  for (int k = 0; k < 200; ++k) {
    t.push_back(10.0 * k);
    p.push_back(k >= 50 && k < 140 ? 1 : 0);
  }
  const auto e = ga::presence_episodes(t, p);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(e[0].dissolved);
  EXPECT_DOUBLE_EQ(e[0].birth, 500.0);
  EXPECT_DOUBLE_EQ(e[0].end, 1400.0);
}

TEST(Episodes, CensoredDurationsFromTracker) {
  const std::vector<double> birth{0.0, 10.0, 50.0};
  const std::vector<double> death{30.0, NAN, 200.0};
  const auto d = ga::censored_durations(birth, death, 100.0);
  EXPECT_EQ(d.time, (std::vector<double>{30.0, 90.0, 50.0}));
  EXPECT_EQ(d.observed, (std::vector<int>{1, 0, 0}));
  const std::vector<double> bad{40.0};
  EXPECT_THROW((void)ga::censored_durations(std::vector<double>{50.0}, bad, 100.0), std::invalid_argument);
}

// 40 clusters per realisation, born at snapshot times in [0, 1000), each
// living an exponential time of mean 400, seen every 10 until t = 2000 (a
// third censored). Over 300 realisations the 95% Brookmeyer-Crowley interval
// of the Kaplan-Meier median holds the true median 400 ln 2 at least 90%
// of the time and Cox's interval for the mean holds 400 at least 93%.
TEST(Episodes, KaplanMeierOfSyntheticClustersCoversTrueMedian) {
  const double mean = 400.0, every = 10.0, t_end = 2000.0;
  unsigned median_in = 0, mean_in = 0, realisations = 300;
  for (unsigned r = 0; r < realisations; ++r) {
    ga::Rng rng(ga::stream_seed(31, r));
    std::vector<double> t;
    for (double s = 0.0; s <= t_end + 1e-9; s += every) t.push_back(s);
    std::vector<ga::Episode> all;
    for (int c = 0; c < 40; ++c) {
      const double birth = every * std::floor(rng.uniform() * 100.0);
      const double death = birth + gsl_ran_exponential(rng.gsl(), mean);
      std::vector<std::uint8_t> p(t.size());
      for (std::size_t k = 0; k < t.size(); ++k) p[k] = t[k] >= birth && t[k] < death;
      const auto e = ga::presence_episodes(t, p, {0, 1});
      all.insert(all.end(), e.begin(), e.end());
    }
    const auto d = ga::episode_durations(all);
    const auto km = ga::kaplan_meier(d.time, d.observed);
    const auto med = ga::median_lifetime(km);
    const double truth = mean * std::numbers::ln2;
    median_in += med.lower <= truth && truth <= med.upper;
    const auto ex = ga::exponential_mle(d.time, d.observed);
    mean_in += ex.mean_lower <= mean && mean <= ex.mean_upper;
  }
  EXPECT_GE(median_in, 270u);
  EXPECT_GE(mean_in, 279u);
  RecordProperty("median_coverage", static_cast<int>(median_in));
  RecordProperty("mean_coverage", static_cast<int>(mean_in));
}
