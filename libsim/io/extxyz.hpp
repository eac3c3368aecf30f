#pragma once
// A run's frames as extended XYZ, for OVITO and ASE. Every particle has
// species X (ASE's dummy element: ASE accepts only element symbols, and a
// disk is none); the base disks are told apart by move_mask = F, which ASE
// turns into a FixAtoms constraint. Per frame: Lattice (L along x, the frame's
// height along y, 1 along z), pbc="T F F", Time and step; per particle pos,
// velo, radius, then omega and angle when the run has spin, then image (3
// integers) when the file has image counts, then move_mask.
#include <ostream>

#include "libsim/io/frames.hpp"

namespace granflow::sim {

void write_extxyz(const FrameReader& run, std::ostream& out);

}  // namespace granflow::sim
