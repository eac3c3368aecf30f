#include "libsim/scene/initial.hpp"

#include <cmath>
#include <string>

#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"
#include "libsim/io/initial_from.hpp"

namespace granflow::sim {

namespace {

constexpr int kMaxRedraws = 1000;

double min_image(double dx, double L) { return dx - L * std::nearbyint(dx / L); }

// Disks overlap if their centres are closer than d (touching is allowed).
bool overlaps(const State& s, std::size_t i, std::size_t j, double L) {
  const double dx = min_image(s.x[j] - s.x[i], L), dy = s.y[j] - s.y[i];
  return dx * dx + dy * dy < kDiameter * kDiameter * (1.0 - 1e-12);
}

}  // namespace

void place_initial(const Scene& sc, State& s) {
  const std::size_t n = static_cast<std::size_t>(sc.n);
  const double L = sc.L();
  s.resize(n, sc.effects.spin_active());
  s.step = 0;
  if (!sc.initial_from.empty()) {
    place_from_run(sc, s);
    return;
  }
  if (sc.layout == Layout::list) {
    for (std::size_t i = 0; i < n; ++i) {
      s.x[i] = sc.list_x[i] - L * std::floor(sc.list_x[i] / L);
      if (!(s.x[i] >= 0.0 && s.x[i] < L)) {  // far outside the box the product rounds: wrap exactly
        s.x[i] = std::fmod(sc.list_x[i], L);
        if (s.x[i] < 0.0) s.x[i] += L;
        if (s.x[i] >= L) s.x[i] = 0.0;
      }
      s.y[i] = sc.list_y[i];
      if (!sc.list_u.empty()) s.vx[i] = sc.list_u[i];
      if (!sc.list_v.empty()) s.vy[i] = sc.list_v[i];
      if (s.has_spin() && !sc.list_omega.empty()) s.omega[i] = sc.list_omega[i];
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (overlaps(s, i, j, L))
          throw InputError("initial.x/y: disks " + std::to_string(j + 1) + " and " + std::to_string(i + 1) +
                           " overlap (centres closer than d); move them apart");
    return;
  }
  // Paper layout: x_i(0) = (L/n)(i-1), y_i(0) = (1 + 2 eps) d + alpha xi_i. For
  // rho > 1 neighbours in x are closer than d, so xi_i is redrawn until disk i
  // overlaps none placed before it (the paper is silent on this; docs/model.md).
  Random rng(sc.seed);
  const double y0 = (1.0 + 2.0 * sc.epsilon) * kDiameter;
  const double spacing = L / static_cast<double>(n);
  // Only disks within d in x can overlap: the previous ceil(d / spacing) ones and,
  // across the periodic boundary, the first ones.
  const std::size_t reach = static_cast<std::size_t>(std::ceil(kDiameter / spacing)) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = spacing * static_cast<double>(i);
    int tries = 0;
    while (true) {
      s.y[i] = y0 + sc.alpha * rng.uniform();
      bool clash = false;
      for (std::size_t back = 1; back <= reach && back <= i && !clash; ++back) clash = overlaps(s, i, i - back, L);
      for (std::size_t j = 0; j < reach && j + reach < i && !clash; ++j) clash = overlaps(s, i, j, L);
      if (!clash) break;
      if (++tries >= kMaxRedraws)
        throw InputError("scene.rho = " + format_number(sc.rho()) + ": no place for disk " + std::to_string(i + 1) +
                         " without overlap after " + std::to_string(kMaxRedraws) +
                         " draws; rho is too high for alpha = " + format_number(sc.alpha) + " (raise scene.alpha)");
    }
    s.vx[i] = sc.u0;
    s.vy[i] = sc.v0;
    if (s.has_spin()) s.omega[i] = sc.omega0;
  }
}

}  // namespace granflow::sim
