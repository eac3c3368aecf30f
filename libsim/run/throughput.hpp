#pragma once
// Measured speed of the engine on a scene: moving-particle-steps per second
// (n x steps / wall time) over repeated windows after a warm-up, so the flow
// is past its initial drop when timing starts.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "libsim/scene/scene.hpp"
#include "libsim/state/state.hpp"

namespace granflow::sim {

struct Throughput {
  std::string scene;
  std::int64_t n = 0;
  std::int64_t steps_per_repeat = 0;
  double warmup_time = 0.0;
  std::vector<double> rates;      // moving-particle-steps per wall-clock second, one per repeat
  std::vector<double> cpu_rates;  // the same per second of this thread's CPU time: what a loaded machine
                                  // does not take away (equal to the wall rate on a quiet one)
  // With free-flight jumps (numerics.free_flight = jump), over the timed windows:
  std::string free_flight = "step";
  double stepped_share = 1.0;   // disk-steps integrated by stepping, of all
  double contact_share = -1.0;  // disk-steps in contact, of all (-1: not counted, step mode)
  double events_per_time = 0.0; // frees + wakes per unit of simulated time
  // Steps with at least one disk stepped, of all steps (the others the clock
  // jumps over), and the disks stepped in each of them on average: what a
  // step's fixed cost is spread over.
  double active_step_share = 1.0;
  double disks_per_active_step = 0.0;
  // Attempts to free a disk per unit time, and the shares that failed because
  // an active disk was close (blocked) or the flight would have been too short.
  double tries_per_time = 0.0, tries_blocked_share = 0.0, tries_short_share = 0.0;
  // Contacts (base and pairs) per disk-step over the timed windows, in either
  // mode: a dense flow is bistable, and two windows that differ in it differ
  // in work for reasons of physics, not of the engine.
  double contacts_per_disk_step = 0.0;
  // Wakes per unit of simulated time by what ended the flight (kWakeCauseNames
  // order), and the schedule's rebuilds of the pair list per unit time.
  std::vector<double> wakes_by_per_time;
  double list_builds_per_time = 0.0;
  double list_moves_per_time = 0.0;  // list events met by moving one disk's reference, per unit time
  double median() const;
  double cpu_median() const;
  std::string composition;
};

// Times `repeats` windows of `steps` from a given configuration (another
// run's state), so that scenes which differ in their effects are timed on the
// same disks.
Throughput measure_throughput_from(const Scene& scene, const State& start, std::int64_t steps, int repeats);
// The scene stepped and with jumps, from the same configuration, their windows
// interleaved (step, jump, step, ...) so a noisy machine slows both alike.
std::pair<Throughput, Throughput> measure_step_and_jump(Scene scene, const State& start, std::int64_t steps,
                                                        int repeats);

}  // namespace granflow::sim
