#pragma once
// The study options the studies' tests run with: no progress lines on the
// test's output and a set number of worker threads rather than every core
// (the default), so a test takes the same time on any machine.
#include "studies/common.hpp"

namespace granflow::test {

inline studies::StudyOptions quiet_study(int jobs) {
  studies::StudyOptions s;
  s.runner.quiet = true;
  s.runner.jobs = jobs;
  return s;
}

}  // namespace granflow::test
