#!/usr/bin/env bash
# A model of separate parts whose bounding-box centre lies deep inside a smaller part, not in
# the largest, which is all that solidify keeps (as the spider of Debian's assimp-testmodels:
# its box centre lies in a leg, outside the body kept; the core was not around O, could not be
# cut to what O sees, and every count of pieces locked onto it). A ball of radius 80 (the
# largest part by area) beside an open box 220 x 70 x 70 mm that holds the box centre 25 mm
# deep. `sherd prepare` moves O into the ball, says why, cuts the core to what O sees, and the
# search finds a pattern.
#   parts_centre.sh SHERD WORKDIR SHERD_ROOT
set -euo pipefail
sherd=$1 work=$2 root=$3
rm -rf "$work"; mkdir -p "$work"
python3 - "$work/parts.stl" <<'PY'
import math, sys
tris = []
# The ball: radius 80 about (110, 0, 0), outward.
c, r, n = (110.0, 0.0, 0.0), 80.0, 32
def p(i, j):
    th, ph = math.pi * i / n, 2 * math.pi * j / (2 * n)
    return (c[0] + r * math.sin(th) * math.cos(ph), c[1] + r * math.sin(th) * math.sin(ph),
            c[2] + r * math.cos(th))
for i in range(n):
    for j in range(2 * n):
        a, b, cc, d = p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)
        if i > 0: tris.append((a, b, d))
        if i < n - 1: tris.append((b, cc, d))
# The box x in [-200, 20], y and z in [-35, 35], outward, open at x = -200 (no end there).
x0, x1, h = -200.0, 20.0, 35.0
def quad(a, b, cc, d):
    tris.append((a, b, cc)); tris.append((a, cc, d))
quad((x1, -h, -h), (x1, h, -h), (x1, h, h), (x1, -h, h))      # +x end
quad((x0, -h, -h), (x1, -h, -h), (x1, -h, h), (x0, -h, h))    # -y
quad((x0, h, -h), (x0, h, h), (x1, h, h), (x1, h, -h))        # +y
quad((x0, -h, -h), (x0, h, -h), (x1, h, -h), (x1, -h, -h))    # -z
quad((x0, -h, h), (x1, -h, h), (x1, h, h), (x0, h, h))        # +z
with open(sys.argv[1], "w") as f:
    f.write("solid parts\n")
    for t in tris:
        f.write(" facet normal 0 0 0\n  outer loop\n")
        for v in t: f.write("   vertex %.6f %.6f %.6f\n" % v)
        f.write("  endloop\n endfacet\n")
    f.write("endsolid parts\n")
PY
cat > "$work/puzzle.json" <<JSON
{ "name": "parts", "input": "$work/parts.stl", "output": "$work/out", "mesh": { "height": 160 }, "pattern": { "pieces": 8 } }
JSON
status=0
SHERD_ROOT="$root" "$sherd" prepare "$work/puzzle.json" > "$work/prepare.log" 2>&1 || status=$?
cut -c1-400 "$work/prepare.log"
[ "$status" = 0 ] || { echo "sherd prepare exited $status"; exit 1; }
grep -q "centre O moved .*the box centre lies outside the scan's largest part" "$work/prepare.log" ||
  { echo "O was not moved into the part solidified"; exit 1; }
if grep -q "O does not lie inside it" "$work/prepare.log"; then echo "the core is not around O"; exit 1; fi
SHERD_ROOT="$root" "$sherd" search "$work/puzzle.json" > "$work/search.log" 2>&1 || status=$?
grep -v "passed the estimate, not" "$work/search.log" | cut -c1-400 | tail -5
[ "$status" = 0 ] || { echo "sherd search exited $status"; exit 1; }
grep -q "search: chosen seed" "$work/search.log" || { echo "no pattern chosen"; exit 1; }
# O set at the box centre (outside the ball): the core cannot be cut to what O sees, pieces
# lock onto it, and the verdict names what works (O at the interior point), not core.max_slope.
cat > "$work/boxcentre.json" <<JSON
{ "name": "parts", "input": "$work/parts.stl", "output": "$work/out-box",
  "mesh": { "height": 160, "centre": [-5, 0, 0] }, "pattern": { "pieces": 4 } }
JSON
SHERD_ROOT="$root" "$sherd" prepare "$work/boxcentre.json" > "$work/prepare-box.log" 2>&1 ||
  { cut -c1-400 "$work/prepare-box.log"; echo "sherd prepare (O at the box centre) failed"; exit 1; }
status=0
SHERD_ROOT="$root" "$sherd" search "$work/boxcentre.json" > "$work/search-box.log" 2>&1 || status=$?
grep -v "passed the estimate, not" "$work/search-box.log" | cut -c1-400 | tail -3
[ "$status" != 0 ] || { echo "a pattern passed with O outside the core"; exit 1; }
grep -q "O lies outside the core.*try --centre interior" "$work/search-box.log" ||
  { echo "the verdict does not name --centre interior"; exit 1; }
if grep -q "try core.max_slope" "$work/search-box.log"; then echo "the verdict names core.max_slope"; exit 1; fi
echo parts-centre-ok
