#!/usr/bin/env bash
# The fig4 scene, t = 0 to 4000, in granflow against Debian's LAMMPS, on both
# cores at once and mirrored, so that each ratio is of two codes on one core
# close in time (this host's cores differ by up to 1.5x and drift):
#   core 0: LAMMPS, then granflow runs of seeds 1..R
#   core 1: granflow runs of seeds 1..R, then LAMMPS
# Each time is the process's user CPU seconds. Prints every run, each core's
# ratio (LAMMPS over the median of its granflow runs) and the two ratios'
# mean. About 20 minutes of LAMMPS plus R granflow runs (about 40 s each).
#
#   scripts/bench/lammps_ratio.sh [-r R] [-t T] [BIN]    (BIN: build/cli/granflow)
#
# LAMMPS: datasets/lammps/fig4_bench.in with -var warm 0 -var nrun T / 1e-4
# (the same t = 0..T at dt = 1e-4, T = 4000 unless -t says; its own seed for
# the initial heights). A shorter T is a quick try, not the scene.
# Installs Debian's lammps when `lmp` is missing.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
rounds=5 t_end=4000
while getopts "r:t:" o; do case $o in r) rounds=$OPTARG ;; t) t_end=$OPTARG ;; *) exit 2 ;; esac; done
shift $((OPTIND - 1))
bin=${1:-$ROOT/build/cli/granflow}
[ -x "$bin" ] || { echo "lammps_ratio.sh: $bin is not an executable (build first: bash scripts/test.sh)" >&2; exit 2; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "lammps_ratio.sh: -r $rounds is not a positive whole number" >&2; exit 2; }
[[ "$t_end" =~ ^[1-9][0-9]*$ ]] || { echo "lammps_ratio.sh: -t $t_end is not a positive whole number of time units" >&2; exit 2; }
nrun=$((t_end * 10000))
if ! command -v lmp >/dev/null 2>&1; then
  source "$ROOT/scripts/install_missing.sh"
  install_missing lammps_ratio lammps
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMP_NUM_THREADS=1

lammps() {  # core
  (cd "$ROOT/datasets/lammps" && /usr/bin/time -o "$work/lmp_$1.t" -f "%U" taskset -c "$1" lmp -in fig4_bench.in \
    -var warm 0 -var nrun $nrun -log "$work/lmp_$1.log" -screen none) ||
    { echo "lammps_ratio.sh: LAMMPS failed on core $1 (log: $work/lmp_$1.log)" >&2; return 1; }
  echo "core $1: LAMMPS $(tail -1 "$work/lmp_$1.t") s"
}
granflow() {  # core
  local s
  for s in $(seq "$rounds"); do
    /usr/bin/time -o "$work/gf_$1.t" -f "%U" taskset -c "$1" "$bin" run "$ROOT/datasets/scenes/fig4.ini" \
      --set scene.seed="$s" --set scene.t_end="$t_end" --set output.snapshot_every=0 --set output.checkpoint_every=0 -q --force \
      -o "$work/gf_$1.h5" >/dev/null 2>"$work/gf_$1.err" ||
      { echo "lammps_ratio.sh: granflow failed on core $1:" >&2; cat "$work/gf_$1.err" >&2; return 1; }
    tail -1 "$work/gf_$1.t" >>"$work/gf_$1.all"
    echo "core $1: granflow seed $s $(tail -1 "$work/gf_$1.t") s"
  done
}
{ lammps 0 && granflow 0; } & p0=$!
{ granflow 1 && lammps 1; } & p1=$!
wait $p0 && wait $p1

median() { sort -g "$1" | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
sum=0
for c in 0 1; do
  l=$(tail -1 "$work/lmp_$c.t") m=$(median "$work/gf_$c.all")
  r=$(awk -v l="$l" -v m="$m" 'BEGIN {printf "%.2f", l / m}')
  echo "core $c: LAMMPS $l s, granflow median $m s of $rounds: ${r}x"
  sum=$(awk -v s="$sum" -v r="$r" 'BEGIN {print s + r}')
done
echo "$("$bin" --version 2>/dev/null | head -1), t = 0..$t_end: $(awk -v s="$sum" 'BEGIN {printf "%.2f", s / 2}')x LAMMPS (mean of the two cores' ratios)"
