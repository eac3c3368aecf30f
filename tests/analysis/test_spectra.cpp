// Spectral building blocks against definitions computed the slow way.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <ostream>
#include <vector>

#include "libanalysis/spectra/autocorrelation.hpp"
#include "libanalysis/spectra/peak.hpp"
#include "libanalysis/spectra/significance.hpp"
#include "libanalysis/spectra/welch.hpp"
#include "synthetic.hpp"

namespace ga = granflow::analysis;

namespace granflow::analysis {
// gtest prints a case by its name, not its bytes (found by ADL).
inline void PrintTo(Window w, std::ostream* os) { *os << (w == Window::hann ? "hann" : "rectangular"); }
}  // namespace granflow::analysis

namespace {

// O(N^2) one-sided PSD straight from the definition in welch.hpp.
std::vector<double> naive_psd(std::vector<double> x, double dt, ga::Window w, bool remove_mean) {
  const std::size_t n = x.size();
  if (remove_mean) {
    double m = 0;
    for (double v : x) m += v;
    m /= static_cast<double>(n);
    for (double& v : x) v -= m;
  }
  const auto wt = ga::window_weights(w, n);
  double sw2 = 0;
  for (double v : wt) sw2 += v * v;
  std::vector<double> p(n / 2 + 1);
  for (std::size_t k = 0; k < p.size(); ++k) {
    std::complex<double> s = 0;
    for (std::size_t j = 0; j < n; ++j)
      s += wt[j] * x[j] * std::polar(1.0, -2.0 * std::numbers::pi * static_cast<double>(j * k) / static_cast<double>(n));
    const bool single = k == 0 || (n % 2 == 0 && k == n / 2);
    p[k] = (single ? 1.0 : 2.0) * dt * std::norm(s) / sw2;
  }
  return p;
}

}  // namespace

class PeriodogramVsNaiveDft : public ::testing::TestWithParam<std::tuple<std::size_t, ga::Window>> {};

TEST_P(PeriodogramVsNaiveDft, AgreesToRoundOff) {
  const auto [n, w] = GetParam();
  ga::Rng rng(n);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = 3.0 + rng.normal() + std::sin(0.7 * static_cast<double>(i));
  const double dt = 0.5;
  const auto s = ga::periodogram(x, dt, w, ga::Detrend::mean);
  const auto ref = naive_psd(x, dt, w, true);
  ASSERT_EQ(s.power.size(), ref.size());
  double scale = 0;
  for (double v : ref) scale = std::max(scale, v);
  for (std::size_t k = 0; k < ref.size(); ++k) {
    EXPECT_NEAR(s.power[k], ref[k], 1e-12 * scale) << "k = " << k;
    EXPECT_DOUBLE_EQ(s.frequency[k], static_cast<double>(k) / (static_cast<double>(n) * dt));
  }
}

INSTANTIATE_TEST_SUITE_P(ShortSignals, PeriodogramVsNaiveDft,
                         ::testing::Combine(::testing::Values(std::size_t{37}, std::size_t{64}, std::size_t{101}),
                                            ::testing::Values(ga::Window::rectangular, ga::Window::hann)));

TEST(Welch, ParsevalForRectangularWindow) {
  ga::Rng rng(3);
  std::vector<double> x(200);
  for (double& v : x) v = rng.normal();
  const auto s = ga::periodogram(x, 2.0, ga::Window::rectangular, ga::Detrend::mean);
  double m = 0, ms = 0;
  for (double v : x) m += v;
  m /= 200.0;
  for (double v : x) ms += (v - m) * (v - m);
  ms /= 200.0;
  double area = 0;
  for (double p : s.power) area += p * s.df();
  EXPECT_NEAR(area, ms, 1e-12);
}

TEST(Welch, SegmentsAndEquivalentDof) {
  std::vector<double> x(1024, 0.0);
  ga::WelchOptions o;
  o.segment_length = 256;
  o.overlap = 0.5;
  o.window = ga::Window::hann;
  const auto s = ga::welch(x, 1.0, o);
  EXPECT_EQ(s.segments, 7u);
  // Hann at 50% overlap: rho_1 = 1/6 exactly, so nu = 36 K^2 / (19 K - 1)
  // (Percival & Walden 1993, p. 293).
  EXPECT_NEAR(s.dof, 36.0 * 49.0 / (19.0 * 7.0 - 1.0), 1e-9);
  o.overlap = 0.0;
  o.window = ga::Window::rectangular;
  const auto r = ga::welch(x, 1.0, o);
  EXPECT_EQ(r.segments, 4u);
  EXPECT_DOUBLE_EQ(r.dof, 8.0);
}

TEST(Welch, WhiteNoiseLevelAndOrdinateScatterMatchDof) {
  // White noise of variance 1, dt = 10: flat PSD 2 dt = 20. Relative
  // variance of an interior Welch ordinate: 2 / nu.
  ga::Rng rng(5);
  const std::size_t n = 1024;
  ga::WelchEstimator est(n, 10.0, {});
  std::vector<double> x(n), p(est.bins());
  double s1 = 0, s2 = 0;
  std::size_t cnt = 0;
  for (int rep = 0; rep < 400; ++rep) {
    for (double& v : x) v = rng.normal();
    est.estimate(x, p);
    for (std::size_t k = 5; k + 5 < p.size(); k += 8) {  // spaced out: nearly independent
      s1 += p[k];
      s2 += p[k] * p[k];
      ++cnt;
    }
  }
  const double mean = s1 / static_cast<double>(cnt);
  const double rel_var = s2 / static_cast<double>(cnt) / (mean * mean) - 1.0;
  EXPECT_NEAR(mean, 20.0, 0.3);
  EXPECT_NEAR(rel_var, 2.0 / est.dof(), 0.1 * 2.0 / est.dof());
}

TEST(Peak, RefinedFrequencyOfOffGridSine) {
  const double dt = 10.0, f0 = 1.0 / 173.3;
  std::vector<double> x(1024);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 50.0 + 5.0 * std::sin(2 * std::numbers::pi * f0 * dt * static_cast<double>(i) + 0.3);
  const auto s = ga::welch(x, dt, {});
  const auto band = ga::frequency_band(s.segment_length, dt, 0.0, 0.0);
  const auto pk = ga::dominant_peak(s, band);
  EXPECT_LT(std::fabs(pk.frequency - f0), s.df());  // Welch grid: within one bin
  const double fr = ga::refine_frequency(x, dt, pk.frequency - s.df(), pk.frequency + s.df());
  EXPECT_LT(std::fabs(fr - f0) / f0, 1e-3);
}

TEST(Peak, BandExcludesDcAndNyquist) {
  const auto b = ga::frequency_band(256, 10.0, 0.0, 0.0);
  EXPECT_EQ(b.first, 1u);
  EXPECT_EQ(b.last, 127u);
  const auto c = ga::frequency_band(256, 10.0, 1.0 / 500.0, 1.0 / 50.0);  // df = 1/2560
  EXPECT_EQ(c.first, 6u);   // ceil(5.12)
  EXPECT_EQ(c.last, 51u);   // floor(51.2)
}

TEST(Fisher, ExactFormulaSmallCases) {
  // m = 2: g >= 1/2 always and P(G > g) = 2 (1 - g).
  EXPECT_NEAR(ga::fisher_g_p_value(0.75, 2), 0.5, 1e-14);
  // m = 3: 3 (1-g)^2 - 3 (1-2g)^2 for g < 1/2, 3 (1-g)^2 above.
  EXPECT_NEAR(ga::fisher_g_p_value(0.6, 3), 3 * 0.16, 1e-14);
  EXPECT_NEAR(ga::fisher_g_p_value(0.4, 3), 3 * 0.36 - 3 * 0.04, 1e-14);
  EXPECT_EQ(ga::fisher_g_p_value(1.0, 10), 0.0);
}

TEST(Fisher, PValueUniformUnderGaussianWhiteNoise) {
  // Periodogram ordinates of white Gaussian noise are iid exponential.
  ga::Rng rng(17);
  const std::size_t m = 200;
  const unsigned trials = 4000;
  std::vector<double> o(m);
  unsigned below01 = 0, below05 = 0, below50 = 0;
  for (unsigned t = 0; t < trials; ++t) {
    for (double& v : o) v = gsl_ran_exponential(rng.gsl(), 1.0);
    const double p = ga::fisher_g_test(o).p_value;
    below01 += p <= 0.01;
    below05 += p <= 0.05;
    below50 += p <= 0.5;
  }
  for (auto [count, level] : {std::pair{below01, 0.01}, std::pair{below05, 0.05}, std::pair{below50, 0.5}}) {
    const auto band = ga::test::binomial_band(level, trials);
    EXPECT_GE(count, band.lo) << "level " << level;
    EXPECT_LE(count, band.hi) << "level " << level;
  }
}

TEST(Ar1, SpectrumIntegratesToVarianceAndFitRecoversPhi) {
  const ga::Ar1 m{0.8, 4.0, 4.0 * (1 - 0.64)};
  const double dt = 10.0, fn = 0.5 / dt;
  const int steps = 20000;
  double area = 0;
  for (int i = 0; i < steps; ++i) area += ga::ar1_spectrum(m, (i + 0.5) * fn / steps, dt) * fn / steps;
  EXPECT_NEAR(area, 4.0, 1e-6);
  ga::Rng rng(23);
  const auto x = ga::test::ar1_series(rng, 100000, 0.8, 4.0, 7.0);
  const auto fit = ga::fit_ar1(x);
  EXPECT_NEAR(fit.phi, 0.8, 0.01);
  EXPECT_NEAR(fit.variance, 4.0, 0.15);
}

TEST(Autocorrelation, MatchesDirectSum) {
  ga::Rng rng(29);
  const auto x = ga::test::ar1_series(rng, 300, 0.7, 1.0);
  const auto rho = ga::autocorrelation(x, 20);
  double m = 0;
  for (double v : x) m += v;
  m /= 300.0;
  double c0 = 0;
  for (double v : x) c0 += (v - m) * (v - m);
  for (std::size_t k = 0; k <= 20; ++k) {
    double ck = 0;
    for (std::size_t i = 0; i + k < x.size(); ++i) ck += (x[i] - m) * (x[i + k] - m);
    EXPECT_NEAR(rho[k], ck / c0, 1e-12) << "lag " << k;
  }
}

TEST(Autocorrelation, IntegratedTimeOfAr1) {
  // tau_int = (1 + phi) / (1 - phi) = 19 for phi = 0.9.
  ga::Rng rng(31);
  const auto x = ga::test::ar1_series(rng, 200000, 0.9, 1.0);
  const auto it = ga::integrated_autocorrelation_time(x);
  EXPECT_NEAR(it.tau, 19.0, 1.5);
  EXPECT_GE(static_cast<double>(it.window), 5.0 * it.tau);
}
