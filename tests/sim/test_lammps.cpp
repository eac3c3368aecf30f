// Against an independent implementation: Debian's LAMMPS (pair_style granular,
// hooke + damping velocity, tangential linear_history with xgammat 1/3, velocity
// Verlet; datasets/lammps/README.md). Its sliding rule is our `capped`.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "libsim/run/run.hpp"
#include "scenes.hpp"

using namespace granflow;

namespace {

struct Row {
  double x1, y1, vx1, vy1, w1, x2, y2, vx2, vy2, w2;
};

std::vector<Row> read_csv(const std::string& name) {
  std::ifstream in(std::string(GRANFLOW_SOURCE_DIR) + "/datasets/lammps/" + name);
  EXPECT_TRUE(in.good()) << name;
  std::string line;
  std::getline(in, line);  // header
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    rows.push_back({v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11]});
  }
  return rows;
}

// Our engine started where LAMMPS starts (shifted into our periodic box, which is
// wide enough that the pair never meets an image), stepping alongside it.
struct Comparison {
  double max_dv = 0, max_dw = 0, max_dx = 0;
  Row last{};
};
Comparison compare(const std::vector<Row>& ref, const std::string& integrator, const std::string& tangential) {
  const Row& r0 = ref.front();
  const double sx = 10.0, sy = 5.0;
  auto list = [](double a, double b) { std::ostringstream o; o.precision(17); o << a << "," << b; return o.str(); };
  sim::Run run(test::scene({"scene.n=2", "effects.gravity=off", "effects.base=off", "initial.layout=list",
                            "initial.x=" + list(r0.x1 + sx, r0.x2 + sx), "initial.y=" + list(r0.y1 + sy, r0.y2 + sy),
                            "initial.u=" + list(r0.vx1, r0.vx2), "initial.v=" + list(r0.vy1, r0.vy2),
                            "model.integrator=" + integrator, "model.tangential=" + tangential}));
  Comparison c;
  for (std::size_t k = 1; k < ref.size(); ++k) {
    run.step();
    const auto& s = run.state();  // valid until the next step (free flight carries disks lazily)
    const Row& r = ref[k];
    c.max_dx = std::max({c.max_dx, std::abs(s.x[0] - sx - r.x1), std::abs(s.y[1] - sy - r.y2)});
    c.max_dv = std::max({c.max_dv, std::abs(s.vx[0] - r.vx1), std::abs(s.vy[0] - r.vy1), std::abs(s.vx[1] - r.vx2),
                         std::abs(s.vy[1] - r.vy2)});
    c.max_dw = std::max({c.max_dw, std::abs(s.omega[0] - r.w1), std::abs(s.omega[1] - r.w2)});
  }
  const auto& s = run.state();
  c.last = {s.x[0] - sx, s.y[0] - sy, s.vx[0], s.vy[0], s.omega[0], s.x[1] - sx, s.y[1] - sy, s.vx[1], s.vy[1], s.omega[1]};
  return c;
}

}  // namespace

TEST(Lammps, HeadOnVerletAgreesToRoundOff) {
  const auto ref = read_csv("head_on.csv");
  ASSERT_EQ(ref.size(), 1001u);
  const Comparison c = compare(ref, "verlet", "capped");
  // Same law, same integrator, same touch phase: only the summation order differs.
  EXPECT_LT(c.max_dv, 1e-9);
  EXPECT_LT(c.max_dx, 1e-12);
  const double e_lammps = (ref.back().vx2 - ref.back().vx1) / 2.0;  // closing speed 2 before
  const double e_ours = (c.last.vx2 - c.last.vx1) / 2.0;
  EXPECT_NEAR(e_ours, e_lammps, 1e-9);
  // Both against the analytic 0.69995 at this touch phase: within 0.3%.
  EXPECT_NEAR(e_lammps / 0.69995, 1.0, 3e-3);
  const Comparison g = compare(ref, "gear3", "paper");
  const double e_gear3 = (g.last.vx2 - g.last.vx1) / 2.0;
  EXPECT_NEAR(e_gear3 / 0.69995, 1.0, 3e-3);
  RecordProperty("e_n_lammps", std::to_string(e_lammps));
  RecordProperty("e_n_gear3", std::to_string(e_gear3));
  std::printf("head-on e_n: LAMMPS %.6f, granflow verlet %.6f, granflow gear3 %.6f, analytic 0.69995\n", e_lammps,
              e_ours, e_gear3);
}

TEST(Lammps, ObliqueVerletCappedAgreesWithinTheLeverArmDifference) {
  // LAMMPS takes the torque's lever arm as R - overlap/2, we take d/2 (the
  // paper's): with overlaps below 6e-3 that is a difference below 0.3%.
  const auto ref = read_csv("oblique.csv");
  const Comparison c = compare(ref, "verlet", "capped");
  const double w = std::abs(ref.back().w1);
  EXPECT_GT(w, 0.1);
  EXPECT_LT(c.max_dw, 3e-3 * w) << "spin difference " << c.max_dw;  // measured 1.1e-3 w
  EXPECT_LT(c.max_dv, 1e-3) << "velocity difference " << c.max_dv;  // measured 1.8e-4
  // Same signs of the spins as LAMMPS (counter-clockwise positive in both).
  EXPECT_GT(c.last.w1 * ref.back().w1, 0.0);
  EXPECT_GT(c.last.w2 * ref.back().w2, 0.0);
  std::printf("oblique: max |dv| %.3g, max |d omega| %.3g (omega %.6f LAMMPS, %.6f granflow)\n", c.max_dv, c.max_dw,
              ref.back().w1, c.last.w1);
}
