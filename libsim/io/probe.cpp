#include "libsim/io/probe.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <new>
#include <stdexcept>

#include "libsim/core/errors.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define GRANFLOW_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GRANFLOW_ASAN 1
#endif
#endif

namespace granflow::sim {

namespace {
// The child's exit codes: anything else (a sanitizer's exit code 1, abort's
// SIGABRT, a segfault) means the read did not end by itself.
constexpr int kReadReturned = 0;
constexpr int kReadRefused = 86;     // InputError; its message follows on the pipe
constexpr int kReadThrew = 87;       // another exception; its message follows
constexpr int kReadOutOfMemory = 88; // bad_alloc: RLIMIT_AS was reached
constexpr std::size_t kMessageLimit = 1 << 16;

// Pages of the process `pid` ("self" for this one): field 0 of statm is the
// address space, field 1 what is resident.
std::uint64_t statm_bytes(const std::string& pid, int field) {
  std::ifstream in("/proc/" + pid + "/statm");
  std::uint64_t v[2] = {0, 0};
  in >> v[0] >> v[1];
  return v[field] * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

double env_limit(const char* name, double fallback) {
  const char* e = std::getenv(name);
  if (!e || !*e) return fallback;
  double v = 0.0;
  const char* end = e + std::strlen(e);
  const auto r = std::from_chars(e, end, v);
  if (r.ec != std::errc() || r.ptr != end || !(v > 0.0) || !std::isfinite(v))
    throw InputError(std::string(name) + " = '" + e + "': must be a positive number");
  return v;
}

void write_all(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size() && done < kMessageLimit) {
    const ssize_t w = ::write(fd, s.data() + done, std::min(s.size(), kMessageLimit) - done);
    if (w <= 0) return;
    done += static_cast<std::size_t>(w);
  }
}

[[noreturn]] void run_child(const std::function<void()>& read, const ReadLimits& limits, int message_fd) {
  // The parent reports; the child's messages would only repeat them (or be a
  // sanitizer's report of HDF5's fault).
  const int null = open("/dev/null", O_WRONLY);
  if (null >= 0) dup2(null, STDERR_FILENO);
#ifndef GRANFLOW_ASAN  // ASan reserves terabytes of address space: the parent's watch of the resident size stands in
  const rlim_t cap = statm_bytes("self", 0) + limits.bytes;
  const rlimit as{cap, cap};
  setrlimit(RLIMIT_AS, &as);
#else
  (void)limits;
#endif
  int code = kReadReturned;
  try {
    read();
  } catch (const InputError& e) {
    write_all(message_fd, e.what());
    code = kReadRefused;
  } catch (const std::bad_alloc&) {
    code = kReadOutOfMemory;
  } catch (const std::exception& e) {
    write_all(message_fd, e.what());
    code = kReadThrew;
  } catch (...) {
    code = kReadThrew;
  }
  _exit(code);  // no atexit handlers, no stdio flush: the parent's buffers are its own
}

std::string megabytes(std::uint64_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MB"; }

}  // namespace

ReadLimits read_limits_for(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  const double file = ec ? 0.0 : static_cast<double>(size);
  const double mib = 1024.0 * 1024.0;
  const double seconds = env_limit("GRANFLOW_READ_SECONDS", 10.0 + file / (16.0 * mib));
  const double mb = env_limit("GRANFLOW_READ_MB", 512.0 + 16.0 * file / mib);
  return {seconds, static_cast<std::uint64_t>(mb * mib)};
}

void probe_read(const std::string& path, const std::function<void()>& read) {
  probe_read(path, read, read_limits_for(path));
}

void probe_read(const std::string& path, const std::function<void()>& read, const ReadLimits& limits) {
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) throw RunFailure(std::string("cannot make a pipe to check '") + path + "': " + std::strerror(errno));
  // The child's resident size starts as the parent's (shared pages count):
  // the limit is on what it adds.
  const std::uint64_t inherited = statm_bytes("self", 1);
  const pid_t pid = fork();
  if (pid < 0) {
    close(pipe_fd[0]);
    close(pipe_fd[1]);
    throw RunFailure(std::string("cannot fork to check '") + path + "': " + std::strerror(errno));
  }
  if (pid == 0) {
    close(pipe_fd[0]);
    run_child(read, limits, pipe_fd[1]);
  }
  close(pipe_fd[1]);
  const std::string child = std::to_string(pid);
  const auto start = std::chrono::steady_clock::now();
  std::string message;
  bool open_pipe = true;
  int status = 0;
  std::string killed_for;
  // One read of the pipe into the message; its end closes it.
  const auto read_message = [&] {
    char buf[4096];
    const ssize_t r = ::read(pipe_fd[0], buf, sizeof buf);
    if (r > 0 && message.size() < kMessageLimit) message.append(buf, static_cast<std::size_t>(r));
    if (r == 0) open_pipe = false;
    return r;
  };
  while (true) {
    // Wait on the pipe (the child's message, or its end) for at most poll_ms
    // (10 ms), then look at the child: the watch costs nothing measurable beside a read.
    pollfd p{pipe_fd[0], POLLIN, 0};
    if (open_pipe && poll(&p, 1, limits.poll_ms) > 0) {
      read_message();
    } else if (!open_pipe) {
      usleep(static_cast<useconds_t>(1000 * limits.poll_ms));
    }
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) {
      // The child may have written its message and ended between the poll
      // and the wait: what it wrote is all in the pipe now. Read while the
      // pipe has data (never blocking: another fork may hold its write end).
      pollfd q{pipe_fd[0], POLLIN, 0};
      while (open_pipe && poll(&q, 1, 0) > 0)
        if (read_message() < 0 && errno != EINTR) break;
      break;
    }
    if (w < 0 && errno != EINTR) {
      close(pipe_fd[0]);
      throw RunFailure(std::string("cannot wait for the check of '") + path + "': " + std::strerror(errno));
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::uint64_t resident = statm_bytes(child, 1);
    if (elapsed > limits.seconds) {
      char s[32];
      std::snprintf(s, sizeof s, "%g", limits.seconds);
      killed_for = std::string("reading it did not end within ") + s + " s";
    } else if (resident > inherited + limits.bytes) {
      killed_for = "reading it took more than " + megabytes(limits.bytes) + " of memory";
    }
    if (!killed_for.empty()) {
      kill(pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      break;
    }
  }
  close(pipe_fd[0]);
  const std::string refused = "): a damaged or crafted file; refused, nothing was changed";
  if (!killed_for.empty())
    throw InputError("'" + path + "': " + killed_for + " (stopped; limits: GRANFLOW_READ_SECONDS, GRANFLOW_READ_MB" +
                     refused);
  if (WIFEXITED(status)) {
    switch (WEXITSTATUS(status)) {
      case kReadReturned: return;
      case kReadRefused: throw InputError(message);
      case kReadThrew: throw std::runtime_error(message);
      case kReadOutOfMemory:
        throw InputError("'" + path + "': reading it took more than " + megabytes(limits.bytes) +
                         " of memory (stopped; limits: GRANFLOW_READ_SECONDS, GRANFLOW_READ_MB" + refused);
      default: break;
    }
  }
  const std::string how = WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status))
                                              : "exit code " + std::to_string(WEXITSTATUS(status));
  throw InputError("'" + path + "': the HDF5 library crashed reading it (" + how + refused);
}

}  // namespace granflow::sim
