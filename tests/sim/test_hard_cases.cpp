// Hard cases that must stay stable (issue 5): dense piles, fast impacts, long
// sliding contacts, grazing contacts, leaps to great heights, long accelerated
// runs, dt at the stability bound, coincident disks. Each runs in seconds and
// asserts a stated bound.
#include <gtest/gtest.h>

#include <ostream>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <set>
#include <variant>

#include "libsim/contact/coefficients.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/core/format.hpp"
#include "libsim/core/random.hpp"
#include "libsim/integrate/stability.hpp"
#include "libsim/neighbor/pair_list.hpp"
#include "libsim/observe/energy.hpp"
#include "libsim/run/run.hpp"
#include "integrators.hpp"
#include "scenes.hpp"

using namespace granflow;

namespace {

std::string num(double x) { return sim::format_number(x); }
const double kSpacing = 1.002;                                      // glued disks at k (1 + 2 eps) d
const double kGrooveY = std::sqrt(1.0 - 0.25 * kSpacing * kSpacing);  // a disk resting in a groove

bool finite_state(const sim::State& s) {
  for (std::size_t i = 0; i < s.size(); ++i)
    if (!std::isfinite(s.x[i] + s.y[i] + s.vx[i] + s.vy[i]) || (s.has_spin() && !std::isfinite(s.omega[i])))
      return false;
  return true;
}

// Mechanical energy: kinetic (with spin), gravity (sin theta = 0 here: y cos theta),
// the normal springs k_n overlap^2 / 2 of every touching contact, and, if asked,
// the tangential springs k_t u_t^2 / 2 of the contacts active at this step (read
// from the run's named arrays, as a checkpoint reads them).
double mechanical_energy(sim::Run& run, bool tangential_springs) {
  const auto& s = run.state();
  const auto& sc = run.scene();
  const auto& c = sc.coefficients;
  const double cos_theta = std::sqrt(1.0 - sc.sin_theta * sc.sin_theta);
  double e = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) e += sim::kinetic_energy(s, i) + s.y[i] * cos_theta;
  const sim::RoughBase base = sc.base();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto k0 = base.left_of(s.x[i]);
    for (int d = 0; d < 2; ++d) {
      const double r = std::hypot(static_cast<double>(k0 + d) * base.spacing() - s.x[i], s.y[i]);
      if (r < 1.0) e += 0.5 * c.k_n * (1.0 - r) * (1.0 - r);
    }
  }
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      double dx = s.x[j] - s.x[i];
      dx -= sc.L() * std::nearbyint(dx / sc.L());
      const double r = std::hypot(dx, s.y[j] - s.y[i]);
      if (r < 1.0) e += 0.5 * c.k_n * (1.0 - r) * (1.0 - r);
    }
  if (tangential_springs) {
    const auto arrays = run.checkpoint_arrays();
    for (const std::string prefix : {"base/", "pairs/"}) {
      const std::vector<double>* u = nullptr;
      const std::vector<std::int64_t>* last = nullptr;
      for (const auto& a : arrays) {
        if (a.name == prefix + "u_t") u = std::get<std::vector<double>*>(a.ref);
        if (a.name == prefix + "last_touch") last = std::get<std::vector<std::int64_t>*>(a.ref);
      }
      if (!u || !last) continue;
      for (std::size_t k = 0; k < u->size(); ++k)
        if ((*last)[k] == s.step) e += 0.5 * c.k_t * (*u)[k] * (*u)[k];
    }
  }
  return e;
}

std::int64_t contacts_of(const sim::ForceTerm* t) { return t ? t->stats().contacts : 0; }

// The contact force on disk i when it has exactly one contact this step, from
// what the engine applied: its acceleration less gravity and its angular
// acceleration (torque (d/2) F_t). Returns {|F_n|, |F_t|}.
std::pair<double, double> single_contact_force(const sim::Run& run, std::size_t i) {
  const auto& sc = run.scene();
  const double gx = sc.sin_theta, gy = -std::sqrt(1.0 - sc.sin_theta * sc.sin_theta);
  const double fx = run.accel().ax[i] - gx, fy = run.accel().ay[i] - gy;
  const double F_t = run.accel().alpha[i] * sim::kInertia / sim::kRadius;
  const double F_n2 = fx * fx + fy * fy - F_t * F_t;
  return {std::sqrt(std::max(0.0, F_n2)), std::abs(F_t)};
}

}  // namespace

// ---- a dense pile comes to rest ---------------------------------------------

TEST(HardCases, DensePileComesToRest) {
  // rho = 5 on L = 5.01 (n = 25, five layers once settled), released from up to
  // alpha = 10 above the base at sin theta = 0.
  sim::Run run(test::scene({"scene.n_s=5", "scene.rho=5", "scene.alpha=10", "scene.sin_theta=0"}));
  const auto& s = run.state();
  ASSERT_EQ(s.size(), 25u);
  double y_top = 0.0;
  for (double y : s.y) y_top = std::max(y_top, y);
  const double L = run.scene().L();
  double y_hi = 0.0, y_lo = 1e9;
  for (int k = 0; k < 400000; ++k) {  // t = 40
    run.step();
    for (std::size_t i = 0; i < s.size(); ++i) {
      y_hi = std::max(y_hi, s.y[i]);
      y_lo = std::min(y_lo, s.y[i]);
      ASSERT_TRUE(s.x[i] >= 0.0 && s.x[i] < L);
    }
  }
  EXPECT_LT(sim::mean_kinetic_energy(s), 1e-6);  // at rest (it is below 1e-10 by t = 40)
  EXPECT_LT(run.max_overlap(), 0.02);           // stated bound: 2% of d (measured 0.008)
  EXPECT_LE(y_hi, y_top);                       // nothing escapes upwards: no disk rises above its start
  EXPECT_GE(y_lo, kGrooveY - 0.02);             // nor sinks into the base
}

// ---- fast impacts -----------------------------------------------------------

struct ImpactCase {
  bool on_base;
  double speed;
};
// ctest and gtest print a case by its values, not its bytes.
inline void PrintTo(const ImpactCase& c, std::ostream* os) { *os << (c.on_base ? "on the base" : "free pair") << ", speed " << c.speed; }
class FastImpact : public ::testing::TestWithParam<ImpactCase> {};

TEST_P(FastImpact, NoPassThroughOverlapBelowHalfDAndAnalyticRestitution) {
  const auto [on_base, speed] = GetParam();
  const double m_eff = on_base ? 1.0 : 0.5;
  const sim::contact::Coefficients c;
  const double w0 = std::sqrt(c.k_n / m_eff), gamma = c.eta_n / (2 * m_eff), wd = std::sqrt(w0 * w0 - gamma * gamma);
  const double e_analytic = std::exp(-gamma * std::numbers::pi / wd);  // independent of speed for the linear law
  const double t_peak = std::atan(wd / gamma) / wd;
  const double overlap_analytic = speed / wd * std::exp(-gamma * t_peak) * std::sin(wd * t_peak);
  const int phases = 8;
  double e_avg = 0.0, worst_overlap = 0.0;
  for (int k = 0; k < phases; ++k) {
    const double gap = 0.01 + speed * 1e-4 * (k + 0.5) / phases;
    std::vector<std::string> sets{"effects.gravity=off", "initial.layout=list"};
    if (on_base) {
      for (const std::string& x : std::vector<std::string>{"scene.n=1", "initial.x=" + num(5 * kSpacing), "initial.y=" + num(1.0 + gap),
                            "initial.v=" + num(-speed)})
        sets.push_back(x);
    } else {
      for (const std::string& x : std::vector<std::string>{"scene.n=2", "effects.base=off", "initial.x=5," + num(6.0 + gap), "initial.y=5,5",
                            "initial.u=" + num(speed) + ",0"})
        sets.push_back(x);
    }
    sim::Run run(test::scene(sets));
    const auto& s = run.state();
    bool touched = false;
    for (int step = 0; step < 100000; ++step) {
      run.step();
      const double sep = on_base ? s.y[0] : s.x[1] - s.x[0];  // centre distance along the line of impact
      ASSERT_GT(sep, 0.5) << "passed through";
      if (sep < 1.0) touched = true;
      else if (touched) break;
    }
    ASSERT_TRUE(touched);
    const double e = on_base ? s.vy[0] / speed : (s.vx[1] - s.vx[0]) / speed;
    EXPECT_GT(e, 0.0);  // bounced back
    e_avg += e / phases;
    worst_overlap = std::max(worst_overlap, run.max_overlap());
  }
  EXPECT_LT(worst_overlap, 0.5);
  EXPECT_NEAR(worst_overlap / overlap_analytic, 1.0, 0.02);
  EXPECT_NEAR(e_avg / e_analytic, 1.0, 0.02) << "e_n " << e_avg << " analytic " << e_analytic;
}

INSTANTIATE_TEST_SUITE_P(Table, FastImpact,
                         ::testing::Values(ImpactCase{false, 50}, ImpactCase{false, 100}, ImpactCase{true, 50},
                                           ImpactCase{true, 100}));

// ---- long sliding and rolling contacts --------------------------------------

struct LongContactCase {
  std::string integrator, tangential;
};
inline void PrintTo(const LongContactCase& c, std::ostream* os) { *os << c.integrator << ", tangential = " << c.tangential; }
class LongContact : public ::testing::TestWithParam<LongContactCase> {};

TEST_P(LongContact, SpinningInAGrooveCappedIsPassivePaperGivesEnergyBack) {
  // A disk in a groove spun at omega = 10: both contacts slide until the spin
  // is gone (t ~ 5). Mechanical energy (without the tangential springs) may rise
  // only by what the two springs hold at the Coulomb cap, 2 (mu F_n)^2 / (2 k_t)
  // with F_n = m g / (2 cos 30) = 0.58: 5e-6. The paper's law keeps the u_t the
  // slide piled up, pushes on at the cap when the slide ends and spins the disk
  // back up: most of the energy returns. That is the model as written
  // (docs/model.md keeps it by default); the test pins it down.
  const auto& p = GetParam();
  sim::Run run(test::scene({"scene.n=1", "scene.sin_theta=0", "initial.layout=list", "initial.x=" + num(5.5 * kSpacing),
                            "initial.y=" + num(kGrooveY + 1e-6), "initial.omega=10", "model.integrator=" + p.integrator,
                            "model.tangential=" + p.tangential}));
  double e_min = mechanical_energy(run, false), rise = 0.0;
  const double e0 = e_min;
  for (int k = 0; k < 120000; ++k) {  // t = 12
    run.step();
    const double e = mechanical_energy(run, false);
    rise = std::max(rise, e - e_min);
    e_min = std::min(e_min, e);
  }
  EXPECT_LT(e_min, e0 - 6.0);  // the spin's 6.25 went somewhere
  if (p.tangential == "capped") {
    EXPECT_LT(rise, 1e-5);
    EXPECT_LT(std::abs(run.state().omega[0]), 1e-6);  // and it stays at rest
  } else {
    EXPECT_GT(rise, 1.0) << "the paper's law no longer returns energy: update docs/accuracy.md";
  }
}

TEST_P(LongContact, SlidingOverTheBaseEnergyNeverRisesAndFrictionStaysCapped) {
  // A disk kicked out of a groove at u = 3 (gravity on, sin theta = 0) bumps and
  // slides over the glued disks for t = 10. Whenever it has a single contact,
  // the force the engine applied is split into F_n and F_t: |F_t| <= mu |F_n|.
  // With the capped law the total energy including the tangential springs
  // k_t u_t^2 / 2 never rises beyond the integrator's error: round-off for
  // Verlet, first order in dt for the Gear schemes (measured 1.1e-4 E for gear3
  // and 3.3e-4 E for gear6 at dt = 1e-4, halving with dt).
  const auto& p = GetParam();
  sim::Run run(test::scene({"scene.n=1", "scene.sin_theta=0", "initial.layout=list", "initial.x=" + num(5.5 * kSpacing),
                            "initial.y=" + num(kGrooveY + 1e-6), "initial.u=3", "model.integrator=" + p.integrator,
                            "model.tangential=" + p.tangential}));
  const bool capped = p.tangential == "capped";
  double e_min = mechanical_energy(run, capped), rise = 0.0;
  const double e0 = e_min, mu = run.scene().coefficients.mu;
  std::int64_t before = contacts_of(run.composition().base), single = 0;
  for (int k = 0; k < 100000; ++k) {
    run.step();
    const std::int64_t now = contacts_of(run.composition().base);
    if (now - before == 1) {
      const auto [F_n, F_t] = single_contact_force(run, 0);
      ASSERT_LE(F_t, mu * F_n * (1 + 1e-9) + 1e-12) << "step " << k;
      ++single;
    }
    before = now;
    if (capped) {
      const double e = mechanical_energy(run, true);
      rise = std::max(rise, e - e_min);
      e_min = std::min(e_min, e);
    }
  }
  EXPECT_GT(single, 300);                   // it did touch, often
  EXPECT_GT(run.state().x[0], 7.0);         // and travelled
  if (capped) {
    const double bound = p.integrator == "verlet" ? 1e-11 : p.integrator == "gear3" ? 2e-4 : 5e-4;
    EXPECT_LT(rise, bound * e0) << "rise " << rise / e0 << " of E";
  }
}

TEST_P(LongContact, DiskSpinningOnTopOfAnotherSlidesWithCappedFriction) {
  // Disk 2 on top of disk 1 (which rests in a groove), spinning at 20: one long
  // sliding pair contact. Disk 2 touches only disk 1, so its applied force splits
  // into F_n and F_t; the mechanical energy (no tangential springs: the contact
  // slides throughout) never rises. The disks start exactly touching (the list
  // layout refuses overlaps), so the contact is loaded within the first steps.
  const auto& p = GetParam();
  const double x = 5.5 * kSpacing;
  sim::Run run(test::scene({"scene.n=2", "scene.sin_theta=0", "initial.layout=list", "initial.x=" + num(x) + "," + num(x),
                            "initial.y=" + num(kGrooveY) + "," + num(kGrooveY + 1.0), "initial.omega=0,20",
                            "model.integrator=" + p.integrator, "model.tangential=" + p.tangential}));
  double e_min = mechanical_energy(run, false), rise = 0.0;
  const double e0 = e_min, mu = run.scene().coefficients.mu;
  int pressed = 0;
  for (int k = 0; k < 7000; ++k) {  // t = 0.7: the slide, before disk 2 falls off
    run.step();
    const auto [F_n, F_t] = single_contact_force(run, 1);
    pressed += F_n > 0.5;
    ASSERT_LE(F_t, mu * F_n * (1 + 1e-9) + 1e-12) << "step " << k;
    const double e = mechanical_energy(run, false);
    rise = std::max(rise, e - e_min);
    e_min = std::min(e_min, e);
  }
  EXPECT_GT(pressed, 6500);                // pressed on disk 1 nearly all along
  EXPECT_LT(run.state().omega[1], 19.0);  // friction worked on the spin
  EXPECT_LE(rise, 1e-12 * e0);
}

INSTANTIATE_TEST_SUITE_P(Laws, LongContact,
                         ::testing::Values(LongContactCase{"gear3", "paper"}, LongContactCase{"gear3", "capped"},
                                           LongContactCase{"gear6", "capped"}, LongContactCase{"verlet", "paper"},
                                           LongContactCase{"verlet", "capped"}));

// ---- grazing contacts -------------------------------------------------------

struct GrazingCase {
  bool on_base;
  double angle_deg;  // between the approach velocity and the line of centres at touch-down
};
inline void PrintTo(const GrazingCase& c, std::ostream* os) { *os << (c.on_base ? "on the base" : "free pair") << ", " << c.angle_deg << " degrees"; }
class Grazing : public ::testing::TestWithParam<GrazingCase> {};

TEST_P(Grazing, FiniteForcesNoSpinBlowUpNoEnergyGain) {
  const auto [on_base, angle_deg] = GetParam();
  const double angle = angle_deg * std::numbers::pi / 180.0, u = 5.0;
  std::vector<std::string> sets{"effects.gravity=off", "initial.layout=list"};
  if (!on_base) {  // disk 1 along +x at height offset b = d sin(angle) below disk 2
    for (const std::string& x : std::vector<std::string>{"scene.n=2", "effects.base=off", "initial.x=5,7", "initial.y=5," + num(5 + std::sin(angle)),
                          "initial.u=" + num(u) + ",0"})
      sets.push_back(x);
  } else if (angle_deg <= 30.0) {  // dropped straight down, off the top of glued disk 5 by d sin(angle)
    for (const std::string& x : std::vector<std::string>{"scene.n=1", "initial.x=" + num(5 * kSpacing + std::sin(angle)), "initial.y=1.5",
                          "initial.v=" + num(-u)})
      sets.push_back(x);
  } else {  // along +x at height d sin(angle) from a groove, over the top of glued disk 5
    for (const std::string& x : std::vector<std::string>{"scene.n=1", "initial.x=" + num(4.5 * kSpacing), "initial.y=" + num(std::sin(angle)),
                          "initial.u=" + num(u)})
      sets.push_back(x);
  }
  sim::Run run(test::scene(sets));
  const auto& s = run.state();
  const auto& c = run.scene().coefficients;
  const double v_n = u * std::cos(angle);
  double ke0 = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) ke0 += sim::kinetic_energy(s, i);
  double max_omega = 0.0, max_accel = 0.0;
  std::int64_t touching = 0, quiet = 0;
  for (int k = 0; k < 20000 && quiet < 20; ++k) {
    const std::int64_t before = contacts_of(run.composition().base) + contacts_of(run.composition().pairs);
    run.step();
    const bool now = contacts_of(run.composition().base) + contacts_of(run.composition().pairs) > before;
    touching += now;
    quiet = touching > 0 && !now ? quiet + 1 : 0;
    ASSERT_TRUE(finite_state(s));
    for (std::size_t i = 0; i < s.size(); ++i) {
      max_omega = std::max(max_omega, std::abs(s.omega[i]));
      max_accel = std::max(max_accel, std::hypot(run.accel().ax[i], run.accel().ay[i]));
    }
  }
  ASSERT_GT(touching, 0);
  double ke1 = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) ke1 += sim::kinetic_energy(s, i);
  // The largest force the law gives at the overlap reached and speed u (F_t <= mu |F_n|),
  // per contact; a disk touches at most two glued disks (the 30 degree drop lands in a groove).
  const double F_max = (on_base ? 2.0 : 1.0) * std::sqrt(1 + c.mu * c.mu) * (c.k_n * run.max_overlap() + c.eta_n * u);
  EXPECT_LE(max_accel, F_max);
  // |omega| <= (d/2) mu J_n / I with J_n <= 2 m_eff v_n: 2 v_n for a pair, 4 v_n on the base.
  EXPECT_LE(max_omega, (on_base ? 4.0 : 2.0) * v_n + 1e-9);
  EXPECT_LE(ke1, ke0 * (1 + 1e-12));
}

INSTANTIATE_TEST_SUITE_P(Angles, Grazing,
                         ::testing::Values(GrazingCase{false, 30}, GrazingCase{false, 60}, GrazingCase{false, 75},
                                           GrazingCase{false, 80}, GrazingCase{false, 85}, GrazingCase{true, 0},
                                           GrazingCase{true, 30}, GrazingCase{true, 60}, GrazingCase{true, 75},
                                           GrazingCase{true, 80}, GrazingCase{true, 85}));

// ---- leaps to great heights -------------------------------------------------

namespace {
// Pairs closer than r, by brute force over all pairs (minimum image in x).
std::set<std::pair<std::uint32_t, std::uint32_t>> pairs_within(const sim::State& s, double L, double r) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i = 0; i < s.size(); ++i)
    for (std::uint32_t j = i + 1; j < s.size(); ++j) {
      double dx = s.x[j] - s.x[i];
      dx -= L * std::nearbyint(dx / L);
      const double dy = s.y[j] - s.y[i];
      if (dx * dx + dy * dy < r * r) out.insert({i, j});
    }
  return out;
}
std::set<std::pair<std::uint32_t, std::uint32_t>> listed(const sim::PairList& l) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t i = 0; i + 1 < l.row_start().size(); ++i)
    for (std::uint32_t e = l.row_start()[i]; e < l.row_start()[i + 1]; ++e) out.insert({i, l.neighbour()[e]});
  return out;
}
bool includes(const std::set<std::pair<std::uint32_t, std::uint32_t>>& big,
              const std::set<std::pair<std::uint32_t, std::uint32_t>>& small) {
  return std::includes(big.begin(), big.end(), small.begin(), small.end());
}
}  // namespace

TEST(HardCases, PairListThroughALeapToTenThousand) {
  // 150 disks on L = 60.12: 20 leap ballistically (g = 1) to y ~ 1e4 and back in
  // two side-by-side groups, the rest jiggle near the base. The list is checked
  // as the engine uses it (rebuilt when some disk moved skin/2): every touching
  // pair is listed at every step, each build equals brute force within d + skin,
  // and memory stays fixed by n and L, not by the heights.
  const double L = 60.12, skin = 0.3, dt = 2e-3, v0 = std::sqrt(2.0 * 1e4);
  sim::State s;
  s.resize(150, false);
  sim::Random rng(11);
  std::vector<double> y_base(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const bool leaper = i < 20;
    s.x[i] = leaper ? 10.0 + 1.05 * static_cast<double>(i % 10) + 30.0 * static_cast<double>(i / 10) : L * rng.uniform();
    y_base[i] = s.y[i] = leaper ? 1.0 + 1.05 * static_cast<double>(i / 10 % 2) : 1.0 + 5.0 * rng.uniform();
  }
  sim::PairList list(L, skin);
  list.build(s);
  const int columns = list.columns();
  std::size_t most_entries = 0;
  std::int64_t builds_checked = 0;
  double highest = 0.0;
  const int steps = static_cast<int>(2.0 * v0 / dt);
  for (int k = 1; k <= steps; ++k) {
    const double t = k * dt;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (i < 20) {
        s.y[i] = y_base[i] + std::max(0.0, v0 * t - 0.5 * t * t);
      } else {
        s.x[i] += 0.02 * (rng.uniform() - 0.5);
        s.x[i] -= L * std::floor(s.x[i] / L);
        s.y[i] = std::max(0.5, s.y[i] + 0.02 * (rng.uniform() - 0.5));
      }
      highest = std::max(highest, s.y[i]);
    }
    if (list.needs_rebuild(s)) {
      list.build(s);
      if (builds_checked < 200 || k % 50 == 0) {  // each build against brute force (a sample late on)
        ASSERT_EQ(listed(list), pairs_within(s, L, 1.0 + skin)) << "build at t = " << t;
        ++builds_checked;
      }
    }
    if (k % 5 == 0) {
      ASSERT_TRUE(includes(listed(list), pairs_within(s, L, 1.0))) << "a touching pair missed at t = " << t;
    }
    most_entries = std::max(most_entries, list.neighbour().capacity());
    ASSERT_EQ(list.columns(), columns);
    ASSERT_EQ(list.row_start().size(), s.size() + 1);
  }
  EXPECT_GT(highest, 0.99e4);
  EXPECT_GT(builds_checked, 100);
  EXPECT_LE(most_entries, 10 * s.size());  // bounded by the density near the base, not by the height
}

TEST(HardCases, EngineLeapsToFiveThousandAndLands) {
  // In the engine: 6 disks resting in grooves, two side by side leaping at
  // v = 100 (to y ~ 5000; landing on the base at 100 is as hard as the base
  // takes: overlap ~ 0.4 d). The pair list is compared with brute force along
  // the way; the run stays healthy.
  std::string xs, ys, vs;
  for (int k = 0; k < 8; ++k) {
    const bool leaper = k >= 6;
    const double x = (leaper ? 12.5 + (k - 6) : 1.5 + k) * kSpacing;
    xs += (k ? "," : "") + num(x);
    ys += (k ? "," : "") + num(leaper ? 1.5 : kGrooveY + 1e-6);
    vs += (k ? "," : "") + std::string(leaper ? "100" : "0");
  }
  sim::Run run(test::scene({"scene.n=8", "scene.sin_theta=0", "initial.layout=list", "initial.x=" + xs,
                            "initial.y=" + ys, "initial.v=" + vs, "scene.t_end=205"}));
  const auto& s = run.state();
  const sim::PairList& list = *run.composition().pair_list;
  double highest = 0.0;
  bool landed[2] = {false, false};
  std::size_t most_entries = 0;
  for (std::int64_t k = 1; k <= run.scene().total_steps(); ++k) {
    run.step();
    highest = std::max({highest, s.y[6], s.y[7]});
    for (int j = 0; j < 2; ++j) landed[j] = landed[j] || (highest > 4900.0 && s.y[6 + j] < 1.0);  // touching the base
    if (k % 200 == 0) {
      ASSERT_TRUE(includes(listed(list), pairs_within(s, run.scene().L(), 1.0))) << "t = " << run.time();
      ASSERT_TRUE(finite_state(s));
    }
    most_entries = std::max(most_entries, list.neighbour().capacity());
  }
  EXPECT_GT(highest, 4900.0);
  EXPECT_TRUE(landed[0] && landed[1]);  // back down on the base
  EXPECT_LT(run.max_overlap(), 0.5);
  EXPECT_LE(most_entries, 28u);  // at most every pair of 8
}

// ---- a long run in the accelerated regime -----------------------------------

TEST(HardCases, TenMillionStepsAccelerating) {
  // fig. 2 at rho = 0.5 (n = 10): mean E grows without bound; the run goes to
  // t = 1000 (1e7 steps) or until mean E > 500 (reached near t = 977).
  sim::Run run(test::scene({"scene.rho=0.5", "scene.t_end=1000", "stop.mean_E_above=500"}));
  const auto& s = run.state();
  const double L = run.scene().L(), xf = run.scene().flux_plane();
  std::vector<double> X(s.x), before(s.x);  // unwrapped positions, as in test_periodic.cpp
  const std::vector<double> X0 = X;
  std::int64_t steps = 0;
  double mean_E = 0.0;
  for (; steps < run.scene().total_steps(); ++steps) {
    before = s.x;
    run.step();
    for (std::size_t i = 0; i < s.size(); ++i) {
      ASSERT_TRUE(s.x[i] >= 0.0 && s.x[i] < L) << "x = " << s.x[i];
      X[i] += s.x[i] - before[i] - L * std::nearbyint((s.x[i] - before[i]) / L);
    }
    if (steps % 1000 == 0) {
      ASSERT_TRUE(finite_state(s)) << "t = " << run.time();
      mean_E = sim::mean_kinetic_energy(s);
      if (mean_E > 500.0) break;
    }
  }
  std::int64_t expected = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    expected += static_cast<std::int64_t>(std::floor((X[i] - xf) / L) - std::floor((X0[i] - xf) / L));
  EXPECT_TRUE(steps >= 9000000 || mean_E > 500.0) << steps;
  EXPECT_GT(run.crossings().size(), 1000u);
  EXPECT_EQ(run.crossings().net(), expected);
  EXPECT_LT(run.max_overlap(), 0.5);
}

// ---- dt at the stability bound ----------------------------------------------

class AtTheBound : public ::testing::TestWithParam<std::string> {};

TEST_P(AtTheBound, BoundedAtAndJustBelowRefusedJustAbove) {
  // fig. 2 at rho = 1 (n = 20, uniform flow, mean E of order 1 to 10) for t = 200 at
  // the bound check_dt() enforces and 1% below it: the run completes, mean E
  // stays below 100 (the class does not change), overlaps below 0.1 d.
  sim::Scene scene = test::scene({"model.integrator=" + GetParam(), "scene.t_end=200"});
  const sim::DtCheck check = sim::check_dt(scene);
  for (double f : {1.0, 0.99}) {
    scene.dt = f * check.dt_max;
    sim::Run run(scene);
    ASSERT_NO_THROW(run.run()) << "dt = " << scene.dt;
    double highest = 0.0;
    for (double e : run.energy().mean_E) highest = std::max(highest, e);
    EXPECT_LT(highest, 100.0) << "dt = " << scene.dt;
    EXPECT_LT(run.max_overlap(), 0.1);
    EXPECT_NE(sim::check_dt(scene).verdict, sim::DtVerdict::unstable);
  }
  scene.dt = check.dt_max * (1 + 1e-9);
  EXPECT_EQ(sim::check_dt(scene).verdict, sim::DtVerdict::unstable);
}

INSTANTIATE_TEST_SUITE_P(Integrators, AtTheBound, ::testing::ValuesIn(test::registry_integrators()),
                         test::integrator_name);

TEST(HardCases, VerletBeyondItsCollisionBoundGainsEnergy) {
  // Why check_dt() takes the collision bound too: inside verlet's linear bound
  // (omega0 dt = 1.79) but beyond its collision bound (1.32), a head-on
  // collision returns faster than it came at some touch phases.
  auto verlet = sim::make_integrator("verlet");
  const sim::ContactMode pair{"free pair, normal", sim::ModeKind::normal, 2.0};
  const sim::contact::Coefficients c;
  const double w0 = pair.omega0(c);
  double worst = 0.0;
  for (int k = 0; k < 32; ++k) worst = std::max(worst, sim::collision_e_n(*verlet, pair, c, 1.6 / w0, (k + 0.5) / 32));
  EXPECT_GT(worst, 1.0);
  worst = 0.0;
  for (int k = 0; k < 32; ++k) worst = std::max(worst, sim::collision_e_n(*verlet, pair, c, 1.2 / w0, (k + 0.5) / 32));
  EXPECT_LT(worst, 1.0);
}

// ---- coincident disks -------------------------------------------------------

struct CoincidentCase {
  const char* x;
  const char* y;
  const char* message;  // empty: accepted
};
inline void PrintTo(const CoincidentCase& c, std::ostream* os) { *os << "x = " << c.x << ", y = " << c.y; }
class Coincident : public ::testing::TestWithParam<CoincidentCase> {};

TEST_P(Coincident, RefusedWithAClearMessage) {
  const auto& p = GetParam();
  const int n = 1 + static_cast<int>(std::count(p.x, p.x + std::strlen(p.x), ','));
  const auto scene = test::scene({"scene.n=" + std::to_string(n), "initial.layout=list", std::string("initial.x=") + p.x,
                                  std::string("initial.y=") + p.y});
  if (std::string(p.message).empty()) {
    EXPECT_NO_THROW(sim::Run{scene});
    return;
  }
  try {
    sim::Run run(scene);
    FAIL() << "accepted";
  } catch (const sim::InputError& e) {
    EXPECT_EQ(std::string(e.what()), p.message);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, Coincident,
    ::testing::Values(
        CoincidentCase{"5,5", "5,5", "initial.x/y: disks 1 and 2 overlap (centres closer than d); move them apart"},
        CoincidentCase{"5,5.0000001", "5,5", "initial.x/y: disks 1 and 2 overlap (centres closer than d); move them apart"},
        CoincidentCase{"5,8,5.3", "5,5,5.1", "initial.x/y: disks 1 and 3 overlap (centres closer than d); move them apart"},
        CoincidentCase{"0.2,19.9", "5,5", "initial.x/y: disks 1 and 2 overlap (centres closer than d); move them apart"},
        CoincidentCase{"5,6", "5,5", ""}));  // touching exactly is allowed

// A fault that shows only in the spin (omega, phi) must stop the run too: a
// disk in free flight never feeds its spin back into x, y, u, v.
TEST(HardCases, ANonFiniteSpinIsCaughtByTheHealthCheck) {
  for (const char* field : {"omega", "phi"}) {
    sim::Run run(test::scene({"scene.n=1", "initial.layout=list", "initial.x=5", "initial.y=5", "scene.t_end=0.2"}));
    ASSERT_TRUE(run.state().has_spin());
    (std::string(field) == "omega" ? run.raw_state().omega : run.raw_state().phi)[0] = NAN;
    try {
      run.run(nullptr, {});
      FAIL() << field << ": the run completed";
    } catch (const sim::RunFailure& e) {
      EXPECT_EQ(std::string(e.what()), "the state holds NaN or inf at t = 0.1") << field;
    }
    EXPECT_EQ(run.end(), sim::RunEnd::failed) << field;
  }
}
