#!/usr/bin/env bash
# `sherd prepare` of scans whose inside the winding number tells (closed parts through each
# other, halves meeting at a point, separate solids), two sherd builds side by side in one run:
# wall and CPU seconds and the outcome (ok, or the error's first words). Bar (issue 12): a scan
# that fails, fails in under 10 s with one line. Prints figures; not a test.
#   bash scripts/bench/winding_bench.sh OLD_SHERD NEW_SHERD
# The scans: the corpus' bunny-through-bunny (collect.py), CGAL's bones.off (libcgal-demo), and
# constructed pairs of balls: meeting at a point, 3 units apart, through each other.
set -euo pipefail
old=$1 new=$2
root="$(cd "$(dirname "$0")/../.." && pwd)"
work="${WORK:-/tmp/sherd-winding-bench}"
rm -rf "$work"; mkdir -p "$work/scans"
python3 "$root/scripts/scan-corpus/collect.py" --out "$work/corpus" --only bunny-through-bunny >/dev/null
cp "$work/corpus/scans/bunny-through-bunny.off" "$work/scans/"
tar xzf /usr/share/doc/libcgal-dev/data.tar.gz -C "$work" data/meshes/bones.off
cp "$work/data/meshes/bones.off" "$work/scans/"
for gap in 0 3 -20; do
python3 - "$work/scans" "$gap" <<'PY'
import math, sys
# Two balls (radius 30 and 25) `gap` apart: 0 meeting at one point (a statuette's halves on its
# axis), 3 separate, -20 through each other (a limb through a body).
gap = float(sys.argv[2])
name = {0: "balls-at-a-point", 3: "balls-apart"}.get(gap, "balls-through")
out, base = [], 1
def ball(r, cz, rings=48, segs=96):
    global base
    vs = [(0, 0, cz - r)] + [(r * math.sin(math.pi * i / rings) * math.cos(2 * math.pi * j / segs),
                              r * math.sin(math.pi * i / rings) * math.sin(2 * math.pi * j / segs),
                              cz - r * math.cos(math.pi * i / rings))
                             for i in range(1, rings) for j in range(segs)] + [(0, 0, cz + r)]
    out.extend("v %.6f %.6f %.6f" % v for v in vs)
    top = len(vs) - 1
    ring = lambda i, j: 1 + (i - 1) * segs + j % segs
    for j in range(segs):
        out.append("f %d %d %d" % (base, base + ring(1, j + 1), base + ring(1, j)))
        out.append("f %d %d %d" % (base + top, base + ring(rings - 1, j), base + ring(rings - 1, j + 1)))
    for i in range(1, rings - 1):
        for j in range(segs):
            a, b, c, d = ring(i, j), ring(i, j + 1), ring(i + 1, j), ring(i + 1, j + 1)
            out.append("f %d %d %d" % (base + a, base + b, base + d))
            out.append("f %d %d %d" % (base + a, base + d, base + c))
    base += len(vs)
ball(30, -30 - gap / 2)
ball(25, 25 + gap / 2)
open(f"{sys.argv[1]}/{name}.obj", "w").write("\n".join(out) + "\n")
PY
done
printf '%-22s %-4s %8s %8s  %s\n' scan sherd wall_s cpu_s outcome
for scan in bunny-through-bunny.off bones.off balls-at-a-point.obj balls-apart.obj balls-through.obj; do
  name=${scan%.*}
  up=z; [ "$name" = bunny-through-bunny ] && up=y
  printf '{ "input": "scans/%s", "mesh": { "up": "%s" } }\n' "$scan" "$up" > "$work/$name.json"
  for v in old new; do
    bin=${!v}
    rm -rf "$work/out-$v-$name"
    rc=0
    /usr/bin/time -f "%e %U %S" -o "$work/time.txt" "$bin" prepare "$work/$name.json" \
      -o "$work/out-$v-$name" > "$work/$v-$name.log" 2>&1 || rc=$?
    read -r wall user sys_ < <(tail -1 "$work/time.txt")
    if [ "$rc" = 0 ]; then outcome=ok; else outcome="exit $rc: $(grep -v '^prepare' "$work/$v-$name.log" | tail -1 | cut -c1-70)"; fi
    printf '%-22s %-4s %8.1f %8.1f  %s\n' "$name" "$v" "$wall" "$(echo "$user + $sys_" | bc)" "$outcome"
  done
done
