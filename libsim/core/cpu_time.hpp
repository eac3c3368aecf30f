#pragma once
// CPU time of the calling thread: what a benchmark window or a study's task
// cost, whatever else the machine ran meanwhile (wall time counts that too).
#include <ctime>

namespace granflow::sim {

inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace granflow::sim
