# Has Debian's LAMMPS (lmp) read granflow's LAMMPS dump export with read_dump,
# at the middle and the last frame, and compares what LAMMPS then holds (atom
# count, x, vx, vy, ix and the unwrapped xu of the first and last moving disk
# and of the first base disk) with what granflow reads itself.
# usage: python3 check_lammps_dump.py LMP RUN.dump EXPECTED.json WORKDIR
import json
import os
import subprocess
import sys

lmp, dump, expected, work = sys.argv[1], sys.argv[2], json.load(open(sys.argv[3])), sys.argv[4]
n, n_s, L = expected["n"], len(expected["base_x"]), expected["L"]
failures = []


def check(what, got, want):
    if got != want:
        failures.append("%s: LAMMPS %r, granflow %r" % (what, got, want))


atoms = [1, n, n + 1] if n_s else [1, n]
for k in sorted({expected["frames"] // 2, expected["frames"] - 1}):
    step = expected["steps"][k]
    columns = []
    deck = ["units lj", "dimension 2", "boundary p f p", "atom_style sphere", "atom_modify map array",
            "region box block 0 %r -0.5 10 -0.5 0.5" % L, "create_box 2 box",
            "read_dump %s %d x y vx vy ix box yes add keep" % (os.path.abspath(dump), step),
            "compute u all property/atom xu ix"]
    for a in atoms:
        deck += ["variable x%d equal x[%d]" % (a, a), "variable vx%d equal vx[%d]" % (a, a),
                 "variable vy%d equal vy[%d]" % (a, a), "variable xu%d equal c_u[%d][1]" % (a, a),
                 "variable ix%d equal c_u[%d][2]" % (a, a)]
        columns += ["v_x%d" % a, "v_vx%d" % a, "v_vy%d" % a, "v_xu%d" % a, "v_ix%d" % a]
    deck += ["thermo_style custom step atoms " + " ".join(columns), "thermo_modify format float %.17g", "run 0"]
    deck_path = os.path.join(work, "read_dump_%d.in" % k)
    with open(deck_path, "w") as f:
        f.write("\n".join(deck) + "\n")
    out = subprocess.run([lmp, "-in", deck_path, "-log", "none", "-nocite"], capture_output=True, text=True, cwd=work)
    lines = out.stdout.splitlines()
    head = [i for i, line in enumerate(lines) if line.split()[:2] == ["Step", "Atoms"]]
    if out.returncode != 0 or not head:
        print(out.stdout[-2000:], out.stderr[-2000:])
        sys.exit("LAMMPS did not read frame %d (exit %d)" % (k, out.returncode))
    values = lines[head[0] + 1].split()
    check("frame %d step" % k, int(values[0]), step)
    check("frame %d atoms" % k, int(values[1]), n + n_s)
    want = expected["frame"][k]
    for m, a in enumerate(atoms):
        got = [float(v) for v in values[2 + 5 * m: 7 + 5 * m]]
        if a <= n:
            img = want["image"][a - 1] if want["image"] else 0
            ref = [want["x"][a - 1], want["vx"][a - 1], want["vy"][a - 1], want["x"][a - 1] + img * L, float(img)]
        else:
            ref = [expected["base_x"][a - n - 1], 0.0, 0.0, expected["base_x"][a - n - 1], 0.0]
        check("frame %d atom %d (x, vx, vy, xu, ix)" % (k, a), got, ref)
if failures:
    print("\n".join(failures))
    sys.exit(1)
print("LAMMPS read_dump: frames read at steps %s, %d atoms each, values as granflow reads them" %
      (sorted({expected["steps"][expected["frames"] // 2], expected["steps"][-1]}), n + n_s))
