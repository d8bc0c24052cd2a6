#!/usr/bin/env bash
# A vessel modelled inside and out with a wall thinner than the shell (6 mm, a real pot's at
# 300 mm) and two handles as separate closed shells: shell.mode "auto" builds the shell 10 mm
# in from the outer wall, the handles in it, the inner face dropped, and the build passes.
#   thin_vessel.sh SHERD WORKDIR SOURCE_DIR
set -euo pipefail
sherd=$1 work=$2 src=$3
rm -rf "$work"; mkdir -p "$work"
python3 - "$src/examples/saltdean-urn/profile.json" "$work/profile.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1])); p["wall_thickness"] = 6; json.dump(p, open(sys.argv[2], "w"))
PY
"$sherd" urn "$work/profile.json" -o "$work/body.stl" -t 8000 > /dev/null
python3 - "$src/scripts/scan-corpus" "$work/body.stl" "$work/vessel.stl" <<'PY'
import math, sys
sys.path.insert(0, sys.argv[1]); import meshkit as m
v, f = m.read_mesh(sys.argv[2])
def handle(side):  # a ring of radius 36 mm, tube 7 mm, touching the shoulder, outward
    nu, nv, base = 48, 16, len(v)
    for i in range(nu):
        for j in range(nv):
            u, w = 2 * math.pi * i / nu, 2 * math.pi * j / nv
            r = 36 + 7 * math.cos(w)
            v.append((side * (180 + r * math.cos(u)), 7 * math.sin(w), 176 + r * math.sin(u)))
    at = lambda i, j: base + (i % nu) * nv + j % nv
    for i in range(nu):
        for j in range(nv):
            a, b, c, d = at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)
            f.extend([(a, b, c), (a, c, d)] if side > 0 else [(a, c, b), (a, d, c)])
handle(1); handle(-1)
m.write_stl(sys.argv[3], v, f)
PY
cat > "$work/puzzle.json" <<JSON
{ "name": "thin-vessel", "input": "vessel.stl", "output": "$work/out", "mesh": { "up": "z" },
  "shell": { "voxel": 2 }, "pattern": { "pieces": 8 }, "search": { "candidates": 60 } }
JSON
"$sherd" build "$work/puzzle.json" > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
grep "^prepare: the wall is" "$work/build.log" || { cat "$work/build.log"; echo "the 6 mm wall was kept"; exit 1; }
grep -q "2 other parts kept whole" "$work/build.log" || { echo "the handles were not kept"; exit 1; }
grep -q "^verify: PASS" "$work/build.log" || { cat "$work/build.log"; exit 1; }
python3 "$src/scripts/scan-corpus/check_stls.py" "$work/out" --quiet || { echo "check_stls failed"; exit 1; }
python3 - "$src/scripts/scan-corpus" "$work/out/mesh" "$work/body.stl" <<'PY'
import sys
sys.path.insert(0, sys.argv[1]); import meshkit as m
d = sys.argv[2]
shell = m.read_mesh(d + "/shell.stl"); art = m.read_mesh(d + "/artefact.stl"); body = m.read_mesh(sys.argv[3])
(slo, shi), (blo, bhi) = m.bbox(shell[0]), m.bbox(body[0])
assert shi[0] - slo[0] > bhi[0] - blo[0] + 100, ("the handles are not in the shell", slo, shi)
# The 6 mm wall (both faces) holds 2V/A = 6 mm; the shell, 10 mm in from the outer wall, more.
v, f = shell
area = m.surface_area
wall = 2 * m.signed_volume(v, f) / area(v, f)
assert wall > 8, ("the shell is no thicker than the thin wall", wall)
print(f"shell mean wall {wall:.1f} mm, {shi[0] - slo[0]:.0f} mm wide with its handles")
PY
echo thin-vessel-ok
