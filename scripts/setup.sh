#!/usr/bin/env bash
# Shared set-up for demo.sh and test.sh: install what is missing, configure, build.
# Sourced, not run: it leaves BUILD_DIR set for the caller.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build}"

# Every Debian package the build, the tests and the demo need. Checked with
# dpkg first so that a machine that has them all never touches apt.
PACKAGES=(g++ cmake make pkg-config git
  libeigen3-dev libfftw3-dev libgsl-dev libhdf5-dev hdf5-tools
  libboost-program-options-dev libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox
  libopenmpi-dev openmpi-bin
  # The programs the exports are tested with (tests/export): ParaView's
  # pvpython, ASE, LAMMPS, and Pillow for the pictures. About 1.1 GB
  # installed, 195 MB to download.
  paraview python3-paraview python3-ase lammps python3-pil
  # granflow movie -o FILE.mp4 encodes with ffmpeg (and its test reads the
  # movie back with ffprobe); .gif needs only gnuplot.
  ffmpeg)
PACKAGES+=("${GRANFLOW_EXTRA_PACKAGES[@]:-}")

source "$ROOT/scripts/install_missing.sh"
install_missing setup "${PACKAGES[@]}"

JOBS="$(nproc 2>/dev/null || echo 2)"
cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release ${GRANFLOW_CMAKE_ARGS:-} >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"
