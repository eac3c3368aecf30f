# Run by Debian's python3 with python3-pil: granflow snapshot's PNG and SVG and
# granflow movie's GIF, decoded by Pillow (and the SVG by an XML parser), are
# what they claim: the picture's size, one colour per moving disk with the
# fastest one at the top of the colour scale (pure red), the base in grey, the
# movie's frame count and frame duration.
# usage: python3 check_pictures.py GRANFLOW WORKDIR
import subprocess
import sys
import xml.etree.ElementTree as ET
from collections import Counter

from PIL import Image

granflow, work = sys.argv[1], sys.argv[2]
failures = []


def run(*args):
    p = subprocess.run([granflow, *args], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("granflow %s: exit %d\n%s%s" % (" ".join(args), p.returncode, p.stdout, p.stderr))
    return p.stderr


def check(what, ok, detail=""):
    if not ok:
        failures.append(what + (": " + detail if detail else ""))


h5 = work + "/run.h5"
run("run", "-q", "-o", h5, "--set", "scene.rho=0.6", "--set", "scene.t_end=30", "--set", "output.snapshot_every=5")
said = run("snapshot", h5, "--t", "14", "-o", work + "/snap.png")
check("snapshot names the frame it drew", "t = 15, the frame nearest t = 14" in said, said)
png = Image.open(work + "/snap.png")
check("PNG format", png.format == "PNG", str(png.format))
check("PNG width", png.size[0] == 1600, str(png.size))
pixels = Counter(png.convert("RGB").getdata())
grey = pixels[(190, 190, 190)]
disk_colours = {c: k for c, k in pixels.items() if k > 1000 and c not in ((255, 255, 255), (0, 0, 0), (190, 190, 190))}
# Each disk is one flat colour of its speed; two disks at nearly the same speed
# can share one, so a colour covers a whole number of disks, and the 12 disks
# are counted by area (the smallest colour being one whole disk).
one = min(disk_colours.values()) if disk_colours else 1
wholes = {c: k / one for c, k in disk_colours.items()}
check("each disk colour covers whole disks", all(abs(w - round(w)) < 0.05 for w in wholes.values()), str(wholes))
check("the disks' colours cover 12 disks", round(sum(wholes.values())) == 12, str(sorted(disk_colours.items())))
check("the fastest disk is at the top of the colour scale (red)", pixels[(255, 0, 0)] > 1000, str(pixels[(255, 0, 0)]))
check("the base is drawn (grey)", grey > 20 * 1000, str(grey))

run("snapshot", h5, "--t", "30", "-o", work + "/snap.svg")
svg = ET.parse(work + "/snap.svg").getroot()
check("SVG root", svg.tag.endswith("svg"), svg.tag)
text = "".join(svg.itertext())
for words in ("t = 30 tau", "sin theta = 0.45", "x (d), down the slope", "y (d), above the base", "speed |v| (d/tau)"):
    check("SVG says '%s'" % words, words in text)

run("snapshot", h5, "--t", "30", "--colour", "omega", "-o", work + "/omega.svg")
text = "".join(ET.parse(work + "/omega.svg").getroot().itertext())
check("SVG coloured by omega says so", "omega (rad/tau), + counter-clockwise" in text and "speed |v|" not in text)

run("movie", h5, "-o", work + "/m.gif", "--from", "5", "--to", "25", "--fps", "4")
gif = Image.open(work + "/m.gif")
check("GIF format", gif.format == "GIF", str(gif.format))
check("GIF frames (t = 5, 10, 15, 20, 25)", gif.n_frames == 5, str(gif.n_frames))
check("GIF frame duration 1/4 s", gif.info.get("duration") == 250, str(gif.info.get("duration")))
if failures:
    sys.exit("\n".join(failures))
print("Pillow: PNG 1600 px wide with 12 disks in their speed colours, red fastest, grey base; SVG with its labels; GIF of 5 frames at 4 fps")
