#include "libsim/io/probe.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>

#include "libsim/core/errors.hpp"

namespace granflow::sim {

namespace {
// The child's exit codes: anything else (a sanitizer's exit code 1, abort's
// SIGABRT, a segfault) means the read did not end by itself.
constexpr int kReadReturned = 0;
constexpr int kReadThrew = 86;
}  // namespace

void probe_read(const std::string& path, const std::function<void()>& read) {
  const pid_t pid = fork();
  if (pid < 0) throw RunFailure(std::string("cannot fork to check '") + path + "': " + std::strerror(errno));
  if (pid == 0) {
    // The parent reports; the child's messages would only repeat them (or be
    // a sanitizer's report of HDF5's fault).
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) dup2(null, STDERR_FILENO);
    int code = kReadReturned;
    try {
      read();
    } catch (...) {
      code = kReadThrew;
    }
    _exit(code);  // no atexit handlers, no stdio flush: the parent's buffers are its own
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw RunFailure(std::string("cannot wait for the check of '") + path + "': " + std::strerror(errno));
  if (WIFEXITED(status) && (WEXITSTATUS(status) == kReadReturned || WEXITSTATUS(status) == kReadThrew)) return;
  const std::string how = WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status))
                                              : "exit code " + std::to_string(WEXITSTATUS(status));
  throw InputError("'" + path + "': the HDF5 library crashed reading it (" + how +
                   "): a damaged or crafted file; refused, nothing was changed");
}

}  // namespace granflow::sim
