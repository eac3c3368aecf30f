#!/usr/bin/env bash
# Fuzzing (docs/reliability.md): builds the libFuzzer targets of tests/fuzz
# with clang (ASan + UBSan + libFuzzer) in build-fuzz/, then runs each for
# SECONDS (default 60), one after the other, on its seed corpus.
#   bash scripts/fuzz.sh [SECONDS] [TARGET ...]     targets: scene run_file lammps_dump
# New coverage-increasing inputs go to build-fuzz/new/TARGET (scratch; the seed
# corpus in tests/fuzz/corpus/ is never written), crashes, timeouts and leaks to
# tests/fuzz/findings/TARGET-*. Exit status 1 if any target found something.
# Not part of scripts/test.sh: the normal suite only replays the corpus
# (ctest fuzz.replay.*).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SECONDS_EACH="${1:-60}"
shift || true
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(scene run_file lammps_dump)
BUILD="${FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
JOBS="${FUZZ_JOBS:-2}"

# clang and its sanitizer/libFuzzer runtimes (Debian 12: clang 14), if missing.
source "$ROOT/scripts/install_missing.sh"
install_missing fuzz clang libclang-rt-14-dev
# The project's own build dependencies (scripts/setup.sh's list) are assumed.

# The whole library gets coverage instrumentation (fuzzer-no-link) and
# ASan + UBSan (GRANFLOW_SANITIZE); UBSan aborts on its first report.
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link -fno-sanitize-recover=undefined" \
  -DGRANFLOW_SANITIZE=ON -DGRANFLOW_FUZZ=ON -DGRANFLOW_TESTS=OFF -DGRANFLOW_BENCHMARKS=OFF \
  -DGRANFLOW_ANALYSIS=OFF >/dev/null
cmake --build "$BUILD" -j "$JOBS" --target $(printf 'fuzz_%s ' "${TARGETS[@]}")

# Dictionaries: the scene keys (from the one keyword table) and the names a run
# file holds, so that mutations speak the formats' words.
mkdir -p "$BUILD/dict"
{
  grep -oE '^ *\{"[a-z]+", "[A-Za-z0-9_]+"' "$ROOT/libsim/scene/scene.cpp" |
    sed -E 's/^ *\{"([a-z]+)", "([A-Za-z0-9_]+)"/\1 \2/' | sort -u |
    while read -r section key; do
      echo "\"[$section]\""
      echo "\"$key = \""
    done
  for w in on off paper repulsive capped list gear3 gear6 verlet nan inf -inf 1e308 1e-320 \
    9223372036854775807 9223372036854775808 -1 0x10 "#" ";" "=" ","; do
    printf '"%s"\n' "$w"
  done
} | sort -u >"$BUILD/dict/scene.dict"
{
  for w in format_version granflow_version git_commit units created scene_text composition completed end \
    failure steps_done t_reached wall_seconds L rho h5md particles all box position velocity angular_velocity \
    step time value observables mean_E E_tracked crossings particle direction x_f final_state \
    complete frames state integrator base pairs energy HDF "\x89HDF\x0d\x0a\x1a\x0a"; do
    printf '"%s"\n' "$w"
  done
} >"$BUILD/dict/run_file.dict"
# The LAMMPS dump's item lines and the columns granflow analyze reads.
for w in "ITEM: TIMESTEP" "ITEM: TIME" "ITEM: UNITS" "ITEM: NUMBER OF ATOMS" "ITEM: BOX BOUNDS" "ITEM: ATOMS" \
  pp ff mm xy xz yz id type x y z vx vy omegaz ix radius mass; do
  printf '"%s"\n' "$w"
done >"$BUILD/dict/lammps_dump.dict"

# HDF5's own over-reads in its memcpy calls only (tests/fuzz/asan.supp).
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=1:allocator_may_return_null=1:suppressions=$ROOT/tests/fuzz/asan.supp}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
# Leaks inside HDF5 on damaged files only (see the file); ours are still reported.
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$ROOT/tests/fuzz/lsan.supp:print_suppressions=0}"
mkdir -p "$ROOT/tests/fuzz/findings"
status=0
for t in "${TARGETS[@]}"; do
  mkdir -p "$BUILD/new/$t"
  log="$BUILD/logs/fuzz-$t-$(date +%Y%m%d-%H%M%S).log"
  mkdir -p "$BUILD/logs"
  # run_file goes on after a finding (fork mode, one worker): HDF5 1.10.8 has
  # crashes of its own on damaged files (tests/fuzz/findings/hdf5/) that would
  # otherwise end every run within minutes. Findings are saved either way.
  mode=()
  [ "$t" = run_file ] && mode=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  before=$(find "$ROOT/tests/fuzz/findings" -maxdepth 1 -type f -name "$t-*" | wc -l)
  echo "[fuzz] $t for ${SECONDS_EACH} s (log: $log)"
  if ! "$BUILD/tests/fuzz/fuzz_$t" "$BUILD/new/$t" "$ROOT/tests/fuzz/corpus/$t" "${mode[@]}" \
      -dict="$BUILD/dict/$t.dict" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$ROOT/tests/fuzz/findings/$t-" -print_final_stats=1 >"$log" 2>&1; then
    found=1
  else
    found=0
  fi
  after=$(find "$ROOT/tests/fuzz/findings" -maxdepth 1 -type f -name "$t-*" | wc -l)
  [ "$after" -gt "$before" ] && found=1
  if [ $found -eq 1 ]; then
    echo "[fuzz] $t: FOUND something; see $log and tests/fuzz/findings/"
    status=1
  fi
  grep -E '^#[0-9]+' "$log" | tail -1 || true
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$log" || true
done
exit $status
