#!/usr/bin/env bash
# A scan of points alone (a point cloud, here a binary PLY with normals, as scanners write
# it) is reconstructed into a closed surface and hollowed like any closed solid; one too
# sparse for its shape fails in one line that says what was tried and what to do.
#   point_cloud.sh SHERD WORKDIR
set -euo pipefail
sherd=$1 work=$2
rm -rf "$work"; mkdir -p "$work"
# Points uniform by area on an ellipsoid with semi-axes 50, 35, 30 (by rejection: a point of
# the sphere is kept with probability proportional to the area element there).
python3 - "$work" <<'PY'
import math, random, struct, sys
def cloud(path, n, seed):
    rnd, a, pts = random.Random(seed), (50.0, 35.0, 30.0), []
    while len(pts) < n:
        d = [rnd.gauss(0, 1) for _ in range(3)]
        r = math.sqrt(sum(x * x for x in d))
        if r < 1e-9: continue
        u = [x / r for x in d]
        g = [u[k] / a[k] for k in range(3)]  # the normal there, unnormalised
        w = a[0] * a[1] * a[2] * math.sqrt(sum(x * x for x in g))
        if rnd.random() * a[0] * a[1] > w: continue
        gn = math.sqrt(sum(x * x for x in g))
        pts.append([a[k] * u[k] for k in range(3)] + [x / gn for x in g])
    with open(path, "wb") as f:
        f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % n)
        for p in "x y z nx ny nz".split(): f.write(b"property float %s\n" % p.encode())
        f.write(b"end_header\n")
        for p in pts: f.write(struct.pack("<6f", *p))
cloud(sys.argv[1] + "/pebble.ply", 8000, 1)
# 150 points on a ring 106 mm round with a 6 mm thick tube: too few for its shape.
rnd, ring = random.Random(2), []
while len(ring) < 150:
    a, v = rnd.uniform(0, 2 * math.pi), rnd.uniform(0, 2 * math.pi)
    w = 50 + 3 * math.cos(v)
    ring.append((3 * math.sin(v), w * math.cos(a), w * math.sin(a)))
with open(sys.argv[1] + "/sparse.ply", "w") as f:
    f.write("ply\nformat ascii 1.0\nelement vertex %d\n" % len(ring))
    f.write("property float x\nproperty float y\nproperty float z\nend_header\n")
    for p in ring: f.write("%.4f %.4f %.4f\n" % p)
PY
cat > "$work/puzzle.json" <<JSON
{ "name": "pebble", "input": "$work/pebble.ply", "output": "$work/out", "mesh": { "height": 60 },
  "shell": { "thickness": 8 } }
JSON
"$sherd" prepare "$work/puzzle.json" > "$work/prepare.log" 2>&1 || { cat "$work/prepare.log"; exit 1; }
cat "$work/prepare.log"
grep -Eq "^prepare: points only \(8000 points, spacing [0-9.]+ mm\): reconstructed a closed surface \([0-9]+ triangles, radius [0-9.]+ mm, gaps up to [0-9.]+ mm closed\)$" "$work/prepare.log" ||
  { echo "no reconstruction line"; exit 1; }
grep -q "closed solid .*hollowing it" "$work/prepare.log" || { echo "not hollowed as a closed solid"; exit 1; }
# The reconstructed artefact: the ellipsoid at the scale of mesh.height (60 mm for its 60 mm
# height), closed, within 4 % of its volume.
python3 - "$work/out/mesh/artefact.stl" <<'PY'
import math, struct, sys
data = open(sys.argv[1], "rb").read()
n = struct.unpack("<I", data[80:84])[0]
edges, vol = {}, 0.0
for t in range(n):
    f = struct.unpack("<12f", data[84 + 50 * t:132 + 50 * t])
    a, b, c = f[3:6], f[6:9], f[9:12]
    vol += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6
    for p, q in ((a, b), (b, c), (c, a)):
        edges[(p, q)] = edges.get((p, q), 0) + 1
open_edges = sum(1 for (p, q), k in edges.items() if k != 1 or edges.get((q, p)) != 1)
want = 4 / 3 * math.pi * 50 * 35 * 30
print("artefact: %d triangles, %d open or non-manifold edges, volume %.0f mm³ (ellipsoid %.0f)" % (n, open_edges, vol, want))
assert open_edges == 0, open_edges
assert abs(vol / want - 1) < 0.04, vol / want
PY
test -s "$work/out/mesh/core_surface.stl" || { echo "no core"; exit 1; }
# The ring's points, meshed closed and open, give no surface: one line says so.
err=$("$sherd" prepare "$work/puzzle.json" --input "$work/sparse.ply" --height 300 -o "$work/sparse" 2>&1 >/dev/null) &&
  { echo "the sparse cloud did not fail"; exit 1; }
echo "$err"
[ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || { echo "not one line"; exit 1; }
[ "${#err}" -le 320 ] || { echo "longer than 300 characters: ${#err}"; exit 1; }
printf '%s\n' "$err" | grep -Eq "sparse.ply: holds points but no faces, too sparse .*meshed closed and open, the largest part holds [0-9]+ % of them; wrapped: [^;]+; a denser scan" || { echo "wrong reason"; exit 1; }
echo point-cloud-ok
