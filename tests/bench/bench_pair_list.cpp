// Google Benchmark: the pair-list build scales linearly with n, and disks far
// above the base cost nothing extra. Run: build/tests/bench/bench_engine
// (bench_contact.cpp: one contact's force, as a chain and in a stream)
#include <benchmark/benchmark.h>

#include "libsim/core/random.hpp"
#include "libsim/forces/pair_term.hpp"
#include "libsim/neighbor/pair_list.hpp"
#include "libsim/run/run.hpp"
#include "libsim/scene/scene.hpp"

using namespace granflow;

namespace {

sim::State dilute_layer(std::size_t n, double leap_fraction) {
  sim::State s;
  s.resize(n, false);
  sim::Random rng(1);
  const double L = static_cast<double>(n);  // rho = 1
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = L * rng.uniform();
    s.y[i] = rng.uniform() < leap_fraction ? 1e4 * rng.uniform() : 1.0 + 4.0 * rng.uniform();
  }
  return s;
}

void PairListBuild(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  const sim::State s = dilute_layer(n, static_cast<double>(st.range(1)) / 100.0);
  sim::PairList list(static_cast<double>(n), 0.3);
  for (auto _ : st) {
    list.build(s);
    benchmark::DoNotOptimize(list.neighbour().data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * n));
  st.counters["pairs_per_disk"] = static_cast<double>(list.neighbour().size()) / static_cast<double>(n);
}
BENCHMARK(PairListBuild)->ArgsProduct({{1000, 10000, 100000}, {0, 10}})->ArgNames({"n", "leap%"});

// The rebuild the free-flight schedule makes in the fig4 scene (at t = 2, its
// disks still falling onto the slope), with the pair term's history attached
// so each rebuild also carries it over: the rebuild is about a third of the
// whole scene's time with jumps (docs/performance.md).
void PairListBuildFig4(benchmark::State& st) {
  sim::Run run(sim::parse_scene_text("", "fig4", std::vector<std::string>{"scene.n_s=1000", "scene.n=1000", "numerics.free_flight=step"}));
  run.advance(20000);
  const sim::State s = run.state();
  sim::PairHistory history;
  sim::PairList list(run.scene().L(), 0.3);
  list.attach(&history);
  list.build(s);
  for (auto _ : st) {
    list.build(s);
    benchmark::DoNotOptimize(list.neighbour().data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * s.size()));
  st.counters["pairs_per_disk"] = static_cast<double>(list.neighbour().size()) / static_cast<double>(s.size());
}
BENCHMARK(PairListBuildFig4);

// Whole steps of the paper's fig4 scene from its initial condition.
void Fig4Steps(benchmark::State& st) {
  sim::Run run(sim::parse_scene_text("", "fig4", std::vector<std::string>{"scene.n_s=1000", "scene.n=1000"}));
  run.advance(20000);
  for (auto _ : st) run.advance(1000);
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * 1000 * 1000));  // moving-particle-steps
}
BENCHMARK(Fig4Steps)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

// Rebuilds along a run, as the schedule makes them: the fig4 scene's disks at
// sixteen moments 0.05 time units apart (about a rebuild's interval in the
// clustered flow), built in turn with the history attached, so each build
// starts from another build's order and carries another list's pairs, where
// PairListBuildFig4 rebuilds one state over and over.
void PairListRebuildAlongFig4(benchmark::State& st) {
  sim::Run run(sim::parse_scene_text("", "fig4", std::vector<std::string>{"scene.n_s=1000", "scene.n=1000", "numerics.free_flight=step"}));
  run.advance(20000);
  std::vector<sim::State> states;
  for (int k = 0; k < 16; ++k) {
    states.push_back(run.state());
    run.advance(500);
  }
  sim::PairHistory history;
  sim::PairList list(run.scene().L(), 1.0);
  list.attach(&history);
  std::size_t k = 0, pairs = 0;
  for (auto _ : st) {
    list.build(states[k]);
    pairs += list.neighbour().size();
    k = (k + 1) % states.size();
    benchmark::DoNotOptimize(list.neighbour().data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * states[0].size()));
  st.counters["pairs_per_disk"] =
      static_cast<double>(pairs) / static_cast<double>(st.iterations()) / static_cast<double>(states[0].size());
}
BENCHMARK(PairListRebuildAlongFig4);
