#pragma once
// Runs a shell command line and captures its stdout (stderr apart when asked).
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "../common/temp_dir.hpp"

namespace granflow::test {

struct Shell {
  int code;
  std::string out;
};

inline Shell shell(const std::string& line) {
  Shell r{-1, {}};
  FILE* p = popen(line.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  std::size_t got;
  while ((got = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), got);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : (WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1);
  return r;
}

inline std::string temp_dir(const std::string& name) { return fresh_temp_dir("granflow-studies-", name); }

inline std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

inline const std::string kGranflow = GRANFLOW_BIN;

}  // namespace granflow::test
