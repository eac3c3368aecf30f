#pragma once
// `[initial] from = RUN.h5`: a new scene (another angle, seed, density, model)
// starts from a finished run's final state: its positions, velocities and
// spins. Contact histories and the integrator start afresh, as at any t = 0.
#include "libsim/scene/scene.hpp"
#include "libsim/state/state.hpp"

namespace granflow::sim {

// Fills `s` (sized for sc.n) from sc.initial_from. x is scaled by L / L_run
// when the lengths differ (another n_s: another density at the same n), y and
// the velocities are kept; spins where both simulate them, else 0; the
// rotation angle starts at 0. Throws InputError naming the file for a run
// that failed, is unfinished, has another n, or whose disks the scaling
// makes overlap.
void place_from_run(const Scene& sc, State& s);

}  // namespace granflow::sim
