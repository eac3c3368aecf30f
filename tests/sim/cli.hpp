#pragma once
// Runs the granflow program as a user would and captures what it says.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>
#include <unistd.h>

#include "../common/temp_dir.hpp"

namespace granflow::test {

struct Result {
  int code;
  std::string output;  // stdout and stderr together
};

inline Result granflow(const std::string& args) {
  const std::string cmd = std::string(GRANFLOW_BIN) + " " + args + " 2>&1";
  Result r{-1, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t got;
  while ((got = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), got);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// A shell command line as given (for env assignments, timeout, pipes).
inline Result granflow_shell(const std::string& line) {
  Result r{-1, {}};
  FILE* p = popen((line + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t got;
  while ((got = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), got);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : (WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1);
  return r;
}

inline std::string temp_dir(const std::string& name) { return fresh_temp_dir("granflow-test-", name); }

}  // namespace granflow::test
