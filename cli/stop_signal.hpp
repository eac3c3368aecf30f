#pragma once
// SIGINT and SIGTERM during `granflow run`: the handler only records the
// signal (all it may safely do); the run's progress callback, called every
// 4096 steps at most twice a second, sees it, writes a checkpoint and throws
// Interrupted, so the stopped run resumes to the bits of an uninterrupted one.
// A second signal ends the process at once (the handler is reset after one).
#include <stdexcept>
#include <string>

namespace granflow::cli {

void catch_stop_signals();
// The signal caught so far (SIGINT or SIGTERM), else 0.
int stop_signal();

struct Interrupted : std::runtime_error {
  int signal;
  explicit Interrupted(int sig) : std::runtime_error("interrupted by signal " + std::to_string(sig)), signal(sig) {}
};

}  // namespace granflow::cli
