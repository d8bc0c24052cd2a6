#!/usr/bin/env bash
# A single view of points (a depth camera saw one side of a pebble: no faces, no back) is
# meshed as an open surface and solidified like an open scan: a puzzle whose shell keeps the
# side seen as its outer wall.
#   partial_view.sh SHERD WORKDIR
set -euo pipefail
sherd=$1 work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$work"
# An ellipsoid with semi-axes 50, 35, 30 and a few bumps, seen from +y by an orthographic
# depth camera: one point a 1.5 mm pixel, where the ray meets the front half, with 0.1 mm
# noise. A PLY of points only.
python3 - "$work/view.ply" <<'PY'
import math, random, sys
rnd, a, pts, step = random.Random(1), (50.0, 35.0, 30.0), [], 1.5
for i in range(-40, 41):
    for k in range(-25, 26):
        x, z = i * step, k * step
        q = 1 - (x / a[0]) ** 2 - (z / a[2]) ** 2
        if q <= 0.02: continue  # the rim, seen edge-on, gives no depth
        y = a[1] * math.sqrt(q) + 1.5 * math.sin(x / 7) * math.cos(z / 6)
        pts.append((x + rnd.gauss(0, 0.1), y + rnd.gauss(0, 0.1), z + rnd.gauss(0, 0.1)))
with open(sys.argv[1], "w") as f:
    f.write("ply\nformat ascii 1.0\nelement vertex %d\n" % len(pts))
    f.write("property float x\nproperty float y\nproperty float z\nend_header\n")
    for p in pts: f.write("%.4f %.4f %.4f\n" % p)
PY
cat > "$work/puzzle.json" <<JSON
{ "name": "view", "input": "$work/view.ply", "output": "$work/out", "mesh": { "up": "z", "height": 150 },
  "shell": { "voxel": 2 }, "pattern": { "pieces": 4, "seed": 3 }, "render": { "jobs": 2 } }
JSON
"$sherd" build "$work/puzzle.json" > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
grep -E "^prepare: points only|solidifying|^verify: " "$work/build.log"
grep -Eq "^prepare: points only \([0-9]+ points, spacing [0-9.]+ mm\) that do not close \(a single view\?\): meshed the side they show as an open surface" "$work/build.log" ||
  { echo "no open-surface line"; exit 1; }
grep -q "the scan is open: solidifying it into a shell and a core" "$work/build.log" || { echo "not solidified as an open scan"; exit 1; }
python3 "$root/scripts/scan-corpus/check_stls.py" "$work/out" | tail -1
python3 - "$work/out" "$root/scripts/scan-corpus" <<'PY'
import json, os, struct, sys
out = sys.argv[1]
sys.path.insert(0, sys.argv[2]); import meshkit
m = json.load(open(os.path.join(out, "manifest.json")))
assert m["ok"], m["problems"]
def verts(path):
    data = open(path, "rb").read()
    n = struct.unpack("<I", data[80:84])[0]
    return [struct.unpack("<3f", data[84 + 50 * t + 12 * k:96 + 50 * t + 12 * k]) for t in range(n) for k in (1, 2, 3)]
sheet, shell = verts(os.path.join(out, "mesh/artefact.stl")), verts(os.path.join(out, "mesh/shell.stl"))
# The side seen is the shell's outer wall: the shell reaches as far towards the camera as the
# sheet (not grown past it), and holds about the sheet's area times the 10 mm shell.thickness.
def area(path):
    verts, tris = meshkit.read_mesh(path)
    return meshkit.surface_area(verts, tris)
front = lambda vs: max(v[1] for v in vs)
ratio = m["shell_volume_mm3"] / (10 * area(os.path.join(out, "mesh/artefact.stl")))
print("sheet front %.1f mm, shell front %.1f mm; shell volume / (sheet area x 10 mm) = %.2f" % (front(sheet), front(shell), ratio))
assert abs(front(shell) - front(sheet)) < 1.5, (front(shell), front(sheet))
assert 0.8 < ratio < 1.5, ratio
PY
echo partial-view-ok
