// The step of one or two active disks taken whole (run/active_step.hpp) is
// the step of the separate passes, to the bit, for every contact law.
#include <gtest/gtest.h>

#include <string>
#include <variant>
#include <vector>

#include "libsim/run/active_step.hpp"
#include "libsim/run/run.hpp"
#include "libsim/scene/scene.hpp"

using namespace granflow;

namespace {

// Twenty disks at rho = 1 on the slope of fig. 2 with jumps, t = 0 to 30:
// lone disks on the base, pairs colliding in flight, groups of three or more.
sim::Scene flow(std::vector<std::string> sets) {
  sets.insert(sets.begin(), {"scene.n=20", "scene.t_end=30", "numerics.free_flight=jump"});
  return sim::parse_scene_text("", "test", sets);
}

// Every array a checkpoint carries, by name: the state, gear3's own, the
// contact histories, the schedule's, the energy series and the crossings.
void expect_same_arrays(sim::Run& a, sim::Run& b, const std::string& what) {
  const auto xa = a.checkpoint_arrays(), xb = b.checkpoint_arrays();
  ASSERT_EQ(xa.size(), xb.size()) << what;
  for (std::size_t k = 0; k < xa.size(); ++k) {
    ASSERT_EQ(xa[k].name, xb[k].name) << what;
    const bool same = std::visit(
        [&](auto* pa) {
          auto* pb = std::get<std::remove_reference_t<decltype(pa)>>(xb[k].ref);
          return *pa == *pb;
        },
        xa[k].ref);
    EXPECT_TRUE(same) << what << ": " << xa[k].name;
  }
}

}  // namespace

TEST(ActiveStep, OneOrTwoDisksTakenWholeAreTheirPassesToTheBit) {
  const std::vector<std::vector<std::string>> laws{
      {},                                        // the paper's: friction and spin
      {"effects.spin=off"},                      // friction, no spin: two channels
      {"effects.friction=off"},                  // no history
      {"model.normal=repulsive", "model.tangential=capped"},
  };
  for (const auto& law : laws) {
    const std::string what = law.empty() ? "paper" : law.front();
    sim::Run whole(flow(law)), passes(flow(law));
    ASSERT_NE(whole.composition().active_step, nullptr) << what;
    passes.composition().active_step.reset();  // every step through the passes
    whole.run(nullptr, {});
    passes.run(nullptr, {});
    expect_same_arrays(whole, passes, what);
    EXPECT_EQ(whole.crossings().step, passes.crossings().step) << what;
    EXPECT_EQ(whole.crossings().particle, passes.crossings().particle) << what;
    const auto& terms_a = whole.composition().terms;
    const auto& terms_b = passes.composition().terms;
    for (std::size_t t = 0; t < terms_a.size(); ++t) {
      EXPECT_EQ(terms_a[t]->stats().contacts, terms_b[t]->stats().contacts) << what << ": " << terms_a[t]->name();
      EXPECT_EQ(terms_a[t]->stats().max_overlap, terms_b[t]->stats().max_overlap) << what;
    }
    const sim::FlightCounters &a = whole.free_flight()->counters(), &b = passes.free_flight()->counters();
    EXPECT_EQ(a.active_steps, b.active_steps) << what;
    EXPECT_EQ(a.contact_disk_steps, b.contact_disk_steps) << what;
    EXPECT_EQ(a.wakes, b.wakes) << what;
    // The whole step was taken, and only where asked for.
    EXPECT_GT(a.whole_steps, 5000) << what;
    EXPECT_EQ(b.whole_steps, 0) << what;
    EXPECT_GT(terms_a.back()->stats().contacts, 1000) << what << ": pairs touched";
  }
}

// Only gear3 has the whole step; the other integrators step through the passes.
TEST(ActiveStep, IsComposedForGear3Only) {
  EXPECT_NE(sim::Run(flow({})).composition().active_step, nullptr);
  EXPECT_EQ(sim::Run(flow({"model.integrator=verlet"})).composition().active_step, nullptr);
  EXPECT_EQ(sim::Run(flow({"model.integrator=gear6"})).composition().active_step, nullptr);
}
