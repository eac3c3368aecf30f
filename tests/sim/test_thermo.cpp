// granflow run --thermo N: the rows printed and kept in thermo/ are the
// numbers a direct computation from the snapshot frames at those times gives.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "cli.hpp"
#include "libsim/io/h5.hpp"
#include "libsim/io/run_file.hpp"

using namespace granflow;

namespace {

std::vector<double> column(const std::string& path, const std::string& name) {
  sim::h5::Handle f = sim::h5::open_file(path);
  return sim::h5::read_doubles(f, name);
}

std::vector<std::int64_t> int_column(const std::string& path, const std::string& name) {
  sim::h5::Handle f = sim::h5::open_file(path);
  return sim::h5::read_ints(f, name);
}

std::vector<double> row(const std::string& path, const std::string& group, std::size_t k) {
  sim::h5::Handle f = sim::h5::open_file(path);
  sim::h5::Handle g = sim::h5::open_group(f, "particles/all/" + group);
  return sim::h5::read_double_rows(g, "value", k, 1);
}

}  // namespace

TEST(Thermo, RowsAreTheDirectComputationFromTheFrames) {
  const std::string dir = test::temp_dir("thermo");
  const std::string out = dir + "/t.h5";
  // Thermo and snapshots on the same cadence: row k is frame k.
  const auto r = test::granflow("run --set scene.t_end=60 --set output.snapshot_every=5 --thermo 5 -q -o " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const sim::RunData d = sim::read_run_file(out);
  const auto t = column(out, "thermo/time"), E = column(out, "thermo/mean_E"), ux = column(out, "thermo/mean_vx"),
             uy = column(out, "thermo/mean_vy"), T = column(out, "thermo/T_gran");
  const auto steps = int_column(out, "thermo/step"), contacts = int_column(out, "thermo/contacts");
  ASSERT_EQ(t.size(), 13u);  // t = 0, 5, .., 60
  ASSERT_EQ(d.snapshot_time, t);
  const double L = d.L, spacing = L / 20.0;  // n_s = 20
  std::int64_t all_contacts = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_EQ(steps[k], d.snapshot_step[k]);
    const auto pos = row(out, "position", k), vel = row(out, "velocity", k), om = row(out, "angular_velocity", k);
    const std::size_t n = om.size();
    const double disks = static_cast<double>(n);
    double e = 0, sx = 0, sy = 0;
    for (std::size_t i = 0; i < n; ++i) {
      e += 0.5 * (vel[2 * i] * vel[2 * i] + vel[2 * i + 1] * vel[2 * i + 1]) + 0.5 * 0.125 * om[i] * om[i];
      sx += vel[2 * i];
      sy += vel[2 * i + 1];
    }
    const double mx = sx / disks, my = sy / disks;
    double var = 0;
    for (std::size_t i = 0; i < n; ++i)
      var += (vel[2 * i] - mx) * (vel[2 * i] - mx) + (vel[2 * i + 1] - my) * (vel[2 * i + 1] - my);
    // Every pair by the minimum image, every disk against every glued disk.
    std::int64_t c = 0;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        double dx = pos[2 * j] - pos[2 * i];
        dx -= L * std::nearbyint(dx / L);
        const double dy = pos[2 * j + 1] - pos[2 * i + 1];
        c += dx * dx + dy * dy < 1.0;
      }
      for (int g = 0; g < 20; ++g) {
        double dx = pos[2 * i] - g * spacing;
        dx -= L * std::nearbyint(dx / L);
        c += dx * dx + pos[2 * i + 1] * pos[2 * i + 1] < 1.0;
      }
    }
    all_contacts += c;
    EXPECT_NEAR(E[k], e / disks, 1e-12 * (1 + e / disks)) << "t = " << t[k];
    EXPECT_NEAR(ux[k], mx, 1e-12 * (1 + std::fabs(mx))) << "t = " << t[k];
    EXPECT_NEAR(uy[k], my, 1e-12 * (1 + std::fabs(my))) << "t = " << t[k];
    EXPECT_NEAR(T[k], var / (2.0 * disks), 1e-12 * (1 + var)) << "t = " << t[k];
    EXPECT_EQ(contacts[k], c) << "t = " << t[k];
  }
  EXPECT_GT(all_contacts, 0);  // the check above counted something
  // mean E is the run's own: the same bits as observables/mean_E at those times.
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_EQ(E[k], d.mean_E[static_cast<std::size_t>(std::llround(t[k]))]);
  // Printed: a header and one line per row, the same numbers to 8 digits.
  std::istringstream lines(r.output);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "#          t         mean_E        mean_vx        mean_vy         T_gran  contacts  rate(tau/s)");
  for (std::size_t k = 0; k < t.size(); ++k) {
    ASSERT_TRUE(std::getline(lines, line));
    std::istringstream f(line);
    double tt, ee, vx, vy, tg;
    long long cc;
    f >> tt >> ee >> vx >> vy >> tg >> cc;
    EXPECT_EQ(tt, t[k]);
    EXPECT_NEAR(ee, E[k], 1e-7 * (1 + E[k]));
    EXPECT_NEAR(tg, T[k], 1e-7 * (1 + T[k]));
    EXPECT_EQ(cc, contacts[k]);
  }
  ASSERT_TRUE(std::getline(lines, line));
  EXPECT_EQ(line.rfind("granflow run: completed at t = 60", 0), 0u) << line;
}

TEST(Thermo, BadValuesAreRefused) {
  auto r = test::granflow("run --thermo -2 -o /tmp/x.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow run: error: --thermo -2: must be a positive time\n");
  r = test::granflow("run --resume /tmp/x.h5 --thermo 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow run: error: --thermo with --resume: the run keeps its own output.thermo_every\n");
}

// With free flights jumped (numerics.free_flight = jump) the clock stops at
// every thermo row too: the rows fall on the cadence, none is skipped.
TEST(Thermo, JumpsStopAtEveryRow) {
  const std::string dir = test::temp_dir("thermojump");
  const std::string out = dir + "/j.h5";
  const auto r = test::granflow("run --set scene.t_end=40 --set numerics.free_flight=jump --set output.energy_every=7 "
                                "--set output.snapshot_every=0 --thermo 2.5 -q -o " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto steps = int_column(out, "thermo/step");
  ASSERT_EQ(steps.size(), 17u);  // t = 0, 2.5, .., 40
  for (std::size_t k = 0; k < steps.size(); ++k) EXPECT_EQ(steps[k], static_cast<std::int64_t>(k) * 25000);
}
