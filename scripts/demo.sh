#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on built-in scenes:
# the paper's Fig. 2 at sin theta = 0.45, L = 20.04, rho = 0.5 and rho = 1.0,
# side by side on two cores, then a table of mean E(t): one keeps growing
# (accelerated), the other stays bounded (uniform flow).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
GF="$BUILD_DIR/cli/granflow"
OUT="${DEMO_OUT:-$ROOT/out/demo}"
T_END="${DEMO_T_END:-20000}"   # 19 s (rho 0.5) and 5 s (rho 1) of wall time here, one run per core
mkdir -p "$OUT"
echo "[demo] fig. 2 scenes to t = $T_END, output in $OUT"
"$GF" run "$ROOT/datasets/scenes/fig2_rho0.50.ini" --set scene.t_end="$T_END" -o "$OUT/fig2_rho0.50.h5" --force &
p1=$!
"$GF" run "$ROOT/datasets/scenes/fig2_rho1.00.ini" --set scene.t_end="$T_END" -o "$OUT/fig2_rho1.00.h5" --force -q &
p2=$!
wait $p1
wait $p2
echo
echo "[demo] mean E(t) (the paper's Fig. 2: grows for rho <= 0.60, bounded for rho >= 0.65)"
"$GF" energy "$OUT/fig2_rho0.50.h5" "$OUT/fig2_rho1.00.h5" --at 1,10,100,1000,2000,5000,10000,20000
