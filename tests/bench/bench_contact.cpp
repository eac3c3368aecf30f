// Google Benchmark: one contact's force (contact::evaluate), as a chain and
// in a stream. Run: build/tests/bench/bench_engine --benchmark_filter=Contact
//
// ContactChain: each contact's r_ij waits on the force of the one before, as
// a disk's next step waits on its force, so the time per item is the latency
// from r_ij to F: what a step of one or two disks in contact pays
// (docs/performance.md, "The contact's chain"). ContactStream: independent
// contacts, the throughput a step of many disks sees.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "libsim/contact/law.hpp"
#include "libsim/core/random.hpp"

using namespace granflow;
using namespace granflow::sim::contact;

namespace {

template <class L>
void ContactChain(benchmark::State& st) {
  const L law{Coefficients{}, 1e-4};
  double rx = 0.6, u_t = 1e-5, acc = 0.0;
  const double ry = 0.79, dvx = -0.3, dvy = 0.2, omega_sum = 0.1;
  for (auto _ : st) {
    const ContactForce f = evaluate(law, rx, ry, rx * rx + ry * ry, dvx, dvy, omega_sum, u_t);
    double fx = f.fx;
    benchmark::DoNotOptimize(fx);  // the compiler may not see through the chain
    rx = 0.6 + fx * 1e-30;         // r_ij from the force: 0.6 to the bit, but only once F is known
    u_t = 1e-5;
    acc += f.fy;
  }
  benchmark::DoNotOptimize(acc);
  st.SetItemsProcessed(st.iterations());
}

template <class L>
void ContactStream(benchmark::State& st) {
  const L law{Coefficients{}, 1e-4};
  constexpr std::size_t kN = 1024;
  std::vector<double> rx(kN), ry(kN), dvx(kN), dvy(kN), om(kN), u(kN, 0.0);
  sim::Random rng(5);
  for (std::size_t k = 0; k < kN; ++k) {
    const double phi = 2.0 * std::numbers::pi * rng.uniform(), r = 0.97 + 0.03 * rng.uniform();
    rx[k] = r * std::cos(phi);
    ry[k] = r * std::sin(phi);
    dvx[k] = rng.uniform() - 0.5;
    dvy[k] = rng.uniform() - 0.5;
    om[k] = rng.uniform() - 0.5;
  }
  double acc = 0.0;
  for (auto _ : st) {
    for (std::size_t k = 0; k < kN; ++k) {
      double u_t = u[k];
      const ContactForce f = evaluate(law, rx[k], ry[k], rx[k] * rx[k] + ry[k] * ry[k], dvx[k], dvy[k], om[k], u_t);
      acc += f.fx + f.fy;
    }
    benchmark::DoNotOptimize(acc);
  }
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(kN));
}

using Paper = Law<NormalPaper, TangentialPaper, true>;
using NoSpin = Law<NormalPaper, TangentialPaper, false>;
using Frictionless = Law<NormalPaper, TangentialNone, false>;
BENCHMARK(ContactChain<Paper>)->Name("ContactChain/paper");
BENCHMARK(ContactChain<NoSpin>)->Name("ContactChain/no_spin");
BENCHMARK(ContactChain<Frictionless>)->Name("ContactChain/frictionless");
BENCHMARK(ContactStream<Paper>)->Name("ContactStream/paper");
BENCHMARK(ContactStream<Frictionless>)->Name("ContactStream/frictionless");

}  // namespace
