#pragma once
// `granflow run --thermo N`: one line per thermo row on stdout, under a header,
// with the rate (simulated time per wall second since the previous line). The
// rate is the one column the run file does not keep: it is the machine's, and
// the file's datasets are the same bits for the same scene.
#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "libsim/observe/thermo.hpp"
#include "libsim/scene/scene.hpp"

namespace granflow::cli {

class ThermoPrinter {
 public:
  // clear_bar: the progress bar is drawn on this terminal; wipe its line first.
  explicit ThermoPrinter(bool clear_bar) : clear_bar_(clear_bar) {}
  void operator()(const sim::ThermoRow& r) {
    const auto now = std::chrono::steady_clock::now();
    if (clear_bar_) std::fprintf(stderr, "\r\033[K");
    if (!header_done_) {
      std::printf("# %10s %14s %14s %14s %14s %9s %12s\n", "t", "mean_E", "mean_vx", "mean_vy", "T_gran", "contacts",
                  "rate(tau/s)");
      header_done_ = true;
    }
    const double wall = std::chrono::duration<double>(now - last_).count();
    const bool have_rate = seen_ && wall > 0.0;
    std::printf("  %10.6g %14.8g %14.8g %14.8g %14.8g %9lld ", r.time, r.mean_E, r.mean_vx, r.mean_vy, r.T_gran,
                static_cast<long long>(r.contacts));
    if (have_rate) std::printf("%12.4g\n", (r.time - last_time_) / wall);
    else std::printf("%12s\n", "-");
    std::fflush(stdout);
    last_ = now;
    last_time_ = r.time;
    seen_ = true;
  }

 private:
  bool clear_bar_, header_done_ = false, seen_ = false;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  double last_time_ = 0.0;
};

}  // namespace granflow::cli
