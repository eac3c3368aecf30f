// What viewers need from a run file (format 1.1: angle, image counts, radii,
// base disks, units) and `granflow export`'s promises (no overwrite without
// --force, atomic, same bits). The exports read by other programs are the
// export.reader.* tests (check_reader.sh).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "cli.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/io/frames.hpp"
#include "libsim/io/h5.hpp"
#include "libsim/io/run_file.hpp"

using namespace granflow;
namespace fs = std::filesystem;

namespace {

std::string run_to(const std::string& dir, const std::string& name, const std::string& sets) {
  const std::string out = dir + "/" + name + ".h5";
  const auto r = test::granflow("run -q -o " + out + " --set scene.rho=0.6 --set scene.t_end=30 " + sets);
  EXPECT_EQ(r.code, 0) << r.output;
  return out;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string unit_of(hid_t f, const std::string& dataset) {
  sim::h5::Handle d(H5Dopen2(f, dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) return "(no dataset " + dataset + ")";
  return sim::h5::read_attr_string(d, "unit");
}

}  // namespace

TEST(RunFileViewerData, UnitsRadiiAndTheBaseAreStored) {
  const std::string dir = test::temp_dir("viewer-layout");
  const std::string path = run_to(dir, "a", "--set output.snapshot_every=5 --set scene.n_s=25");
  sim::h5::Handle f = sim::h5::open_file(path);
  EXPECT_EQ(sim::h5::read_attr_int(f, "format_version"), 1);  // readers of format 1 still read it
  EXPECT_EQ(sim::h5::read_attr_int(f, "format_minor"), 2);
  EXPECT_EQ(unit_of(f, "particles/all/position/value"), "d");
  EXPECT_EQ(unit_of(f, "particles/all/position/time"), "tau");
  EXPECT_EQ(unit_of(f, "particles/all/velocity/value"), "d tau-1");
  EXPECT_EQ(unit_of(f, "particles/all/angle/value"), "rad");
  EXPECT_EQ(unit_of(f, "particles/all/angular_velocity/value"), "rad tau-1");
  EXPECT_EQ(unit_of(f, "observables/mean_E/value"), "m d+2 tau-2");
  EXPECT_EQ(unit_of(f, "crossings/time"), "tau");
  EXPECT_EQ(unit_of(f, "final_state/omega"), "rad tau-1");
  EXPECT_EQ(unit_of(f, "particles/base/position"), "d");
  const auto base = sim::h5::read_doubles(f, "particles/base/position");
  ASSERT_EQ(base.size(), 50u);  // n_s = 25 disks, (x, y)
  const double spacing = 1.002;  // (1 + 2 epsilon) d
  for (int k = 0; k < 25; ++k) {
    EXPECT_DOUBLE_EQ(base[2 * k], k * spacing);
    EXPECT_EQ(base[2 * k + 1], 0.0);
  }
  EXPECT_EQ(sim::h5::read_doubles(f, "particles/all/radius"), std::vector<double>(15, 0.5));  // rho 0.6 of L = 25.05
  EXPECT_EQ(sim::h5::dims_of(f, "particles/all/image/value"), (std::vector<hsize_t>{7, 15, 2}));
  EXPECT_EQ(sim::h5::dims_of(f, "particles/all/angle/value"), (std::vector<hsize_t>{7, 15}));
  // The reader of format 1.0 still reads it.
  EXPECT_NO_THROW(sim::read_run_file(path));
}

TEST(RunFileViewerData, NoSpinNoAngleNoBaseNoBaseGroup) {
  const std::string dir = test::temp_dir("viewer-nospin");
  const std::string path = run_to(dir, "a", "--set output.snapshot_every=5 --set effects.spin=off --set effects.base=off "
                                            "--set effects.gravity=off");
  sim::h5::Handle f = sim::h5::open_file(path);
  EXPECT_FALSE(sim::h5::exists(f, "particles/all/angle"));
  EXPECT_FALSE(sim::h5::exists(f, "particles/base"));
  EXPECT_TRUE(sim::h5::exists(f, "particles/all/image/value"));
}

// Image counts come from the crossing log (libsim/observe/images.hpp). If they
// were wrong, the unwrapped x = x + image L of a densely sampled run would
// jump by L between frames.
TEST(RunFileViewerData, ImageCountsUnwrapToAContinuousPath) {
  const std::string dir = test::temp_dir("viewer-images");
  const std::string dense = run_to(dir, "dense", "--set output.snapshot_every=0.01");
  const std::string sparse = run_to(dir, "sparse", "--set output.snapshot_every=5");
  const sim::FrameReader d(dense), s(sparse);
  ASSERT_TRUE(d.has_image());
  ASSERT_EQ(d.frames(), 3001u);
  sim::Frame prev;
  int wraps = 0;
  double max_step = 0.0;
  for (std::size_t k = 0; k < d.frames(); ++k) {
    sim::Frame f = d.frame(k);
    if (k == 0) {
      EXPECT_EQ(f.image, std::vector<std::int32_t>(f.x.size(), 0));
    } else {
      for (std::size_t i = 0; i < f.x.size(); ++i) {
        const double X = f.x[i] + d.L() * f.image[i], X_prev = prev.x[i] + d.L() * prev.image[i];
        max_step = std::max(max_step, std::abs(X - X_prev));
        wraps += std::abs(prev.x[i] - f.x[i]) > 0.5 * d.L();
      }
    }
    prev = std::move(f);
  }
  EXPECT_GT(wraps, 12) << "the disks must cross the periodic boundary for this test to mean anything";
  EXPECT_LT(max_step, 0.1);  // 0.01 time units at speeds of a few d/tau
  // The sparse run's frames carry the dense run's counts at the same times.
  for (std::size_t k = 0; k < s.frames(); ++k) {
    const std::size_t kd = d.frame_at(s.times()[k]);
    ASSERT_EQ(d.times()[kd], s.times()[k]);
    EXPECT_EQ(s.frame(k).image, d.frame(kd).image) << "t = " << s.times()[k];
    EXPECT_EQ(s.frame(k).x, d.frame(kd).x);
  }
  // And the final state carries the last frame's.
  sim::h5::Handle f = sim::h5::open_file(sparse);
  const auto last = s.frame(s.frames() - 1).image;
  const auto final_image = sim::h5::read_ints(f, "final_state/image_x");
  EXPECT_EQ(std::vector<std::int64_t>(last.begin(), last.end()), final_image);
}

// A resumed run restores its crossings whole, so its image counts and angles
// are those of an uninterrupted run.
TEST(RunFileViewerData, AResumedRunHasTheSameFramesBitForBit) {
  const std::string dir = test::temp_dir("viewer-resume");
  const std::string sets = "--set scene.t_end=200 --set output.checkpoint_every=20 --set output.snapshot_every=3 ";
  const std::string whole = run_to(dir, "whole", sets);
  const std::string out = dir + "/killed.h5";
  const auto killed = test::granflow_shell("GRANFLOW_FAULT_KILL_IN_CHECKPOINT=4 " + std::string(GRANFLOW_BIN) +
                                           " run -q --set scene.rho=0.6 " + sets + " -o " + out);
  ASSERT_EQ(killed.code, 137) << killed.output;
  const auto resumed = test::granflow("run --resume " + out + " -q");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  const sim::FrameReader a(whole), b(out);
  ASSERT_EQ(a.frames(), b.frames());
  ASSERT_EQ(a.frames(), 67u);
  for (std::size_t k = 0; k < a.frames(); ++k) {
    const sim::Frame x = a.frame(k), y = b.frame(k);
    EXPECT_EQ(x.x, y.x) << k;
    EXPECT_EQ(x.image, y.image) << k;
    EXPECT_EQ(x.phi, y.phi) << k;
    EXPECT_EQ(x.omega, y.omega) << k;
  }
  const auto last = a.frame(a.frames() - 1).image;
  EXPECT_GT(std::count_if(last.begin(), last.end(), [](std::int32_t m) { return m > 2; }), 0) << "no disk lapped the box";
}

// Files written before format 1.1 have no angle, images, radii or base: they
// are still exported, with the base taken from the scene.
TEST(FrameReader, ReadsFormat10Files) {
  const std::string dir = test::temp_dir("viewer-old");
  const std::string path = run_to(dir, "a", "--set output.snapshot_every=5");
  auto now = std::make_unique<sim::FrameReader>(path);
  const std::vector<double> base_now = now->base().x, x_now = now->frame(3).x;
  now.reset();  // it holds the file open
  {
    sim::h5::Handle f = sim::h5::open_file_rw(path);
    for (const char* link : {"particles/all/image", "particles/all/angle", "particles/all/radius", "particles/base"})
      ASSERT_GE(H5Ldelete(f, link, H5P_DEFAULT), 0) << link;
    ASSERT_GE(H5Adelete(f, "format_minor"), 0);
  }
  const sim::FrameReader old(path);
  EXPECT_EQ(old.format_minor(), 0);
  EXPECT_FALSE(old.has_image());
  EXPECT_FALSE(old.has_angle());
  EXPECT_TRUE(old.has_spin());
  ASSERT_EQ(old.base().x.size(), base_now.size());
  for (std::size_t k = 0; k < base_now.size(); ++k) EXPECT_NEAR(old.base().x[k], base_now[k], 1e-12);
  EXPECT_EQ(old.frame(3).x, x_now);
  const auto r = test::granflow("export " + path + " --format lammps-dump -o " + dir + "/old.dump");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string dump = slurp(dir + "/old.dump");
  EXPECT_NE(dump.find("ITEM: ATOMS id type x y z vx vy vz radius omegaz\n"), std::string::npos);
}

TEST(FrameReader, RefusesInconsistentFrames) {
  const std::string dir = test::temp_dir("viewer-bad");
  const std::string path = run_to(dir, "a", "--set output.snapshot_every=5");
  {
    sim::h5::Handle f = sim::h5::open_file_rw(path);
    ASSERT_GE(H5Ldelete(f, "particles/all/velocity/value", H5P_DEFAULT), 0);
    sim::h5::Handle g = sim::h5::open_group(f, "particles/all/velocity");
    sim::h5::write_dataset(g, "value", std::vector<double>(7 * 3 * 2, 0.0), {7, 3, 2});  // 3 disks, not 12
  }
  try {
    sim::FrameReader r(path);
    FAIL() << "read a velocity of the wrong shape";
  } catch (const sim::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'" + path + "': particles/all/velocity/value is not [frames, 12, 2]"),
              std::string::npos)
        << e.what();
  }
  const auto r = test::granflow("export " + path + " --format extxyz -o " + dir + "/a.extxyz");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/a.extxyz"));
}

TEST(Export, SameRunSameBytes) {
  const std::string dir = test::temp_dir("export-bits");
  const std::string a = run_to(dir, "a", "--set output.snapshot_every=5");
  const std::string b = run_to(dir, "b", "--set output.snapshot_every=5");
  for (const char* format : {"lammps-dump", "extxyz", "xdmf"}) {
    ASSERT_EQ(test::granflow("export " + a + " --format " + format + " -o " + dir + "/a." + format).code, 0);
    ASSERT_EQ(test::granflow("export " + b + " --format " + format + " -o " + dir + "/b." + format).code, 0);
    std::string x = slurp(dir + "/a." + format), y = slurp(dir + "/b." + format);
    if (std::string(format) == "xdmf") {  // each names its own run file
      for (std::size_t p; (p = y.find("b.h5")) != std::string::npos;) y.replace(p, 4, "a.h5");
    }
    EXPECT_FALSE(x.empty());
    EXPECT_EQ(x, y) << format;
  }
}

TEST(Export, NeverOverwritesWithoutForce) {
  const std::string dir = test::temp_dir("export-force");
  const std::string run = run_to(dir, "a", "--set output.snapshot_every=5");
  const std::string out = dir + "/a.extxyz";
  std::ofstream(out) << "precious";
  auto r = test::granflow("export " + run + " --format extxyz -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("'" + out + "' exists; granflow never overwrites a file unless asked (--force)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(slurp(out), "precious");
  r = test::granflow("export " + run + " --format extxyz --force -o " + out);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(slurp(out).rfind("32\nLattice=", 0), 0u);  // 12 disks + 20 base disks
  EXPECT_FALSE(fs::exists(out + ".tmp"));
}

TEST(Export, BadInputIsNamed) {
  const std::string dir = test::temp_dir("export-bad");
  const std::string run = run_to(dir, "a", "--set output.snapshot_every=5");
  auto r = test::granflow("export " + run + " --format xdfm -o " + dir + "/x");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--format 'xdfm': not one of xdmf, lammps-dump, extxyz; did you mean 'xdmf'?"),
            std::string::npos)
      << r.output;
  r = test::granflow("export " + run + " --format xdmf -o " + dir + "/no/such/folder/a.xdmf");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("the folder '" + dir + "/no/such/folder' does not exist"), std::string::npos) << r.output;
  const std::string none = run_to(dir, "none", "--set output.snapshot_every=0");
  r = test::granflow("export " + none + " --format xdmf -o " + dir + "/none.xdmf");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("holds no snapshot frames"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/none.xdmf"));
  EXPECT_FALSE(fs::exists(dir + "/none.xdmf.tmp"));
  r = test::granflow("export " + dir + "/missing.h5 --format xdmf -o " + dir + "/m.xdmf");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(dir + "/missing.h5"), std::string::npos) << r.output;
}

TEST(Export, XdmfNamesTheRunFileRelativeToItself) {
  const std::string dir = test::temp_dir("export-rel");
  fs::create_directories(dir + "/views");
  const std::string run = run_to(dir, "a", "--set output.snapshot_every=5");
  ASSERT_EQ(test::granflow("export " + run + " --format xdmf -o " + dir + "/views/a.xdmf").code, 0);
  const std::string x = slurp(dir + "/views/a.xdmf");
  EXPECT_NE(x.find(">../a.h5:/particles/all/position/value<"), std::string::npos);
  EXPECT_EQ(x.find(dir), std::string::npos);
}

TEST(Pictures, BadRequestsAreRefusedBeforeAnyWork) {
  const std::string dir = test::temp_dir("pictures-bad");
  const std::string run = run_to(dir, "a", "--set output.snapshot_every=5");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"snapshot " + run + " --t 5 -o " + dir + "/a.jpg", "-o " + dir + "/a.jpg: the picture must end in .png or .svg"},
      {"snapshot " + run + " -o " + dir + "/a.png", "missing --t T (the time to draw)"},
      {"snapshot " + run + " --t 5 -o " + dir + "/none/a.png", "the folder '" + dir + "/none' does not exist"},
      {"movie " + run + " -o " + dir + "/a.avi", "-o " + dir + "/a.avi: the movie must end in .gif or .mp4"},
      {"snapshot " + run + " --t 5 --colour spin -o " + dir + "/a.png", "--colour 'spin': one of speed, vx, vy, omega"},
      {"movie " + run + " -o " + dir + "/a.gif --from 40 --to 50",
       "no snapshot frame between t = 40 and 50 (the run's frames span t = 0 .. 30)"},
      {"movie " + run + " -o " + dir + "/a.gif --fps 0", "--fps must be in (0, 100]"},
      {"movie " + run + " -o " + dir + "/a.gif --from 20 --to 10", "--from must not be after --to"},
  };
  for (const auto& [args, message] : cases) {
    const auto r = test::granflow(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
  }
  std::ofstream(dir + "/keep.png") << "mine";
  const auto r = test::granflow("snapshot " + run + " --t 5 -o " + dir + "/keep.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(slurp(dir + "/keep.png"), "mine");
  EXPECT_EQ(test::granflow("snapshot " + run + " --t 5 --force -o " + dir + "/keep.png").code, 0);
  EXPECT_EQ(slurp(dir + "/keep.png").substr(1, 3), "PNG");
  EXPECT_FALSE(fs::exists(dir + "/keep.png.tmp"));
}

// Without ffmpeg an .mp4 is refused before any drawing, saying how to get one.
TEST(Pictures, AnMp4WithoutFfmpegIsRefusedWithTheWayOut) {
  const std::string dir = test::temp_dir("mp4-none");
  const std::string run = run_to(dir, "a", "--set output.snapshot_every=5");
  const auto r = test::granflow_shell("GRANFLOW_FFMPEG=/nonexistent/ffmpeg " + std::string(GRANFLOW_BIN) + " movie " +
                                      run + " -o " + dir + "/a.mp4");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow movie: error: an .mp4 needs ffmpeg, which was not found (looked for "
                      "'/nonexistent/ffmpeg'); install it (Debian: apt-get install ffmpeg), set GRANFLOW_FFMPEG, or "
                      "make a .gif\n");
  EXPECT_FALSE(fs::exists(dir + "/a.mp4"));
  EXPECT_FALSE(fs::exists(dir + "/a.mp4.tmp"));
}

// Issue 12's small things: did-you-mean, a missing output folder, --help.
TEST(Cli, MistypedNamesGetANearbySuggestionAndOnlyThen) {
  const std::string dir = test::temp_dir("cli-typos");
  auto r = test::granflow("exprot");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("unknown command 'exprot'; did you mean 'export'?"), std::string::npos) << r.output;
  r = test::granflow("zzz");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("unknown command 'zzz'\n"), std::string::npos) << r.output;
  r = test::granflow("run --set scene.rhoo=1 -o " + dir + "/a.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("unknown key 'scene.rhoo' in --set; did you mean 'scene.rho'?"), std::string::npos) << r.output;
  std::ofstream(dir + "/s.ini") << "[scene]\nsin_thta = 0.4\n";
  r = test::granflow("run " + dir + "/s.ini -o " + dir + "/a.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("unknown key 'scene.sin_thta' in '" + dir + "/s.ini'; did you mean 'scene.sin_theta'?"),
            std::string::npos)
      << r.output;
  r = test::granflow("run --set scene.foo=1 -o " + dir + "/a.h5");
  EXPECT_EQ(r.output.find("did you mean"), std::string::npos) << r.output;
}

TEST(Cli, RunIntoAMissingFolderSaysSo) {
  const std::string dir = test::temp_dir("cli-folder");
  const auto r = test::granflow("run -q -o " + dir + "/no/such/x.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("cannot write '" + dir + "/no/such/x.h5': the folder '" + dir + "/no/such' does not exist"),
            std::string::npos)
      << r.output;
}

TEST(Cli, HelpListsEveryCommandInOneColumnAndEveryStudyOptionIsDescribed) {
  const auto r = test::granflow("--help");
  ASSERT_EQ(r.code, 0);
  std::istringstream lines(r.output);
  std::size_t column = 0, listed = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("  ", 0) != 0 || line.size() < 4 || line[2] == ' ') continue;
    const std::size_t at = line.find_first_not_of(' ', line.find(' ', 2));
    if (column == 0) column = at;
    EXPECT_EQ(at, column) << line;
    ++listed;
  }
  EXPECT_GE(listed, 12u);
  for (const char* study : {"phase-diagram", "scaling-study", "regimes"}) {
    const auto h = test::granflow(std::string(study) + " --help");
    std::istringstream opts(h.output);
    for (std::string line; std::getline(opts, line);) {
      if (line.rfind("  --", 0) != 0) continue;
      const std::size_t desc = line.find_first_not_of(' ', line.find(' ', 4));
      EXPECT_TRUE(desc != std::string::npos && line[desc] != '(') << study << ": " << line;
    }
  }
}
