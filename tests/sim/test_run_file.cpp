// The run file: its layout (H5MD particles), provenance, and reproducibility.
#include <gtest/gtest.h>

#include "cli.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/core/version.hpp"

#include <filesystem>
#include "libsim/io/h5.hpp"
#include "libsim/io/run_file.hpp"

using namespace granflow;

namespace {
std::string run_to(const std::string& dir, const std::string& name, const std::string& sets) {
  const std::string out = dir + "/" + name + ".h5";
  const auto r = test::granflow("run -q -o " + out + " --set scene.t_end=30 --set output.snapshot_every=5 " + sets);
  EXPECT_EQ(r.code, 0) << r.output;
  return out;
}
}  // namespace

TEST(RunFile, LayoutFollowsDocsRunFileMd) {
  const std::string dir = test::temp_dir("layout");
  const std::string path = run_to(dir, "a", "--set scene.rho=0.6");
  sim::h5::Handle f = sim::h5::open_file(path);
  for (const char* p : {"h5md", "particles/all/box", "particles/all/position/step", "particles/all/position/time",
                        "particles/all/position/value", "particles/all/velocity/value",
                        "particles/all/angular_velocity/value", "observables/mean_E/value",
                        "observables/E_tracked/value", "crossings/time", "crossings/particle", "crossings/direction",
                        "final_state/x"})
    EXPECT_TRUE(sim::h5::exists(f, p)) << p;
  const auto dims = sim::h5::dims_of(f, "particles/all/position/value");
  ASSERT_EQ(dims.size(), 3u);
  EXPECT_EQ(dims[0], 7u);   // t = 0, 5, ..., 30
  EXPECT_EQ(dims[1], 12u);  // n
  EXPECT_EQ(dims[2], 2u);   // dimension
  EXPECT_EQ(sim::h5::read_attr_double(f, "scene.sin_theta"), 0.45);
  EXPECT_EQ(sim::h5::read_attr_int(f, "scene.n"), 12);
  EXPECT_EQ(sim::h5::read_attr_int(f, "format_version"), 1);
  EXPECT_FALSE(sim::h5::read_attr_string(f, "git_commit").empty());
  EXPECT_NE(sim::h5::read_attr_string(f, "units").find("d = 1"), std::string::npos);
  const sim::RunData d = sim::read_run_file(path);
  EXPECT_TRUE(d.completed);
  EXPECT_EQ(d.energy_time.size(), 31u);  // every 1 from 0 to 30
  EXPECT_EQ(d.energy_time.back(), 30.0);
  // Positions in snapshots are wrapped into [0, L).
  for (std::size_t k = 0; k < d.snapshot_time.size(); ++k) {
    const auto xy = sim::read_snapshot_positions(path, k);
    for (std::size_t i = 0; i < xy.size(); i += 2) {
      EXPECT_GE(xy[i], 0.0);
      EXPECT_LT(xy[i], d.L);
    }
  }
}

TEST(RunFile, SameSeedSameBitsAnotherSeedOthers) {
  const std::string dir = test::temp_dir("seed");
  const sim::RunData a = sim::read_run_file(run_to(dir, "a", "--set scene.seed=11"));
  const sim::RunData b = sim::read_run_file(run_to(dir, "b", "--set scene.seed=11"));
  const sim::RunData c = sim::read_run_file(run_to(dir, "c", "--set scene.seed=12"));
  EXPECT_EQ(a.mean_E, b.mean_E);
  EXPECT_EQ(a.crossing_time, b.crossing_time);
  EXPECT_EQ(a.final_x, b.final_x);
  EXPECT_EQ(a.final_omega, b.final_omega);
  EXPECT_EQ(sim::read_snapshot_positions(dir + "/a.h5", 3), sim::read_snapshot_positions(dir + "/b.h5", 3));
  EXPECT_NE(a.mean_E, c.mean_E);
  EXPECT_NE(a.final_x, c.final_x);
}

TEST(RunFile, NotARunFileGetsAClearError) {
  const std::string dir = test::temp_dir("notrun");
  std::system(("echo 'hello' > " + dir + "/text.h5").c_str());
  try {
    sim::read_run_file(dir + "/text.h5");
    FAIL();
  } catch (const sim::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not an HDF5 file, or it is truncated or unreadable"), std::string::npos)
        << e.what();
  }
  // A run file cut in half.
  const std::string path = run_to(dir, "whole", "");
  std::system(("head -c 4000 " + path + " > " + dir + "/half.h5").c_str());
  EXPECT_THROW(sim::read_run_file(dir + "/half.h5"), sim::InputError);
}

namespace {
std::string read_error(const std::string& path) {
  try {
    sim::read_run_file(path);
  } catch (const sim::InputError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(RunFile, HostileFilesGetTheirExactMessage) {
  const std::string dir = test::temp_dir("hostile");
  {  // HDF5, but not a run file
    sim::h5::Handle f = sim::h5::create_file(dir + "/other.h5");
    sim::h5::write_attr(f, "hello", std::int64_t{1});
  }
  EXPECT_EQ(read_error(dir + "/other.h5"), "'" + dir + "/other.h5': not a granflow run file (no format_version attribute)");
  {  // a run file's header with a group missing
    sim::h5::Handle f = sim::h5::create_file(dir + "/nogroup.h5");
    sim::h5::write_attr(f, "format_version", std::int64_t{1});
    sim::h5::write_attr(f, "scene_text", std::string("[scene]\n"));
    sim::h5::write_attr(f, "completed", std::int64_t{1});
    sim::h5::write_attr(f, "end", std::string("completed"));
    // Every attribute the reader checks against the scene_text, agreeing with it.
    const sim::Scene sc = sim::parse_scene_text("[scene]\n", "test");
    sim::h5::write_attr(f, "L", sc.L());
    sim::h5::write_attr(f, "scene.dt", sc.dt);
    sim::h5::write_attr(f, "scene.n", sc.n);
    sim::h5::write_attr(f, "scene.n_s", std::int64_t{sc.n_s});
    sim::h5::write_attr(f, "scene.t_end", sc.t_end);
    sim::h5::write_attr(f, "model.epsilon", sc.epsilon);
    sim::h5::write_attr(f, "output.energy_every", sc.energy_every);
    sim::h5::write_attr(f, "output.snapshot_every", sc.snapshot_every);
  }
  EXPECT_EQ(read_error(dir + "/nogroup.h5"), "'" + dir + "/nogroup.h5': missing group 'observables/mean_E'");
  // A run file from another format version.
  const std::string path = run_to(dir, "future", "");
  const auto before = std::filesystem::last_write_time(path);
  { sim::h5::Handle f = sim::h5::open_file_rw(path); sim::h5::write_attr(f, "format_version", std::int64_t{99}); }
  EXPECT_EQ(read_error(path), "'" + path + "': run-file format 99, but this granflow (" + std::string(kVersion) +
                                  ") reads format 1");
  EXPECT_NE(std::filesystem::last_write_time(path), before);  // (we changed it; the reader never does)
  const auto again = std::filesystem::last_write_time(path);
  read_error(path);
  EXPECT_EQ(std::filesystem::last_write_time(path), again);
}

// A run killed mid-flush: the writer appends steps and times before values,
// so its .partial may list a snapshot whose values never reached the file.
// The reader takes the frames that have values (this happened in a kill test).
TEST(RunFile, AStepListAheadOfTheValuesGivesTheFramesWithValues) {
  const std::string dir = test::temp_dir("ahead");
  const std::string path = run_to(dir, "ahead", "--set output.snapshot_every=0.25 --set scene.n_s=5 --set scene.n=3");
  const std::size_t frames = sim::read_run_file(path).snapshot_step.size();
  ASSERT_GT(frames, 1u);
  {
    sim::h5::Handle f = sim::h5::open_file_rw(path);
    // The last frame's values cut off: its step and time stay listed.
    sim::h5::Handle d(H5Dopen2(f, "particles/all/position/value", H5P_DEFAULT), H5Dclose);
    const hsize_t dims[3] = {frames - 1, 3, 2};
    ASSERT_GE(H5Dset_extent(d, dims), 0);
  }
  const sim::RunData d = sim::read_run_file(path);
  EXPECT_EQ(d.snapshot_step.size(), frames - 1);
  EXPECT_EQ(d.snapshot_time.size(), frames - 1);
}
