#!/usr/bin/env bash
# A sparse cloud of points all round an object (1500 points, a few % of its size apart: too
# sparse for balls that keep the shape) is meshed through the points into a closed surface,
# smoothed, and built into a puzzle that passes. With CAP, the points above z = CAP are
# dropped (a cap the scanner never saw, as under a figure's base): 1600 points are left, which
# no front closes; they are wrapped closed instead.
#   sparse_cloud.sh SHERD WORKDIR [CAP]
set -euo pipefail
sherd=$1 work=$2 cap=${3:-}
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$work"
# An ellipsoid with semi-axes 50, 35, 30 and a few bumps: 1500 points about uniform by area
# (by rejection on the ellipsoid), 0.1 mm noise, no normals. A PLY of points only.
python3 - "$work/cloud.ply" "$cap" <<'PY'
import math, random, sys
rnd, a, pts = random.Random(3), (50.0, 35.0, 30.0), []
cap = float(sys.argv[2]) if sys.argv[2] else None
while len(pts) < (1600 if cap is not None else 1500):
    d = [rnd.gauss(0, 1) for _ in range(3)]
    r = math.sqrt(sum(x * x for x in d))
    if r < 1e-9: continue
    u = [x / r for x in d]
    g = [u[k] / a[k] for k in range(3)]
    if rnd.random() * a[0] * a[1] > a[0] * a[1] * a[2] * math.sqrt(sum(x * x for x in g)): continue
    p = [a[k] * u[k] for k in range(3)]
    s = 1 + 0.06 * math.sin(p[0] / 9) * math.cos(p[2] / 8)
    q = [p[k] * s + rnd.gauss(0, 0.1) for k in range(3)]
    if cap is None or q[2] < cap: pts.append(q)
with open(sys.argv[1], "w") as f:
    f.write("ply\nformat ascii 1.0\nelement vertex %d\n" % len(pts))
    f.write("property float x\nproperty float y\nproperty float z\nend_header\n")
    for p in pts: f.write("%.4f %.4f %.4f\n" % tuple(p))
PY
cat > "$work/puzzle.json" <<JSON
{ "name": "cloud", "input": "$work/cloud.ply", "output": "$work/out", "mesh": { "up": "z", "height": 200 },
  "shell": { "voxel": 2 }, "pattern": { "pieces": 8, "seed": 3 }, "render": { "jobs": 2 } }
JSON
"$sherd" build "$work/puzzle.json" > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
grep -E "^prepare: points only|closed solid|^verify: " "$work/build.log"
if [ -n "$cap" ]; then
  grep -Eq "^prepare: points only \(1600 points, spacing [0-9.]+ mm\) with regions no point samples: wrapped them closed" "$work/build.log" ||
    { echo "no wrapped line"; exit 1; }
else
  grep -Eq "^prepare: points only \(1500 points, spacing [0-9.]+ mm\) too sparse for balls: meshed through them closed" "$work/build.log" ||
    { echo "no closed-mesh line"; exit 1; }
fi
grep -q "^verify: PASS" "$work/build.log" || { echo "verify did not pass"; exit 1; }
python3 "$root/scripts/scan-corpus/check_stls.py" "$work/out" | tail -1
echo sparse-cloud-ok
