#!/usr/bin/env bash
# Another code's run in: Debian's LAMMPS runs the slope deck and dumps it;
# granflow analyze reads the dump; n, n_s, L and the last mean E must be
# LAMMPS's own (its CHECK_FINAL line).
# usage: check_lammps_run.sh GRANFLOW DECK
set -euo pipefail
granflow="$1" deck="$2"
command -v lmp >/dev/null || { echo "lmp is not installed (scripts/setup.sh installs lammps): not checked"; exit 77; }
work="$(mktemp -d /tmp/granflow-lammps-run-XXXXXX)"
trap 'rm -rf "$work"' EXIT
cd "$work"
lmp -in "$deck" -var dump slope.dump -log slope.log -screen none -nocite
want="$(awk '/^CHECK_FINAL/ {print $5}' slope.log)"
[ -n "$want" ] || { echo "LAMMPS printed no CHECK_FINAL line"; tail -20 slope.log; exit 1; }
"$granflow" analyze slope.dump --base-type 1 --sin-theta 0.45 --json > report.json
/usr/bin/env python3 - "$want" report.json <<'PY'
import json, sys
want, report = float(sys.argv[1]), json.load(open(sys.argv[2]))
run = report["runs"][0]
scene, flow = run["scene"], run["flow"]
problems = []
if scene["n"] != 20 or scene["n_s"] != 20: problems.append("n = %r, n_s = %r, not 20 and 20" % (scene["n"], scene["n_s"]))
if scene["L"] != 20.04: problems.append("L = %r, not 20.04" % scene["L"])
if scene["t_reached"] != 20: problems.append("t_reached = %r, not 20" % scene["t_reached"])
if abs(flow["final_mean_E"] - want) > 1e-12 * want:
    problems.append("last mean E %r, LAMMPS %r" % (flow["final_mean_E"], want))
if problems:
    sys.exit("\n".join(problems))
print("granflow analyze on LAMMPS's dump: n = 20, n_s = 20, L = 20.04, last mean E %.15g = LAMMPS's %.15g; flow %s"
      % (flow["final_mean_E"], want, flow["state"]))
PY
