#pragma once
// Scratch directories for tests that run granflow as a user would. Each is
// made fresh (named by the test process's pid) and removed when the process
// exits with every test passed; a failing test leaves its files for a look
// (their paths are printed). Without this each run of the suite left about
// 30 MB in /tmp.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace granflow::test {

namespace detail {
inline std::vector<std::string>& made_dirs() {
  static std::vector<std::string> dirs;
  return dirs;
}
inline void remove_made_dirs() {
  const bool passed = ::testing::UnitTest::GetInstance()->Passed();
  for (const std::string& d : made_dirs()) {
    if (!passed) {
      std::fprintf(stderr, "kept for a look (a test failed): %s\n", d.c_str());
      continue;
    }
    std::error_code ec;
    std::filesystem::remove_all(d, ec);
  }
}
}  // namespace detail

// "/tmp/<prefix><name>-<pid>", empty; removed at exit as above.
inline std::string fresh_temp_dir(const std::string& prefix, const std::string& name) {
  const std::string d = "/tmp/" + prefix + name + "-" + std::to_string(::getpid());
  std::error_code ec;
  std::filesystem::remove_all(d, ec);
  std::filesystem::create_directories(d);
  auto& dirs = detail::made_dirs();
  if (dirs.empty()) std::atexit(detail::remove_made_dirs);
  dirs.push_back(d);
  return d;
}

}  // namespace granflow::test
