#pragma once
// A run: the scene composed into force terms and an integrator, the state, and
// the observers. One step is predict -> forces -> correct -> wrap -> observe.
// With numerics.free_flight = jump, only the active disks take these steps; the
// others fly on parabolas (run/free_flight.hpp) and the clock jumps to the next
// event when no disk is active.
#include <chrono>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "libsim/core/errors.hpp"
#include "libsim/observe/crossings.hpp"
#include "libsim/observe/energy.hpp"
#include "libsim/run/compose.hpp"
#include "libsim/run/free_flight.hpp"
#include "libsim/scene/scene.hpp"
#include "libsim/state/named_array.hpp"
#include "libsim/state/state.hpp"

namespace granflow::sim {

enum class RunEnd { running, completed, stopped_above, stopped_below, failed };
std::string_view to_string(RunEnd e);

// Receives what a run produces as it goes (the run file writer is one).
class RunSink {
 public:
  virtual ~RunSink() = default;
  virtual void snapshot(const State& s, double time) = 0;
  // Called at every checkpoint interval and at the end: new records may be flushed.
  virtual void checkpoint() = 0;
  // Called every output.thermo_every (and at t = 0), when the scene asks for it.
  virtual void sample(const State&, double /*time*/) {}
};

// What composing a run does with a dt beyond the integrator's stability bound
// (integrate/stability.hpp): refuse it (the default, for the CLI, the studies
// and library users alike), or run it (granflow run --allow-unstable-dt, and
// the tests that show what happens there).
enum class DtPolicy { refuse, allow };

class Run {
 public:
  explicit Run(const Scene& scene, DtPolicy dt_policy = DtPolicy::refuse);

  // Advances to the scene's t_end or until a stop condition; returns why it ended.
  // progress(fraction) is called about twice a second. Throws RunFailure when
  // the run goes bad (NaN, an overlap beyond d/2), after recording `failure()`.
  RunEnd run(RunSink* sink = nullptr, const std::function<void(double)>& progress = {});
  // The same with several sinks at once (a file writer and a study's own
  // observer, say), called in the order given.
  RunEnd run(std::span<RunSink* const> sinks, const std::function<void(double)>& progress = {});
  // Exactly k steps with no observers but the crossings (benchmarks, tests).
  void advance(std::int64_t k);
  void step();
  // Continue from another run's configuration (positions, velocities, and spins
  // where both simulate spin) at its step: contact histories start afresh and
  // the integrator restarts from the forces there. For benchmarks that time
  // several effect sets on one configuration.
  void adopt(const State& other);

  const Scene& scene() const { return scene_; }
  // Every disk at the current step. With free-flight jumps this is a view (the
  // disks in free flight carried along their parabolas) that step(), advance()
  // and run() bring up to date when they return, so a reference taken once
  // stays current.
  const State& state() const;
  // The arrays as stored: a disk in free flight holds its state at the step it
  // was freed. For checkpoint restores and adopt-like surgery only.
  State& raw_state() { return state_; }
  const FreeFlight* free_flight() const { return jump_ ? &flight_ : nullptr; }
  double time() const { return static_cast<double>(state_.step) * scene_.dt; }
  const EnergySeries& energy() const { return energy_; }
  const CrossingLog& crossings() const { return crossings_; }
  const Composition& composition() const { return composition_; }
  Composition& composition() { return composition_; }
  const Accel& accel() const { return accel_; }
  RunEnd end() const { return end_; }
  const std::string& failure() const { return failure_; }
  // Largest overlap d - |r_ij| seen so far, over base and pair contacts.
  double max_overlap() const;
  std::string description() const;
  // Inside a dense window contact is read on every k-th step only (the bench's
  // contact share is an estimate there). k = 1 reads it every step: for tests,
  // which compare the estimate with the count; the state's bits do not depend on k.
  static constexpr std::int64_t kWindowContactEvery = 16;
  void set_window_contact_every(std::int64_t k) {
    if (k < 1) throw InputError("window contact sampling: every " + std::to_string(k) + " steps is not a positive count");
    window_contact_every_ = k;
  }

  // Checkpoints: every array the run carries from step to step (state,
  // integrator, contact histories, observers), by name. Restoring them all,
  // plus the step and the terms' stats, continues the run bit for bit.
  std::vector<NamedArray> checkpoint_arrays();
  // After the arrays were filled from a checkpoint: re-point the integrator at
  // the (possibly reallocated) state arrays.
  void rebind_after_restore();

 private:
  void compute_forces(std::int64_t step_index);
  // Every step up to `limit` (with free-flight jumps, the clock jumping
  // where no disk is active).
  void step_to(std::int64_t limit);
  // Every disk stepped, step by step, up to step `last` at most. After step
  // s's forces after_forces(s) says whether nothing between s and s + 1
  // reads a position or a velocity; if so (and s < last) s's corrector and
  // the next predictor are one pass (Integrator::correct_wrap_predict), and
  // the arrays hold the predicted state when between(s) is called; else the
  // step ends corrected (then wrapped). between(s) false ends the steps.
  template <class AfterForces, class Between>
  void step_all_until(std::int64_t last, AfterForces&& after_forces, Between&& between);
  // A corrected step's x wrap and crossings test against x_prev_.
  void wrap_and_cross(std::int64_t step);
  // The crossings between x_prev_ and x_now (both wrapped, corrected x).
  void cross(const std::vector<double>& x_now, std::int64_t step);
  void report_crossings(const double* x_now, std::int64_t step);
  void step_active(std::int64_t limit);
  // Marks the disks whose forces are not gravity's alone (from an all-disk step's forces); how many.
  std::int64_t mark_touched();
  void start_integrator();
  std::vector<Channel> channels();
  void check_health();

  Scene scene_;
  State state_;
  Accel accel_;
  Composition composition_;
  EnergySeries energy_;
  CrossingLog crossings_;
  std::vector<double> x_prev_;
  std::vector<double> x_corrected_;  // a fused step's corrected x (step_all_until)
  bool jump_ = false;
  std::int64_t window_contact_every_ = kWindowContactEvery;
  FreeFlight flight_;
  mutable State view_;
  mutable std::int64_t view_step_ = -1;
  RunEnd end_ = RunEnd::running;
  std::string failure_;
};

}  // namespace granflow::sim
