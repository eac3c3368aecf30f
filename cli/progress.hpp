#pragma once
// Progress of a long job on stderr: a bar with ETA on a terminal, a plain line
// every 10% otherwise, nothing when quiet.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace granflow::cli {

// A duration for a progress line: "3m07s", or "1h42m" from an hour on.
inline std::string clock_text(double seconds) {
  char buf[32];
  const long t = static_cast<long>(seconds + 0.5);
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  return buf;
}

class Progress {
 public:
  Progress(std::string label, bool quiet) : label_(std::move(label)), quiet_(quiet), tty_(isatty(2) != 0) {}
  void operator()(double fraction) {
    if (quiet_) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    if (tty_) {
      const int width = 30, filled = static_cast<int>(fraction * width);
      std::string bar(static_cast<std::size_t>(filled), '#');
      bar.resize(width, '.');
      std::fprintf(stderr, "\r%s [%s] %5.1f%%  elapsed %s  ETA %s ", label_.c_str(), bar.c_str(), 100.0 * fraction,
                   clock_text(elapsed).c_str(), clock_text(eta).c_str());
      if (fraction >= 1.0) std::fprintf(stderr, "\n");
    } else {
      const int decile = static_cast<int>(fraction * 10.0 + 1e-9);
      if (decile <= last_decile_) return;
      last_decile_ = decile;
      std::fprintf(stderr, "%s: %3d%% done, elapsed %s, ETA %s\n", label_.c_str(), decile * 10, clock_text(elapsed).c_str(),
                   clock_text(eta).c_str());
    }
    std::fflush(stderr);
  }

 private:
  std::string label_;
  bool quiet_, tty_;
  int last_decile_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace granflow::cli
