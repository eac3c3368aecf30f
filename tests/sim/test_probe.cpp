// The process boundary around the readers: a file that crashes HDF5 itself is
// refused with a message, and nothing is changed (docs/reliability.md H1, H2).
#include <gtest/gtest.h>

#include <hdf5.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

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

// The child writes its message and ends; the parent polls the pipe, then
// looks whether the child has ended. A child that ended between the two left
// its message unread in the pipe, and the refusal came out empty. With no
// wait in the poll the parent spends most of its time between the two, so
// that case is the common one here: every refusal must keep its message.
TEST(Probe, ARefusalKeepsItsMessageWhenTheReaderEndsBetweenPollAndWait) {
  const sim::ReadLimits busy{10.0, 512u << 20, 0};
  int empty = 0;
  for (int k = 0; k < 200; ++k) {
    try {
      sim::probe_read("f.h5", [k] {
        usleep(static_cast<useconds_t>((k * 97) % 2000));
        throw sim::InputError("'f.h5': damaged");
      }, busy);
    } catch (const sim::InputError& e) {
      empty += std::string(e.what()) != "'f.h5': damaged";
    }
  }
  EXPECT_EQ(empty, 0);
}

TEST(Probe, AReadThatReturnsPassesAndARefusalKeepsItsMessage) {
  EXPECT_NO_THROW(sim::probe_read("f.h5", [] {}));
  // The child's refusal is the caller's: same type and message, and no second
  // read in-process (which would run without the child's limits).
  try {
    sim::probe_read("f.h5", [] { throw sim::InputError("'f.h5': damaged"); });
    FAIL() << "no error";
  } catch (const sim::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "'f.h5': damaged");
  }
  try {
    sim::probe_read("f.h5", [] { throw std::logic_error("anything"); });
    FAIL() << "no error";
  } catch (const sim::InputError&) {
    FAIL() << "another exception is not bad input";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "anything");
  }
}

TEST(Probe, AReadThatNeverEndsIsStoppedAtItsTimeLimit) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    sim::probe_read("loops.h5", [] {
      for (;;) pause();
    }, {0.3, 1u << 30});
    FAIL() << "no error";
  } catch (const sim::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "'loops.h5': reading it did not end within 0.3 s (stopped; limits: GRANFLOW_READ_SECONDS, "
              "GRANFLOW_READ_MB): a damaged or crafted file; refused, nothing was changed");
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

TEST(Probe, AReadThatGrowsWithoutEndIsStoppedAtItsMemoryLimit) {
  // 32 MB blocks, each touched so that it is resident: RLIMIT_AS stops it in
  // a plain build (bad_alloc), the parent's watch of the resident size under ASan.
  try {
    sim::probe_read("grows.h5", [] {
      std::vector<std::vector<char>> held;
      for (int k = 0; k < 1000; ++k) held.emplace_back(32u << 20, static_cast<char>(k | 1));
    }, {60.0, 256u << 20});
    FAIL() << "no error";
  } catch (const sim::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "'grows.h5': reading it took more than 256 MB of memory (stopped; limits: GRANFLOW_READ_SECONDS, "
              "GRANFLOW_READ_MB): a damaged or crafted file; refused, nothing was changed");
  }
}

// The 19 KB run file that hung every reader (docs/reliability.md, R3): HDF5
// 1.10.8's SWMR-read open loops on it, its memory growing. h5::open_file no
// longer tries that open on a file of its superblock version; here both opens
// are made as before, to show that the child's limits stop HDF5's own loop.
TEST(Probe, TheLimitsStopHdf5sOwnLoopOnTheOomFinding) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string f = std::string(GRANFLOW_SOURCE_DIR) + "/tests/fuzz/findings/run_file-oom-ff3b4567.h5";
  try {
    sim::probe_read(f, [&] {
      H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
      // As open_file did before: the plain open fails, and leaves HDF5 in the
      // state in which the SWMR-read open loops.
      if (H5Fopen(f.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT) >= 0) return;
      const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
      H5Pset_metadata_read_attempts(fapl, 27);
      const hid_t id = H5Fopen(f.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
      if (id >= 0) H5Fclose(id);
      throw sim::InputError("refused");  // what h5::open_file says when HDF5 gives up
    }, {2.0, 256u << 20});
    FAIL() << "no error";
  } catch (const sim::InputError& e) {
    // The loop allocates as it goes: under RLIMIT_AS HDF5's own malloc fails and
    // the open gives up (a plain build); under ASan the parent's watch of the
    // resident size or of the time stops it.
    const std::string what = e.what();
    EXPECT_TRUE(what == "refused" || what == "'" + f + "': reading it did not end within 2 s (stopped; limits: GRANFLOW_READ_SECONDS, "
                                  "GRANFLOW_READ_MB): a damaged or crafted file; refused, nothing was changed" ||
                what == "'" + f + "': reading it took more than 256 MB of memory (stopped; limits: "
                                  "GRANFLOW_READ_SECONDS, GRANFLOW_READ_MB): a damaged or crafted file; refused, "
                                  "nothing was changed")
        << what;
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
}

TEST(Probe, LimitsFollowTheFileSizeAndTheEnvironment) {
  const std::string dir = test::temp_dir("probe-limits");
  const std::string f = dir + "/32mib.h5";
  {
    std::ofstream out(f, std::ios::binary);
    out.seekp((32 << 20) - 1);
    out.put('\0');
  }
  unsetenv("GRANFLOW_READ_SECONDS");
  unsetenv("GRANFLOW_READ_MB");
  const sim::ReadLimits l = sim::read_limits_for(f);
  EXPECT_DOUBLE_EQ(l.seconds, 10.0 + 2.0);
  EXPECT_EQ(l.bytes, (512u + 16u * 32u) << 20);
  setenv("GRANFLOW_READ_SECONDS", "2.5", 1);
  setenv("GRANFLOW_READ_MB", "100", 1);
  EXPECT_DOUBLE_EQ(sim::read_limits_for(f).seconds, 2.5);
  EXPECT_EQ(sim::read_limits_for(f).bytes, 100u << 20);
  setenv("GRANFLOW_READ_MB", "lots", 1);
  try {
    (void)sim::read_limits_for(f);
    FAIL() << "no error";
  } catch (const sim::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "GRANFLOW_READ_MB = 'lots': must be a positive number");
  }
  unsetenv("GRANFLOW_READ_SECONDS");
  unsetenv("GRANFLOW_READ_MB");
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
