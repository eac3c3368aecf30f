# Run by Debian's python3 with python3-ase: reads granflow's extended XYZ
# export with ase.io and compares every frame with what granflow reads itself.
# usage: python3 check_extxyz.py RUN.extxyz EXPECTED.json
import json
import sys

import ase.io
from ase.constraints import FixAtoms

path, expected = sys.argv[1], json.load(open(sys.argv[2]))
failures = []


def check(what, got, want):
    if got != want:
        failures.append("%s: ASE %r, granflow %r" % (what, got, want))


frames = ase.io.read(path, index=":", format="extxyz")
n, n_s = expected["n"], len(expected["base_x"])
check("frames", len(frames), expected["frames"])
for k, atoms in enumerate(frames):
    want = expected["frame"][k]
    check("frame %d particles" % k, len(atoms), n + n_s)
    check("frame %d Time" % k, float(atoms.info["Time"]), expected["times"][k])
    check("frame %d step" % k, int(atoms.info["step"]), expected["steps"][k])
    check("frame %d pbc" % k, [bool(p) for p in atoms.pbc], [True, False, False])
    check("frame %d L" % k, float(atoms.cell[0][0]), expected["L"])
    fixed = [c for c in atoms.constraints if isinstance(c, FixAtoms)]
    check("frame %d fixed (base) disks" % k, [int(i) for i in fixed[0].index] if fixed else [], list(range(n, n + n_s)))
    pos, velo = atoms.positions, atoms.arrays["velo"]
    for i in range(n):
        check("frame %d disk %d position" % (k, i + 1), [float(v) for v in pos[i]], [want["x"][i], want["y"][i], 0.0])
        check("frame %d disk %d velocity" % (k, i + 1), [float(v) for v in velo[i]], [want["vx"][i], want["vy"][i], 0.0])
        check("frame %d disk %d radius" % (k, i + 1), float(atoms.arrays["radius"][i]), expected["radius"])
        if want["omega"]:
            check("frame %d disk %d omega" % (k, i + 1), float(atoms.arrays["omega"][i]), want["omega"][i])
        if want["phi"]:
            check("frame %d disk %d angle" % (k, i + 1), float(atoms.arrays["angle"][i]), want["phi"][i])
        if want["image"]:
            check("frame %d disk %d image" % (k, i + 1), [int(v) for v in atoms.arrays["image"][i]], [want["image"][i], 0, 0])
    for j in range(n_s):
        check("frame %d base disk %d" % (k, j), [float(v) for v in pos[n + j][:2]], [expected["base_x"][j], expected["base_y"][j]])
if failures:
    print("\n".join(failures[:20]))
    print("%d mismatches" % len(failures))
    sys.exit(1)
print("ase.io (extxyz): %d frames of %d disks and %d base disks, every value as granflow reads it" % (len(frames), n, n_s))
