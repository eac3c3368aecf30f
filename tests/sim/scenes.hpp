#pragma once
// Scenes for tests, written as the overrides a user would pass with --set.
#include <cstdlib>
#include <string>
#include <vector>

#include "libsim/scene/scene.hpp"

namespace granflow::test {

// Every scene here runs in the default mode (free-flight jumps), or with
// GRANFLOW_TEST_FREE_FLIGHT=step (the ctest entry sim.step.*) stepped: the
// hard cases must hold in both modes.
inline sim::Scene scene(std::vector<std::string> sets) {
  if (const char* mode = std::getenv("GRANFLOW_TEST_FREE_FLIGHT"); mode && *mode)
    sets.push_back(std::string("numerics.free_flight=") + mode);
  return sim::parse_scene_text("", "test", sets);
}

// Two free disks (no gravity, no base) approaching head-on along x at relative speed 2 u.
inline std::vector<std::string> free_pair(double gap, double u, double y_offset = 0.0) {
  return {"scene.n=2", "effects.gravity=off", "effects.base=off", "initial.layout=list",
          "initial.x=5," + std::to_string(5.0 + 1.0 + gap), "initial.y=5," + std::to_string(5.0 + y_offset),
          "initial.u=" + std::to_string(u) + ",0", "initial.v=0,0", "output.track=1,2"};
}

}  // namespace granflow::test
