#!/usr/bin/env bash
# End-to-end: a real small puzzle, rendered with a real engine, checked on its STLs.
#   e2e.sh SHERD WORKDIR PIECES TRIANGLES ENGINE [KIND]
set -euo pipefail
sherd=$1 work=$2 pieces=$3 triangles=$4 engine=$5 kind=${6:-voronoi}
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$work"
# CGAL is slow on the core's level-set surface: a coarser one, in two sections, without
# the guide-line grooves (hundreds of small differences; on by default).
extra=""
# Each of 4 pieces of the 300 mm urn is larger than the default print bed (about 250 x 200 x
# 215 mm: the bed gate rejects them, see bed_gate.sh); this test is about the engine.
[ "$engine" = cgal ] && extra=', "shell": { "voxel": 3 }, "core": { "sections": 2 }, "finish": { "guide_lines": false }, "print": { "bed": [400, 400, 400] }'
# The seed is searched (the default): a fixed one may cut a piece in two, which verify rejects.
cat > "$work/puzzle.json" <<JSON
{ "name": "e2e", "input": "$root/examples/saltdean-urn/profile.json", "output": "$work/out",
  "mesh": { "triangles": $triangles }, "pattern": { "kind": "$kind", "pieces": $pieces },
  "search": { "candidates": 60 }, "render": { "engine": "$engine", "jobs": 2 } $extra }
JSON
"$sherd" build "$work/puzzle.json" 2> "$work/build.log" || { cat "$work/build.log"; exit 1; }
out=$work/out
python3 - "$out" "$pieces" "$engine" <<'PY'
import json, struct, sys, os
out, pieces, engine = sys.argv[1], int(sys.argv[2]), sys.argv[3]
m = json.load(open(os.path.join(out, "manifest.json")))
assert m["ok"], m["problems"]
assert len(m["pieces"]) == pieces, len(m["pieces"])
# The engine that rendered, and why it was the one, are recorded.
assert m["render"]["engine"] and m["render"]["engine_origin"], m.get("render")
assert all(p["render"]["engine"] == m["render"]["engine"] for p in m["pieces"]), m["render"]
if engine == "cgal":
    assert "(CGAL)" in m["render"]["engine"] and "render.engine = cgal" in m["render"]["engine_origin"], m["render"]
total = 0.0
placed = 0
for p in m["pieces"]:
    assert p["ok"] and p["closed"] and p["oriented"], p
    path = os.path.join(out, p["stl"])
    data = open(path, "rb").read()
    # Independent of sherd's reader: a binary or ASCII STL with triangles, and its signed volume.
    tris = []
    if data[:5] == b"solid" and b"facet" in data[:400]:
        vs = [tuple(map(float, l.split()[1:4])) for l in data.decode().splitlines() if l.strip().startswith("vertex")]
        tris = [vs[i:i+3] for i in range(0, len(vs), 3)]
    else:
        n = struct.unpack("<I", data[80:84])[0]
        assert len(data) == 84 + 50 * n, "truncated STL " + path
        for i in range(n):
            f = struct.unpack("<12f", data[84 + 50*i: 84 + 50*i + 48])
            tris.append([f[3:6], f[6:9], f[9:12]])
    assert tris, "empty STL " + path
    v = sum(a[0]*(b[1]*c[2]-b[2]*c[1]) - a[1]*(b[0]*c[2]-b[2]*c[0]) + a[2]*(b[0]*c[1]-b[1]*c[0]) for a, b, c in tris) / 6
    assert abs(v - p["volume_mm3"]) <= 1e-3 * abs(v) + 1e-6, (path, v, p["volume_mm3"])
    holes = p.get("magnets", {}).get("holes", [])
    assert len(holes) == p["magnets"]["placed"], ("holes found", p["name"], p["magnets"])
    # What the magnet holes removed goes back in: the pieces then fill the shell.
    total += v + sum(h["removed_mm3"] for h in holes)
    placed += len(holes)
assert abs(total - m["shell_volume_mm3"]) / m["shell_volume_mm3"] < 1e-3, (total, m["shell_volume_mm3"])
assert placed >= pieces, ("fewer magnets than pieces", placed)
print("pieces ok:", pieces, "magnets", placed, "total volume", round(total), "shell", round(m["shell_volume_mm3"]))
PY
# A re-run renders nothing; after deleting one STL it renders only that one.
"$sherd" render "$work/puzzle.json" 2> "$work/rerun.log"
grep -Eq "render: [0-9]+ up to date in" "$work/rerun.log" || { echo "re-run rendered again:"; cat "$work/rerun.log"; exit 1; }
rm "$out/stl/piece_02.stl"
"$sherd" render "$work/puzzle.json" 2> "$work/rerun2.log"
grep -q "1 rendered" "$work/rerun2.log" || { echo "re-run did not render exactly one:"; cat "$work/rerun2.log"; exit 1; }
# The output folder's own Makefile works without sherd and renders only what changed.
touch "$out/scad/piece_03.scad"
PATH="$(dirname "$sherd"):$PATH" make -C "$out" -j2 > "$work/make.log" 2>&1 || { cat "$work/make.log"; exit 1; }
[ "$(grep -c '^render ' "$work/make.log")" = 1 ] && grep -q '^render piece_03$' "$work/make.log" \
  || { echo "make re-rendered more than piece_03:"; cat "$work/make.log"; exit 1; }
"$sherd" verify "$work/puzzle.json" 2> "$work/verify.log" || { cat "$work/verify.log"; exit 1; }
# A shell newer than the chunks cut from it (here the same solid under another STL header):
# sherd render says to cut them again; make falls back to copies of the whole shell, and the
# pieces stay the same. (A shell only touched is still the one they were cut from:
# tests/cli/reproducible.sh.)
cp "$out/manifest.json" "$work/manifest-before.json"
sleep 0.01; printf 'a shell of another run' | dd of="$out/mesh/shell.stl" bs=1 seek=0 conv=notrunc status=none
chunks=$(find "$out/mesh/chunks" -name '*.stl' 2>/dev/null | wc -l)
if [ "$chunks" -gt 0 ]; then  # wide sectors (few pieces) import the whole shell: no chunks
  if "$sherd" render "$work/puzzle.json" 2> "$work/stale.log"; then echo "render used stale chunks"; exit 1; fi
  grep -q "older than .*shell.stl: run \`sherd plan\`" "$work/stale.log" || { cat "$work/stale.log"; exit 1; }
fi
PATH="$(dirname "$sherd"):$PATH" make -C "$out" -j2 > "$work/make2.log" 2>&1 || { cat "$work/make2.log"; exit 1; }
[ "$(grep -c '^chunk ' "$work/make2.log")" = "$chunks" ] && [ "$(grep -c '^render piece_' "$work/make2.log")" = "$pieces" ] \
  || { echo "make did not rebuild every chunk ($chunks) and piece:"; cat "$work/make2.log"; exit 1; }
"$sherd" verify "$work/puzzle.json" 2> "$work/verify2.log" || { cat "$work/verify2.log"; exit 1; }
python3 - "$work/manifest-before.json" "$out/manifest.json" <<'PY'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
for p, q in zip(a["pieces"], b["pieces"]):
    assert abs(p["volume_mm3"] - q["volume_mm3"]) <= 1e-6 * p["volume_mm3"], (p["name"], p["volume_mm3"], q["volume_mm3"])
print("pieces from whole-shell copies match the chunked ones within 1e-6")
PY
echo "e2e ok"
