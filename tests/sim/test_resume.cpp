// Nothing lost: a run killed at any instant resumes to the bits of an
// uninterrupted one; a finished run is left alone.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "cli.hpp"
#include "same_datasets.hpp"
#include "libsim/io/h5.hpp"
#include "libsim/io/run_file.hpp"

using namespace granflow;
namespace fs = std::filesystem;

namespace {

// About 3.5 s of work on a quiet machine with jumps (the default),
// checkpointed every 20 time units: a kill 1 s after the start lands mid-run
// with room to spare on a faster machine or engine (at t_end = 800 stepped
// the run took 1.0 s, and at 2000 with jumps 0.5 s: the late kill raced its end).
const std::string kScene =
    "--set scene.rho=1.0 --set scene.t_end=10000 --set output.checkpoint_every=20 --set output.snapshot_every=7 "
    "--set output.track=1,5 -q";

void expect_same_run(const std::string& a, const std::string& b) {
  const sim::RunData x = sim::read_run_file(a), y = sim::read_run_file(b);
  EXPECT_TRUE(y.completed);
  EXPECT_EQ(x.energy_step, y.energy_step);
  EXPECT_EQ(x.mean_E, y.mean_E);
  EXPECT_EQ(x.E_tracked, y.E_tracked);
  EXPECT_EQ(x.crossing_time, y.crossing_time);
  EXPECT_EQ(x.crossing_particle, y.crossing_particle);
  EXPECT_EQ(x.crossing_direction, y.crossing_direction);
  EXPECT_EQ(x.snapshot_step, y.snapshot_step);
  EXPECT_EQ(x.final_x, y.final_x);
  EXPECT_EQ(x.final_vy, y.final_vy);
  EXPECT_EQ(x.final_omega, y.final_omega);
  ASSERT_EQ(x.snapshot_time.size(), y.snapshot_time.size());
  for (std::size_t k : {std::size_t{0}, x.snapshot_time.size() / 2, x.snapshot_time.size() - 1})
    EXPECT_EQ(sim::read_snapshot_positions(a, k), sim::read_snapshot_positions(b, k)) << "frame " << k;
}

std::string reference(const std::string& dir) {
  const std::string out = dir + "/whole.h5";
  const auto r = test::granflow("run " + kScene + " -o " + out);
  EXPECT_EQ(r.code, 0) << r.output;
  return out;
}

// A stepped run's file as an engine before numerics.free_flight wrote it: no
// free_flight line in its scene_text, no typed attribute. False if the file
// did not name `step`.
bool name_no_mode(const std::string& path) {
  sim::h5::Handle h = sim::h5::open_file_rw(path);
  std::string text = sim::h5::read_attr_string(h, "scene_text");
  const std::string line = "free_flight = step\n";
  const std::size_t at = text.find(line);
  if (at == std::string::npos) return false;
  text.erase(at, line.size());
  sim::h5::write_attr(h, "scene_text", text);
  if (sim::h5::has_attr(h, "numerics.free_flight")) H5Adelete(h, "numerics.free_flight");
  return true;
}

}  // namespace

class KilledRun : public ::testing::TestWithParam<const char*> {};

TEST_P(KilledRun, ResumesToTheSameBits) {
  const std::string dir = test::temp_dir("kill");
  const std::string whole = reference(dir);
  const std::string out = dir + "/killed.h5";
  // SIGKILL the given wall time after the run file appeared: wherever the run then is.
  const auto killed = test::granflow_shell("bash -c '" + std::string(GRANFLOW_BIN) + " run " + kScene + " -o " + out +
                                           " & pid=$!; for k in $(seq 2000); do [ -e " + out +
                                           ".partial ] && break; sleep 0.01; done; sleep " + GetParam() +
                                           "; kill -9 $pid; wait $pid'");
  EXPECT_EQ(killed.code, 137) << "the run was not killed: " << killed.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::exists(out + ".partial"));
  // What was flushed is readable while nothing holds it.
  EXPECT_NO_THROW(sim::read_run_file(out + ".partial"));
  const auto resumed = test::granflow("run --resume " + out + " -q");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  expect_same_run(whole, out);
  EXPECT_FALSE(fs::exists(out + ".partial"));
  EXPECT_FALSE(fs::exists(out + ".ckpt"));
}

INSTANTIATE_TEST_SUITE_P(Early, KilledRun, ::testing::Values("0.1"));
INSTANTIATE_TEST_SUITE_P(Mid, KilledRun, ::testing::Values("0.5"));
INSTANTIATE_TEST_SUITE_P(Late, KilledRun, ::testing::Values("1.0"));

TEST(KilledRun, MidCheckpointWriteLeavesThePreviousCheckpointWhole) {
  const std::string dir = test::temp_dir("killckpt");
  const std::string whole = reference(dir);
  const std::string out = dir + "/killed.h5";
  // Fault injection: SIGKILL half-way through writing the 5th checkpoint.
  const auto killed =
      test::granflow_shell("GRANFLOW_FAULT_KILL_IN_CHECKPOINT=5 " + std::string(GRANFLOW_BIN) + " run " + kScene + " -o " + out);
  EXPECT_EQ(killed.code, 137) << killed.output;
  EXPECT_TRUE(fs::exists(out + ".ckpt.tmp"));  // the torn one
  sim::h5::Handle ckpt = sim::h5::open_file(out + ".ckpt");
  EXPECT_EQ(sim::h5::read_attr_int(ckpt, "step"), 4 * 200000);  // the 4th, whole
  ckpt.reset();
  const auto resumed = test::granflow("run --resume " + out + " -q");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  expect_same_run(whole, out);
}

// A run file and checkpoint written before numerics.free_flight existed
// name no mode: their run was stepped, and is resumed stepped, to the bits
// of a whole stepped run (read as the default, jumps, it would look for the
// schedule's arrays a stepped checkpoint does not hold).
TEST(Resume, ACheckpointNamingNoModeResumesStepped) {
  const std::string dir = test::temp_dir("nomode");
  const std::string scene =
      "--set scene.rho=1.0 --set scene.t_end=60 --set output.checkpoint_every=10 --set output.snapshot_every=7 "
      "--set numerics.free_flight=step -q";
  const std::string whole = dir + "/whole.h5", out = dir + "/old.h5";
  ASSERT_EQ(test::granflow("run " + scene + " -o " + whole).code, 0);
  const auto killed = test::granflow_shell("GRANFLOW_FAULT_KILL_IN_CHECKPOINT=3 " + std::string(GRANFLOW_BIN) + " run " +
                                           scene + " -o " + out);
  ASSERT_EQ(killed.code, 137) << killed.output;
  for (const std::string& f : {out + ".partial", out + ".ckpt"}) ASSERT_TRUE(name_no_mode(f)) << f;
  const auto resumed = test::granflow("run --resume " + out + " -q");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  expect_same_run(whole, out);
}

TEST(Resume, AFinishedRunSaysSoAndIsLeftAlone) {
  const std::string dir = test::temp_dir("finished");
  const std::string whole = reference(dir);
  struct stat before {};
  ::stat(whole.c_str(), &before);
  const auto r = test::granflow("run --resume " + whole);
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("is finished (completed at t = 10000); nothing to resume (to extend it: --set scene.t_end=T)"),
            std::string::npos)
      << r.output;
  struct stat after {};
  ::stat(whole.c_str(), &after);
  EXPECT_EQ(before.st_mtim.tv_nsec, after.st_mtim.tv_nsec);
  EXPECT_EQ(before.st_size, after.st_size);
}

TEST(Resume, NothingToResumeIsAnError) {
  const auto r = test::granflow("run --resume /tmp/granflow-no-such-run.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("nothing to resume: neither '/tmp/granflow-no-such-run.h5' nor"), std::string::npos)
      << r.output;
  const auto s = test::granflow("run datasets/x.ini --resume /tmp/a.h5");
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.output.find("--resume continues the run's own scene"), std::string::npos) << s.output;
}

// Runs that continue: a finished run extended to a later t_end ends with the
// bits of one run straight there, every dataset of the file (an end off the
// energy and snapshot cadences, whose extra end sample must go).
const std::string kExtendScene =
    "--set scene.rho=1.0 --set output.snapshot_every=7 --set output.track=1,5 --set output.energy_every=2 "
    "--set output.thermo_every=3 -q";

TEST(Extend, AFinishedRunExtendedGivesTheBitsOfOneLongRun) {
  const std::string dir = test::temp_dir("extend");
  ASSERT_EQ(test::granflow("run " + kExtendScene + " --set scene.t_end=300 -o " + dir + "/long.h5").code, 0);
  ASSERT_EQ(test::granflow("run " + kExtendScene + " --set scene.t_end=151.3 -o " + dir + "/ext.h5").code, 0);
  const auto e = test::granflow("run --resume " + dir + "/ext.h5 --set scene.t_end=300");
  ASSERT_EQ(e.code, 0) << e.output;
  EXPECT_NE(e.output.find("granflow run: extending '" + dir + "/ext.h5' from t = 151.3 to t = 300 into '" + dir +
                          "/ext.h5'"),
            std::string::npos)
      << e.output;
  EXPECT_EQ(test::differing_datasets(dir + "/long.h5", dir + "/ext.h5"), std::vector<std::string>{});
  EXPECT_EQ(test::dataset_bytes(dir + "/ext.h5").at("thermo/step").size(), 8u * 101);  // t = 0, 3, .., 300
  EXPECT_FALSE(fs::exists(dir + "/ext.h5.partial"));
  EXPECT_FALSE(fs::exists(dir + "/ext.h5.ckpt"));
  // Twice, into another file: the extended run stays as it was.
  ASSERT_EQ(test::granflow("run " + kExtendScene + " --set scene.t_end=100 -o " + dir + "/a.h5").code, 0);
  ASSERT_EQ(test::granflow("run --resume " + dir + "/a.h5 --set scene.t_end=200 -q -o " + dir + "/b.h5").code, 0);
  EXPECT_EQ(sim::read_run_file(dir + "/a.h5").energy_time.back(), 100.0);
  ASSERT_EQ(test::granflow("run --resume " + dir + "/b.h5 --set scene.t_end=300 -q").code, 0);
  EXPECT_EQ(test::differing_datasets(dir + "/long.h5", dir + "/b.h5"), std::vector<std::string>{});
}

// A finished run from an engine before numerics.free_flight names no mode:
// extended, it goes on stepped, as it was made.
TEST(Extend, AFinishedRunNamingNoModeGoesOnStepped) {
  const std::string dir = test::temp_dir("extendold");
  const std::string stepped = kExtendScene + " --set numerics.free_flight=step";
  ASSERT_EQ(test::granflow("run " + stepped + " --set scene.t_end=200 -o " + dir + "/long.h5").code, 0);
  const std::string old = dir + "/old.h5";
  ASSERT_EQ(test::granflow("run " + stepped + " --set scene.t_end=100 -o " + old).code, 0);
  ASSERT_TRUE(name_no_mode(old));
  const auto e = test::granflow("run --resume " + old + " --set scene.t_end=200 -q");
  ASSERT_EQ(e.code, 0) << e.output;
  EXPECT_EQ(test::differing_datasets(dir + "/long.h5", old), std::vector<std::string>{});
}

TEST(Extend, RefusesWhatCannotBeExtended) {
  const std::string dir = test::temp_dir("extendno");
  const std::string run = dir + "/r.h5";
  ASSERT_EQ(test::granflow("run --set scene.t_end=10 -q -o " + run).code, 0);
  auto r = test::granflow("run --resume " + run + " --set scene.t_end=5");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow run: error: scene.t_end = 5 is not after the run's own t_end = 10: nothing to extend\n");
  r = test::granflow("run --resume " + run + " --set scene.sin_theta=0.3");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow run: error: --set scene.sin_theta=0.3: extending a finished run changes only "
                      "scene.t_end (a run with other keys is another run: start it with [initial] from = " +
                          run + ")\n");
  ASSERT_EQ(test::granflow("run --set scene.t_end=10 -q -o " + dir + "/other.h5").code, 0);
  r = test::granflow("run --resume " + run + " --set scene.t_end=20 -o " + dir + "/other.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow run: error: '" + dir +
                          "/other.h5' exists; granflow never overwrites a result unless asked (--force)\n");
  const auto bad = test::granflow("run --set scene.dt=0.02 --set scene.t_end=50 -q --allow-unstable-dt -o " + dir + "/bad.h5");
  ASSERT_EQ(bad.code, 1) << bad.output;
  r = test::granflow("run --resume " + dir + "/bad.h5 --set scene.t_end=60");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output.rfind("granflow run: error: '" + dir + "/bad.h5' is a failed run (", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("): it cannot be continued\n"), std::string::npos) << r.output;
  // Stopped on its own [stop] condition: a longer run stops there too.
  ASSERT_EQ(test::granflow("run --set scene.t_end=100 --set stop.mean_E_above=1 -q -o " + dir + "/stop.h5").code, 0);
  r = test::granflow("run --resume " + dir + "/stop.h5 --set scene.t_end=200");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow run: error: '" + dir +
                          "/stop.h5' stopped: mean E above stop.mean_E_above: a longer run stops there too; nothing "
                          "to extend\n");
  // A file without the engine state (as format 1.1 wrote them).
  fs::copy_file(run, dir + "/old.h5");
  {
    sim::h5::Handle f = sim::h5::open_file_rw(dir + "/old.h5");
    ASSERT_GE(H5Ldelete(f, "final_state/engine", H5P_DEFAULT), 0);
  }
  r = test::granflow("run --resume " + dir + "/old.h5 --set scene.t_end=20");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow run: error: '" + dir +
                          "/old.h5' holds no final_state/engine (written by a granflow before run-file format 1.2, or "
                          "not finished): it cannot be continued\n");
  // Being run (or killed): resume that first.
  std::ofstream(run + ".partial") << "";
  r = test::granflow("run --resume " + run + " --set scene.t_end=20");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow run: error: '" + run + ".partial' exists: '" + run +
                          "' is being run or was killed; resume it first (granflow run --resume " + run + ", no --set)\n");
}

// SIGTERM (and SIGINT) write a checkpoint before the run ends, with no
// periodic checkpoint configured: the stopped run resumes to the same bits.
TEST(Signal, SigtermCheckpointsAndTheRunResumesToTheSameBits) {
  const std::string dir = test::temp_dir("sigterm");
  const std::string scene =
      "--set scene.rho=1.0 --set scene.t_end=10000 --set output.snapshot_every=7 --set output.checkpoint_wall=0 "
      "--set output.thermo_every=5 -q";  // about 2.5 s with jumps: the signal, 0.6 s in, is seen up to 0.5 s later
  ASSERT_EQ(test::granflow("run " + scene + " -o " + dir + "/whole.h5").code, 0);
  const std::string out = dir + "/stopped.h5";
  const auto stopped = test::granflow_shell("bash -c '" + std::string(GRANFLOW_BIN) + " run " + scene + " -o " + out +
                                            " & pid=$!; for k in $(seq 2000); do [ -e " + out +
                                            ".partial ] && break; sleep 0.01; done; sleep 0.6; kill -TERM $pid; wait $pid'");
  ASSERT_EQ(stopped.code, 143) << stopped.output;
  EXPECT_NE(stopped.output.find("granflow run: stopped by SIGTERM at t = "), std::string::npos) << stopped.output;
  EXPECT_NE(stopped.output.find("; checkpoint written; continue with: granflow run --resume " + out + "\n"),
            std::string::npos)
      << stopped.output;
  ASSERT_TRUE(fs::exists(out + ".ckpt"));
  {
    sim::h5::Handle ckpt = sim::h5::open_file(out + ".ckpt");
    const std::int64_t step = sim::h5::read_attr_int(ckpt, "step");
    EXPECT_GT(step, 0);
    EXPECT_LT(step, 100000000);
    EXPECT_EQ(step % 4096, 0);  // where the run looks at the clock
  }
  // Read while stopped, it is marked incomplete.
  const auto e = test::granflow("energy " + out + ".partial --at 0");
  EXPECT_EQ(e.code, 3) << e.output;
  EXPECT_NE(e.output.find("granflow energy: note: '" + out + ".partial' is incomplete (still running, or killed)\n"),
            std::string::npos)
      << e.output;
  EXPECT_NE(e.output.find("    status      INCOMPLETE\n"), std::string::npos) << e.output;
  const auto resumed = test::granflow("run --resume " + out + " -q");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_EQ(test::differing_datasets(dir + "/whole.h5", out), std::vector<std::string>{});
}

// [initial] from = RUN.h5: a new scene starts from a run's final state, at
// another angle, or another length (density) with x scaled.
TEST(InitialFrom, ANewSceneStartsFromARunsFinalState) {
  const std::string dir = test::temp_dir("from");
  const std::string a = dir + "/a.h5";
  // Stepped: the overlap named below is of this run's final state.
  ASSERT_EQ(test::granflow("run --set scene.rho=0.5 --set scene.t_end=30 --set numerics.free_flight=step -q -o " + a).code, 0);
  const sim::RunData src = sim::read_run_file(a);
  ASSERT_EQ(src.n, 10);
  auto frame0 = [](const std::string& path, const char* group) {
    sim::h5::Handle f = sim::h5::open_file(path);
    sim::h5::Handle g = sim::h5::open_group(f, std::string("particles/all/") + group);
    return sim::h5::read_double_rows(g, "value", 0, 1);
  };
  // Another angle: the same disks, the same velocities and spins at t = 0.
  const std::string b = dir + "/b.h5";
  const auto rb = test::granflow("run --set initial.from=" + a + " --set scene.n=10 --set scene.sin_theta=0.3 "
                                 "--set scene.t_end=1 -q -o " + b);
  ASSERT_EQ(rb.code, 0) << rb.output;
  const auto pos = frame0(b, "position"), vel = frame0(b, "velocity"), omega = frame0(b, "angular_velocity");
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(pos[2 * i], src.final_x[i]);
    EXPECT_EQ(pos[2 * i + 1], src.final_y[i]);
    EXPECT_EQ(vel[2 * i], src.final_vx[i]);
    EXPECT_EQ(vel[2 * i + 1], src.final_vy[i]);
    EXPECT_EQ(omega[i], src.final_omega[i]);
  }
  EXPECT_EQ(sim::read_run_file(b).scene.at("initial.from"), a);
  // Twice the length (rho 0.25): x scaled by L / L_run, the rest kept. From
  // a run's state early in the fall, every disk above the base: a disk that
  // rests on the base lands elsewhere on its bumps when x is scaled, and may
  // overlap a glued disk (which is refused, as below for disks).
  const std::string early = dir + "/early.h5", c = dir + "/c.h5";
  ASSERT_EQ(test::granflow("run --set scene.rho=0.5 --set scene.t_end=0.2 -q -o " + early).code, 0);
  const sim::RunData src_early = sim::read_run_file(early);
  ASSERT_EQ(test::granflow("run --set initial.from=" + early + " --set scene.n=10 --set scene.n_s=40 --set scene.t_end=1 -q -o " + c).code, 0);
  const double scale = sim::read_run_file(c).L / src_early.L;
  EXPECT_EQ(scale, 2.0);
  const auto pos_c = frame0(c, "position");
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(pos_c[2 * i], src_early.final_x[i] * scale);
    EXPECT_EQ(pos_c[2 * i + 1], src_early.final_y[i]);
  }
  // What cannot start from it, each with its reason.
  auto r = test::granflow("run --set initial.from=" + a + " --set scene.t_end=1 -q -o " + dir + "/x.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow run: error: initial.from = " + a +
                          ": the run has n = 10 disks, this scene n = 20 (give scene.n = 10)\n");
  r = test::granflow("run --set initial.from=" + a + " --set scene.n=10 --set scene.n_s=10 --set scene.t_end=1 -q -o " +
                     dir + "/x.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow run: error: initial.from = " + a +
                          ": with x scaled by L / L_run = 0.5, disks 5 and 9 overlap by 0.2108 d (more than 0.01 d); "
                          "start from a more dilute run or keep its n_s\n");
  r = test::granflow("run --set initial.from=" + dir + "/none.h5 --set scene.t_end=1 -q -o " + dir + "/x.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(dir + "/none.h5' does not exist"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/x.h5"));
}

// The same with free-flight jumps (numerics.free_flight = jump): the engine
// state at the end carries the free-flight schedule too, or the bits differ.
TEST(Extend, WithFreeFlightJumpsToo) {
  const std::string dir = test::temp_dir("extendjump");
  const std::string scene = kExtendScene + " --set numerics.free_flight=jump --set scene.rho=0.3";
  ASSERT_EQ(test::granflow("run " + scene + " --set scene.t_end=300 -o " + dir + "/long.h5").code, 0);
  ASSERT_EQ(test::granflow("run " + scene + " --set scene.t_end=151.3 -o " + dir + "/ext.h5").code, 0);
  const auto e = test::granflow("run --resume " + dir + "/ext.h5 --set scene.t_end=300 -q");
  ASSERT_EQ(e.code, 0) << e.output;
  EXPECT_EQ(test::differing_datasets(dir + "/long.h5", dir + "/ext.h5"), std::vector<std::string>{});
}
