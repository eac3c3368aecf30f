#pragma once
// An XDMF (version 2) description of a run file, so that ParaView opens the
// run file itself: nothing is copied, every array is a reference into the
// HDF5 file. A temporal collection with one grid per snapshot frame; each
// frame's arrays are HyperSlab items of the [F, n, 2] or [F, n] datasets
// (Debian's ParaView 5.11 reads this with its XDMF2 reader, `XDMFReader`; its
// Xdmf3 readers crash on such files). Per frame: the moving disks
// (Polyvertex, XY geometry; radius, velocity, omega, angle, image_x) and, when
// the run has a base, the base disks (radius).
#include <string>

#include "libsim/io/frames.hpp"

namespace granflow::sim {

// h5_reference: the run file as the XDMF file should name it (relative to the
// XDMF file's folder, so that the pair can be moved together).
std::string xdmf_document(const FrameReader& run, const std::string& h5_reference);

}  // namespace granflow::sim
