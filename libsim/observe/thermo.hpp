#pragma once
// Thermo: a row of bulk numbers of the flow every output.thermo_every time
// units (`granflow run --thermo N` prints them; the run file keeps them in
// thermo/). Each is a function of the state alone, so a resumed run writes
// the rows an uninterrupted one would.
#include <cstdint>
#include <vector>

#include "libsim/scene/scene.hpp"
#include "libsim/state/state.hpp"

namespace granflow::sim {

struct ThermoRow {
  std::int64_t step = 0;
  double time = 0.0;
  double mean_E = 0.0;             // (1/n) sum E_i, as observables/mean_E
  double mean_vx = 0.0, mean_vy = 0.0;  // the flow velocity
  double T_gran = 0.0;             // granular temperature (1/2n) sum |v_i - <v>|^2 (m = 1, two degrees of freedom)
  std::int64_t contacts = 0;       // touching pairs (|r_ij| < d) plus disk-base contacts, at this state
};

ThermoRow thermo_row(const Scene& sc, const State& s, double time);
// Touching pairs and disk-base contacts: sorted by x, each disk against the
// ones within d ahead of it (periodic in x), O(n log n).
std::int64_t count_contacts(const Scene& sc, const State& s);

// The rows as columns, the way the run file stores them.
struct ThermoSeries {
  std::vector<std::int64_t> step, contacts;
  std::vector<double> time, mean_E, mean_vx, mean_vy, T_gran;
  void push(const ThermoRow& r);
  std::size_t size() const { return step.size(); }
  void clear();
};

}  // namespace granflow::sim
