// LAMMPS dumps in: the parser (libsim/io/lammps_dump.hpp) refuses every
// malformed dump with the file and line, and `granflow analyze` reads a dump
// as it reads a run file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>

#include "cli.hpp"
#include "libanalysis/report/read_dump.hpp"
#include "libanalysis/report/read_run.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/io/lammps_dump.hpp"

using namespace granflow;

namespace {

const std::string kTwoFrames =
    "ITEM: TIME\n0.5\nITEM: TIMESTEP\n5000\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp ff pp\n0 20.04\n-0.5 4\n"
    "-0.5 0.5\nITEM: ATOMS id type x y vx vy\n2 1 3.5 1.25 -1e-3 +2\n1 2 0 0 0 0\n"
    "ITEM: TIME\n0.6\nITEM: TIMESTEP\n6000\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp ff pp\n0 20.04\n-0.5 4\n"
    "-0.5 0.5\nITEM: ATOMS id type x y vx vy\r\n2 1 3.6 1.5 0.25 2\r\n1 2 0 0 0 0\r\n";

std::string error_of(const std::string& bytes) {
  try {
    sim::parse_lammps_dump(bytes, "d.dump");
  } catch (const sim::InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(LammpsDump, ReadsFramesAsWritten) {
  const auto frames = sim::parse_lammps_dump(kTwoFrames, "d.dump");
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].timestep, 5000);
  ASSERT_TRUE(frames[1].time.has_value());
  EXPECT_EQ(*frames[1].time, 0.6);
  EXPECT_EQ(frames[0].boundary[0], "pp");
  EXPECT_EQ(frames[0].boundary[1], "ff");
  EXPECT_EQ(frames[0].hi[0], 20.04);
  EXPECT_EQ(frames[0].lo[1], -0.5);
  EXPECT_EQ(frames[0].columns, (std::vector<std::string>{"id", "type", "x", "y", "vx", "vy"}));
  EXPECT_EQ(frames[0].atoms, 2u);
  EXPECT_EQ(frames[0].at(0, frames[0].column("vx")), -1e-3);
  EXPECT_EQ(frames[0].at(0, frames[0].column("vy")), 2.0);
  EXPECT_EQ(frames[1].at(0, frames[1].column("y")), 1.5);  // CRLF line ends
  EXPECT_EQ(frames[0].column("omegaz"), -1);
}

TEST(LammpsDump, MalformedDumpsAreRefusedWithFileAndLine) {
  const std::string head = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n";
  const std::string box = "ITEM: BOX BOUNDS pp ff pp\n0 10\n0 5\n-0.5 0.5\n";
  const std::map<std::string, std::string> cases{
      {"", "'d.dump' line 1: empty file (not a LAMMPS dump)"},
      {"hello\n", "'d.dump' line 1: expected 'ITEM: TIMESTEP', found 'hello' (not a LAMMPS text dump?)"},
      {head + "1000000000\n" + box, "'d.dump' line 4: declares 1000000000 atoms, but only 44 bytes follow"},
      {head + "99999999999999999999\n", "'d.dump' line 4: the number of atoms '99999999999999999999' is not a whole number"},
      {head + "-3\n", "'d.dump' line 4: the number of atoms '-3' is not a whole number"},
      {head + "3\n" + box + "ITEM: ATOMS id x y z vx vy vz q fx fy fz\n1 2 3\n",
       "'d.dump' line 4: declares 3 atoms of 11 columns, but only 6 bytes follow"},
      {head + "1\n" + box + "ITEM: ATOMS id x y\n1 2.5\n", "'d.dump' line 10: atom line with 2 values, but ITEM: ATOMS names 3 columns"},
      {head + "1\n" + box + "ITEM: ATOMS id x y\n1 2 nan\n", "'d.dump' line 10: column 'y': 'nan' is not a finite number"},
      {head + "1\n" + box + "ITEM: ATOMS id x y\n1 2 0x1p3\n", "'d.dump' line 10: column 'y': '0x1p3' is not a finite number"},
      {head + "1\n" + box + "ITEM: ATOMS id x x\n1 2 3\n", "'d.dump' line 9: column 'x' appears twice"},
      {head + "1\n" + box + "ITEM: ATOMS\n1\n", "'d.dump' line 9: ITEM: ATOMS names no columns"},
      {head + "1\nITEM: BOX BOUNDS xy xz yz pp ff pp\n0 1 0\n0 1 0\n0 1 0\n",
       "'d.dump' line 5: a triclinic box (xy xz yz): only orthogonal boxes are read"},
      {head + "1\nITEM: BOX BOUNDS pp ff pp\n10 0\n", "'d.dump' line 6: box bounds '10 0': lo above hi"},
      {head + "1\nITEM: BOX BOUNDS pp ff pp\n0 1\n", "'d.dump' line 7: the file ends where a box bound line was expected"},
      {head + "0\n" + box + "ITEM: ATOMS id\n" + head + "0\n", "'d.dump' line 11: timestep 0 does not follow 0"},
      {head + "0\n" + box + "ITEM: ATOM id\n", "'d.dump' line 9: expected 'ITEM: ATOMS', found 'ITEM: ATOM id'"},
      {std::string("ITEM: TIMESTEP\n0\0\n", 18), "'d.dump' line 2: a NUL byte (not a text dump)"},
      {"ITEM: TIME\nsoon\n", "'d.dump' line 2: the time 'soon' is not a finite number"},
  };
  for (const auto& [bytes, message] : cases) {
    const std::string got = error_of(bytes);
    EXPECT_EQ(got.substr(0, message.size()), message) << "input:\n" << bytes;
  }
}

// granflow's own run, exported as a LAMMPS dump and analysed as another code's
// run, gives granflow's own mean E and net crossings.
TEST(AnalyzeDump, AGranflowRunAsADumpGivesItsOwnEnergyAndCrossings) {
  const std::string dir = test::temp_dir("dump-own");
  const std::string run = dir + "/a.h5", dump = dir + "/a.dump";
  auto r = test::granflow("run -q -o " + run + " --set scene.rho=0.6 --set scene.t_end=40 --set output.snapshot_every=1 "
                          "--set output.energy_every=1");
  ASSERT_EQ(r.code, 0) << r.output;
  r = test::granflow("export " + run + " --format lammps-dump -o " + dump);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto own = analysis::report::read_run(run);
  analysis::report::DumpReading how;
  how.base_type = 2;
  how.dt = 1e-4;
  const auto in = analysis::report::read_lammps_run(dump, how);
  EXPECT_EQ(in.n, own.n);
  EXPECT_EQ(in.n_s, 20);
  EXPECT_EQ(in.L, own.L);
  ASSERT_EQ(in.energy_time.size(), 41u);
  ASSERT_EQ(own.energy_time.size(), 41u);
  for (std::size_t k = 0; k < in.energy_time.size(); ++k) {
    EXPECT_DOUBLE_EQ(in.energy_time[k], own.energy_time[k]);
    EXPECT_NEAR(in.mean_E[k], own.mean_E[k], 1e-13 * std::max(1.0, own.mean_E[k])) << "t = " << own.energy_time[k];
  }
  EXPECT_EQ(in.snapshot_positions(17), own.snapshot_positions(17));
  std::map<int, int> net_own, net_dump;
  for (std::size_t c = 0; c < own.crossing_time.size(); ++c) net_own[own.crossing_particle[c]] += own.crossing_direction[c];
  for (std::size_t c = 0; c < in.crossing_time.size(); ++c) net_dump[in.crossing_particle[c]] += in.crossing_direction[c];
  EXPECT_EQ(net_dump, net_own);
  EXPECT_GT(own.crossing_time.size(), 20u);
  // Between frames 1 apart the crossings are nearly all seen, at nearly their times.
  EXPECT_GE(in.crossing_time.size() + 2, own.crossing_time.size());
}

TEST(AnalyzeDump, TheCommandNamesTheBadFileAndLine) {
  const std::string dir = test::temp_dir("dump-bad");
  std::ofstream(dir + "/bad.dump") << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n5000000\n";
  auto r = test::granflow("analyze " + dir + "/bad.dump --dt 0.001");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("'" + dir + "/bad.dump' line 4: declares 5000000 atoms, but only 0 bytes follow"),
            std::string::npos)
      << r.output;
  std::string no_time = kTwoFrames;
  for (const char* item : {"ITEM: TIME\n0.5\n", "ITEM: TIME\n0.6\n"}) no_time.erase(no_time.find(item), std::string(item).size());
  std::ofstream(dir + "/notime.dump") << no_time;
  r = test::granflow("analyze " + dir + "/notime.dump");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("has no ITEM: TIME: give the time per timestep with --dt"), std::string::npos) << r.output;
}
