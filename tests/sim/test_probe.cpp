// The process boundary around the readers: a file that crashes HDF5 itself is
// refused with a message, and nothing is changed (docs/reliability.md H1, H2).
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cli.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/io/probe.hpp"

using namespace granflow;
namespace fs = std::filesystem;

namespace {
std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
const std::string kFindings = std::string(GRANFLOW_SOURCE_DIR) + "/tests/fuzz/findings/hdf5/";
}  // namespace

TEST(Probe, AReadThatReturnsOrThrowsPassesThrough) {
  EXPECT_NO_THROW(sim::probe_read("f.h5", [] {}));
  // A refusal in the child is the caller's own read's business: it gives the same message.
  EXPECT_NO_THROW(sim::probe_read("f.h5", [] { throw sim::InputError("damaged"); }));
  EXPECT_NO_THROW(sim::probe_read("f.h5", [] { throw std::runtime_error("anything"); }));
}

TEST(Probe, AReadThatDiesIsRefusedNamingTheFile) {
  // SIGKILL rather than SIGSEGV: a sanitizer build turns a segfault into its own report and exit code 1.
  try {
    sim::probe_read("crafted.h5", [] { std::raise(SIGKILL); });
    FAIL() << "no error";
  } catch (const sim::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "'crafted.h5': the HDF5 library crashed reading it (signal 9, Killed): a damaged or "
                                     "crafted file; refused, nothing was changed");
  }
  try {
    sim::probe_read("crafted.h5", [] { std::_Exit(1); });  // what a sanitizer's report ends with
    FAIL() << "no error";
  } catch (const sim::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "'crafted.h5': the HDF5 library crashed reading it (exit code 1): a damaged or "
                                     "crafted file; refused, nothing was changed");
  }
}

// The two inputs that crash HDF5 1.10.8 inside its own code (found by fuzzing).
// Under a sanitizer the child ends with the sanitizer's exit code, not the signal.
const std::string kCrashed = "': the HDF5 library crashed reading it (";
const std::string kRefused = "): a damaged or crafted file; refused, nothing was changed\n";

TEST(Probe, EnergyRefusesARunFileThatCrashesHdf5) {
  const std::string dir = test::temp_dir("probe-energy");
  const std::string f = dir + "/crafted.h5";
  fs::copy_file(kFindings + "heap-overflow-H5O__msg_iterate_real-H5Aexists.h5", f);
  const std::string before = bytes_of(f);
  const auto r = test::granflow("energy " + f);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(r.output.rfind("granflow energy: error: '" + f + kCrashed, 0), 0u) << r.output;
  EXPECT_NE(r.output.find(kRefused), std::string::npos) << r.output;
  EXPECT_EQ(bytes_of(f), before);
}

TEST(Probe, ResumeRefusesACheckpointThatCrashesHdf5) {
  const std::string dir = test::temp_dir("probe-resume");
  const std::string run = dir + "/killed.h5";
  fs::copy_file(kFindings + "segv-H5F__accum_read-H5HL_protect.ckpt", run + ".ckpt");
  const std::string before = bytes_of(run + ".ckpt");
  const auto r = test::granflow("run -q --resume " + run);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(r.output.rfind("granflow run: error: '" + run + ".ckpt" + kCrashed, 0), 0u) << r.output;
  EXPECT_NE(r.output.find(kRefused), std::string::npos) << r.output;
  EXPECT_EQ(bytes_of(run + ".ckpt"), before);
  EXPECT_FALSE(fs::exists(run));
  EXPECT_FALSE(fs::exists(run + ".partial"));
}
