#include "libsim/integrate/stability.hpp"

// The matrices here are at most 7 x 7: no SIMD needed (and GCC 12 warns
// spuriously inside Eigen's AVX-512 paths).
#define EIGEN_DONT_VECTORIZE
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "libsim/contact/analytic.hpp"
#include "libsim/contact/normal.hpp"
#include "libsim/contact/tangential.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"
#include "libsim/core/units.hpp"

namespace granflow::sim {

namespace {

constexpr double kScanStep = 0.01;  // in omega0 dt
constexpr double kScanMax = 20.0;
// Eigenvalues of a small nonsymmetric matrix carry round-off of order 1e-15;
// a damped mode below its bound sits clearly under 1.
constexpr double kRadiusTolerance = 1e-10;

// Diagonal similarity by powers of two (so exact) that equalises row and
// column norms, as LAPACK's dgebal does. The unscaled Gear state mixes q with
// derivatives up to d^5q/dt^5, whose entries differ by 1/dt^5: unbalanced, the
// eigenvalues of such a map carry errors far above the 1e-10 decided on.
void balance(Eigen::MatrixXd& m) {
  const Eigen::Index n = m.rows();
  for (bool changed = true; changed;) {
    changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0.0, r = 0.0;
      for (Eigen::Index k = 0; k < n; ++k) {
        if (k == i) continue;
        c += std::abs(m(k, i));
        r += std::abs(m(i, k));
      }
      if (c == 0.0 || r == 0.0) continue;
      double f = 1.0;
      const double s = c + r;
      while (c < r / 2.0) { c *= 2.0; r /= 2.0; f *= 2.0; }
      while (c >= r * 2.0) { c /= 2.0; r *= 2.0; f /= 2.0; }
      if ((c + r) < 0.95 * s) {
        changed = true;
        m.col(i) *= f;
        m.row(i) /= f;
      }
    }
  }
}

std::string g4(double x) { return sim::format_4g(x); }

// e_n of one head-on collision under the normal law N (collision_e_n below).
template <class N>
double collision_e_n_of(Integrator& integrator, const ContactMode& mode, const contact::Coefficients& c, double dt,
                        double phase) {
  // q = |r_ij| - d: contact while q < 0. Approach at unit speed (the linear law's
  // e_n does not depend on it), touching down `phase` of a step into a step.
  double q = phase * dt, v = -1.0, a = 0.0;
  const Channel channel{&q, &v, &a};
  integrator.bind(std::span(&channel, 1), 1);
  integrator.start();
  auto force = [&] {
    if (q >= 0.0) return 0.0;
    return -mode.inv_mass * N::force(c, -q, v);
  };
  bool touched = false;
  const int max_steps = 100 + static_cast<int>(100.0 / (mode.omega0(c) * dt));
  for (int k = 0; k < max_steps; ++k) {
    integrator.predict(dt);
    a = force();
    integrator.correct(dt);
    if (q < 0.0) touched = true;
    else if (touched) return v;  // separated: outgoing speed over incoming speed 1
  }
  return touched ? 0.0 : 1.0;  // stuck (overdamped) or never touched (cannot happen from q = phase dt)
}

}  // namespace

double ContactMode::omega0(const contact::Coefficients& c) const {
  return std::sqrt((kind == ModeKind::normal ? c.k_n : c.k_t) * inv_mass);
}
double ContactMode::gamma(const contact::Coefficients& c) const {
  return 0.5 * (kind == ModeKind::normal ? c.eta_n : c.eta_t) * inv_mass;
}

std::vector<ContactMode> contact_modes(const Scene& s) {
  // Disk: 1/m = 1, R^2/I = (d/2)^2 / (m d^2 / 8) = 2. A glued disk adds nothing.
  const double spin = s.effects.spin_active() ? kRadius * kRadius * kInvInertia : 0.0;
  std::vector<ContactMode> out;
  const bool pairs = s.effects.pairs && s.n > 1, base = s.effects.base;
  auto mode = [&](const char* name, ModeKind kind, double inv_mass) {
    out.push_back({name, kind, inv_mass, s.normal, s.tangential});
  };
  if (pairs) mode("free pair, normal", ModeKind::normal, 2.0 / kMass);
  if (base) mode("disk on glued disk, normal", ModeKind::normal, 1.0 / kMass);
  if (s.effects.friction && s.coefficients.mu > 0.0 && s.coefficients.k_t + s.coefficients.eta_t > 0.0) {
    if (pairs) mode("free pair, tangential", ModeKind::tangential, 2.0 / kMass + 2.0 * spin);
    if (base) mode("disk on glued disk, tangential", ModeKind::tangential, 1.0 / kMass + spin);
  }
  return out;
}

StepMap one_step_map(Integrator& integrator, const ContactMode& mode, const contact::Coefficients& c, double dt) {
  double q = 0.0, v = 0.0, a = 0.0;
  const Channel channel{&q, &v, &a};
  integrator.bind(std::span(&channel, 1), 1);
  const auto own = integrator.own_arrays();
  const bool tangential = mode.kind == ModeKind::tangential;
  const int dim = 2 + static_cast<int>(own.size()) + (tangential ? 1 : 0);
  double u_t = 0.0;
  // The state as a list of the doubles it lives in.
  std::vector<double*> slot{&q, &v};
  for (const auto& [name, arr] : own) slot.push_back(arr->data());
  if (tangential) slot.push_back(&u_t);

  StepMap map{dim, std::vector<double>(static_cast<std::size_t>(dim * dim), 0.0)};
  // The force where the integrator evaluates it (q = |r_ij| - d, so overlap = -q),
  // of the law's linear part.
  auto steps = [&](auto force) {
    for (int col = 0; col < dim; ++col) {
      for (int k = 0; k < dim; ++k) *slot[k] = k == col ? 1.0 : 0.0;
      integrator.predict(dt);
      a = -mode.inv_mass * force();
      integrator.correct(dt);
      for (int row = 0; row < dim; ++row) map.m[static_cast<std::size_t>(row * dim + col)] = *slot[row];
    }
  };
  if (tangential) {
    contact::TangentialLaws::visit(mode.tangential.index, [&](auto law) {
      // No cap: the linearised sticking contact. u_t advances inside force().
      using T = contact::linear_of<decltype(law)>;
      steps([&] { return T::force(c, -std::numeric_limits<double>::max(), v, u_t, dt); });
    });
  } else {
    contact::NormalLaws::visit(mode.normal.index, [&](auto law) {
      using N = contact::linear_of<decltype(law)>;
      steps([&] { return N::force(c, -q, v); });
    });
  }
  return map;
}

double spectral_radius(Integrator& integrator, const ContactMode& mode, const contact::Coefficients& c, double dt) {
  const StepMap map = one_step_map(integrator, mode, c, dt);
  Eigen::MatrixXd m(map.dim, map.dim);
  for (int r = 0; r < map.dim; ++r)
    for (int k = 0; k < map.dim; ++k) m(r, k) = map.m[static_cast<std::size_t>(r * map.dim + k)];
  // A tangential force does not depend on q itself (only on u_t and v_t), so
  // q's column is a unit vector: the neutral eigenvalue 1 of a translation.
  // Drop it; the rest of the spectrum decides stability.
  const int skip = mode.kind == ModeKind::tangential ? 1 : 0;
  Eigen::MatrixXd block = m.bottomRightCorner(map.dim - skip, map.dim - skip);
  balance(block);
  const Eigen::VectorXcd ev = block.eigenvalues();
  double rho = 0.0;
  for (int k = 0; k < ev.size(); ++k) rho = std::max(rho, std::abs(ev(k)));
  return rho;
}

double stability_bound(Integrator& integrator, const ContactMode& mode, const contact::Coefficients& c) {
  const double w0 = mode.omega0(c);
  if (!(w0 > 0.0)) return std::numeric_limits<double>::infinity();
  auto unstable = [&](double x) { return !(spectral_radius(integrator, mode, c, x / w0) <= 1.0 + kRadiusTolerance); };
  double lo = 0.0, hi = 0.0;
  for (double x = kScanStep; x <= kScanMax; x += kScanStep) {
    if (unstable(x)) {
      hi = x;
      break;
    }
    lo = x;
  }
  if (hi == 0.0) return std::numeric_limits<double>::infinity();
  for (int it = 0; it < 60; ++it) {  // to round-off in omega0 dt
    const double mid = 0.5 * (lo + hi);
    (unstable(mid) ? hi : lo) = mid;
  }
  return lo / w0;
}

double collision_e_n(Integrator& integrator, const ContactMode& mode, const contact::Coefficients& c, double dt,
                     double phase) {
  return contact::NormalLaws::visit(mode.normal.index, [&](auto law) {
    return collision_e_n_of<decltype(law)>(integrator, mode, c, dt, phase);
  });
}

double collision_bound(Integrator& integrator, const ContactMode& mode, const contact::Coefficients& c, double up_to,
                       int phases) {
  const double w0 = mode.omega0(c);
  if (mode.kind != ModeKind::normal || !(w0 > 0.0)) return std::numeric_limits<double>::infinity();
  // A (nearly) elastic law returns e_n within round-off of 1 at any dt: "gains
  // energy" then means nothing, and the linear bound alone applies.
  if (contact::analytic_collision(c, 1.0 / mode.inv_mass).e_n > 0.99)
    return std::numeric_limits<double>::infinity();
  auto gains = [&](double x) {
    for (int k = 0; k < phases; ++k)
      if (collision_e_n(integrator, mode, c, x / w0, (k + 0.5) / phases) > 1.0) return true;
    return false;
  };
  const double x_max = std::min(up_to * w0, kScanMax);
  double lo = 0.1, hi = 0.0;
  if (gains(lo)) return lo / w0;  // not expected of any integrator here: say so by a tiny bound
  for (double x = lo + kScanStep; x <= x_max; x += kScanStep) {
    if (gains(x)) {
      hi = x;
      break;
    }
    lo = x;
  }
  if (hi == 0.0) return std::numeric_limits<double>::infinity();
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (gains(mid) ? hi : lo) = mid;
  }
  return lo / w0;
}

double stability_bound(std::string_view name, const ContactMode& mode, const contact::Coefficients& c) {
  auto integrator = make_integrator(name);
  if (!integrator) throw InputError("unknown integrator '" + std::string(name) + "'");
  return stability_bound(*integrator, mode, c);
}

DtCheck check_dt(const Scene& scene) {
  DtCheck out;
  out.dt = scene.dt;
  out.integrator = scene.integrator;
  out.t_c = std::numeric_limits<double>::infinity();
  out.dt_max = out.dt_linear = std::numeric_limits<double>::infinity();
  const auto& c = scene.coefficients;
  double stiffest = -1.0;
  for (const ContactMode& mode : contact_modes(scene)) {
    if (mode.kind == ModeKind::normal && mode.omega0(c) > stiffest) {
      stiffest = mode.omega0(c);
      // Over-damped there is no collision time: pi / omega0 is then the contact's time scale.
      const double t_c = contact::analytic_collision(c, 1.0 / mode.inv_mass).contact_time;
      out.t_c = std::isfinite(t_c) ? t_c : std::numbers::pi / mode.omega0(c);
      out.stiffest = mode.name.substr(0, mode.name.find(','));
    }
    auto integrator = make_integrator(scene.integrator);
    const double linear = stability_bound(*integrator, mode, c);
    out.dt_linear = std::min(out.dt_linear, linear);
    const double collision = collision_bound(*integrator, mode, c, linear);
    const double bound = std::min(linear, collision);
    if (bound < out.dt_max) {
      out.dt_max = bound;
      out.limiting_mode = mode.name;
      out.limit_is_collision = collision < linear;
      out.omega0_dt_max = bound * mode.omega0(c);
    }
  }
  if (scene.dt > out.dt_max) out.verdict = DtVerdict::unstable;
  else if (scene.dt > out.t_c / 20.0) out.verdict = DtVerdict::coarse;
  return out;
}

std::string DtCheck::warning() const {
  std::string w = "scene.dt = " + format_number(dt) + " is above t_c/20 = " + g4(t_c / 20.0) + " (t_c = " + g4(t_c) +
                  ", the contact time of a " + stiffest + "): a collision spans fewer than 20 steps";
  if (verdict == DtVerdict::unstable) w += "; it also exceeds the stability bound " + g4(dt_max) + " of " + integrator + ": running anyway (--allow-unstable-dt)";
  return w;
}

std::string DtCheck::refusal() const {
  const std::string why = limit_is_collision ? ": beyond it a collision gains energy at some touch phase" : "";
  return "scene.dt = " + format_number(dt) + " exceeds the stability bound dt_max = " + g4(dt_max) + " of integrator " +
         integrator + " (" + limiting_mode + " mode, omega0 dt_max = " + g4(omega0_dt_max) + why +
         "); lower scene.dt or pass --allow-unstable-dt to run anyway";
}

}  // namespace granflow::sim
