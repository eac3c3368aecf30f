#!/usr/bin/env bash
# Do two granflow binaries give the same bits? Nine scenes (two of them
# with velocity Verlet, one with gear6), each stepped and with jumps, run by
# both (side by side, one per core); their run files are compared dataset by
# dataset with h5diff (attributes such as wall times are left out). Prints
# "same" or the first differences per scene and mode; exits 1 if any differ.
# What an engine change that claims the same bits is checked with.
#
#   scripts/bench/same_bits.sh BIN_A BIN_B
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
S="$ROOT/datasets/scenes"
[ $# -eq 2 ] || { echo "usage: $0 BIN_A BIN_B" >&2; exit 2; }
for b in "$@"; do [ -x "$b" ] || { echo "same_bits.sh: $b is not an executable" >&2; exit 2; }; done
if ! command -v h5diff >/dev/null 2>&1; then
  source "$ROOT/scripts/install_missing.sh"
  install_missing same_bits hdf5-tools
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cases=(
  "fig4|$S/fig4.ini --set scene.t_end=300 --set output.snapshot_every=50"
  "fig2|$S/fig2_rho1.00.ini --set scene.t_end=400 --set output.snapshot_every=50"
  "fig2_rho0.5|$S/fig2_rho0.50.ini --set scene.t_end=400 --set output.snapshot_every=50"
  "dense|$S/fig2_rho1.00.ini --set scene.n=30 --set scene.sin_theta=0.35 --set scene.t_end=200 --set output.snapshot_every=50"
  "regime_B|$S/single_particle.ini --set scene.t_end=2000 --set output.snapshot_every=100"
  "fig6c|$S/fig6c.ini --set scene.t_end=200 --set output.snapshot_every=50"
  "fig2_verlet|$S/fig2_rho1.00.ini --set model.integrator=verlet --set scene.t_end=400 --set output.snapshot_every=50"
  "dense_verlet|$S/fig2_rho1.00.ini --set model.integrator=verlet --set scene.n=30 --set scene.sin_theta=0.35 --set scene.t_end=200 --set output.snapshot_every=50"
  "dense_gear6|$S/fig2_rho1.00.ini --set model.integrator=gear6 --set scene.n=30 --set scene.sin_theta=0.35 --set scene.t_end=100 --set output.snapshot_every=50"
)
bad=0
for c in "${cases[@]}"; do
  name=${c%%|*} args=${c#*|}
  for mode in step jump; do
    common="--set numerics.free_flight=$mode --set output.checkpoint_every=0 -q --force"
    "$1" run $args $common -o "$work/a.h5" >/dev/null 2>"$work/a.err" & pa=$!
    "$2" run $args $common -o "$work/b.h5" >/dev/null 2>"$work/b.err" & pb=$!
    wait $pa || { echo "$name $mode: $1 failed: $(cat "$work/a.err")"; bad=1; continue; }
    wait $pb || { echo "$name $mode: $2 failed: $(cat "$work/b.err")"; bad=1; continue; }
    diffs=$(h5diff "$work/a.h5" "$work/b.h5" 2>&1 | grep -v '^attribute:' | grep -iv 'differences found' |
      grep -v 'is an empty dataset\|^-*$\|Some objects are not comparable\|Use -c for' | head -3 || true)
    if [ -n "$diffs" ]; then
      echo "$name $mode: DIFFER"; echo "$diffs" | sed 's/^/    /'; bad=1
    else
      echo "$name $mode: same"
    fi
  done
done
exit $bad
