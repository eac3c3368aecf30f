// A scene pays only for the effects it calls for: what is off is not built.
#include <gtest/gtest.h>

#include "libsim/forces/gravity_term.hpp"
#include "libsim/neighbor/pair_list.hpp"
#include "libsim/run/run.hpp"
#include "scenes.hpp"

using namespace granflow;

TEST(Effects, SingleParticleSceneDoesNoPairSearch) {
  sim::Run run(test::scene({"scene.n=1", "initial.u0=1"}));
  EXPECT_EQ(run.composition().pairs, nullptr);
  EXPECT_EQ(run.composition().pair_list, nullptr);
  EXPECT_NE(run.composition().base, nullptr);
}

namespace {
// The pair term's checkpointed arrays: the list's, then the history it owns.
std::string pair_array_names(sim::Run& run) {
  std::string out;
  for (const auto& a : run.checkpoint_arrays())
    if (a.name.starts_with("pairs/")) out += (out.empty() ? "" : " ") + a.name;
  return out;
}
}  // namespace

TEST(Effects, FrictionlessSceneKeepsNoHistoryAndNoSpin) {
  sim::Run run(test::scene({"effects.friction=off", "scene.t_end=5"}));
  EXPECT_FALSE(run.state().has_spin());
  EXPECT_TRUE(run.state().omega.empty());
  EXPECT_TRUE(run.accel().alpha.empty());
  ASSERT_NE(run.composition().pair_list, nullptr);
  EXPECT_EQ(run.composition().pair_list->stores(), 0u);  // nothing rides on the pair list
  run.run();
  EXPECT_EQ(pair_array_names(run), "pairs/row_start pairs/neighbour pairs/owner pairs/x_ref pairs/y_ref");
  EXPECT_NE(run.composition().law_name.find("tangential=none"), std::string::npos);
}

TEST(Effects, SpinOffKeepsFrictionButNoSpinArrays) {
  sim::Run run(test::scene({"effects.spin=off"}));
  EXPECT_FALSE(run.state().has_spin());
  EXPECT_NE(run.composition().law_name.find("no-spin"), std::string::npos);
  EXPECT_EQ(run.composition().pair_list->stores(), 1u);  // the pair term's history
  EXPECT_EQ(pair_array_names(run),
            "pairs/row_start pairs/neighbour pairs/owner pairs/x_ref pairs/y_ref pairs/u_t pairs/last_touch");
}

TEST(Effects, PairsOffAndBaseOffAreAbsent) {
  sim::Run a(test::scene({"effects.pairs=off"}));
  EXPECT_EQ(a.composition().pairs, nullptr);
  sim::Run b(test::scene({"effects.base=off"}));
  EXPECT_EQ(b.composition().base, nullptr);
  ASSERT_EQ(b.composition().terms.size(), 2u);  // gravity and the pairs
  EXPECT_EQ(b.composition().terms[0]->name(), "gravity");
  EXPECT_EQ(b.composition().terms[0].get(), b.composition().gravity);
}

TEST(Effects, GravityOffMeansNoAcceleration) {
  sim::Run run(test::scene({"scene.n=1", "effects.gravity=off", "initial.layout=list", "initial.x=3", "initial.y=7",
                            "initial.u=0.25"}));
  run.advance(1000);
  EXPECT_EQ(run.state().vx[0], 0.25);
  EXPECT_EQ(run.state().vy[0], 0.0);
}
