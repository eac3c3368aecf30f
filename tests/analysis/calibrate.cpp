// The error rates libanalysis/README.md quotes for the onset and trend tests,
// on more realisations than the suite can afford (about a minute on one
// core): `build/tests/analysis/calibrate_analysis`. Not a test: it asserts
// nothing, the suite's tests assert the bands.
#include <cmath>
#include <cstdio>
#include <vector>

#include "libanalysis/energy/trend.hpp"
#include "libanalysis/onset/onset.hpp"
#include "synthetic.hpp"

namespace ga = granflow::analysis;

int main() {
  std::printf("Trend test (defaults but alpha), AR(1) sd 1 mean 10 (+ ramp), 2000 series each:\n");
  struct Case {
    double phi;
    int n;
    double rise, alpha;
  };
  for (const Case c : {Case{0.0, 1000, 0, 0.05}, Case{0.0, 1000, 0, 0.01}, Case{0.9, 2000, 0, 0.05}, Case{0.9, 2000, 0, 0.01},
                       Case{0.975, 4000, 0, 0.05}, Case{0.975, 4000, 0, 0.01}, Case{0.9, 500, 0, 0.05}, Case{0.9, 500, 0, 0.01},
                       Case{0.8, 226, 0, 0.05}, Case{0.8, 226, 0, 0.01}, Case{0.975, 4000, 1.0, 0.01},
                       Case{0.975, 4000, 3.0, 0.01}}) {
    ga::TrendOptions o;
    o.alpha = c.alpha;
    std::vector<double> t(static_cast<std::size_t>(c.n));
    for (int i = 0; i < c.n; ++i) t[static_cast<std::size_t>(i)] = i;
    int trending = 0, stationary = 0, undecided = 0;
    const int N = 2000;
    for (int i = 0; i < N; ++i) {
      ga::Rng rng(ga::stream_seed(999, static_cast<std::uint64_t>(i)));
      auto x = ga::test::ar1_series(rng, t.size(), c.phi, 1.0, 10.0);
      for (std::size_t k = 0; k < x.size(); ++k) x[k] += c.rise * t[k] / t.back();
      const auto r = ga::trend_test(t, x, o);
      trending += r.verdict == ga::Trend::rising || r.verdict == ga::Trend::falling;
      stationary += r.verdict == ga::Trend::stationary;
      undecided += r.verdict == ga::Trend::undecided;
    }
    std::printf("  phi %.3f n %4d rise %.0f sd, alpha %.2f: trend %4d, stationary %4d, undecided %4d of %d\n", c.phi, c.n,
                c.rise, c.alpha, trending, stationary, undecided, N);
  }
  // Short records, 20 to 100 samples: the test now (AR(1) floor on tau,
  // block correlation, blocks of 3 tau) against the test before (Sokal's tau
  // alone, blocks of 4 tau), on the same series.
  std::printf("Trend test on short records, now / before (ar1_floor off, block_taus 4), 4000 series each:\n");
  for (const Case c : {Case{0.0, 20, 0, 0.05}, Case{0.0, 30, 0, 0.05}, Case{0.5, 30, 0, 0.05}, Case{0.7, 30, 0, 0.05},
                       Case{0.9, 30, 0, 0.05}, Case{0.5, 50, 0, 0.05}, Case{0.7, 50, 0, 0.05}, Case{0.9, 50, 0, 0.05},
                       Case{0.5, 100, 0, 0.05}, Case{0.7, 100, 0, 0.05}, Case{0.9, 100, 0, 0.05}, Case{0.5, 30, 0, 0.01},
                       Case{0.7, 30, 0, 0.01}, Case{0.9, 30, 0, 0.01}, Case{0.7, 50, 0, 0.01}, Case{0.9, 50, 0, 0.01},
                       Case{0.9, 100, 0, 0.01}, Case{0.0, 50, 2, 0.05}, Case{0.5, 50, 2, 0.05}, Case{0.5, 100, 2, 0.05},
                       Case{0.5, 100, 1, 0.05}, Case{0.7, 100, 2, 0.05}}) {
    std::vector<double> t(static_cast<std::size_t>(c.n));
    for (int i = 0; i < c.n; ++i) t[static_cast<std::size_t>(i)] = i;
    int now_trend = 0, now_undecided = 0, before_trend = 0, before_undecided = 0;
    const int N = 4000;
    for (int i = 0; i < N; ++i) {
      ga::Rng rng(ga::stream_seed(4242, static_cast<std::uint64_t>(i)));
      auto x = ga::test::ar1_series(rng, t.size(), c.phi, 1.0, 10.0);
      for (std::size_t k = 0; k < x.size(); ++k) x[k] += c.rise * t[k] / t.back();
      ga::TrendOptions now, before;
      now.alpha = before.alpha = c.alpha;
      before.ar1_floor = false;
      before.block_taus = 4.0;
      const auto a = ga::trend_test(t, x, now), b = ga::trend_test(t, x, before);
      // A false trend on stationary series; with a ramp, power counts "rising".
      auto hit = [&](ga::Trend v) { return c.rise > 0 ? v == ga::Trend::rising : v == ga::Trend::rising || v == ga::Trend::falling; };
      now_trend += hit(a.verdict);
      before_trend += hit(b.verdict);
      now_undecided += a.verdict == ga::Trend::undecided;
      before_undecided += b.verdict == ga::Trend::undecided;
    }
    std::printf("  phi %.1f n %3d rise %.0f sd, alpha %.2f: %s %4d / %4d of %d, undecided %4d / %4d\n", c.phi, c.n, c.rise,
                c.alpha, c.rise > 0 ? "rising" : "trend", now_trend, before_trend, N, now_undecided, before_undecided);
  }
  std::printf("Onset test (defaults), 500 bins of 10, reference 300..1000, 1000 series each:\n");
  for (const double corr : {0.0, 4.0, 40.0}) {
    const double phi = corr > 0 ? std::exp(-1.0 / corr) : 0.0;
    int fired = 0;
    for (int i = 0; i < 1000; ++i) {
      ga::Rng rng(ga::stream_seed(2024, static_cast<std::uint64_t>(i)));
      const auto x = ga::test::ar1_series(rng, 500, phi, 25.0, 50.0);
      ga::OnsetOptions o;
      o.reference_begin = 300;
      o.reference_end = 1000;
      fired += !ga::detect_onset(x, 0.0, 10.0, o).censored;
    }
    std::printf("  correlation time %g bins: %d of 1000 fired (alpha %g)\n", corr, fired, ga::OnsetOptions{}.alpha);
  }
}
