#!/usr/bin/env bash
# Compare granflow binaries on one case: runs interleaved (A, B, A, B, ...),
# each pinned to one core, timed in user CPU seconds; then each binary's
# median and its ratio to the first binary's. This host's cores differ by up
# to 1.5x and drift, so binaries are compared on one core only.
#
#   scripts/bench/compare.sh [-c CPU] [-r ROUNDS] CASE BIN [BIN ...]
#
# CASE (S = datasets/scenes):
#   fig2        S/fig2_rho1.00.ini whole (t = 10 000): uniform dilute flow
#   fig4        S/fig4.ini whole (t = 4 000): warm-up, onset, one cluster
#   cluster     fig4 from datasets/states/fig4_clustered.h5 for 300 time units
#   dense       the phase diagram's dense flow (sin theta 0.35, n = 30 on
#               L = 20.04) for t = 200 from its state at t = 300
#   dense_step  the same, numerics.free_flight = step
# Snapshots and checkpoints are off in every case (they are the same cost
# for every binary and not what is compared). More scene keys for every run:
# GRANFLOW_SET="section.key=value ..." (e.g. numerics.skin=0.3).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
S="$ROOT/datasets/scenes"
cpu=0 rounds=3
while getopts "c:r:" o; do
  case $o in c) cpu=$OPTARG ;; r) rounds=$OPTARG ;; *) exit 2 ;; esac
done
shift $((OPTIND - 1))
[ $# -ge 2 ] || { echo "usage: $0 [-c CPU] [-r ROUNDS] CASE BIN [BIN ...]" >&2; exit 2; }
case_=$1; shift
for b in "$@"; do [ -x "$b" ] || { echo "compare.sh: $b is not an executable" >&2; exit 2; }; done
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "compare.sh: -r $rounds is not a positive whole number" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

dense="$S/fig2_rho1.00.ini --set scene.n=30 --set scene.sin_theta=0.35"
case $case_ in
  fig2) args=("$S/fig2_rho1.00.ini") ;;
  fig4) args=("$S/fig4.ini") ;;
  cluster) args=("$S/fig4.ini" --set "initial.from=$ROOT/datasets/states/fig4_clustered.h5" --set scene.t_end=300) ;;
  dense | dense_step)
    # The flow's state at t = 300, made once (stepped: the same bytes from any binary of the same engine).
    taskset -c "$cpu" "$1" run $dense --set scene.t_end=300 --set numerics.free_flight=step \
      --set output.snapshot_every=0 --set output.checkpoint_every=0 -q -o "$work/dense_300.h5" >/dev/null 2>&1
    args=($dense --set "initial.from=$work/dense_300.h5" --set scene.t_end=200)
    [ "$case_" = dense_step ] && args+=(--set numerics.free_flight=step) ;;
  *) echo "compare.sh: unknown case '$case_' (fig2, fig4, cluster, dense, dense_step)" >&2; exit 2 ;;
esac
for kv in ${GRANFLOW_SET:-}; do args+=(--set "$kv"); done
args+=(--set output.snapshot_every=0 --set output.checkpoint_every=0 -q --force -o "$work/run.h5")

declare -A times
for r in $(seq "$rounds"); do
  line="$case_ round $r (CPU $cpu):"
  for k in $(seq $#); do
    b=${!k}
    /usr/bin/time -o "$work/t" -f "%U" taskset -c "$cpu" "$b" run "${args[@]}" >/dev/null 2>"$work/err" ||
      { echo "compare.sh: $b failed:" >&2; cat "$work/err" >&2; exit 1; }
    t=$(tail -1 "$work/t")
    times[$k]="${times[$k]:-} $t"
    line="$line  [$k] $t s"
  done
  echo "$line"
done
median() { tr ' ' '\n' | grep . | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
m1=$(echo "${times[1]}" | median)
for k in $(seq $#); do
  b=${!k}
  m=$(echo "${times[$k]}" | median)
  echo "[$k] $b: median $m s, $(awk -v a="$m" -v b="$m1" 'BEGIN {printf "%.3f", a / b}') of [1]"
done
