#include "libsim/observe/thermo.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "libsim/core/units.hpp"
#include "libsim/observe/energy.hpp"

namespace granflow::sim {

std::int64_t count_contacts(const Scene& sc, const State& s) {
  const std::size_t n = s.size();
  const double L = sc.L(), d2 = kDiameter * kDiameter;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.x[a] < s.x[b]; });
  std::int64_t c = 0;
  // Each pair once: from each disk, the next ones in x order until d away
  // (wrapping past L; at most n - 1 of them, so no pair is seen twice).
  for (std::size_t a = 0; a < n; ++a) {
    const std::size_t i = order[a];
    for (std::size_t k = 1; k < n; ++k) {
      const std::size_t j = order[(a + k) % n];
      double dx = s.x[j] - s.x[i];
      if (a + k >= n) dx += L;
      if (dx >= kDiameter) break;
      const double dy = s.y[j] - s.y[i];
      if (dx * dx + dy * dy < d2) ++c;
    }
  }
  if (sc.effects.base) {
    const RoughBase b = sc.base();
    for (std::size_t i = 0; i < n; ++i) {
      if (s.y[i] >= RoughBase::reach()) continue;
      for (std::int64_t k = b.left_of(s.x[i]); k <= b.left_of(s.x[i]) + 1; ++k) {
        const double dx = s.x[i] - static_cast<double>(k) * b.spacing();
        if (dx * dx + s.y[i] * s.y[i] < d2) ++c;
      }
    }
  }
  return c;
}

ThermoRow thermo_row(const Scene& sc, const State& s, double time) {
  ThermoRow r;
  r.step = s.step;
  r.time = time;
  r.mean_E = mean_kinetic_energy(s);
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n; ++i) {
    r.mean_vx += s.vx[i];
    r.mean_vy += s.vy[i];
  }
  r.mean_vx /= static_cast<double>(n);
  r.mean_vy /= static_cast<double>(n);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ux = s.vx[i] - r.mean_vx, uy = s.vy[i] - r.mean_vy;
    sum += ux * ux + uy * uy;
  }
  r.T_gran = kMass * sum / (2.0 * static_cast<double>(n));
  r.contacts = count_contacts(sc, s);
  return r;
}

void ThermoSeries::push(const ThermoRow& r) {
  step.push_back(r.step);
  time.push_back(r.time);
  mean_E.push_back(r.mean_E);
  mean_vx.push_back(r.mean_vx);
  mean_vy.push_back(r.mean_vy);
  T_gran.push_back(r.T_gran);
  contacts.push_back(r.contacts);
}

void ThermoSeries::clear() { *this = ThermoSeries{}; }

}  // namespace granflow::sim
