#pragma once
// The normal restitution coefficient of one recorded collision.

#include <cstddef>
#include <limits>
#include <span>

namespace granflow::analysis {

struct Restitution {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double e_n = nan;           ///< -v_post / v_pre
  double v_pre = nan;         ///< v_n at the last sample before contact
  double v_post = nan;        ///< v_n at the first sample after it
  double t_start = nan;       ///< first sample in contact
  double t_end = nan;         ///< first sample out of contact again
  double contact_time = nan;  ///< t_end - t_start: resolved to the sampling step
};

/// t, v_n (relative normal velocity, docs/model.md sign: v_n = v_ij . n < 0
/// while approaching) and overlap (d - |r_ij|, > 0 in contact) sampled
/// together across one collision, starting before touch-down. Uses the
/// first contact; throws when the series does not contain a full contact
/// with a sample on each side.
[[nodiscard]] Restitution restitution_from_series(std::span<const double> t, std::span<const double> v_n,
                                                  std::span<const double> overlap);

}  // namespace granflow::analysis
