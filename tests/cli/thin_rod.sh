#!/usr/bin/env bash
# A rod 50 mm across and 300 mm tall: a 10 mm shell leaves a core too thin for a magnet on
# any piece's inner face, at every count of pieces. `sherd build` with the defaults fails with
# one line that says so (the size of the core O sees: a thin figure).
#   thin_rod.sh SHERD WORKDIR SHERD_ROOT
set -euo pipefail
sherd=$1 work=$2 root=$3
rm -rf "$work"; mkdir -p "$work"
python3 - "$work/rod.stl" <<'PY'
import math, struct, sys
# a surface of revolution about z: radius 25 mm, ends rounded (half balls), 300 mm tall
def radius(z):
    end = min(z, 300 - z)
    return math.sqrt(max(0.0, 25 ** 2 - (25 - end) ** 2)) if end < 25 else 25.0
rings, segs = 120, 48
zs = [300 * (1 - math.cos(math.pi * i / rings)) / 2 for i in range(rings + 1)]
def pts(i, j):
    if i in (0, rings): return (0.0, 0.0, zs[i])
    t = 2 * math.pi * (j % segs) / segs
    r = radius(zs[i])
    return (r * math.cos(t), r * math.sin(t), zs[i])
tris = []
for i in range(rings):
    for j in range(segs):
        a, b, c, d = pts(i, j), pts(i + 1, j), pts(i + 1, j + 1), pts(i, j + 1)
        if i > 0: tris.append((a, d, b))
        if i < rings - 1: tris.append((b, d, c))
with open(sys.argv[1], "wb") as f:
    f.write(b"\0" * 80 + struct.pack("<I", len(tris)))
    for t in tris:
        f.write(struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *v) for v in t) + b"\0\0")
PY
cat > "$work/puzzle.json" <<JSON
{ "name": "rod", "input": "$work/rod.stl", "output": "$work/out" }
JSON
status=0
SHERD_ROOT="$root" "$sherd" build "$work/puzzle.json" > "$work/build.log" 2> "$work/stderr.txt" || status=$?
cat "$work/stderr.txt"
[ "$status" != 0 ] || { echo "expected a non-zero exit"; exit 1; }
[ "$(grep -c 'sherd: error:' "$work/stderr.txt")" = 1 ] || { echo "expected one error line"; exit 1; }
# At most 300 characters besides the path of the whole message in logs/.
line=$(grep 'sherd: error:' "$work/stderr.txt" | sed 's/ (whole message: [^)]*)$//')
[ "${#line}" -le 300 ] || { echo "the error line has ${#line} characters, more than 300"; exit 1; }
grep -E -q "no count of pieces passes: the core O sees is only [0-9]+ x [0-9]+ x [0-9]+ mm \(a thin figure, shell.thickness 10 mm\): no room for magnets" "$work/stderr.txt" ||
  { echo "the error does not name the thin core"; exit 1; }
echo thin-rod-ok
