// The contact law and single collisions against their analytic values.
#include <gtest/gtest.h>

#include <ostream>

#include <cmath>
#include <numbers>

#include "libsim/contact/analytic.hpp"
#include "libsim/contact/law.hpp"
#include "libsim/core/random.hpp"
#include "libsim/run/run.hpp"
#include "scenes.hpp"

using namespace granflow;
using sim::contact::Coefficients;

namespace {

// Linear spring-dashpot without clamp, contact ending when the overlap returns to 0.
struct Analytic {
  double e_n, t_c;
};
Analytic analytic(double m_eff, const Coefficients& c = {}) {
  const auto a = sim::contact::analytic_collision(c, m_eff);
  return {a.e_n, a.contact_time};
}

struct Collision {
  double e_n;
  double contact_time;
};

// Head-on free pair; the gap sets where within a step the touch-down falls.
Collision free_pair_collision(double dt, double gap) {
  auto sets = test::free_pair(gap, 1.0);
  sets.push_back("scene.dt=" + std::to_string(dt));
  sets.push_back("effects.friction=off");
  sim::Run run(test::scene(sets));
  const auto& s = run.state();
  const double v_before = s.vx[1] - s.vx[0];
  std::int64_t in_contact = 0;
  bool touched = false;
  while (true) {
    run.step();
    double dx = s.x[1] - s.x[0];
    const bool touching = std::abs(dx) < 1.0;
    if (touching) { ++in_contact; touched = true; }
    if (touched && !touching) break;
  }
  return {-(s.vx[1] - s.vx[0]) / v_before, static_cast<double>(in_contact) * dt};
}

// A moving disk dropped onto glued disk 5 from straight above.
Collision base_collision(double dt, double gap) {
  const double x5 = 5 * 1.002;
  sim::Run run(test::scene({"scene.n=1", "effects.gravity=off", "effects.friction=off", "initial.layout=list",
                            "initial.x=" + std::to_string(x5), "initial.y=" + std::to_string(1.0 + gap),
                            "initial.v=-1", "scene.dt=" + std::to_string(dt)}));
  const auto& s = run.state();
  std::int64_t in_contact = 0;
  bool touched = false;
  while (true) {
    run.step();
    const bool touching = s.y[0] < 1.0;
    if (touching) { ++in_contact; touched = true; }
    if (touched && !touching) break;
  }
  return {s.vy[0] / 1.0, static_cast<double>(in_contact) * dt};
}

// e_n averaged over touch phases: the dashpot jumps on at touch-down, so a
// single collision's e_n depends on where the touch falls within a step.
template <class F>
Collision phase_average(F collide, double dt, double speed) {
  const int phases = 8;
  Collision avg{0, 0};
  for (int k = 0; k < phases; ++k) {
    const Collision c = collide(dt, 0.01 + speed * dt * (k + 0.5) / phases);
    avg.e_n += c.e_n / phases;
    avg.contact_time += c.contact_time / phases;
  }
  return avg;
}

}  // namespace

TEST(Contact, AnOverDampedContactHasNoRestitutionAndNoEnd) {
  // gamma >= omega0: the overlap never returns to zero (the disks stick).
  Coefficients c;
  c.eta_n = 2.0 * std::sqrt(c.k_n * 0.5);  // critical for m_eff = 1/2
  const auto a = sim::contact::analytic_collision(c, 0.5);
  EXPECT_EQ(a.e_n, 0.0);
  EXPECT_TRUE(std::isinf(a.contact_time));
  c.eta_n *= 0.999;  // just under-damped: a long, nearly dead contact
  const auto b = sim::contact::analytic_collision(c, 0.5);
  const double w0 = std::sqrt(c.k_n / 0.5), w = w0 * std::sqrt(1.0 - 0.999 * 0.999);
  EXPECT_NEAR(b.contact_time, std::numbers::pi / w, 1e-12);  // 0.222, 22 times the paper's t_c
  EXPECT_NEAR(std::log(b.e_n), -0.999 * w0 * std::numbers::pi / w, 1e-9);  // e_n = 4e-31
}

TEST(ContactLaw, AnalyticValuesOfPhysicsMd) {
  EXPECT_NEAR(analytic(0.5).e_n, 0.69995, 5e-6);
  EXPECT_NEAR(analytic(0.5).t_c, 0.0100, 5e-5);
  EXPECT_NEAR(analytic(1.0).e_n, 0.77768, 1e-5);  // 0.7776747: docs/model.md rounds up
  EXPECT_NEAR(analytic(1.0).t_c, 0.0141, 5e-5);
}

TEST(ContactLaw, NormalForceSignsAndRepulsiveClamp) {
  const Coefficients c;
  // Approaching (v_n < 0) and overlapping: pushes i away from j (F_n < 0).
  EXPECT_DOUBLE_EQ(sim::contact::NormalPaper::force(c, 0.01, -1.0), -5e4 * 0.01 - 35.68);
  // Separating fast at small overlap: the paper's law pulls, the clamp does not.
  EXPECT_GT(sim::contact::NormalPaper::force(c, 1e-4, 2.0), 0.0);
  EXPECT_EQ(sim::contact::NormalRepulsive::force(c, 1e-4, 2.0), 0.0);
}

TEST(ContactLaw, TangentialRespectsCoulombCapAndCappedResetsHistory) {
  const Coefficients c;
  double u_paper = 0.0, u_capped = 0.0;
  const double F_n = -10.0, v_t = 3.0, dt = 1e-4;
  for (int k = 0; k < 2000; ++k) {  // a long slide
    const double fp = sim::contact::TangentialPaper::force(c, F_n, v_t, u_paper, dt);
    const double fc = sim::contact::TangentialCapped::force(c, F_n, v_t, u_capped, dt);
    EXPECT_LE(std::abs(fp), c.mu * std::abs(F_n) * (1 + 1e-15));
    EXPECT_LE(std::abs(fc), c.mu * std::abs(F_n) * (1 + 1e-15));
  }
  EXPECT_NEAR(u_paper, v_t * dt * 2000, 1e-12);  // as written: keeps growing
  EXPECT_NEAR(c.k_t * u_capped + c.eta_t * v_t, c.mu * std::abs(F_n), 1e-9);  // capped: |h_t| = mu |F_n|
}

// evaluate() forms v_n, v_t and h_t from r_ij . dv, r_ij x dv and 1 / |r_ij|
// (off the contact's chain); this is the law as docs/model.md writes it, with
// n and t: the two agree to round-off on random contacts, sliding and
// sticking, for each law and each sign of omega.
template <class Law>
void expect_law_as_written(double mu) {
  Coefficients c;
  c.mu = mu;
  const Law law{c, 1e-4};
  sim::Random rng(77);
  auto in = [&](double lo, double hi) { return lo + (hi - lo) * rng.uniform(); };
  int slid = 0, stuck = 0;
  for (int k = 0; k < 2000; ++k) {
    const double phi = in(0.0, 2.0 * std::numbers::pi), r_drawn = in(0.97, 0.9999);
    const double rx = r_drawn * std::cos(phi), ry = r_drawn * std::sin(phi), r = std::sqrt(rx * rx + ry * ry);
    const double dvx = in(-2.0, 2.0), dvy = in(-2.0, 2.0), omega_sum = in(-5.0, 5.0), u0 = in(-3e-2, 3e-2);
    double u = u0;
    const auto f = sim::contact::evaluate(law, rx, ry, rx * rx + ry * ry, dvx, dvy, omega_sum, u);
    // As written: n = r_ij / |r_ij|, t = (-n_y, n_x), v_t = dv . t - (d/2) omega_sum.
    const double nx = rx / r, ny = ry / r, tx = -ny, ty = nx;
    const double v_n = dvx * nx + dvy * ny;
    const double F_n = Law::normal_model::force(c, 1.0 - r, v_n);
    double fx = F_n * nx, fy = F_n * ny, F_t = 0.0, u_w = u0;
    if constexpr (Law::tangential_model::kFriction) {
      const double v_t = dvx * tx + dvy * ty - (Law::kSpin ? 0.5 * omega_sum : 0.0);
      F_t = Law::tangential_model::force(c, F_n, v_t, u_w, law.dt);
      fx += F_t * tx;
      fy += F_t * ty;
      (std::abs(F_t) < c.mu * std::abs(F_n) * (1 - 1e-9) ? stuck : slid) += 1;
    }
    // Round-off on the terms' size: F_n is a difference of k_n overlap and eta_n v_n.
    const double scale = c.k_n * (1.0 - r) + c.eta_n * std::abs(v_n) + std::abs(F_t) + 1.0;
    ASSERT_NEAR(f.F_n, F_n, 1e-12 * scale) << k;
    ASSERT_NEAR(f.F_t, F_t, 1e-12 * scale) << k;
    ASSERT_NEAR(f.fx, fx, 1e-12 * scale) << k;
    ASSERT_NEAR(f.fy, fy, 1e-12 * scale) << k;
    ASSERT_NEAR(u, u_w, 1e-15) << k;
    ASSERT_EQ(f.overlap, 1.0 - r) << k;
  }
  if constexpr (Law::tangential_model::kFriction) {
    EXPECT_GT(slid, 100);
    EXPECT_GT(stuck, 100);
  }
}

TEST(ContactLaw, EvaluateIsTheLawAsWrittenToRoundOff) {
  using namespace sim::contact;
  expect_law_as_written<Law<NormalPaper, TangentialPaper, true>>(0.5);
  expect_law_as_written<Law<NormalPaper, TangentialPaper, false>>(0.5);
  expect_law_as_written<Law<NormalRepulsive, TangentialCapped, true>>(0.05);
  expect_law_as_written<Law<NormalPaper, TangentialCapped, false>>(0.05);
  expect_law_as_written<Law<NormalPaper, TangentialNone, false>>(0.5);
}

struct RestitutionCase {
  double dt, tolerance;
};
// ctest and gtest print a case by its values, not its bytes.
inline void PrintTo(const RestitutionCase& c, std::ostream* os) { *os << "dt " << c.dt << ", tolerance " << c.tolerance; }
class Restitution : public ::testing::TestWithParam<RestitutionCase> {};

TEST_P(Restitution, FreePairHeadOn) {
  const auto [dt, tol] = GetParam();
  const Collision c = phase_average(free_pair_collision, dt, 2.0);
  EXPECT_NEAR(c.e_n / 0.69995, 1.0, tol) << "e_n = " << c.e_n;
  EXPECT_NEAR(c.contact_time / analytic(0.5).t_c, 1.0, 0.02) << "t_c = " << c.contact_time;
}

TEST_P(Restitution, DiskOnGluedDisk) {
  const auto [dt, tol] = GetParam();
  const Collision c = phase_average(base_collision, dt, 1.0);
  EXPECT_NEAR(c.e_n / 0.77768, 1.0, tol) << "e_n = " << c.e_n;
  EXPECT_NEAR(c.contact_time / analytic(1.0).t_c, 1.0, 0.02) << "t_c = " << c.contact_time;
}

INSTANTIATE_TEST_SUITE_P(Dt, Restitution, ::testing::Values(RestitutionCase{1e-4, 0.01}, RestitutionCase{1e-5, 0.001}));

TEST(Restitution, ConvergesWithDtAtFirstOrder) {
  // The dashpot jump at touch-down makes the error first order whatever the integrator.
  const double e1 = std::abs(phase_average(free_pair_collision, 2e-4, 2.0).e_n - 0.69995);
  const double e2 = std::abs(phase_average(free_pair_collision, 5e-5, 2.0).e_n - 0.69995);
  EXPECT_LT(e2, e1 / 2.0);  // dt / 4 cuts the error at least in half
}

TEST(ObliqueCollision, CoulombCapAndSpinSigns) {
  // Disk 1 moving +x strikes disk 2 below its centre line (impact parameter 0.5).
  sim::Run run(test::scene(test::free_pair(0.05, 1.0, 0.5)));
  const auto& s = run.state();
  const double p2x0 = s.vx[1], p2y0 = s.vy[1];
  double nx = 0, ny = 0;
  bool touched = false;
  for (int k = 0; k < 4000; ++k) {
    run.step();
    const double dx = s.x[1] - s.x[0], dy = s.y[1] - s.y[0];
    const double r = std::hypot(dx, dy);
    if (r < 1.0 && !touched) { nx = dx / r; ny = dy / r; touched = true; }
  }
  ASSERT_TRUE(touched);
  // Impulse on disk 2 split along the normal at touch-down and its tangent.
  const double Jx = s.vx[1] - p2x0, Jy = s.vy[1] - p2y0;
  const double J_n = Jx * nx + Jy * ny, J_t = -Jx * ny + Jy * nx;
  EXPECT_GT(J_n, 0.0);                          // disk 2 pushed away from disk 1
  EXPECT_LE(std::abs(J_t), 0.5 * J_n * 1.02);   // |J_t| <= mu J_n (normal turns slightly in contact)
  EXPECT_GT(std::abs(J_t), 0.0);
  // Friction on 1 along +t, torque (d/2) F_t on both: both spin counter-clockwise, equally.
  EXPECT_GT(s.omega[0], 0.0);
  EXPECT_GT(s.omega[1], 0.0);
  EXPECT_DOUBLE_EQ(s.omega[0], s.omega[1]);
}

// A disk right above a glued disk's centre, where the index of the glued disk
// left of it changes (the base term finds it by a product with 1/spacing):
// the same push from either side and on the centre, to round-off.
TEST(Contact, ADiskOverAGluedDisksCentreIsPushedTheSameFromEitherSide) {
  sim::Run run(test::scene({"scene.n=1", "effects.gravity=off", "effects.friction=off", "initial.layout=list",
                            "initial.x=3", "initial.y=2", "initial.v=0"}));
  const double centre = 5 * run.scene().base().spacing();
  const double overlap = 0.05, push = Coefficients{}.k_n * overlap;  // F_n n / m, straight up
  for (double x : {std::nextafter(centre, 0.0), centre, std::nextafter(centre, 10.0), centre - 1e-9, centre + 1e-9}) {
    sim::State s = run.state();
    s.x[0] = x;
    s.y[0] = 1.0 - overlap;
    s.vx[0] = s.vy[0] = 0.0;
    run.adopt(s);
    EXPECT_NEAR(run.accel().ay[0], push, 1e-12 * push) << "x - centre = " << x - centre;
    EXPECT_NEAR(run.accel().ax[0], 0.0, 1e-6 * push) << "x - centre = " << x - centre;
  }
}
