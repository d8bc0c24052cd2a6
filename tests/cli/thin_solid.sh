#!/usr/bin/env bash
# A closed solid that is thin on average (mean wall 2V/A at most 1.5 x shell.thickness,
# like a figurine with thin limbs) but has no cavity around O is hollowed like any solid:
# it gets a shell and a core, not kept as a coreless shell. Here a ball 40 mm across.
#   thin_solid.sh SHERD WORKDIR
set -euo pipefail
sherd=$1 work=$2
rm -rf "$work"; mkdir -p "$work"
python3 - "$work/ball.stl" <<'PY'
import math, struct, sys
r, rings, segs = 20.0, 24, 48
def pts(i, j):
    if i in (0, rings): return (0.0, 0.0, r if i == 0 else -r)
    s, t = math.pi * i / rings, 2 * math.pi * (j % segs) / segs
    return (r * math.sin(s) * math.cos(t), r * math.sin(s) * math.sin(t), r * math.cos(s))
tris = []
for i in range(rings):
    for j in range(segs):
        a, b, c, d = pts(i, j), pts(i + 1, j), pts(i + 1, j + 1), pts(i, j + 1)
        if i > 0: tris.append((a, b, d))
        if i < rings - 1: tris.append((b, c, d))
with open(sys.argv[1], "wb") as f:
    f.write(b"\0" * 80 + struct.pack("<I", len(tris)))
    for t in tris:
        f.write(struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *v) for v in t) + b"\0\0")
PY
cat > "$work/puzzle.json" <<JSON
{ "name": "ball", "input": "$work/ball.stl", "output": "$work/out", "mesh": { "height": 40 } }
JSON
"$sherd" prepare "$work/puzzle.json" > "$work/prepare.log" 2>&1 || { cat "$work/prepare.log"; exit 1; }
cat "$work/prepare.log"
# Thin on average, but O lies in no cavity: a solid, hollowed (not kept as a shell first).
grep -q "closed solid (mean thickness [0-9.]* mm, but O lies in no cavity of it): hollowing it" "$work/prepare.log" || { echo "not hollowed as a solid thin on average"; exit 1; }
! grep -q "already a hollow shell" "$work/prepare.log" || { echo "the ball was read as a hollow shell"; exit 1; }
test -s "$work/out/mesh/core_surface.stl" || { echo "no core surface"; exit 1; }
test -s "$work/out/mesh/inner.stl" || { echo "no inner surface"; exit 1; }
echo thin-solid-ok
