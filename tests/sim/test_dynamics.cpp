// Laws of motion the engine must keep: free flight, momentum, energy, rest in a groove.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "libsim/core/random.hpp"
#include "libsim/integrate/integrator.hpp"
#include "libsim/observe/energy.hpp"
#include "libsim/run/run.hpp"
#include "integrators.hpp"
#include "scenes.hpp"

using namespace granflow;

namespace {

// n disks on a grid in a periodic box with no gravity and no base, random velocities.
std::vector<std::string> gas(int n, const std::string& integrator, bool elastic) {
  sim::Random rng(7);
  std::string xs, ys, us, vs;
  for (int i = 0; i < n; ++i) {
    const double x = 1.5 * (i % 20), y = 1.5 * (i / 20);
    for (auto [str, val] : {std::pair{&xs, x}, {&ys, y}, {&us, 2 * rng.uniform() - 1}, {&vs, 2 * rng.uniform() - 1}}) {
      if (i) *str += ",";
      *str += std::to_string(val);
    }
  }
  std::vector<std::string> sets{"scene.n_s=30", "scene.n=" + std::to_string(n), "effects.gravity=off", "effects.base=off",
                                "initial.layout=list", "initial.x=" + xs, "initial.y=" + ys, "initial.u=" + us,
                                "initial.v=" + vs, "model.integrator=" + integrator};
  if (elastic) {
    sets.push_back("model.eta_n=0");
    sets.push_back("model.eta_t=0");
    sets.push_back("effects.friction=off");
  }
  return sets;
}

double total_energy(const sim::Run& run) {
  // Kinetic plus the normal springs' potential k_n overlap^2 / 2 of every touching pair.
  const auto& s = run.state();
  double e = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) e += sim::kinetic_energy(s, i);
  const double L = run.scene().L();
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      double dx = s.x[j] - s.x[i];
      dx -= L * std::nearbyint(dx / L);
      const double r = std::hypot(dx, s.y[j] - s.y[i]);
      if (r < 1.0) e += 0.5 * run.scene().coefficients.k_n * (1.0 - r) * (1.0 - r);
    }
  return e;
}

}  // namespace

TEST(FreeFlight, Gear3GivesTheParabolaToRoundOff) {
  sim::Run run(test::scene({"scene.n=1", "effects.base=off", "scene.sin_theta=0.3", "initial.layout=list",
                            "initial.x=1", "initial.y=100", "initial.u=0.7", "initial.v=2.5"}));
  const std::int64_t steps = 100000;  // t = 10
  double x_unwrapped = run.state().x[0];
  for (std::int64_t k = 0; k < steps; ++k) {
    const double before = run.state().x[0];
    run.step();
    double d = run.state().x[0] - before;
    if (d < -10) d += run.scene().L();
    x_unwrapped += d;
  }
  const double t = run.time(), gx = 0.3, gy = -std::sqrt(1 - 0.09);
  EXPECT_EQ(t, steps * 1e-4);  // time is step * dt, no running sum
  // Round-off of N sums of doubles of size ~|value|: about N eps |value| at worst.
  auto bound = [&](double value) { return static_cast<double>(steps) * 2.2e-16 * std::max(1.0, std::abs(value)); };
  const double y = 100 + 2.5 * t + 0.5 * gy * t * t, x = 1 + 0.7 * t + 0.5 * gx * t * t;
  EXPECT_NEAR(run.state().y[0], y, bound(100));
  EXPECT_NEAR(x_unwrapped, x, bound(x) + bound(run.scene().L()));
  EXPECT_NEAR(run.state().vy[0], 2.5 + gy * t, bound(2.5 + gy * t));
  EXPECT_NEAR(run.state().vx[0], 0.7 + gx * t, bound(0.7 + gx * t));
  // And the trajectory is not merely close: it is exactly the parabola's Taylor step, so no drift in energy
  // beyond round-off either.
}

class Conservation : public ::testing::TestWithParam<std::string> {};

TEST_P(Conservation, MomentumToRoundOffOver1e5Steps) {
  sim::Run run(test::scene(gas(100, GetParam(), false)));
  auto momentum = [&] {
    double px = 0, py = 0, scale = 0;
    for (std::size_t i = 0; i < run.state().size(); ++i) {
      px += run.state().vx[i];
      py += run.state().vy[i];
      scale += std::hypot(run.state().vx[i], run.state().vy[i]);
    }
    return std::array{px, py, scale};
  };
  const auto p0 = momentum();
  run.advance(100000);
  const auto p1 = momentum();
  EXPECT_GT(run.composition().pairs->stats().contacts, 1000);  // the disks did collide
  EXPECT_LE(std::abs(p1[0] - p0[0]), 1e-12 * p0[2]);
  EXPECT_LE(std::abs(p1[1] - p0[1]), 1e-12 * p0[2]);
}

TEST_P(Conservation, ElasticEnergyDriftIsBounded) {
  // eta_n = eta_t = 0 (and no friction, whose Coulomb sliding dissipates by design).
  sim::Run run(test::scene(gas(100, GetParam(), true)));
  const double e0 = total_energy(run);
  double worst = 0.0;
  for (int block = 0; block < 10; ++block) {
    run.advance(10000);
    worst = std::max(worst, std::abs(total_energy(run) - e0) / e0);
  }
  EXPECT_GT(run.composition().pairs->stats().contacts, 1000);
  // Stated bound: 1e-3 relative over t = 10 at dt = 1e-4 (about 100 collisions per disk).
  EXPECT_LT(worst, 1e-3) << GetParam() << " drift " << worst;
  RecordProperty("relative_energy_drift", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(Integrators, Conservation, ::testing::ValuesIn(test::registry_integrators()),
                         test::integrator_name);

// The index loops step only the listed disks, with the all-disk loops'
// arithmetic: the same bits on those disks, whether a disk's channels are
// stepped channel by channel or disk by disk, and the others untouched.
class ListedDisks : public ::testing::TestWithParam<std::string> {};

TEST_P(ListedDisks, StepTheSameBitsAsTheAllDiskLoopsAndLeaveTheOthers) {
  constexpr std::size_t n = 13;
  for (const std::size_t channels : {std::size_t{2}, std::size_t{3}}) {
    sim::Random rng(11);
    std::vector<std::vector<double>> init(3 * channels, std::vector<double>(n));
    for (auto& v : init)
      for (double& x : v) x = 2.0 * rng.uniform() - 1.0;
    std::vector<double> kick(n);
    for (double& x : kick) x = 2.0 * rng.uniform() - 1.0;
    struct Arrays {
      std::vector<std::vector<double>> d;
      std::unique_ptr<sim::Integrator> integrator;
    } all{init, sim::make_integrator(GetParam())}, listed{init, sim::make_integrator(GetParam())};
    for (Arrays* a : {&all, &listed}) {
      std::vector<sim::Channel> ch;
      for (std::size_t c = 0; c < channels; ++c)
        ch.push_back({a->d[3 * c].data(), a->d[3 * c + 1].data(), a->d[3 * c + 2].data()});
      a->integrator->bind(ch, n);
      a->integrator->start();
    }
    const std::vector<std::uint32_t> list{1, 4, 5, 9, 12};
    const double dt = 1e-3;
    for (int step = 0; step < 3; ++step) {
      all.integrator->predict(dt);
      listed.integrator->predict(dt, sim::DiskRange::of(list));
      for (Arrays* a : {&all, &listed})  // new accelerations: the forces of a made-up law
        for (std::size_t c = 0; c < channels; ++c)
          for (std::size_t i = 0; i < n; ++i)
            a->d[3 * c + 2][i] = kick[i] * (1.0 + a->d[3 * c][i]) - 0.1 * a->d[3 * c + 1][i];
      all.integrator->correct(dt);
      listed.integrator->correct(dt, sim::DiskRange::of(list));
    }
    for (std::size_t c = 0; c < channels; ++c)
      for (std::size_t i = 0; i < n; ++i) {
        const bool on_list = std::find(list.begin(), list.end(), i) != list.end();
        for (std::size_t k = 0; k < 2; ++k) {  // q and v
          const double want = on_list ? all.d[3 * c + k][i] : init[3 * c + k][i];
          EXPECT_EQ(listed.d[3 * c + k][i], want) << GetParam() << ": " << channels << " channels, channel " << c
                                                   << (k ? " v" : " q") << " of disk " << i;
        }
      }
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, ListedDisks, ::testing::ValuesIn(test::registry_integrators()),
                         test::integrator_name);

// An integrator's fused pass (a step's corrector, x put back into [0, L),
// the next step's predictor) is the three passes it stands for, to the bit,
// with disks leaving the box at either end; and its corrected x is the one
// the separate passes leave.
namespace {
void expect_fused_pass_is_the_three_passes(const std::string& name) {
  constexpr std::size_t n = 29;  // vector loops and their tails
  const double L = 20.04, dt = 1e-3;
  for (const std::size_t channels : {std::size_t{2}, std::size_t{3}}) {
    sim::Random rng(5);
    std::vector<std::vector<double>> init(3 * channels, std::vector<double>(n));
    for (auto& v : init)
      for (double& x : v) x = 2.0 * rng.uniform() - 1.0;
    for (std::size_t i = 0; i < n; ++i)  // x: a third near 0, a third near L, a third inside
      init[0][i] = i % 3 == 0 ? 1e-4 * rng.uniform() : i % 3 == 1 ? L - 1e-4 * rng.uniform() : L * rng.uniform();
    for (std::size_t i = 0; i < n; ++i) init[1][i] = 50.0 * (2.0 * rng.uniform() - 1.0);  // vx: out of the box in a step
    struct Arrays {
      std::vector<std::vector<double>> d;
      std::unique_ptr<sim::Integrator> integrator;
    } apart{init, sim::make_integrator(name)}, fused{init, sim::make_integrator(name)};
    for (Arrays* a : {&apart, &fused}) {
      std::vector<sim::Channel> ch;
      for (std::size_t c = 0; c < channels; ++c)
        ch.push_back({a->d[3 * c].data(), a->d[3 * c + 1].data(), a->d[3 * c + 2].data()});
      a->integrator->bind(ch, n);
      a->integrator->start();
      a->integrator->predict(dt);
    }
    auto forces = [&](Arrays& a) {  // a made-up law of the predicted state
      for (std::size_t c = 0; c < channels; ++c)
        for (std::size_t i = 0; i < n; ++i) a.d[3 * c + 2][i] = std::sin(a.d[3 * c][i]) - 0.1 * a.d[3 * c + 1][i];
    };
    std::vector<double> x_corrected(n);
    int wrapped = 0;
    for (int step = 0; step < 4; ++step) {
      forces(apart);
      forces(fused);
      apart.integrator->correct(dt);
      for (double& x : apart.d[0]) {
        wrapped += x < 0.0 || x >= L;
        x = sim::into_box(x, L);
      }
      const std::vector<double> apart_x = apart.d[0];
      apart.integrator->predict(dt);
      fused.integrator->correct_wrap_predict(dt, L, x_corrected.data());
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(x_corrected[i], apart_x[i]) << name << ": corrected x of disk " << i << ", step " << step;
        for (std::size_t c = 0; c < channels; ++c)
          for (std::size_t k = 0; k < 3; ++k)
            EXPECT_EQ(fused.d[3 * c + k][i], apart.d[3 * c + k][i])
                << name << ": " << channels << " channels, channel " << c << " array " << k << " of disk " << i;
      }
    }
    EXPECT_GE(wrapped, 8) << "the disks should leave the box at both ends";
  }
}

}  // namespace

// (gear3, gear6 and Verlet have the pass; an integrator without it keeps
// fuses_steps() false and is stepped by the separate passes.)
TEST(FusedSteps, CorrectWrapPredictIsTheThreePassesToTheBit) {
  ASSERT_TRUE(sim::make_integrator("gear3")->fuses_steps());
  for (const std::string& name : test::registry_integrators())
    if (sim::make_integrator(name)->fuses_steps()) expect_fused_pass_is_the_three_passes(name);
}

// Never trust a declared order: each integrator's global error on a smooth
// problem (the oscillator x'' = -x - 2 g x', started from its exact
// derivatives, error at t = 20) falls as dt^p. Undamped (a force of the
// position only) p is at least the nominal order of every integrator (gear3:
// 4.0, one more). Damped, gear3 and gear6 keep theirs and velocity
// Verlet is first order: its dashpot sees the half-step velocity (as LAMMPS
// does), which lags the velocity by O(dt) (docs/accuracy.md).
double order_on_oscillator(const std::string& name, double g) {
  auto error = [&](double dt) {
    const double w = 1.0, wd = std::sqrt(w * w - g * g);
    auto exact = [&](int k, double t) {  // x = e^{-gt}(cos wd t + (g/wd) sin wd t); d^k/dt^k by powers of the root
      const std::complex<double> l(-g, wd), A = 0.5 * std::complex<double>(1.0, -g / wd);
      return 2.0 * std::real(A * std::pow(l, k) * std::exp(l * t));
    };
    auto it = sim::make_integrator(name);
    double q = exact(0, 0), v = exact(1, 0), a = exact(2, 0);
    const sim::Channel ch{&q, &v, &a};
    it->bind(std::span(&ch, 1), 1);
    it->start();
    const auto own = it->own_arrays();  // derivatives 2, 3, ... of the one channel
    for (std::size_t k = 0; k < own.size(); ++k) (*own[k].second)[0] = exact(2 + static_cast<int>(k), 0.0);
    const long n = std::lround(20.0 / dt);
    for (long s = 0; s < n; ++s) {
      it->predict(dt);
      a = -w * w * q - 2 * g * v;
      it->correct(dt);
    }
    return std::abs(q - exact(0, static_cast<double>(n) * dt));
  };
  return std::log2(error(0.02) / error(0.01));
}

class NominalOrder : public ::testing::TestWithParam<std::string> {};

TEST_P(NominalOrder, GlobalErrorFallsAtTheDeclaredOrder) {
  const int nominal = sim::make_integrator(GetParam())->nominal_order();
  const double undamped = order_on_oscillator(GetParam(), 0.0), damped = order_on_oscillator(GetParam(), 0.1);
  RecordProperty("observed_order_undamped", std::to_string(undamped));
  RecordProperty("observed_order_damped", std::to_string(damped));
  EXPECT_GE(undamped, nominal - 0.25) << GetParam();  // gear3 does better here: 4.0
  EXPECT_NEAR(damped, GetParam() == "verlet" ? 1.0 : nominal, 0.25) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Integrators, NominalOrder, ::testing::ValuesIn(test::registry_integrators()),
                         test::integrator_name);

class Groove : public ::testing::TestWithParam<double> {};

TEST_P(Groove, ADiskRestingInAGrooveStaysThere) {
  // Between glued disks 5 and 6; stable while gravity points between the two
  // contact normals (about 30 degrees either side), i.e. for sin theta < ~0.5.
  const double s = 1.002, x = 5.5 * s, y = std::sqrt(1.0 - 0.25 * s * s) + 1e-6;
  sim::Run run(test::scene({"scene.n=1", "scene.sin_theta=" + std::to_string(GetParam()), "initial.layout=list",
                            "initial.x=" + std::to_string(x), "initial.y=" + std::to_string(y)}));
  run.advance(100000);  // t = 10
  EXPECT_NEAR(run.state().x[0], x, 1e-3);
  EXPECT_LT(std::hypot(run.state().vx[0], run.state().vy[0]), 1e-6);
  EXPECT_LT(run.state().y[0], y + 1e-3);
}

INSTANTIATE_TEST_SUITE_P(SinTheta, Groove, ::testing::Values(0.0, 0.3));
