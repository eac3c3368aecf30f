// dt safety: the stability bound of each integrator on the linearised contact,
// checked against direct simulation, and what `granflow run` says about dt.
#include <gtest/gtest.h>

#include <ostream>

#include <cmath>
#include <complex>
#include <filesystem>
#include <memory>
#include <numbers>

#include "cli.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/contact/normal.hpp"
#include "libsim/contact/tangential.hpp"
#include "libsim/core/format.hpp"
#include "libsim/integrate/gear6.hpp"
#include "libsim/integrate/stability.hpp"
#include "libsim/run/run.hpp"
#include "integrators.hpp"
#include "scenes.hpp"

using namespace granflow;
using sim::ContactMode;
using sim::ModeKind;

namespace {

const ContactMode kPairNormal{"free pair, normal", ModeKind::normal, 2.0};
const ContactMode kBaseNormal{"disk on glued disk, normal", ModeKind::normal, 1.0};
const ContactMode kPairTangential{"free pair, tangential", ModeKind::tangential, 6.0};
const ContactMode kBaseTangential{"disk on glued disk, tangential", ModeKind::tangential, 3.0};

double omega0_dt_max(const std::string& integrator, const ContactMode& mode, const sim::contact::Coefficients& c = {}) {
  return sim::stability_bound(integrator, mode, c) * mode.omega0(c);
}

// The oscillator of `mode` stepped `steps` times by the integrator with the
// law's own force functions, from q = 1e-3 at rest; returns the size of the
// state (|q| or |u_t| for a tangential mode, plus |v| / omega0) at the end.
double direct_oscillation(const std::string& integrator, const ContactMode& mode, double dt, int steps) {
  const sim::contact::Coefficients c;
  auto integ = sim::make_integrator(integrator);
  const bool tangential = mode.kind == ModeKind::tangential;
  double q = tangential ? 0.0 : 1e-3, v = tangential ? 0.3 : 0.0, a = 0.0, u_t = 0.0;
  auto force = [&] {
    if (tangential) {
      double u = u_t;  // the start-up evaluation does not advance the history (as the engine)
      a = -mode.inv_mass * sim::contact::TangentialPaper::force(c, -1e300, v, u, 0.0);
    } else {
      a = -mode.inv_mass * sim::contact::NormalPaper::force(c, -q, v);
    }
  };
  const sim::Channel ch{&q, &v, &a};
  integ->bind(std::span(&ch, 1), 1);
  force();
  integ->start();
  for (int k = 0; k < steps; ++k) {
    integ->predict(dt);
    if (tangential) a = -mode.inv_mass * sim::contact::TangentialPaper::force(c, -1e300, v, u_t, dt);
    else a = -mode.inv_mass * sim::contact::NormalPaper::force(c, -q, v);
    integ->correct(dt);
  }
  return (tangential ? std::abs(u_t) : std::abs(q)) + std::abs(v) / mode.omega0(c);
}

}  // namespace

TEST(Stability, UndampedBoundsAreTheKnownOnes) {
  sim::contact::Coefficients undamped;
  undamped.eta_n = 0.0;
  EXPECT_NEAR(omega0_dt_max("verlet", kPairNormal, undamped), 2.0, 1e-9);  // leapfrog: omega dt < 2
  // gear3 on x'' = -omega^2 x: sqrt(2) (to the bisection's round-off).
  EXPECT_NEAR(omega0_dt_max("gear3", kPairNormal, undamped), std::numbers::sqrt2, 1e-9);
}

struct BoundCase {
  const char* integrator;
  double pair_normal, base_normal, pair_tangential, base_tangential;  // omega0 dt_max
};
// ctest and gtest print a case by its values, not its bytes.
inline void PrintTo(const BoundCase& c, std::ostream* os) { *os << c.integrator; }
class Bounds : public ::testing::TestWithParam<BoundCase> {};

// The paper's parameters (Table 1): zeta = gamma / omega0 = 0.113 (pair), 0.080 (base),
// the same in the tangential modes because k_t / k_n = eta_t / eta_n = 1/3 and
// the spin makes the tangential mass 1/6 (pair) and 1/3 (base) of the normal one's inverse.
TEST_P(Bounds, Omega0DtMaxForThePaperParameters) {
  const auto& b = GetParam();
  EXPECT_NEAR(omega0_dt_max(b.integrator, kPairNormal), b.pair_normal, 1e-5);
  EXPECT_NEAR(omega0_dt_max(b.integrator, kBaseNormal), b.base_normal, 1e-5);
  EXPECT_NEAR(omega0_dt_max(b.integrator, kPairTangential), b.pair_tangential, 1e-5);
  EXPECT_NEAR(omega0_dt_max(b.integrator, kBaseTangential), b.base_tangential, 1e-5);
  const sim::contact::Coefficients c;
  EXPECT_DOUBLE_EQ(kPairTangential.omega0(c), kPairNormal.omega0(c));
  EXPECT_DOUBLE_EQ(kPairTangential.gamma(c), kPairNormal.gamma(c));
}

INSTANTIATE_TEST_SUITE_P(Table, Bounds,
                         ::testing::Values(BoundCase{"gear3", 1.059774, 1.151616, 0.842905, 0.897018},
                                           BoundCase{"gear6", 0.471610, 0.545838, 0.388833, 0.433848},
                                           BoundCase{"verlet", 1.787030, 1.846789, 1.787030, 1.846789}));

TEST(Stability, Gear6C0ChoiceIsCheckedNotTrusted) {
  // Both c0 values on the damped oscillator x'' = -x - 0.2 x' with exact starting
  // derivatives: global error at t = 20, order from halving dt.
  auto error = [](double c0, double dt) {
    const double w = 1.0, g = 0.1, wd = std::sqrt(w * w - g * g);
    auto exact = [&](int k, double t) {  // x = e^{-gt}(cos wd t + (g/wd) sin wd t), derivatives by complex powers
      const std::complex<double> l(-g, wd), A = 0.5 * std::complex<double>(1.0, -g / wd);
      return 2.0 * std::real(A * std::pow(l, k) * std::exp(l * t));
    };
    sim::Gear6 integ(c0);
    double q = exact(0, 0), v = exact(1, 0), a = exact(2, 0);
    const sim::Channel ch{&q, &v, &a};
    integ.bind(std::span(&ch, 1), 1);
    integ.start();
    const auto own = integ.own_arrays();
    for (std::size_t k = 0; k < own.size(); ++k) (*own[k].second)[0] = exact(2 + static_cast<int>(k), 0.0);
    const long n = std::lround(20.0 / dt);
    for (long s = 0; s < n; ++s) {
      integ.predict(dt);
      a = -w * w * q - 2 * g * v;
      integ.correct(dt);
    }
    return std::abs(q - exact(0, static_cast<double>(n) * dt));
  };
  for (double c0 : {sim::Gear6::kC0Velocity, sim::Gear6::kC0Position}) {
    const double order = std::log2(error(c0, 0.02) / error(c0, 0.01));
    EXPECT_NEAR(order, 5.0, 0.1) << "c0 = " << c0;
  }
  // Same accuracy (error constants within 10%): the choice of 3/16 costs nothing here.
  EXPECT_NEAR(error(sim::Gear6::kC0Velocity, 0.01) / error(sim::Gear6::kC0Position, 0.01), 1.0, 0.1);
}

struct DirectCase {
  const char* integrator;
  const ContactMode* mode;
};
inline void PrintTo(const DirectCase& c, std::ostream* os) { *os << c.integrator << ", " << c.mode->name; }
class DirectOscillation : public ::testing::TestWithParam<DirectCase> {};

TEST_P(DirectOscillation, BoundedJustBelowTheBoundAndGrowingJustAbove) {
  const auto [integrator, mode] = GetParam();
  const double dt_max = sim::stability_bound(integrator, *mode, {});
  const double start = direct_oscillation(integrator, *mode, dt_max, 0);
  const double below = direct_oscillation(integrator, *mode, 0.99 * dt_max, 4000);
  const double above = direct_oscillation(integrator, *mode, 1.01 * dt_max, 4000);
  EXPECT_LT(below, start) << "0.99 dt_max";
  EXPECT_GT(above, 1e3 * start) << "1.01 dt_max";
}

INSTANTIATE_TEST_SUITE_P(IntegratorsAndModes, DirectOscillation,
                         ::testing::Values(DirectCase{"gear3", &kPairNormal}, DirectCase{"gear3", &kPairTangential},
                                           DirectCase{"gear6", &kPairNormal}, DirectCase{"gear6", &kPairTangential},
                                           DirectCase{"verlet", &kPairNormal},
                                           DirectCase{"verlet", &kPairTangential}));

class EngineOscillation : public ::testing::TestWithParam<std::string> {};

namespace {
std::string exact(double x) { return sim::format_number(x); }

// A disk resting on top of glued disk 5 (sin theta = 0) in the engine, pressed
// 1e-9 beyond its equilibrium overlap m g / k_n = 2e-5 (normal mode), or given
// a spin of 1e-8 (tangential mode, sticking). Below the bound the oscillation
// decays; above it grows, until the predicted state (where the force is
// evaluated) leaves the contact, which caps it near the equilibrium overlap.
// The disk may start to roll off the top (an inverted pendulum, growth rate
// 0.8 per unit time), which keeps the contact point at rest, so the
// tangential mode is watched through the sliding speed v_t of that point.
double disk_on_top(const std::string& integrator, bool tangential, double dt) {
  const double x5 = 5 * 1.002, eq = 1.0 / 5e4;
  std::vector<std::string> sets{"scene.n=1", "scene.sin_theta=0", "initial.layout=list", "initial.x=" + exact(x5),
                                "model.integrator=" + integrator, "scene.dt=" + exact(dt)};
  if (tangential) {
    sets.push_back("initial.y=" + exact(1.0 - eq));
    sets.push_back("initial.omega=1e-8");
  } else {
    sets.push_back("initial.y=" + exact(1.0 - eq - 1e-9));
    sets.push_back("effects.friction=off");
  }
  sim::Run run(test::scene(sets), sim::DtPolicy::allow);  // beyond the bound on purpose
  const auto& s = run.state();
  // At most t = 6, before rolling off the top matters (e^{0.8 t} = 120).
  const int steps = std::min(2000, static_cast<int>(6.0 / dt));
  double deviation = 0.0;  // largest |overlap - equilibrium| or |v_t| over the last quarter
  for (int k = 0; k < steps; ++k) {
    run.step();
    if (4 * k < 3 * steps) continue;
    if (tangential) {
      const double rx = x5 - s.x[0], ry = -s.y[0], r = std::hypot(rx, ry);
      const double v_t = (-s.vx[0]) * (-ry / r) + (-s.vy[0]) * (rx / r) - 0.5 * s.omega[0];  // docs/model.md
      deviation = std::max(deviation, std::abs(v_t));
    } else {
      deviation = std::max(deviation, std::abs(1.0 - s.y[0] - eq));
    }
  }
  return deviation;
}
}  // namespace

TEST_P(EngineOscillation, OverlapOfADiskOnAGluedDisk) {
  const double dt_max = sim::stability_bound(GetParam(), kBaseNormal, {});
  EXPECT_LT(disk_on_top(GetParam(), false, 0.99 * dt_max), 1e-9);  // started at 1e-9
  EXPECT_GT(disk_on_top(GetParam(), false, 1.01 * dt_max), 1e-7);
}

TEST_P(EngineOscillation, TangentialSpringOfADiskOnAGluedDisk) {
  const double dt_max = sim::stability_bound(GetParam(), kBaseTangential, {});
  EXPECT_LT(disk_on_top(GetParam(), true, 0.99 * dt_max), 5e-9);  // v_t = -(d/2) omega = -5e-9 at the start
  EXPECT_GT(disk_on_top(GetParam(), true, 1.01 * dt_max), 5e-6);
}

INSTANTIATE_TEST_SUITE_P(Integrators, EngineOscillation, ::testing::ValuesIn(test::registry_integrators()),
                         test::integrator_name);

TEST(DtCheck, VerdictsAndExactMessages) {
  auto check = [](std::vector<std::string> sets) { return sim::check_dt(test::scene(std::move(sets))); };
  const sim::DtCheck fine = check({});
  EXPECT_EQ(fine.verdict, sim::DtVerdict::ok);
  EXPECT_NEAR(fine.t_c, 0.0099985, 1e-7);  // pi / sqrt(omega0^2 - gamma^2) of a free pair
  EXPECT_EQ(fine.stiffest, "free pair");
  EXPECT_EQ(fine.limiting_mode, "free pair, tangential");

  const sim::DtCheck coarse = check({"scene.dt=1e-3"});
  EXPECT_EQ(coarse.verdict, sim::DtVerdict::coarse);
  EXPECT_EQ(coarse.warning(),
            "scene.dt = 0.001 is above t_c/20 = 0.0004999 (t_c = 0.009998, the contact time of a free pair): a "
            "collision spans fewer than 20 steps");

  const sim::DtCheck bad = check({"scene.dt=0.005"});
  EXPECT_EQ(bad.verdict, sim::DtVerdict::unstable);
  EXPECT_EQ(bad.refusal(),
            "scene.dt = 0.005 exceeds the stability bound dt_max = 0.002665 of integrator gear3 (free pair, "
            "tangential mode, omega0 dt_max = 0.8429); lower scene.dt or pass --allow-unstable-dt to run anyway");

  // One disk: only the base, m_eff = 1; without friction only the normal mode.
  const sim::DtCheck single = check({"scene.n=1", "effects.friction=off", "scene.dt=0.004", "model.integrator=verlet"});
  EXPECT_EQ(single.stiffest, "disk on glued disk");
  EXPECT_NEAR(single.t_c, 0.0140946, 1e-7);  // docs/model.md: 0.01410
  EXPECT_EQ(single.verdict, sim::DtVerdict::coarse);  // 0.004 < 0.00462, verlet's collision bound on the base
  EXPECT_TRUE(single.limit_is_collision);
  EXPECT_NEAR(single.omega0_dt_max, 1.0325, 1e-3);     // (its linear bound there: 1.8468)
}

TEST(DtCheck, VerletIsLimitedByItsCollisionBound) {
  // Verlet's linear bound is omega0 dt = 1.79, but beyond 1.32 a head-on pair can
  // leave faster than it came (tests/sim/test_hard_cases.cpp shows a flow run
  // gaining energy there): check_dt() enforces the smaller.
  const sim::DtCheck v = sim::check_dt(test::scene({"model.integrator=verlet", "scene.dt=0.005"}));
  EXPECT_TRUE(v.limit_is_collision);
  EXPECT_NEAR(v.omega0_dt_max, 1.3154, 1e-3);
  EXPECT_NEAR(v.dt_linear * kPairNormal.omega0({}), 1.787030, 1e-5);
  EXPECT_EQ(v.verdict, sim::DtVerdict::unstable);
  EXPECT_EQ(v.refusal(),
            "scene.dt = 0.005 exceeds the stability bound dt_max = 0.00416 of integrator verlet (free pair, normal "
            "mode, omega0 dt_max = 1.315: beyond it a collision gains energy at some touch phase); lower scene.dt or "
            "pass --allow-unstable-dt to run anyway");
  // An elastic law has no collision bound (e_n ~ 1 at any dt): the linear one, 2 for leapfrog.
  const sim::DtCheck elastic = sim::check_dt(test::scene({"model.integrator=verlet", "model.eta_n=0", "model.eta_t=0"}));
  EXPECT_FALSE(elastic.limit_is_collision);
  EXPECT_NEAR(elastic.omega0_dt_max, 2.0, 1e-6);
}

TEST(DtCheck, ExactlyAtTheBoundIsAccepted) {
  sim::Scene s = test::scene({});
  s.dt = sim::check_dt(s).dt_max;
  EXPECT_NE(sim::check_dt(s).verdict, sim::DtVerdict::unstable);
  s.dt = std::nextafter(s.dt, 1.0) * (1.0 + 1e-12);
  EXPECT_EQ(sim::check_dt(s).verdict, sim::DtVerdict::unstable);
}

TEST(DtCheck, GranflowRunWarnsRefusesAndForces) {
  const std::string dir = test::temp_dir("dtcheck");
  const auto warned = test::granflow("run --set scene.dt=1e-3 --set scene.t_end=0.1 -q -o " + dir + "/w.h5");
  EXPECT_EQ(warned.code, 0) << warned.output;
  EXPECT_NE(warned.output.find("granflow run: warning: scene.dt = 0.001 is above t_c/20 = 0.0004999 (t_c = 0.009998"),
            std::string::npos)
      << warned.output;

  const auto refused = test::granflow("run --set scene.dt=0.005 --set scene.t_end=0.1 -q -o " + dir + "/r.h5");
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.output.find("granflow run: error: scene.dt = 0.005 exceeds the stability bound dt_max = 0.002665 "
                                "of integrator gear3 (free pair, tangential mode, omega0 dt_max = 0.8429); lower "
                                "scene.dt or pass --allow-unstable-dt to run anyway"),
            std::string::npos)
      << refused.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/r.h5"));

  // --force only overwrites: it does not let an unstable dt through.
  const auto only_forced = test::granflow("run --set scene.dt=0.005 --set scene.t_end=0.1 -q --force -o " + dir + "/r.h5");
  EXPECT_EQ(only_forced.code, 2) << only_forced.output;
  EXPECT_NE(only_forced.output.find("lower scene.dt or pass --allow-unstable-dt to run anyway"), std::string::npos)
      << only_forced.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/r.h5"));

  const auto forced =
      test::granflow("run --set scene.dt=0.005 --set scene.t_end=0.1 -q --allow-unstable-dt -o " + dir + "/r.h5");
  EXPECT_NE(forced.output.find("it also exceeds the stability bound 0.002665 of gear3: running anyway (--allow-unstable-dt)"),
            std::string::npos)
      << forced.output;
  EXPECT_NE(forced.code, 2) << forced.output;
}

// The bound is checked where a run is composed, so studies and library users
// get the refusal that `granflow run` gives, with the same message.
TEST(DtCheck, ComposingARunBeyondTheBoundIsRefused) {
  const sim::Scene scene = test::scene({"scene.dt=0.01"});
  const sim::DtCheck check = sim::check_dt(scene);
  ASSERT_EQ(check.verdict, sim::DtVerdict::unstable);
  try {
    sim::Run run(scene);
    FAIL() << "composed";
  } catch (const sim::InputError& e) {
    EXPECT_EQ(std::string(e.what()), check.refusal());
  }
  sim::Run forced(scene, sim::DtPolicy::allow);  // asked for explicitly: composed
  EXPECT_EQ(forced.scene().dt, 0.01);
}
