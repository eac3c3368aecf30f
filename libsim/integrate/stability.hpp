#pragma once
// How large dt may be. Each contact of the linear law, linearised about
// touching, is a damped oscillator q'' = -omega0^2 q - 2 gamma q' in one
// relative coordinate ("mode"): the normal overlap of a free pair (m_eff = 1/2,
// the stiffest) or of a disk on a glued disk (m_eff = 1), and, with friction,
// the tangential displacement at the contact point, whose spring is the
// history u_t (advanced by the rectangle rule, contact/tangential.hpp).
//
// An integrator is stable on a mode at dt when the one-step map of that
// oscillator has spectral radius <= 1. The map is not written out by hand: it
// is read off the integrator's own code (the registry's class, bound to one
// degree of freedom) by stepping each unit vector of its state once, with the
// force from the contact law's own functions evaluated where the integrator
// evaluates it. So the bound follows any change to an integrator or to the law.
// docs/accuracy.md lists omega0 dt_max per integrator for the paper's parameters.
//
// Linear stability is not enough. A collision is a contact that switches on
// and off, and lasts only pi / (omega0 dt) steps near the bound: velocity
// Verlet (whose dashpot sees the half-step velocity) returns a pair faster
// than it came (e_n > 1 at some touch phases) from omega0 dt ~ 1.2 on, well
// inside its linear bound 1.79, and a flow run there gains energy without end.
// So the bound check_dt() enforces is the smaller of the linear bound and the
// collision bound: the smallest dt at which a head-on collision of the
// scene's normal law, stepped by the integrator's own code, gains energy at
// some touch phase.
#include <string>
#include <string_view>
#include <vector>

#include "libsim/contact/coefficients.hpp"
#include "libsim/integrate/integrator.hpp"
#include "libsim/scene/scene.hpp"

namespace granflow::sim {

enum class ModeKind { normal, tangential };

// One linearised contact mode: q'' = -inv_mass F(q, q'), F the law's F_n (normal)
// or F_t without the Coulomb cap (tangential, with its u_t history).
struct ContactMode {
  std::string name;  // e.g. "free pair, normal"
  ModeKind kind = ModeKind::normal;
  double inv_mass = 2.0;  // 1/m of the mode: 1/m_i + 1/m_j (+ R^2/I_i + R^2/I_j for a tangential mode with spin)
  // The scene's laws (the default scene's unless set): F of the normal law, of
  // its Linear part for the linear bound (contact/law_list.hpp), of the tangential one.
  NormalModel normal = Scene().normal;
  TangentialModel tangential = Scene().tangential;
  double omega0(const contact::Coefficients& c) const;  // sqrt(k inv_mass)
  double gamma(const contact::Coefficients& c) const;   // eta inv_mass / 2
};

// The modes a scene's contacts have (pairs, base, tangential with friction), with its laws.
std::vector<ContactMode> contact_modes(const Scene& scene);

// The one-step map of the integrator on the mode at dt, row-major, dim x dim;
// the state is (q, v, the integrator's own arrays in own_arrays() order, then
// u_t for a tangential mode). The integrator is rebound to one degree of freedom.
struct StepMap {
  int dim = 0;
  std::vector<double> m;
};
StepMap one_step_map(Integrator& integrator, const ContactMode& mode, const contact::Coefficients& c, double dt);
double spectral_radius(Integrator& integrator, const ContactMode& mode, const contact::Coefficients& c, double dt);

// The smallest dt at which the spectral radius exceeds 1 (scan in omega0 dt by
// 0.01 up to 20, then bisection). Infinity when the mode has no stiffness or no
// instability is found below omega0 dt = 20.
double stability_bound(Integrator& integrator, const ContactMode& mode, const contact::Coefficients& c);
double stability_bound(std::string_view integrator, const ContactMode& mode, const contact::Coefficients& c);

// The smallest dt at which a head-on collision on a normal mode gains energy
// (e_n > 1) at one of `phases` touch phases, searched from omega0 dt = 0.1 (a
// collision resolved in 30 steps: e_n within a few per cent) up to `up_to`;
// infinity if none below it, or if the law is nearly elastic (analytic e_n >
// 0.99: then e_n ~ 1 +- round-off at any dt). The force is the mode's normal law's.
double collision_bound(Integrator& integrator, const ContactMode& mode, const contact::Coefficients& c, double up_to,
                       int phases = 32);
// e_n of one head-on collision on a normal mode at dt, touching down a fraction
// `phase` of a step after the step starts (0 <= phase < 1).
double collision_e_n(Integrator& integrator, const ContactMode& mode, const contact::Coefficients& c, double dt,
                     double phase);

enum class DtVerdict { ok, coarse, unstable };

struct DtCheck {
  double dt = 0.0;
  std::string integrator;
  double t_c = 0.0;             // pi / sqrt(omega0^2 - gamma^2) of the stiffest normal mode (pi/omega0 if overdamped)
  std::string stiffest;         // its name
  double dt_max = 0.0;          // the integrator's bound over every mode of the scene: linear or collision
  std::string limiting_mode;    // the mode that sets dt_max
  bool limit_is_collision = false;  // dt_max is a collision bound (e_n > 1), not a linear one
  double omega0_dt_max = 0.0;   // omega0 dt_max of that mode
  double dt_linear = 0.0;       // the linear bound alone (spectral radius <= 1 on every mode)
  DtVerdict verdict = DtVerdict::ok;  // coarse: dt > t_c / 20; unstable: dt > dt_max
  std::string warning() const;  // for coarse (and for unstable when forced)
  std::string refusal() const;  // for unstable
};

DtCheck check_dt(const Scene& scene);

}  // namespace granflow::sim
