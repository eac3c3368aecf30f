#include "cli/stop_signal.hpp"

#include <csignal>

namespace granflow::cli {

namespace {

volatile std::sig_atomic_t caught = 0;

void on_signal(int sig) { caught = sig; }

}  // namespace

void catch_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // a second Ctrl-C is the default one: it ends the process now
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int stop_signal() { return caught; }

}  // namespace granflow::cli
