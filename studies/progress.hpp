#pragma once
// Progress of a long job on stderr, nothing when quiet: Progress (a fraction
// done: a bar with ETA on a terminal, a plain line every 10% otherwise; granflow
// run) and TaskProgress (the tasks of a study's ensemble).
#include <unistd.h>

#include <chrono>
#include <algorithm>
#include <cstdio>
#include <string>

namespace granflow::studies {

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

// A study's ensemble on stderr: tasks done, running, left, ETA (run_ensemble).
class TaskProgress {
 public:
  TaskProgress(std::string label, bool quiet, std::size_t total, std::size_t reused)
      : label_(std::move(label)), quiet_(quiet), tty_(isatty(2) != 0), total_(total), reused_(reused) {}

  void show(std::size_t done_now, std::size_t running, bool final_line = false) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const std::size_t done = reused_ + done_now, left = total_ - done - running;
    if (!final_line) {
      // On a terminal: twice a second. Into a file: the first line, then every
      // tenth of the tasks or every minute.
      const double since = std::chrono::duration<double>(now - last_).count();
      const bool due = tty_ ? since >= 0.5
                            : (!shown_ || since >= 60.0 || done * 10 / std::max<std::size_t>(total_, 1) > decile_);
      if (!due) return;
    } else if (!tty_ && shown_ && done == last_done_ && running == 0) {
      return;  // the last line said it all
    }
    last_done_ = done;
    decile_ = done * 10 / std::max<std::size_t>(total_, 1);
    last_ = now;
    shown_ = true;
    std::string eta = "-";
    const std::size_t todo = total_ - reused_;
    if (done_now > 0 && todo > done_now) eta = clock_text(elapsed * static_cast<double>(todo - done_now) / static_cast<double>(done_now));
    else if (todo == done_now) eta = "0m00s";
    char line[512];
    std::snprintf(line, sizeof line, "%s: %zu/%zu tasks done%s, %zu running, %zu left; elapsed %s, ETA %s", label_.c_str(),
                  done, total_, reused_ ? (" (" + std::to_string(reused_) + " from an earlier run)").c_str() : "", running,
                  left, clock_text(elapsed).c_str(), eta.c_str());
    if (tty_) std::fprintf(stderr, "\r%s\033[K%s", line, final_line ? "\n" : "");
    else std::fprintf(stderr, "%s\n", line);
    std::fflush(stderr);
  }

 private:
  std::string label_;
  bool quiet_, tty_;
  std::size_t total_, reused_;
  std::size_t decile_ = 0, last_done_ = 0;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = std::chrono::steady_clock::now();
};

}  // namespace granflow::studies
