# Run by ParaView's pvpython: opens granflow's XDMF export with ParaView's
# XDMF2 reader and compares every frame with what granflow reads itself.
# usage: pvpython check_xdmf.py RUN.xdmf EXPECTED.json
import json
import sys

from paraview.simple import XDMFReader
from paraview import servermanager
from vtk.numpy_interface import dataset_adapter as dsa

xdmf, expected = sys.argv[1], json.load(open(sys.argv[2]))
failures = []


def check(what, got, want):
    if got != want:
        failures.append("%s: ParaView %r, granflow %r" % (what, got, want))


reader = XDMFReader(FileNames=[xdmf])
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues)
check("time steps", times, expected["times"])
n, n_s = expected["n"], len(expected["base_x"])
for k, t in enumerate(times):
    reader.UpdatePipeline(t)
    data = servermanager.Fetch(reader)
    # The reader names a block after its grid, with the time index appended: "disks[3]".
    blocks = {data.GetMetaData(b).Get(data.NAME()).split("[")[0]: dsa.WrapDataObject(data.GetBlock(b))
              for b in range(data.GetNumberOfBlocks())}
    check("frame %d blocks" % k, sorted(blocks), ["base", "disks"] if n_s else ["disks"])
    disks, want = blocks["disks"], expected["frame"][k]
    check("frame %d disks" % k, disks.GetNumberOfPoints(), n)
    pts, vel = disks.Points, disks.PointData["velocity"]
    for i in range(n):
        check("frame %d disk %d position" % (k, i + 1), [float(pts[i][0]), float(pts[i][1]), float(pts[i][2])],
              [want["x"][i], want["y"][i], 0.0])
        check("frame %d disk %d velocity" % (k, i + 1), [float(vel[i][0]), float(vel[i][1]), float(vel[i][2])],
              [want["vx"][i], want["vy"][i], 0.0])
        check("frame %d disk %d radius" % (k, i + 1), float(disks.PointData["radius"][i]), expected["radius"])
        if want["omega"]:
            check("frame %d disk %d omega" % (k, i + 1), float(disks.PointData["omega"][i]), want["omega"][i])
        if want["phi"]:
            check("frame %d disk %d angle" % (k, i + 1), float(disks.PointData["angle"][i]), want["phi"][i])
        if want["image"]:
            check("frame %d disk %d image_x" % (k, i + 1), int(disks.PointData["image_x"][i]), want["image"][i])
    if n_s:
        base = blocks["base"]
        check("frame %d base disks" % k, base.GetNumberOfPoints(), n_s)
        for j in range(n_s):
            check("frame %d base disk %d" % (k, j), [float(base.Points[j][0]), float(base.Points[j][1])],
                  [expected["base_x"][j], expected["base_y"][j]])
if failures:
    print("\n".join(failures[:20]))
    print("%d mismatches" % len(failures))
    sys.exit(1)
print("ParaView XDMFReader: %d frames of %d disks and %d base disks, every value as granflow reads it" % (len(times), n, n_s))
