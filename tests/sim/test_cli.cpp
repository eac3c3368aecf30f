// granflow run as a user meets it: exit codes, messages, files kept safe.
#include <gtest/gtest.h>

#include <ostream>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "cli.hpp"
#include "libsim/io/run_file.hpp"

using namespace granflow;
namespace fs = std::filesystem;

namespace {
const std::string kScenes = std::string(GRANFLOW_SOURCE_DIR) + "/datasets/scenes/";
}

struct CliBad {
  const char* args;
  int code;
  const char* message;
};
// ctest and gtest print a case by its values, not its bytes.
inline void PrintTo(const CliBad& c, std::ostream* os) { *os << "run " << c.args << " -> exit " << c.code; }
class CliErrors : public ::testing::TestWithParam<CliBad> {};

TEST_P(CliErrors, ExitCodeAndMessage) {
  const std::string dir = test::temp_dir("clierr");
  const auto r = test::granflow(std::string("run ") + GetParam().args + " -o " + dir + "/out.h5 -q");
  EXPECT_EQ(r.code, GetParam().code) << r.output;
  EXPECT_NE(r.output.find(GetParam().message), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/out.h5"));
}

INSTANTIATE_TEST_SUITE_P(
    Table, CliErrors,
    ::testing::Values(
        CliBad{"--set scene.foo=1", 2, "granflow run: error: unknown key 'scene.foo' in --set"},
        CliBad{"--set scene.n=0", 2, "error: scene.n = 0: must be at least 1"},
        CliBad{"--set scene.n_s=-3", 2, "error: scene.n_s = '-3': must be between 1 and 1e8"},
        CliBad{"--set scene.dt=0", 2, "error: scene.dt = 0: must be positive"},
        CliBad{"--set scene.rho=5 --set scene.alpha=0.5", 2,
               "error: scene.rho = 4.990019960079841: no place for disk 2 without overlap after 1000 draws; rho is too "
               "high for alpha = 0.5 (raise scene.alpha)"},
        CliBad{"/nonexistent/scene.ini", 2, "error: cannot open scene file '/nonexistent/scene.ini'"},
        CliBad{"--bogus", 2, "error: unrecognised option '--bogus'"},
        // A device never ends and a folder is no scene: both refused before reading.
        CliBad{"/dev/zero", 2, "granflow run: error: scene file '/dev/zero' is not a regular file (a folder, a FIFO or a device)"},
        CliBad{"/tmp", 2, "granflow run: error: scene file '/tmp' is not a regular file (a folder, a FIFO or a device)"}));

// Whatever a command is handed ends at once with a message: a FIFO (whose open
// would block for ever), a device, a folder, a file that is not there, a scene
// file beyond the size limit.
TEST(Cli, FilesThatAreNotRegularFilesAreRefusedAtOnce) {
  const std::string dir = test::temp_dir("clififo");
  const std::string fifo = dir + "/run.h5";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string command : {"energy", "analyze"}) {
    const auto r = test::granflow_shell("timeout 20 " + std::string(GRANFLOW_BIN) + " " + command + " " + fifo);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_EQ(r.output, "granflow " + command + ": error: '" + fifo + "' is not a regular file (a folder, a FIFO or a device)\n");
  }
  const auto e = test::granflow("energy " + dir + "/none.h5");
  EXPECT_EQ(e.output, "granflow energy: error: '" + dir + "/none.h5' does not exist\n");
  const auto scene = test::granflow_shell("timeout 20 " + std::string(GRANFLOW_BIN) + " run -q " + fifo + " -o " + dir + "/o.h5");
  EXPECT_EQ(scene.code, 2);
  EXPECT_EQ(scene.output, "granflow run: error: scene file '" + fifo + "' is not a regular file (a folder, a FIFO or a device)\n");
  const std::string big = dir + "/big.ini";
  ASSERT_EQ(truncate((std::ofstream(big), big.c_str()), (64 << 20) + 1), 0);
  const auto b = test::granflow("run -q " + big + " -o " + dir + "/o.h5");
  EXPECT_EQ(b.code, 2);
  EXPECT_EQ(b.output, "granflow run: error: scene file '" + big + "' is larger than 64 MiB; granflow reads scene files up to that size\n");
  EXPECT_FALSE(fs::exists(dir + "/o.h5"));
}

TEST(Cli, MissingOutputIsAnError) {
  const auto r = test::granflow("run -q");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("missing -o RUN.h5"), std::string::npos) << r.output;
}

TEST(Cli, AnExistingResultIsNeverOverwrittenWithoutForce) {
  const std::string dir = test::temp_dir("cliforce");
  const std::string out = dir + "/run.h5";
  { std::ofstream(out) << "precious"; }
  const auto r = test::granflow("run --set scene.t_end=0.01 -q -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("exists; granflow never overwrites a result unless asked (--force)"), std::string::npos);
  std::ifstream in(out);
  std::string content;
  in >> content;
  EXPECT_EQ(content, "precious");
  const auto forced = test::granflow("run --set scene.t_end=0.01 -q --force -o " + out);
  EXPECT_EQ(forced.code, 0) << forced.output;
  EXPECT_TRUE(sim::read_run_file(out).completed);
  EXPECT_FALSE(fs::exists(out + ".partial"));
}

TEST(Cli, ARunThatGoesBadStopsWithExit1AndLeavesAReadableFile) {
  // dt far above the contact's stability limit: the first hard contact explodes.
  const std::string dir = test::temp_dir("clibad");
  const auto r = test::granflow("run --set scene.dt=0.02 --set scene.t_end=50 -q --allow-unstable-dt -o " + dir + "/bad.h5");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("granflow run: the run went bad:"), std::string::npos) << r.output;
  const sim::RunData d = sim::read_run_file(dir + "/bad.h5");
  EXPECT_FALSE(d.completed);
  EXPECT_EQ(d.end, "failed");
  EXPECT_FALSE(d.failure.empty());
  EXPECT_FALSE(d.mean_E.empty());

  // Read back, it is marked: in the table, on stderr, and by exit 3.
  const auto e = test::granflow("energy " + dir + "/bad.h5 --at 0");
  EXPECT_EQ(e.code, 3) << e.output;
  EXPECT_NE(e.output.find("granflow energy: note: '" + dir +
                          "/bad.h5' is a failed run (see its attribute failure); its last frames may be bad\n"),
            std::string::npos)
      << e.output;
  EXPECT_NE(e.output.find("# WARNING " + dir + "/bad.h5: FAILED RUN: " + d.failure), std::string::npos) << e.output;
  EXPECT_NE(e.output.find("    status          FAILED\n"), std::string::npos) << e.output;
  // The exports and pictures say so too.
  const auto x = test::granflow("export " + dir + "/bad.h5 --format extxyz -o " + dir + "/bad.extxyz");
  EXPECT_NE(x.output.find("granflow export: note: '" + dir +
                          "/bad.h5' is a failed run (see its attribute failure); its last frames may be bad\n"),
            std::string::npos)
      << x.output;
}

TEST(Cli, EnergyOfAGoodRunHasNoMarkAndExit0) {
  const std::string dir = test::temp_dir("cligood");
  ASSERT_EQ(test::granflow("run --set scene.t_end=0.1 -q -o " + dir + "/good.h5").code, 0);
  const auto e = test::granflow("energy " + dir + "/good.h5 --at 0");
  EXPECT_EQ(e.code, 0) << e.output;
  EXPECT_EQ(e.output.find("WARNING"), std::string::npos) << e.output;
  EXPECT_EQ(e.output.find("status"), std::string::npos) << e.output;
}

TEST(Cli, ShippedScenesAllLoad) {
  int count = 0;
  for (const auto& f : fs::directory_iterator(kScenes)) {
    if (f.path().extension() != ".ini") continue;
    ++count;
    const std::string dir = test::temp_dir("scenes");
    const auto r = test::granflow("run " + f.path().string() + " --set scene.t_end=0.001 -q -o " + dir + "/s.h5");
    EXPECT_EQ(r.code, 0) << f.path() << r.output;
  }
  EXPECT_GE(count, 10);
}

TEST(Cli, QuietKeepsTheOneLineSummarySilentPrintsNothing) {
  const std::string dir = test::temp_dir("cliquiet");
  const auto q = test::granflow("run --set scene.t_end=0.1 -q -o " + dir + "/q.h5");
  ASSERT_EQ(q.code, 0) << q.output;
  EXPECT_EQ(q.output.rfind("granflow run: completed at t = 0.1 after ", 0), 0u) << q.output;
  EXPECT_EQ(q.output.substr(q.output.size() - std::string("; wrote " + dir + "/q.h5\n").size()),
            "; wrote " + dir + "/q.h5\n");
  EXPECT_EQ(std::count(q.output.begin(), q.output.end(), '\n'), 1) << q.output;
  const auto s = test::granflow("run --set scene.t_end=0.1 --silent -o " + dir + "/s.h5");
  EXPECT_EQ(s.code, 0);
  EXPECT_EQ(s.output, "");
  EXPECT_TRUE(sim::read_run_file(dir + "/s.h5").completed);
}

// Before a run starts: its projected size, and a refusal with the figure and
// the free space when it does not fit (GRANFLOW_FREE_BYTES stands in for the disk).
TEST(Cli, TheProjectedSizeIsShownAndARunThatDoesNotFitIsRefused) {
  const std::string dir = test::temp_dir("clisize");
  const std::string scene = "--set scene.t_end=100 --set output.snapshot_every=0.1";
  const auto shown = test::granflow("run " + scene + " -o " + dir + "/a.h5");
  ASSERT_EQ(shown.code, 0) << shown.output;
  const std::string line = "granflow run: projected output about 1.41 MB (1001 frames of 20 disks, 102 mean-E samples; "
                           "+ 21 B per crossing of x_f)\n";
  EXPECT_NE(shown.output.find(line), std::string::npos) << shown.output;
  // The projection is the file within 5% here (1001 frames: the data dominate).
  const double actual = static_cast<double>(fs::file_size(dir + "/a.h5"));
  EXPECT_NEAR(actual / 1.41e6, 1.0, 0.05) << actual;

  const auto refused = test::granflow_shell("GRANFLOW_FREE_BYTES=1000000 " + std::string(GRANFLOW_BIN) + " run " + scene +
                                            " -o " + dir + "/b.h5");
  EXPECT_EQ(refused.code, 2);
  EXPECT_EQ(refused.output, "granflow run: error: the run would write about 1.41 MB (1001 frames of 20 disks, 102 "
                            "mean-E samples; + 21 B per crossing of x_f) into '" + dir +
                                "', but only 1 MB are free there; raise output.snapshot_every or make room\n");
  EXPECT_FALSE(fs::exists(dir + "/b.h5.partial"));
  // The case: fig4 with a snapshot every 0.001 for 10 time units, refused on a disk of 100 MB.
  const auto fig4 = test::granflow_shell("GRANFLOW_FREE_BYTES=100000000 " + std::string(GRANFLOW_BIN) + " run " +
                                         std::string(GRANFLOW_SOURCE_DIR) +
                                         "/datasets/scenes/fig4.ini --set output.snapshot_every=0.001 --set "
                                         "scene.t_end=10 -o " + dir + "/c.h5");
  EXPECT_EQ(fig4.code, 2);
  EXPECT_NE(fig4.output.find("the run would write about 562 MB (10001 frames of 1000 disks"), std::string::npos)
      << fig4.output;
  const auto bad = test::granflow_shell("GRANFLOW_FREE_BYTES=lots " + std::string(GRANFLOW_BIN) + " run " + scene +
                                        " -o " + dir + "/d.h5");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.output, "granflow run: error: GRANFLOW_FREE_BYTES = 'lots' is not a whole number of bytes >= 0\n");
}

// A scene file handed to analyze is named as such, with the command to run it.
TEST(Cli, AnalyzeOnASceneFileSaysToRunItFirst) {
  const std::string scene = std::string(GRANFLOW_SOURCE_DIR) + "/datasets/scenes/fig4.ini";
  const auto r = test::granflow("analyze " + scene);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.output, "granflow analyze: error: '" + scene + "' is a scene file, not a run: run it first (granflow run " +
                          scene + " -o RUN.h5), then granflow analyze RUN.h5\n");
}

// bench --set: a key applied on top of each bench scene's own, so any point of
// a study can be benched; the table says what was set, and a bad key is
// refused by name.
TEST(Cli, BenchSetChangesTheBenchedSceneAndSaysSo) {
  const auto j = test::granflow("bench --free-flight --only regime_C --repeats 1 --set scene.n=2 --json");
  ASSERT_EQ(j.code, 0) << j.output;
  EXPECT_NE(j.output.find("\"regime_C\": {\"n\": 2,"), std::string::npos) << j.output;  // the scene's own n is 1
  const auto t = test::granflow("bench --free-flight --only regime_C --repeats 1 --set scene.sin_theta=0.35");
  ASSERT_EQ(t.code, 0) << t.output;
  EXPECT_NE(t.output.find("interleaved windows per mode; with --set scene.sin_theta=0.35\n"), std::string::npos)
      << t.output;
  const auto p = test::granflow("bench --only single_particle --repeats 1 --steps 100 --set scene.n=3 --json");
  ASSERT_EQ(p.code, 0) << p.output;
  EXPECT_NE(p.output.find("\"n\": 3,"), std::string::npos) << p.output;
  const auto bad = test::granflow("bench --free-flight --only regime_C --set scene.bogus=1");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_EQ(bad.output, "granflow bench: error: unknown key 'scene.bogus' in --set (see `granflow keys`)\n");
}

// The number after "key": in the bench's JSON object for `scene` (NaN if absent).
static double bench_number(const std::string& json, const std::string& scene, const std::string& key) {
  const std::size_t at = json.find("\"" + scene + "\": {");
  if (at == std::string::npos) return std::nan("");
  const std::size_t k = json.find("\"" + key + "\": ", at);
  if (k == std::string::npos || k > json.find('}', at)) return std::nan("");
  return std::strtod(json.c_str() + k + key.size() + 4, nullptr);
}

// bench --scene: a user's own scene file is timed (alone, unless --only names
// built-in scenes too), with --set on top, its warm-up and window as given,
// and the free-flight table's shares obey what they count: a disk-step in
// contact is a stepped one.
TEST(Cli, BenchTimesAUsersSceneFile) {
  const std::string dir = test::temp_dir("bench_scene");
  const std::string box = dir + "/box.ini", lone = dir + "/lone.ini", twin = dir + "/twin.ini";
  std::ofstream(box) << "[scene]\nname = my_box\nn_s = 40\nn = 30\nsin_theta = 0.4\n";
  std::ofstream(lone) << "[scene]\nname = my_disk\nn = 1\nsin_theta = 0.3\n[initial]\nu0 = 3\n";
  std::ofstream(twin) << "[scene]\nname = my_box\nn = 5\n";

  const auto f = test::granflow("bench --free-flight --scene " + box + " --scene " + lone +
                                " --repeats 1 --steps 300 --warmup 0.5 --json");
  ASSERT_EQ(f.code, 0) << f.output;
  EXPECT_EQ(f.output.find("fig2_rho1"), std::string::npos) << "built-in scenes ran without --only:\n" << f.output;
  EXPECT_EQ(bench_number(f.output, "my_box", "n"), 30.0) << f.output;
  EXPECT_EQ(bench_number(f.output, "my_box", "warmup_time"), 0.5);
  EXPECT_EQ(bench_number(f.output, "my_box", "steps_per_repeat"), 300.0);
  EXPECT_EQ(bench_number(f.output, "my_disk", "n"), 1.0);
  EXPECT_EQ(bench_number(f.output, "my_disk", "steps_per_repeat"), 30000.0);  // 100 times: a lone disk
  for (const std::string scene : {"my_box", "my_disk"}) {
    const double stepped = bench_number(f.output, scene, "stepped_share");
    const double contact = bench_number(f.output, scene, "contact_share");
    EXPECT_GT(stepped, 0.0) << scene;
    EXPECT_LE(stepped, 1.0) << scene;
    EXPECT_GE(contact, 0.0) << scene;
    EXPECT_LE(contact, stepped) << scene;
  }

  const auto both = test::granflow("bench --free-flight --only regime_C --scene " + box +
                                   " --repeats 1 --steps 300 --warmup 0.5 --set scene.n=12 --json");
  ASSERT_EQ(both.code, 0) << both.output;
  EXPECT_EQ(bench_number(both.output, "my_box", "n"), 12.0) << both.output;  // --set on top of the file
  EXPECT_EQ(bench_number(both.output, "regime_C", "n"), 12.0) << both.output;

  // The plain table: the scene in its own mode, which the row names.
  const auto plain = test::granflow("bench --scene " + box + " --repeats 1 --steps 300 --warmup 0.5 --json");
  ASSERT_EQ(plain.code, 0) << plain.output;
  EXPECT_NE(plain.output.find("\"free_flight\": \"jump\""), std::string::npos) << plain.output;
  const auto stepped = test::granflow("bench --scene " + box +
                                      " --repeats 1 --steps 300 --warmup 0.5 --set numerics.free_flight=step --json");
  ASSERT_EQ(stepped.code, 0) << stepped.output;
  EXPECT_NE(stepped.output.find("\"free_flight\": \"step\""), std::string::npos) << stepped.output;

  const auto missing = test::granflow("bench --scene " + dir + "/none.ini");
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(missing.output, "granflow bench: error: cannot open scene file '" + dir + "/none.ini'\n");
  const auto same = test::granflow("bench --free-flight --scene " + box + " --scene " + twin);
  EXPECT_EQ(same.code, 2);
  EXPECT_EQ(same.output, "granflow bench: error: --scene: '" + box + "' and '" + twin +
                             "' are both named 'my_box' (scene.name); the bench's rows are keyed by it\n");
}
