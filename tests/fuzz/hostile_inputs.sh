#!/usr/bin/env bash
# What `granflow` answers to hostile inputs: prints a Markdown table (input,
# exit code, message) for docs/reliability.md.
#   bash tests/fuzz/hostile_inputs.sh [GRANFLOW_BIN]   (default build/cli/granflow)
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
G="$(realpath "${1:-$ROOT/build/cli/granflow}")"
SC="$ROOT/tests/fuzz/corpus/scene"
RF="$ROOT/tests/fuzz/corpus/run_file"
T="$(mktemp -d)"
trap 'rm -rf "$T"' EXIT
cd "$T"

row() {  # row DESCRIPTION COMMAND...
  local what=$1
  shift
  "$@" >/dev/null 2>err.txt
  local rc=$?
  local msg
  msg=$(grep -av '^\s*$' err.txt | head -3 | tr '\n' ' ' | sed -e 's/|/\\|/g' -e "s#$T/##g" -e "s#$ROOT/##g" -e 's/ *$//')
  printf '| %s | %s | `%s` |\n' "$what" "$rc" "$msg"
  rm -f ./*.h5 ./*.h5.partial
}
scene() { row "$1" "$G" run -q "$2" -o out.h5; }
echo '| input | exit | message |'
echo '|---|---|---|'
scene "empty scene file" "$SC/edge-empty.ini"
scene "binary garbage (NUL bytes)" "$SC/edge-binary.ini"
printf '\x80\x81[scene]\n\xff = 1\n' >garbage.ini
scene "binary garbage (no NUL)" garbage.ini
scene "bad syntax: no '='" "$SC/edge-no-equals.ini"
scene "bad syntax: unclosed [section" "$SC/edge-bad-section.ini"
scene "key outside any section" "$SC/edge-no-section.ini"
scene "unknown section" "$SC/edge-unknown-section.ini"
scene "unknown key" "$SC/edge-unknown-key.ini"
scene "duplicate key" "$SC/edge-duplicate-key.ini"
scene "wrong type: n = ten" "$SC/edge-wrong-type-int.ini"
scene "wrong type: n = 3.5" "$SC/edge-fraction-for-int.ini"
scene "wrong type: n = 0x10" "$SC/edge-hex.ini"
scene "wrong type: gravity = maybe" "$SC/edge-wrong-type-switch.ini"
scene "NaN: sin_theta = nan" "$SC/edge-nan.ini"
scene "inf: t_end = inf" "$SC/edge-inf.ini"
scene "-inf: k_n = -inf" "$SC/edge-neg-inf.ini"
scene "huge integer: n = 1e20 written out" "$SC/edge-huge-int.ini"
scene "huge real: rho = 1e400" "$SC/edge-huge-real.ini"
scene "too many disks: n_s = 1e8, rho = 1" "$SC/edge-too-many-disks.ini"
scene "too many steps: t_end = 1e300, dt = 1e-300" "$SC/edge-too-many-steps.ini"
scene "huge particle number: track = 1,2,1e300" "$SC/edge-track-huge.ini"
scene "huge x in a list layout" "$SC/edge-list-huge-x.ini"
scene "list layout: too few x" "$SC/edge-list-short.ini"
scene "contradictory: n = 20, rho = 0.5" "$SC/edge-contradictory-n-rho.ini"
scene "contradictory: rho = 3 with alpha = 0" "$SC/edge-rho-too-high.ini"
scene "box too small: n_s = 2" "$SC/edge-box-too-small.ini"
scene "finding S2: a bad line holding %invalid_line%" "$SC/finding-boost-invalid-line-token-min.ini"
scene "finding S1: list x = 1e30, -1e30 (accepted, wrapped)" "$SC/finding-list-x-far-outside.ini"
scene "missing scene file" "$T/no-such.ini"
row "--set scene.name=a#b" "$G" run -q --set 'scene.name=a#b' -o out.h5
row "--set without '='" "$G" run -q --set scene.n -o out.h5
energy() { row "$1" "$G" energy "$2"; }
energy "missing run file" "$T/no-such.h5"
mkfifo "$T/fifo.h5"
energy "a FIFO (its open would block)" "$T/fifo.h5"
energy "a device: /dev/zero" /dev/zero
scene "a scene file that is a device: /dev/zero" /dev/zero
truncate -s 70M "$T/big.ini"
scene "a scene file of 70 MB" "$T/big.ini"
energy "empty file" "$RF/trunc-spin-0.h5"
energy "not HDF5 (a scene file)" "$RF/other-scene.ini"
energy "HDF5 signature only" "$RF/other-signature-only.h5"
energy "truncated to 2048 bytes" "$RF/trunc-spin-2048.h5"
energy "truncated to 40000 of 80485 bytes" "$RF/trunc-spin-40000.h5"
energy "truncated to 20000 of 25875 bytes (repacked)" "$RF/trunc-small-20000.h5"
energy "one bit flipped (superblock)" "$RF/flip-superblock-real-spin.h5"
energy "one bit flipped (object header)" "$RF/flip-3-real-spin.h5"
energy "HDF5 but no format_version" "$RF/run-no-version.h5"
energy "format_version = 2" "$RF/run-version-2.h5"
energy "format_version as text" "$RF/run-version-text.h5"
energy "missing group observables/mean_E" "$RF/run-no-mean_E.h5"
energy "missing group crossings" "$RF/run-no-crossings.h5"
energy "missing group particles/all/position" "$RF/run-no-position.h5"
energy "missing attribute end" "$RF/run-no-end.h5"
energy "scene.n as text" "$RF/run-n-as-text.h5"
energy "scene_text variable-length string" "$RF/run-scene-text-vlen.h5"
energy "mean_E/value extent 2^40 rows" "$RF/run-mean_E-huge-extent.h5"
energy "mean_E/value one row longer than time" "$RF/run-mean_E-longer.h5"
energy "mean_E/time of strings" "$RF/run-time-as-text.h5"
energy "E_tracked particles as text" "$RF/run-tracked-text.h5"
energy "a checkpoint instead of a run file" "$RF/real-killed.ckpt"
energy "finding R1: damaged checksummed block, SWMR-read retries" "$RF/finding-swmr-retries-forever.h5"
energy "HDF5 bug H1: crafted object header" "$ROOT/tests/fuzz/findings/hdf5/heap-overflow-H5O__msg_iterate_real-H5Aexists.h5"
energy "finding R3: the 19 KB file that hung every reader" "$ROOT/tests/fuzz/findings/run_file-oom-ff3b4567.h5"
energy "scene.n = 2^62 (attribute only)" "$RF/run-n-huge.h5"
energy "scene.n = 2^62 in scene_text too" "$RF/run-scene-text-n-huge.h5"
energy "scene.n an array of 1000 integers" "$RF/run-n-array.h5"
energy "scene.n_s contradicts scene_text" "$RF/run-n_s-contradicts.h5"
energy "L = 1e300" "$RF/run-L-contradicts.h5"
energy "scene.dt = 1e-300" "$RF/run-dt-contradicts.h5"
energy "steps_done = 2^60" "$RF/run-steps-done-huge.h5"
energy "mean_E/value: 10^6 rows, deflated into 1 KB" "$RF/run-mean_E-million-compressed.h5"
energy "final_state/x: 10^6 values, deflated" "$RF/run-final-x-million.h5"
energy "snapshots of 100000 disks where n = 3" "$RF/run-position-wrong-n.h5"
energy "energy steps out of order" "$RF/run-energy-steps-reversed.h5"
energy "a crossing of disk 0" "$RF/run-crossing-particle-zero.h5"
energy "observables: an external link to /dev/zero" "$RF/run-external-link.h5"
energy "crossings: a soft link" "$RF/run-soft-link.h5"
energy "mean_E/time stored in /dev/zero (external storage)" "$RF/run-external-storage.h5"
row "analyze: finding R3" "$G" analyze "$ROOT/tests/fuzz/findings/run_file-oom-ff3b4567.h5"
row "analyze: scene.n = 2^62" "$G" analyze "$RF/run-n-huge.h5"
resume() {  # resume DESCRIPTION CHECKPOINT
  cp "$2" killed.h5.ckpt
  row "$1" "$G" run -q --resume killed.h5
  rm -f killed.h5.ckpt killed.h5.partial
}
cp "$RF/real-spin.h5" killed.h5.partial  # any partial: the checkpoint is read first
resume "--resume: checkpoint with format_version = 2" "$RF/ckpt-version-2.ckpt"
cp "$RF/real-spin.h5" killed.h5.partial  # any partial: the checkpoint is read first
resume "--resume: half-written checkpoint" "$RF/real-killed-half-written.ckpt"
cp "$RF/real-spin.h5" killed.h5.partial  # any partial: the checkpoint is read first
resume "--resume: state/x of 5 values for n = 3" "$RF/ckpt-x-longer.ckpt"
cp "$RF/real-spin.h5" killed.h5.partial  # any partial: the checkpoint is read first
resume "--resume: pair list pointing at disk 1000000" "$RF/ckpt-pairs-bad-index.ckpt"
cp "$RF/real-spin.h5" killed.h5.partial  # any partial: the checkpoint is read first
resume "--resume: step = 2^62" "$RF/ckpt-step-huge.ckpt"
cp "$RF/real-spin.h5" killed.h5.partial  # any partial: the checkpoint is read first
resume "--resume: frames = -1" "$RF/ckpt-frames-negative.ckpt"
cp "$RF/real-spin.h5" killed.h5.partial  # any partial: the checkpoint is read first
resume "--resume: finding R2, a NaN position" "$RF/finding-ckpt-nan-position.ckpt"
cp "$RF/real-spin.h5" killed.h5.partial  # any partial: the checkpoint is read first
resume "--resume: HDF5 bug H2, damaged local heap" "$ROOT/tests/fuzz/findings/hdf5/segv-H5F__accum_read-H5HL_protect.ckpt"
cp "$RF/real-spin.h5" killed.h5.partial  # any partial: the checkpoint is read first
resume "--resume: finding R3 as the checkpoint" "$ROOT/tests/fuzz/findings/run_file-oom-ff3b4567.h5"
cp "$RF/real-spin.h5" killed.h5.partial  # any partial: the checkpoint is read first
resume "--resume: state/x of 10^6 values, deflated" "$RF/ckpt-x-million-compressed.ckpt"
cp "$RF/real-spin.h5" killed.h5.partial  # any partial: the checkpoint is read first
resume "--resume: frames = 2^40" "$RF/ckpt-frames-huge.ckpt"
cp "$RF/real-spin.h5" killed.h5.partial  # any partial: the checkpoint is read first
resume "--resume: step an array of 1000" "$RF/ckpt-step-array.ckpt"
cp "$ROOT/tests/fuzz/findings/run_file-oom-ff3b4567.h5" killed.h5.partial
row "--resume: finding R3 as the .partial (no checkpoint)" "$G" run -q --resume killed.h5
rm -f killed.h5.partial
cp "$RF/real-killed.ckpt" killed.h5.ckpt
cp "$RF/run-position-wrong-n.h5" killed.h5.partial
row "--resume: a good checkpoint beside a .partial whose snapshots hold 100000 disks" "$G" run -q --resume killed.h5
rm -f killed.h5.partial killed.h5.ckpt
