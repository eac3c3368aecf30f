#pragma once
// RunInput from a LAMMPS text dump (`dump custom` with id, x, y, vx, vy and,
// when present, type, omegaz, ix, mass, radius): a run of another code
// analysed as granflow analyses its own. What the dump does not hold is
// derived: mean E from the velocities, the crossings of x_f from the
// positions of consecutive frames (exact with ix; else each disk is taken to
// move less than L/2 between frames).
#include <string>

#include "libanalysis/report/run_input.hpp"

namespace granflow::analysis::report {

struct DumpReading {
  int base_type = 0;       ///< atoms of this type are the glued base (0: every atom moves)
  double dt = 0.0;         ///< time per timestep when the dump has no ITEM: TIME (0: it must have)
  double sin_theta = RunInput::nan;  ///< for the report only: a dump does not say
};

/// Throws InputError naming the file (and the line or the frame) when the
/// dump is malformed or lacks what the analysis needs.
RunInput read_lammps_run(const std::string& path, const DumpReading& how);

}  // namespace granflow::analysis::report
