#pragma once
// When does uniform flow end? A sliding-window variance of the flux compared
// with its level in an early reference window where the flow is uniform,
// judged against red noise: uniform flux is autocorrelated, so bins are not
// independent draws and an F test on them fires far too often.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace granflow::analysis {

struct OnsetOptions {
  double reference_begin = 0.0;  ///< [begin, end): uniform-flow reference (e.g. 300..1000 for L = 1002)
  double reference_end = 0.0;
  double window = 200.0;  ///< sliding window length (time); 20 bins of Delta t = 10
  double step = 0.0;      ///< window advance (time); 0 means one bin
  /// False-alarm probability per series (not per window) under the AR(1)
  /// null fitted to the reference window: the whole record, every window and
  /// the persistence rule are inside the surrogate null.
  double alpha = 0.01;
  /// Floor on the threshold of r: an onset must at least multiply the
  /// prewhitened variance by this. 1 leaves the calibrated test alone.
  double min_ratio = 1.0;
  /// r must stay above threshold for this long (time) of consecutive window
  /// ends; 0 means one window length.
  double persistence = 0.0;
  std::size_t surrogates = 199;  ///< AR(1) series for the null; alpha (surrogates + 1) must be >= 1
  std::uint64_t seed = 0x6f6e736574ULL;  ///< mixed with the series' bits (data_seed)
};

struct OnsetResult {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  bool censored = true;   ///< stayed uniform to the end of the series
  double t_onset = nan;   ///< change point (start of the first changed bin)
  double t_detect = nan;  ///< time at which the persistent exceedance is confirmed
  double t_end = nan;     ///< end of the series: the censoring time
  double threshold = nan;  ///< on r: max(min_ratio, surrogate quantile)
  double reference_variance = nan;  ///< of the prewhitened reference
  double phi = nan;        ///< AR(1) coefficient of the reference, bias-corrected
  double statistic = nan;  ///< S: the largest r held over `persistence`
  double p_value = nan;    ///< (1 + #{S_surrogate >= S}) / (1 + surrogates)
  std::vector<double> window_end;  ///< statistic curve: end time of each window
  std::vector<double> ratio;       ///< s^2_window / s^2_reference of the prewhitened flux
};

/// x: flux per bin, bin k covering [t0 + k dt, t0 + (k+1) dt).
/// 1. AR(1) fitted to the reference (mean, lag-1 autocorrelation with
///    Kendall's bias correction phi + (1 + 3 phi) / R), the whole series
///    from reference_begin prewhitened by it: e_k = x_k - m - phi (x_{k-1} - m).
/// 2. r(window) = var(e in window) / var(e in reference); S = the largest
///    value r stays above for `persistence` of consecutive windows.
/// 3. Null: `surrogates` AR(1) series with the fitted phi, each refitted and
///    prewhitened from its own reference exactly as the data; detected when
///    p <= alpha; t_detect is where r first holds above the threshold.
/// 4. Location: the maximum-likelihood change point of a Gaussian with
///    different mean and variance on either side of e, searched from
///    reference_end up to t_detect.
[[nodiscard]] OnsetResult detect_onset(std::span<const double> x, double t0, double dt,
                                       const OnsetOptions& options);

/// The uniform-flow lifetime one run contributes to a survival analysis:
/// t_onset - t_start when the onset was seen, else censored at t_end - t_start.
struct Lifetime {
  double time = 0.0;
  int observed = 0;  ///< 1: onset seen (event), 0: censored
};
[[nodiscard]] Lifetime uniform_flow_lifetime(const OnsetResult& onset, double t_start);

}  // namespace granflow::analysis
