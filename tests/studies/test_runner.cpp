// The ensemble runner: order and bits independent of threads, ranks and
// interruptions; atomic task files; resume after SIGKILL; MPI equals threads.
#include <gtest/gtest.h>

#include <cstdlib>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "studies/regimes.hpp"
#include "studies/runner.hpp"
#include "libsim/core/cpu_time.hpp"
#include "libsim/core/errors.hpp"
#include "shell.hpp"

using namespace granflow::studies;
namespace fs = std::filesystem;
using granflow::test::kGranflow;

namespace {

std::vector<Task> tasks(int n) {
  std::vector<Task> t;
  for (int k = 0; k < n; ++k) t.push_back({"task" + std::to_string(k), "input " + std::to_string(k)});
  return t;
}

// A made-up task: its value from its seed; later tasks finish first.
Record fake(std::size_t i, int n) {
  std::this_thread::sleep_for(std::chrono::milliseconds(2 * (n - static_cast<int>(i))));
  Record r;
  r.set("seed", static_cast<std::int64_t>(task_seed(7, "task" + std::to_string(i))));
  r.set("x", 1.0 / 3.0 + static_cast<double>(i));
  return r;
}

RegimesOptions small_regimes() {
  RegimesOptions o;
  o.sin_theta = {0.1, 0.125, 0.3};
  o.u0 = {1.0, 4.0};
  o.repeats = 2;
  o.t_max = 150.0;
  o.study.runner.quiet = true;
  return o;
}

// The command line of small_regimes().
const std::string kSmall = " regimes --sin-theta 0.1,0.125,0.3 --u0 1,4 --repeats 2 --t-max 150";

std::size_t task_files(const std::string& dir) {
  std::size_t n = 0;
  if (!fs::exists(dir + "/tasks")) return 0;
  for (const auto& e : fs::directory_iterator(dir + "/tasks"))
    if (e.path().extension() == ".txt") ++n;
  return n;
}

}  // namespace

TEST(Runner, ResultsInTaskOrderWhateverTheThreads) {
  const int n = 12;
  const auto t = tasks(n);
  RunnerOptions o;
  o.quiet = true;
  std::vector<std::string> texts;
  for (int jobs : {1, 2, 5}) {
    o.jobs = jobs;
    const auto e = run_ensemble(t, [&](std::size_t i) { return fake(i, n); }, o);
    ASSERT_EQ(e.results.size(), static_cast<std::size_t>(n));
    EXPECT_EQ(e.jobs, jobs);
    std::string all;
    for (std::size_t i = 0; i < e.results.size(); ++i) {
      EXPECT_EQ(e.results[i].real("x"), 1.0 / 3.0 + static_cast<double>(i));  // bit for bit through the text form
      all += e.results[i].to_text();
    }
    texts.push_back(all);
  }
  EXPECT_EQ(texts[0], texts[1]);
  EXPECT_EQ(texts[0], texts[2]);
}

// A task whose input is refused stops the study with the task named (its
// point and seed), still an input error (exit 2); any other failure passes
// through as it was. The tasks finished before it are kept.
TEST(Runner, ARefusedTaskIsNamedInTheError) {
  const auto t = tasks(4);
  const std::string dir = granflow::test::temp_dir("refused");
  RunnerOptions o;
  o.quiet = true;
  o.jobs = 1;
  o.dir = dir;
  auto work = [&](std::size_t i) {
    if (i == 2) throw granflow::sim::InputError("scene.rho = 9: no place for disk 3");
    return fake(i, 4);
  };
  try {
    (void)run_ensemble(t, work, o);
    FAIL() << "no error";
  } catch (const granflow::sim::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "task task2: scene.rho = 9: no place for disk 3");
  }
  EXPECT_EQ(task_files(dir), 2u);  // tasks 0 and 1, run before it on one worker
  o.dir.clear();
  try {
    (void)run_ensemble(t, [&](std::size_t i) -> Record {
      if (i == 1) throw std::runtime_error("out of cheese");
      return fake(i, 4);
    }, o);
    FAIL() << "no error";
  } catch (const granflow::sim::InputError&) {
    FAIL() << "a failure that is not the input's became an input error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "out of cheese");
  }
}

// A study whose seed draws no room for its disks says which run, and exits 2.
TEST(Runner, AStudyNamesTheRunWhoseInitialConditionFailed) {
  const std::string dir = granflow::test::temp_dir("no-room");
  const auto r = granflow::test::shell(kGranflow + " scaling-study --L 10.02 --rho 3 --seeds 1 --t-end 2 --transient 1 -j 1 -q -o " +
                                       dir + " 2>&1");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(r.out, "granflow scaling-study: error: task L10.02_rho3_s0: scene.rho = 2.9940119760479043: no place for disk "
                   "20 without overlap after 1000 draws; rho is too high for alpha = 3 (raise scene.alpha)\n");
}

// A --set key that the study then sets itself would be dropped without a
// word: it is refused, naming the key and the study's value; a key the study
// leaves alone is taken. The placement failure above is cured by the study's
// own option (--alpha), which its message leads to.
TEST(Runner, AStudyRefusesASetKeyItWouldOverride) {
  const std::string small = " scaling-study --L 10.02 --rho 3 --seeds 1 --t-end 2 --transient 1 -j 1 -q";
  const auto alpha = granflow::test::shell(kGranflow + small + " --set scene.alpha=8 2>&1");
  EXPECT_EQ(alpha.code, 2) << alpha.out;
  EXPECT_EQ(alpha.out, "granflow scaling-study: error: --set scene.alpha=8: the study sets scene.alpha itself (here "
                       "alpha = 3), so the key would be ignored; the study's own options set it (--help)\n");
  // A value the study's scene could not even take is refused the same way, not by its own error.
  const auto rho = granflow::test::shell(kGranflow + small + " --set scene.rho=100 2>&1");
  EXPECT_EQ(rho.code, 2) << rho.out;
  EXPECT_EQ(rho.out, "granflow scaling-study: error: --set scene.rho=100: the study sets scene.rho itself, so the key "
                     "would be ignored; the study's own options set it (--help)\n");  // rho is stored as n: no line to quote
  const auto cured = granflow::test::shell(kGranflow + small + " --alpha 8 --set numerics.free_flight=step 2>&1");
  EXPECT_EQ(cured.code, 0) << cured.out;
  EXPECT_NE(cured.out.find("10.02    3     0  30  completed"), std::string::npos) << cured.out;
  const auto t_end = granflow::test::shell(kGranflow + kSmall + " --set scene.t_end=5 2>&1");
  EXPECT_EQ(t_end.code, 2) << t_end.out;
  EXPECT_EQ(t_end.out, "granflow regimes: error: --set scene.t_end=5: the study sets scene.t_end itself (here t_end = "
                       "150), so the key would be ignored; the study's own options set it (--help)\n");
}

// Longest processing time first: on one worker the tasks run in decreasing
// cost (ties in task order), and the results still come back in task order.
TEST(Runner, StartsTheCostliestTasksFirst) {
  std::vector<Task> t = tasks(6);
  const double cost[] = {1.0, 5.0, 0.0, 5.0, 9.0, 2.0};
  for (std::size_t i = 0; i < t.size(); ++i) t[i].cost = cost[i];
  RunnerOptions o;
  o.quiet = true;
  o.jobs = 1;
  std::vector<std::size_t> ran;
  const auto e = run_ensemble(t, [&](std::size_t i) {
    ran.push_back(i);
    Record r;
    r.set("i", static_cast<std::int64_t>(i));
    return r;
  }, o);
  EXPECT_EQ(ran, (std::vector<std::size_t>{4, 1, 3, 5, 0, 2}));
  ASSERT_EQ(e.results.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(e.results[i].integer("i"), static_cast<std::int64_t>(i));
}

TEST(Runner, SeedsDeriveFromStudySeedAndTaskId) {
  EXPECT_EQ(task_seed(1, "a"), task_seed(1, "a"));
  EXPECT_NE(task_seed(1, "a"), task_seed(1, "b"));
  EXPECT_NE(task_seed(1, "a"), task_seed(2, "a"));
  EXPECT_LT(task_seed(1, "a"), 1ULL << 63);  // fits scene.seed
}

TEST(Runner, StoresTasksAndReusesThem) {
  const std::string dir = granflow::test::temp_dir("store");
  const int n = 6;
  const auto t = tasks(n);
  RunnerOptions o;
  o.quiet = true;
  o.dir = dir;
  o.jobs = 2;
  std::atomic<int> calls{0};
  auto work = [&](std::size_t i) {
    ++calls;
    return fake(i, n);
  };
  const auto first = run_ensemble(t, work, o);
  EXPECT_EQ(first.computed, 6u);
  EXPECT_EQ(task_files(dir), 6u);
  fs::remove(dir + "/tasks/task2.txt");
  calls = 0;
  const auto second = run_ensemble(t, work, o);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(second.reused, 5u);
  for (int i = 0; i < n; ++i) EXPECT_EQ(first.results[i].to_text(), second.results[i].to_text());
  // Another input under the same id: refused, not silently mixed.
  auto changed = t;
  changed[3].input = "something else";
  EXPECT_THROW(run_ensemble(changed, work, o), granflow::sim::InputError);
  // A task that throws stops the study and the error comes back.
  RunnerOptions fresh = o;
  fresh.dir.clear();
  EXPECT_THROW(run_ensemble(t, [](std::size_t i) -> Record {
                 if (i == 3) throw std::runtime_error("boom");
                 return Record{};
               }, fresh),
               std::runtime_error);
  fs::remove_all(dir);
}

// What a task took is stored beside its result, never in it: the result's
// bytes must not depend on the machine.
TEST(Runner, EachTaskRunNowHasItsCpuTimeBesideItsResult) {
  const std::string dir = granflow::test::temp_dir("cost");
  const int n = 4;
  const auto t = tasks(n);
  RunnerOptions o;
  o.quiet = true;
  o.dir = dir;
  o.jobs = 2;
  // Task i burns (i + 1) x 20 ms of its thread's CPU time.
  auto work = [&](std::size_t i) {
    const double c0 = granflow::sim::thread_cpu_seconds();
    volatile double sink = 0.0;
    while (granflow::sim::thread_cpu_seconds() - c0 < 0.02 * static_cast<double>(i + 1)) sink = sink + 1.0;
    return fake(i, n);
  };
  const auto first = run_ensemble(t, work, o);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const std::string id = "task" + std::to_string(i);
    const auto cost = Record::from_text(granflow::test::read_file(dir + "/tasks/" + id + ".cost"));
    ASSERT_TRUE(cost) << id;
    EXPECT_EQ(cost->text("task"), id);
    const double cpu = cost->real("cpu_seconds"), wall = cost->real("wall_seconds");
    EXPECT_GE(cpu, 0.02 * (i + 1) - 0.001) << id;
    EXPECT_LT(cpu, 0.02 * (i + 1) + 0.5) << id;
    EXPECT_GE(wall + 0.002, cpu) << id;  // one thread cannot use more CPU than time passed (to the files' rounding)
    sum += cpu;
    EXPECT_EQ(granflow::test::read_file(dir + "/tasks/" + id + ".txt").find("seconds"), std::string::npos) << id;
  }
  EXPECT_NEAR(first.cpu_seconds, sum, 0.01);
  EXPECT_EQ(task_files(dir), static_cast<std::size_t>(n));  // the cost files are not results
  // Reused: nothing run, and the cost files are those of the run that computed them.
  const std::string kept = granflow::test::read_file(dir + "/tasks/task3.cost");
  const auto second = run_ensemble(t, work, o);
  EXPECT_EQ(second.computed, 0u);
  EXPECT_EQ(second.cpu_seconds, 0.0);
  EXPECT_EQ(granflow::test::read_file(dir + "/tasks/task3.cost"), kept);
  fs::remove_all(dir);
}

TEST(Runner, AStudyGivesTheSameBitsOnOneAndTwoThreads) {
  RegimesOptions o = small_regimes();
  o.study.runner.jobs = 1;
  const auto one = run_regimes(o);
  o.study.runner.jobs = 2;
  const auto two = run_regimes(o);
  EXPECT_EQ(regimes_json(one).dump(), regimes_json(two).dump());
  EXPECT_EQ(regimes_table(one), regimes_table(two));
}

TEST(Runner, ResumesAStudyKilledWithSigkill) {
  const std::string dir = granflow::test::temp_dir("resume");
  const std::string killed = dir + "/killed", whole = dir + "/whole";
  // The uninterrupted study, for the table to match.
  const auto ref = granflow::test::shell(kGranflow + kSmall + " -j 1 -q -o " + whole);
  ASSERT_EQ(ref.code, 0) << ref.out;
  const std::size_t total = task_files(whole);
  ASSERT_EQ(total, 12u);
  // The same study, killed with SIGKILL once its first tasks are stored.
  const std::string start = kGranflow + kSmall + " -j 1 -q -o " + killed + " > " + dir + "/killed.out 2>&1 & echo $!";
  const auto pid = granflow::test::shell(start);
  ASSERT_EQ(pid.code, 0);
  const std::string p = pid.out.substr(0, pid.out.find('\n'));
  for (int k = 0; k < 3000 && task_files(killed) < 2; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  granflow::test::shell("kill -9 " + p + " 2> /dev/null; while kill -0 " + p + " 2> /dev/null; do sleep 0.01; done");
  const std::size_t before = task_files(killed);
  EXPECT_GE(before, 2u);
  EXPECT_LT(before, total) << "the study finished before it could be killed";
  // The rerun reuses what was stored and prints the same table.
  const auto again = granflow::test::shell(kGranflow + kSmall + " -j 2 -o " + killed + " 2> " + dir + "/again.err");
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_EQ(again.out, ref.out);
  const std::string err = granflow::test::read_file(dir + "/again.err");
  EXPECT_NE(err.find(std::to_string(before) + " reused"), std::string::npos) << err;
  // A changed setting in the same DIR is refused (exit 2), naming the problem.
  const auto other = granflow::test::shell(kGranflow + " regimes --sin-theta 0.1 --u0 1 --repeats 1 --t-max 100 -q -o " +
                                           killed + " 2>&1");
  EXPECT_EQ(other.code, 2) << other.out;
  EXPECT_NE(other.out.find("other inputs"), std::string::npos) << other.out;
  fs::remove_all(dir);
}

TEST(Runner, MpiRanksGiveTheSameResultAsThreads) {
  const std::string mpiexec = GRANFLOW_MPIEXEC;
  if (mpiexec.empty()) GTEST_SKIP() << "built without MPI (GRANFLOW_MPI off)";
  const std::string dir = granflow::test::temp_dir("mpi");
  const auto threads = granflow::test::shell(kGranflow + kSmall + " -j 2 -q --json=" + dir + "/threads.json");
  ASSERT_EQ(threads.code, 0) << threads.out;
  // Open MPI leaks in its dlopened components, which LeakSanitizer can name
  // neither by function nor by module: leak checking is off for the ranks
  // only (a no-op outside a sanitizer build; the threaded run keeps it).
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string no_leaks = "ASAN_OPTIONS='" + std::string(asan ? asan : "") + ":detect_leaks=0' ";
  const auto mpi = granflow::test::shell(no_leaks + mpiexec + " -np 2 --oversubscribe --allow-run-as-root " + kGranflow + kSmall +
                                         " -o " + dir + "/mpi --json=" + dir + "/mpi.json 2> " + dir + "/mpi.err");
  ASSERT_EQ(mpi.code, 0) << mpi.out << granflow::test::read_file(dir + "/mpi.err");
  EXPECT_EQ(mpi.out, threads.out);  // the table
  EXPECT_EQ(granflow::test::read_file(dir + "/mpi.json"), granflow::test::read_file(dir + "/threads.json"));
  const std::string err = granflow::test::read_file(dir + "/mpi.err");
  EXPECT_NE(err.find("x 2 ranks"), std::string::npos) << err;
  EXPECT_EQ(task_files(dir + "/mpi"), 12u);  // rank 0 stored every task, whoever ran it
  // and every task's cost, sent with its result
  std::size_t costs = 0;
  for (const auto& e : fs::directory_iterator(dir + "/mpi/tasks"))
    if (e.path().extension() == ".cost") {
      const auto cost = Record::from_text(granflow::test::read_file(e.path().string()));
      ASSERT_TRUE(cost) << e.path();
      EXPECT_GT(cost->real("cpu_seconds"), 0.0) << e.path();
      EXPECT_EQ(cost->text("task") + ".cost", e.path().filename().string());
      ++costs;
    }
  EXPECT_EQ(costs, 12u);
  fs::remove_all(dir);
}
