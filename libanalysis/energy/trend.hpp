#pragma once
// Is a sampled series (mean E(t), one disk's E(t)) stationary, or still
// rising or falling? A plateau is only a plateau once a trend test says so:
// a window mean of a series that still grows is the mean of a transient.

#include <cstddef>
#include <limits>
#include <span>
#include <string>

namespace granflow::analysis {

enum class Trend {
  stationary,  ///< no significant slope, and the change it could hide is within tolerance
  rising,      ///< slope > 0 at alpha
  falling,     ///< slope < 0 at alpha
  undecided,   ///< no significant slope, but too imprecise to call stationary, or too short
};
[[nodiscard]] std::string to_string(Trend t);

struct TrendOptions {
  double alpha = 0.01;  ///< two-sided level of the slope test (and the equivalence bound)
  /// Block length in units of the integrated autocorrelation time of the
  /// detrended series. Adjacent block means still correlate (AR(1): about
  /// tau / (4 m), 1/12 at m = 3 tau); with ar1_floor that correlation widens
  /// the slope error, so 3 tau keeps the false-trend rate at alpha on short
  /// records (measured: 4 was conservative there, 2 liberal at alpha 0.01;
  /// libanalysis/README.md section 7).
  double block_taus = 3.0;
  std::size_t min_blocks = 6;  ///< fewer blocks fit in the record: undecided (too short)
  /// More data makes blocks longer rather than more numerous: short blocks
  /// sized by an underestimated tau are correlated and make the test liberal.
  std::size_t max_blocks = 10;
  /// Stationary needs the change over the record, |slope| (t_end - t_begin),
  /// bounded at 1 - alpha by tolerance |mean|. 0.2 is for a plateau value
  /// (analyze's "plateau X +- e"); class_trend_options() relaxes it for a class.
  double tolerance = 0.2;
  /// Floor tau_int at the AR(1) time from the bias-corrected lag-1
  /// autocorrelation of the detrended series, and widen the slope error by
  /// the AR(1) correlation of adjacent block means (short records: without
  /// both, AR(1) phi 0.9 over 30 samples gave 26% false trends at 5%).
  bool ar1_floor = true;
  double ar1_bias_extra = 2.0;  ///< the quadratic detrend's share of the lag-1 bias, x 1 / n
};

/// For a class (uniform / steady against accelerating), not a plateau value:
/// tolerance 1, the series cannot have doubled within the record at
/// 1 - alpha. With 0.2 every uniform run of the quick phase diagram (20
/// disks, t = 2500 .. 5000, slope errors of ~10% of the mean per record)
/// came out undecided.
[[nodiscard]] inline TrendOptions class_trend_options() {
  TrendOptions o;
  o.tolerance = 1.0;
  return o;
}

struct TrendResult {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  Trend verdict = Trend::undecided;
  std::string why;
  std::size_t n = 0;             ///< samples
  double t_begin = nan, t_end = nan;
  double mean = nan;
  double tau_int = nan;          ///< of the detrended series, in samples (the larger of Sokal's and tau_ar1)
  double tau_ar1 = nan;          ///< (1 + phi) / (1 - phi) from the bias-corrected lag-1 autocorrelation
  double phi = nan;              ///< that autocorrelation (clipped to [0, 0.995])
  double block_correlation = 0.0;  ///< AR(1) lag-1 correlation of adjacent block means; widens slope_error
  std::size_t blocks = 0, block_length = 0;  ///< samples per block (the first n - blocks * length dropped)
  double slope = nan, slope_error = nan;     ///< per unit t, from the block means
  double dof = nan, t_statistic = nan, p_value = nan;
  double change = nan, change_bound = nan;   ///< slope (t_end - t_begin), and its 1 - alpha upper bound in size
};

/// t evenly spaced and increasing, x finite. Slope: least squares line
/// through the block means against the block centres (GSL gsl_fit_linear),
/// its error from their scatter, Student t with blocks - 2 dof.
[[nodiscard]] TrendResult trend_test(std::span<const double> t, std::span<const double> x,
                                     const TrendOptions& options = {});

/// The samples with t_begin <= t < t_end of (t, x).
[[nodiscard]] TrendResult window_trend(std::span<const double> t, std::span<const double> x, double t_begin,
                                       double t_end, const TrendOptions& options = {});

/// Does a series keep growing (an accelerating disk, a flow heading for
/// E > 500), has it settled, or is it neither yet?
enum class Growth {
  stationary,  ///< trend_test stationary over the record
  growing,     ///< rising, and the block means not significantly concave (not levelling off)
  slowing,     ///< rising, but the block means bend down at alpha (one-sided): a transient settling
  falling,     ///< falling over the record
  undecided,   ///< trend_test undecided
};
[[nodiscard]] std::string to_string(Growth g);

struct GrowthResult {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  Growth verdict = Growth::undecided;
  std::string why;
  TrendResult whole;
  /// c of a + b u + c u^2 through the block means, u = (t - middle) / half
  /// the span (so c is the bend over the record in units of x), its error
  /// from their scatter and the one-sided p of c < 0 (blocks - 3 dof).
  double curvature = nan, curvature_error = nan, curvature_p = nan;
};

/// trend_test, and when it says rising, the curvature of the same block
/// means: halves of the record would each need eight blocks of four
/// correlation times, which a bouncing disk's E rarely gives.
[[nodiscard]] GrowthResult growth_test(std::span<const double> t, std::span<const double> x,
                                       const TrendOptions& options = {});

}  // namespace granflow::analysis
