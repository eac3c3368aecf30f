#pragma once
// A run's frames as a LAMMPS text dump (`dump custom` layout), for OVITO, VMD
// and LAMMPS's own read_dump. One block per frame: the moving disks are type
// 1 with ids 1..n (the paper's particle numbers), the base disks type 2 with
// ids n+1..n+n_s. Columns: id type x y z vx vy vz radius, then omegaz phi
// when the run has spin, then ix iy iz when the file has image counts. x is
// periodic (pp), y open (ff, the box made to fit the frame's disks), z the
// 2D slab [-0.5, 0.5]. Numbers in their shortest exact form.
#include <ostream>

#include "libsim/io/frames.hpp"

namespace granflow::sim {

void write_lammps_dump(const FrameReader& run, std::ostream& out);

}  // namespace granflow::sim
