#pragma once
// Scaling of the cluster with the system size (docs/model.md, result 7):
// l ~ L^beta, h ~ L^beta', beta + beta' = 1, and the critical size L_c with
// l(L_c) = L_c.

#include <cstddef>
#include <limits>
#include <span>

namespace granflow::analysis {

/// Straight line y = intercept + slope x.
struct LineFit {
  double intercept = 0.0, slope = 0.0;
  double cov_ii = 0.0, cov_is = 0.0, cov_ss = 0.0;  ///< parameter covariance
  double chi2 = 0.0;    ///< weighted residual sum of squares (plain sum when unweighted)
  std::size_t dof = 0;  ///< n - 2
};
/// sigma empty: ordinary least squares, covariance from the residual
/// scatter (gsl_fit_linear). Otherwise weights 1 / sigma^2 and covariance
/// from the given errors (gsl_fit_wlinear).
[[nodiscard]] LineFit fit_line(std::span<const double> x, std::span<const double> y,
                               std::span<const double> sigma = {});

struct PowerLawOptions {
  double confidence = 0.95;
  /// false: the given errors are taken as the truth, interval from the
  /// normal quantile. true: covariance scaled by chi2/dof and the Student-t
  /// quantile with n - 2 dof (errors known only up to a factor).
  bool scale_by_chi2 = false;
};

/// y = A L^b fitted as ln y = a + b ln L with weights 1/(sigma_y / y)^2
/// (first-order error propagation into the log).
struct PowerLawFit {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double log_prefactor = nan;  ///< a = ln A
  double exponent = nan;       ///< b
  double cov_aa = nan, cov_ab = nan, cov_bb = nan;
  double chi2 = nan;
  std::size_t dof = 0;
  double confidence = 0.95;
  double quantile = nan;       ///< the z (or t) used for intervals
  double exponent_lower = nan, exponent_upper = nan;
  [[nodiscard]] double prefactor() const;
  [[nodiscard]] double exponent_error() const;
  [[nodiscard]] double operator()(double L) const;
};
[[nodiscard]] PowerLawFit fit_power_law(std::span<const double> L, std::span<const double> y,
                                        std::span<const double> sigma_y, const PowerLawOptions& options = {});

/// beta + beta' against target (1): difference, its error assuming the two
/// fits independent, z, two-sided normal p-value; consistent when p > alpha.
struct ExponentSum {
  double sum = 0.0, difference = 0.0, error = 0.0, z = 0.0, p_value = 1.0;
  bool consistent = true;
};
[[nodiscard]] ExponentSum check_exponent_sum(const PowerLawFit& length_fit, const PowerLawFit& height_fit,
                                             double target = 1.0, double alpha = 0.05);

/// L_c solving A L_c^b = L_c: ln L_c = a / (1 - b). Its variance by the delta
/// method with the fit covariance, gradient (1/(1-b), a/(1-b)^2); the
/// interval is symmetric in ln L_c, so [L_c e^{-q s}, L_c e^{q s}] with the
/// fit's quantile q. defined = false when b >= 1 (no crossing with l < L above it).
struct CriticalSize {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  bool defined = false;
  double L_c = nan, lower = nan, upper = nan;
  double log_error = nan;  ///< standard error of ln L_c
};
[[nodiscard]] CriticalSize critical_size(const PowerLawFit& length_fit);

}  // namespace granflow::analysis
