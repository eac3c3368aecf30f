#pragma once
// Every integrator of the registry (libsim/integrate/registry.cpp), by name:
// a test over the integrators takes its list from here, so a new integrator is
// tested without a line in the test.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "libsim/integrate/integrator.hpp"

namespace granflow::test {

inline std::vector<std::string> registry_integrators() {
  std::vector<std::string> out;
  for (const auto& e : sim::integrators()) out.emplace_back(e.name);
  return out;
}

// The test's name is the integrator's: Integrators/Conservation.X/gear6.
inline std::string integrator_name(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

}  // namespace granflow::test
