#pragma once
// Runs that continue past their end: a finished run extended to a later
// t_end (`granflow run --resume RUN.h5 --set scene.t_end=T`). The run file
// keeps its engine state at the end (final_state/engine, a checkpoint); the
// extension restores it under the same scene with only t_end changed, and
// ends with the bits of one run straight to the later t_end.
#include <span>
#include <string>

#include "libsim/io/run_file.hpp"
#include "libsim/run/run.hpp"

namespace granflow::sim {

// Where a finished run file keeps its end state.
inline constexpr const char* kEngineGroup = "final_state/engine";

// The finished run's scene with `sets` applied. Refuses (InputError) a run
// that failed or stopped on a [stop] condition, any key but scene.t_end, and
// a t_end that is not later than the run's own.
Scene extended_scene(const RunData& finished, std::span<const std::string> sets);

// A run ends with one more mean-E sample at its last step when that step is
// off the energy_every cadence; a longer run has no sample there. Drops it
// from a run restored from its end state, before it goes on.
void drop_end_only_sample(Run& run);

}  // namespace granflow::sim
