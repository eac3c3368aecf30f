#pragma once
// The linear spring-dashpot's own collision, solved in closed form: a damped
// half-oscillation of the normal overlap (docs/model.md). Without the clamp of
// the normal force at zero, the disks part when the overlap returns to zero:
//   omega0^2 = k_n / m_eff,  gamma = eta_n / (2 m_eff),
//   t_c = pi / sqrt(omega0^2 - gamma^2),  e_n = exp(-gamma t_c).
// Over-damped (gamma >= omega0) the overlap never returns: e_n = 0 and t_c is
// infinite. The one place these formulas live: the restitution and accuracy
// studies, the stability check and the tests all read it.
#include <cmath>
#include <limits>
#include <numbers>

#include "libsim/contact/coefficients.hpp"

namespace granflow::sim::contact {

struct AnalyticCollision {
  double e_n;           // restitution coefficient
  double contact_time;  // t_c
};

/// m_eff: the reduced mass, 1/2 for a free pair of unit disks, 1 against a glued one.
inline AnalyticCollision analytic_collision(const Coefficients& c, double m_eff) {
  const double w0_sq = c.k_n / m_eff, gamma = c.eta_n / (2.0 * m_eff);
  if (gamma * gamma >= w0_sq) return {0.0, std::numeric_limits<double>::infinity()};
  const double t_c = std::numbers::pi / std::sqrt(w0_sq - gamma * gamma);
  return {std::exp(-gamma * t_c), t_c};
}

}  // namespace granflow::sim::contact
