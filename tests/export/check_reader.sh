#!/usr/bin/env bash
# One export read by another program: a tiny run, exported, read back by the
# program, compared with what granflow reads itself (expected_frames).
# usage: check_reader.sh GRANFLOW EXPECTED_FRAMES xdmf|extxyz|lammps-dump PROGRAM
# Exit 77 (ctest: skipped) when PROGRAM is not installed (scripts/setup.sh installs it).
set -euo pipefail
granflow="$1" expected_frames="$2" format="$3" program="$4"
here="$(cd "$(dirname "$0")" && pwd)"
if ! command -v "$program" >/dev/null; then
  echo "$program is not installed (scripts/setup.sh installs it): not checked"; exit 77
fi
if [ "$format" = extxyz ] && ! "$program" -c 'import ase.io' 2>/dev/null; then
  echo "$program has no ase (Debian package python3-ase; scripts/setup.sh installs it): not checked"; exit 77
fi
work="$(mktemp -d /tmp/granflow-export-XXXXXX)"
trap 'rm -rf "$work"' EXIT
"$granflow" run -q -o "$work/run.h5" --set scene.rho=0.6 --set scene.t_end=30 --set output.snapshot_every=5
"$granflow" export "$work/run.h5" --format "$format" -o "$work/run.$format"
"$expected_frames" "$work/run.h5" > "$work/expected.json"
case "$format" in
  xdmf) "$program" "$here/check_xdmf.py" "$work/run.xdmf" "$work/expected.json" ;;
  extxyz) "$program" "$here/check_extxyz.py" "$work/run.extxyz" "$work/expected.json" ;;
  lammps-dump) /usr/bin/env python3 "$here/check_lammps_dump.py" "$(command -v "$program")" "$work/run.lammps-dump" \
                 "$work/expected.json" "$work" ;;
esac
