#include "studies/runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "studies/progress.hpp"
#include "studies/mpi.hpp"
#include "libsim/core/cpu_time.hpp"
#include "libsim/core/errors.hpp"
#include "libsim/core/random.hpp"

namespace fs = std::filesystem;

namespace granflow::studies {

std::uint64_t task_seed(std::uint64_t study_seed, const std::string& task_id) {
  // Shifted to 63 bits: scene.seed is read as a signed 64-bit number.
  return sim::derive_seed(study_seed, fnv1a(task_id)) >> 1;
}

void write_file_atomic(const std::string& path, const std::string& text) {
  // The temporary name is unique per process and thread, so concurrent writers never share one.
  std::ostringstream tmp;
  tmp << path << ".tmp." << ::getpid() << "." << std::hash<std::thread::id>{}(std::this_thread::get_id());
  {
    std::ofstream f(tmp.str(), std::ios::binary | std::ios::trunc);
    if (!f) throw sim::InputError("cannot write '" + tmp.str() + "'");
    f << text;
    f.flush();
    if (!f) throw sim::InputError("cannot write '" + tmp.str() + "' (disk full?)");
  }
  std::error_code ec;
  fs::rename(tmp.str(), path, ec);
  if (ec) throw sim::InputError("cannot rename '" + tmp.str() + "' to '" + path + "': " + ec.message());
}

namespace {

using Clock = std::chrono::steady_clock;

// ---- task files: DIR/tasks/<id>.txt = "task", "input" (hash), then the result ----

std::string task_path(const std::string& dir, const Task& t, const char* ext = ".txt") {
  return dir + "/tasks/" + t.id + ext;
}

// Bumped when the task file layout changes for every study, so older task
// files are refused (as "other inputs") instead of being misread; a study
// whose own result layout changes puts its own version into its task input.
constexpr const char* kResultFormat = "granflow studies result format 1\n";
std::string input_hash(const Task& t) { return hex64(fnv1a(kResultFormat + t.input)); }

std::optional<Record> load_task(const std::string& dir, const Task& t) {
  std::ifstream f(task_path(dir, t), std::ios::binary);
  if (!f) return std::nullopt;
  std::ostringstream buf;
  buf << f.rdbuf();
  const auto rec = Record::from_text(buf.str());
  // Written by rename only, so a file is whole; a foreign or hand-edited one is simply redone.
  if (!rec || rec->entries().size() < 2 || rec->entries()[0].first != "task" || rec->entries()[1].first != "input")
    return std::nullopt;
  if (rec->entries()[0].second != t.id) return std::nullopt;
  if (rec->entries()[1].second != input_hash(t))
    throw sim::InputError("'" + task_path(dir, t) + "' holds task " + t.id +
                          " computed with other inputs (another grid setting, t_max, seed...): use a new -o DIR, "
                          "or remove the old one to start afresh");
  Record out;
  for (std::size_t k = 2; k < rec->entries().size(); ++k) out.set(rec->entries()[k].first, rec->entries()[k].second);
  return out;
}

void save_task(const std::string& dir, const Task& t, const Record& result) {
  if (dir.empty()) return;
  Record file;
  file.set("task", t.id);
  file.set("input", input_hash(t));
  write_file_atomic(task_path(dir, t), file.to_text() + result.to_text());
}

// ---- DIR/tasks/<id>.cost: what a task took, beside its result ----
// Kept out of the result file so that a study's results are the same bytes on
// any machine; written after it, so a cost file never names a missing result.
// A reused task keeps the cost file of the run that computed it.
struct TaskCost {
  double cpu = 0.0, wall = 0.0;
};
void save_cost(const std::string& dir, const Task& t, const TaskCost& cost) {
  if (dir.empty()) return;
  Record file;
  file.set("task", t.id);
  file.set("cpu_seconds", cost.cpu);
  file.set("wall_seconds", cost.wall);
  write_file_atomic(task_path(dir, t, ".cost"), file.to_text());
}

// What the calling thread spends from its construction to cost().
class TaskClock {
 public:
  TaskCost cost() const {
    return {sim::thread_cpu_seconds() - cpu0_, std::chrono::duration<double>(Clock::now() - wall0_).count()};
  }

 private:
  Clock::time_point wall0_ = Clock::now();
  double cpu0_ = sim::thread_cpu_seconds();
};

// ---- the shared state of one process's workers ----

struct Shared {
  const std::vector<Task>* tasks = nullptr;
  const std::function<Record(std::size_t)>* work = nullptr;
  std::string dir;
  std::vector<std::optional<Record>>* results = nullptr;
  std::mutex m;
  std::condition_variable cv;
  std::size_t done = 0, running = 0;
  double cpu_seconds = 0.0;  // of the tasks finished here and received from other ranks
  std::exception_ptr error;
  std::atomic<bool> abort{false};

  void fail(std::exception_ptr e) {
    std::lock_guard lock(m);
    --running;
    if (!error) error = std::move(e);
    abort = true;
  }

  // Runs task i here and stores its result (file and memory).
  void execute(std::size_t i) {
    {
      std::lock_guard lock(m);
      ++running;
    }
    try {
      const TaskClock clock;
      Record r = (*work)(i);
      const TaskCost cost = clock.cost();
      // Through the text form, as a reused or received result would come: same bits either way.
      Record back = *Record::from_text(r.to_text());
      save_task(dir, (*tasks)[i], back);
      save_cost(dir, (*tasks)[i], cost);
      std::lock_guard lock(m);
      (*results)[i] = std::move(back);
      cpu_seconds += cost.cpu;
      ++done;
      --running;
    } catch (const sim::InputError& e) {
      // One run of many refused its input (a seed's initial condition with
      // no room for its disks, say): the message names the task, so the user
      // knows which point and seed, as the MPI workers' message does.
      fail(std::make_exception_ptr(sim::InputError("task " + (*tasks)[i].id + ": " + e.what())));
    } catch (...) {
      fail(std::current_exception());
    }
    cv.notify_all();
  }
};

int resolve_jobs(int jobs) {
  if (jobs > 0) return jobs;
  if (mpi::active()) return 1;
  const unsigned hc = std::thread::hardware_concurrency();
  return hc ? static_cast<int>(hc) : 1;
}

// Message tags and layout: up (worker -> rank 0) = int64 task (-1: none),
// char want (a new task), char bye (finished), double CPU seconds and double
// wall seconds of the task, then the result text; down (rank 0 -> worker) =
// int64 task, -1 when none is left.
constexpr int kUp = 71, kDown = 72;
constexpr std::size_t kUpHeader = 26;

std::string up_message(std::int64_t task, bool want, bool bye, const std::string& text = {}, const TaskCost& cost = {}) {
  std::string m(kUpHeader, '\0');
  std::memcpy(m.data(), &task, 8);
  m[8] = want ? 1 : 0;
  m[9] = bye ? 1 : 0;
  std::memcpy(m.data() + 10, &cost.cpu, 8);
  std::memcpy(m.data() + 18, &cost.wall, 8);
  return m + text;
}
std::string down_message(std::int64_t task) {
  std::string m(8, '\0');
  std::memcpy(m.data(), &task, 8);
  return m;
}
std::int64_t task_of(const std::string& m) {
  std::int64_t t = -1;
  if (m.size() >= 8) std::memcpy(&t, m.data(), 8);
  return t;
}

// Rank > 0: ask rank 0 for tasks, run them on `jobs` threads, send results back.
void worker_rank(Shared& sh, int jobs) {
  std::deque<std::size_t> inbox;                        // tasks given to this rank, not started
  struct Finished {
    std::size_t task;
    std::string text;
    TaskCost cost;
  };
  std::deque<Finished> outbox;  // finished, not yet sent
  bool stop = false, no_more = false;
  std::vector<std::thread> threads;
  std::mutex qm;
  std::condition_variable qcv;
  for (int k = 0; k < jobs; ++k)
    threads.emplace_back([&] {
      while (true) {
        std::size_t i;
        {
          std::unique_lock lock(qm);
          qcv.wait(lock, [&] { return !inbox.empty() || stop; });
          if (inbox.empty()) return;
          i = inbox.front();
          inbox.pop_front();
        }
        std::string text;
        const TaskClock clock;
        try {
          text = (*sh.work)(i).to_text();
        } catch (const std::exception& e) {
          std::fprintf(stderr, "granflow: rank %d, task %s: %s\n", mpi::rank(), (*sh.tasks)[i].id.c_str(), e.what());
          mpi::abort_all(1);
        }
        const TaskCost cost = clock.cost();
        {
          std::lock_guard lock(qm);
          outbox.push_back({i, std::move(text), cost});
        }
        qcv.notify_all();
      }
    });
  std::size_t in_flight = 0;
  auto ask = [&](std::int64_t finished, const std::string& text, const TaskCost& cost) {
    mpi::send(0, kUp, up_message(finished, !no_more, false, text, cost));
    if (no_more) return;
    const std::int64_t next = task_of(mpi::receive(0, kDown));
    if (next < 0) {
      no_more = true;
      return;
    }
    {
      std::lock_guard lock(qm);
      inbox.push_back(static_cast<std::size_t>(next));
    }
    ++in_flight;
    qcv.notify_all();
  };
  while (!no_more && in_flight < static_cast<std::size_t>(jobs)) ask(-1, {}, {});
  while (in_flight > 0) {
    Finished out;
    {
      std::unique_lock lock(qm);
      qcv.wait(lock, [&] { return !outbox.empty(); });
      out = std::move(outbox.front());
      outbox.pop_front();
    }
    --in_flight;
    ask(static_cast<std::int64_t>(out.task), out.text, out.cost);
    while (!no_more && in_flight < static_cast<std::size_t>(jobs)) ask(-1, {}, {});
  }
  mpi::send(0, kUp, up_message(-1, false, true));
  {
    std::lock_guard lock(qm);
    stop = true;
  }
  qcv.notify_all();
  for (auto& t : threads) t.join();
}

EnsembleOutcome run_ensemble_here(const std::vector<Task>& tasks, const std::function<Record(std::size_t)>& work,
                                  const RunnerOptions& options) {
  const auto t0 = Clock::now();
  EnsembleOutcome out;
  out.ranks = mpi::active() ? mpi::size() : 1;
  out.jobs = resolve_jobs(options.jobs);
  const bool root = !mpi::active() || mpi::rank() == 0;
  out.root = root;
  {
    std::set<std::string> seen;
    for (const auto& t : tasks) {
      if (t.id.empty() || t.id.find_first_of("/ \t\n") != std::string::npos)
        throw std::logic_error("task id '" + t.id + "' is not a file name");
      if (!seen.insert(t.id).second) throw std::logic_error("task id '" + t.id + "' given twice");
    }
  }

  Shared sh;
  sh.tasks = &tasks;
  sh.work = &work;
  sh.dir = root ? options.dir : std::string();
  std::vector<std::optional<Record>> results(tasks.size());
  sh.results = &results;

  if (!root) {
    worker_rank(sh, out.jobs);
    out.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
  }

  // Rank 0 (or the only process): what is already done, then the rest.
  std::vector<std::size_t> pending;
  if (!options.dir.empty()) {
    std::error_code ec;
    fs::create_directories(options.dir + "/tasks", ec);
    if (ec) throw sim::InputError("cannot create '" + options.dir + "/tasks': " + ec.message());
  }
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (!options.dir.empty())
      if (auto r = load_task(options.dir, tasks[i])) {
        results[i] = std::move(*r);
        ++out.reused;
        continue;
      }
    pending.push_back(i);
  }
  // Longest first: with the costs known, the workers finish close together.
  std::stable_sort(pending.begin(), pending.end(), [&](std::size_t a, std::size_t b) { return tasks[a].cost > tasks[b].cost; });
  TaskProgress progress(options.label, options.quiet, tasks.size(), out.reused);
  std::atomic<std::size_t> next{0};  // into pending: local threads and remote ranks draw from it alike
  auto draw = [&]() -> std::optional<std::size_t> {
    if (sh.abort) return std::nullopt;
    const std::size_t k = next++;
    if (k >= pending.size()) return std::nullopt;
    return pending[k];
  };

  std::vector<std::thread> threads;
  const int local = out.jobs;
  for (int k = 0; k < local && !pending.empty(); ++k)
    threads.emplace_back([&] {
      while (auto i = draw()) sh.execute(*i);
    });

  out.tasks_per_rank.assign(static_cast<std::size_t>(out.ranks), 0);
  if (mpi::active()) {
    // Hand out tasks to the other ranks and gather their results, polling
    // (a blocking receive would spin a core the workers need).
    int byes = 0, remote_running = 0;
    while (byes < mpi::size() - 1) {
      int from = 0;
      std::string msg;
      if (!mpi::try_receive(kUp, from, msg)) {
        std::size_t d, r;
        {
          std::lock_guard lock(sh.m);
          d = sh.done;
          r = sh.running;
        }
        progress.show(d, r + static_cast<std::size_t>(remote_running));
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        continue;
      }
      const std::int64_t finished = task_of(msg);
      const bool want = msg.size() > 8 && msg[8] != 0, bye = msg.size() > 9 && msg[9] != 0;
      if (finished >= 0) {
        const auto i = static_cast<std::size_t>(finished);
        TaskCost cost;
        if (msg.size() >= kUpHeader) {
          std::memcpy(&cost.cpu, msg.data() + 10, 8);
          std::memcpy(&cost.wall, msg.data() + 18, 8);
        }
        auto rec = msg.size() >= kUpHeader ? Record::from_text(std::string_view(msg).substr(kUpHeader)) : std::nullopt;
        if (!rec) {
          std::fprintf(stderr, "granflow: rank %d sent a damaged result for task %s\n", from, tasks[i].id.c_str());
          mpi::abort_all(1);
        }
        try {
          save_task(options.dir, tasks[i], *rec);
          save_cost(options.dir, tasks[i], cost);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "granflow: %s\n", e.what());
          mpi::abort_all(1);
        }
        std::lock_guard lock(sh.m);
        results[i] = std::move(*rec);
        sh.cpu_seconds += cost.cpu;
        ++sh.done;
        --remote_running;
        ++out.tasks_per_rank[static_cast<std::size_t>(from)];
      }
      if (bye) ++byes;
      if (want) {
        const auto i = draw();
        mpi::send(from, kDown, down_message(i ? static_cast<std::int64_t>(*i) : -1));
        if (i) ++remote_running;
      }
    }
  } else {
    std::unique_lock lock(sh.m);
    while (sh.done < pending.size() && !(sh.abort && sh.running == 0)) {
      sh.cv.wait_for(lock, std::chrono::milliseconds(500));
      const std::size_t d = sh.done, r = sh.running;
      lock.unlock();
      progress.show(d, r);
      lock.lock();
    }
  }
  for (auto& t : threads) t.join();
  if (sh.error) {
    if (mpi::active()) {
      try {
        std::rethrow_exception(sh.error);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "granflow: %s\n", e.what());
      }
      mpi::abort_all(1);
    }
    std::rethrow_exception(sh.error);
  }
  progress.show(sh.done, 0, true);
  out.computed = sh.done;
  out.cpu_seconds = sh.cpu_seconds;
  std::size_t remote = 0;
  for (std::size_t k = 1; k < out.tasks_per_rank.size(); ++k) remote += out.tasks_per_rank[k];
  out.tasks_per_rank[0] = sh.done - remote;
  out.results.reserve(tasks.size());
  for (auto& r : results) {
    if (!r) throw std::logic_error("a task ended without a result");
    out.results.push_back(std::move(*r));
  }
  out.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace

EnsembleOutcome run_ensemble(const std::vector<Task>& tasks, const std::function<Record(std::size_t)>& work,
                             const RunnerOptions& options) {
  if (!mpi::active()) return run_ensemble_here(tasks, work, options);
  // Under MPI an error on one rank would leave the others waiting for
  // messages that never come: say what it was and take every rank down.
  try {
    return run_ensemble_here(tasks, work, options);
  } catch (const sim::InputError& e) {
    std::fprintf(stderr, "granflow: error: %s\n", e.what());
    mpi::abort_all(2);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granflow: error: %s\n", e.what());
    mpi::abort_all(1);
  }
}

}  // namespace granflow::studies
