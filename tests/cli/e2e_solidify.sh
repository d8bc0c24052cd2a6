#!/usr/bin/env bash
# End-to-end from a raw scan: the urn's outer wall (open at the mouth) is
# solidified into a shell and a core with spindle hole and 4 sections in 2 tiers
# (the 289 mm core does not fit the default bed otherwise), then cut into 8
# pieces; checks the manifest, the tiers and the core's STL itself.
#   e2e_solidify.sh SHERD WORKDIR
set -euo pipefail
sherd=$1 work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$work"
cat > "$work/puzzle.json" <<JSON
{ "name": "scan", "input": "$root/examples/saltdean-urn/profile.json", "output": "$work/out",
  "mesh": { "triangles": 4000, "surface": "outer" }, "shell": { "voxel": 3 },
  "pattern": { "pieces": 8, "seed": 2 }, "render": { "jobs": 2 } }
JSON
"$sherd" build "$work/puzzle.json" 2> "$work/build.log" || { cat "$work/build.log"; exit 1; }
grep -q "mouth left open" "$work/build.log" || { echo "the mouth was not kept open"; exit 1; }
grep -q "simplified within" "$work/build.log" || { echo "the level-set surfaces were not simplified"; exit 1; }
python3 - "$work/out" <<'PY'
import json, struct, sys, os
out = sys.argv[1]
m = json.load(open(os.path.join(out, "manifest.json")))
assert m["ok"], (m["problems"], [c for c in m["core"] if not c["ok"]])
names = [c["name"] for c in m["core"]]
# The 300 mm urn's core (289 mm) is too tall for the default 250 x 210 x 210 mm bed lying
# flat: each of its 4 sections is cut across in 2 tiers (core.tiers "auto").
assert names == ["core"] + [f"core_section_{n}" for n in range(1, 9)], names
layout = json.load(open(os.path.join(out, "mesh", "core_layout.json")))
assert layout["tiers"] == 2 and len(layout["tier_cuts"]) == 1, layout["tiers"]
assert all(len(w) > 0 for w in layout["tier_cuts"][0]["sites"]), "a wedge has no pin across the tier cut"
for c in m["core"]:
    assert c["closed"] and c["oriented"] and c["volume_mm3"] > 0, c
sections = sum(c["volume_mm3"] for c in m["core"][1:])
assert abs(sections - m["core"][0]["volume_mm3"]) / m["core"][0]["volume_mm3"] < 0.02, "sections do not add up to the core"
# The spindle hole goes all the way through: no core triangle crosses the up axis.
def triangles(path):
    data = open(path, "rb").read()
    if data[:5] == b"solid" and b"facet" in data[:400]:
        vs = [tuple(map(float, l.split()[1:4])) for l in data.decode().splitlines() if l.strip().startswith("vertex")]
        return [vs[i:i+3] for i in range(0, len(vs), 3)]
    n = struct.unpack("<I", data[80:84])[0]
    return [(f[3:6], f[6:9], f[9:12]) for f in (struct.unpack("<12f", data[84+50*i:84+50*i+48]) for i in range(n))]
tris = triangles(os.path.join(out, "stl/core.stl"))
def crosses_axis(a, b, c):
    d = [(q[0]*r[1] - q[1]*r[0]) for q, r in ((a, b), (b, c), (c, a))]
    return all(x > 0 for x in d) or all(x < 0 for x in d)
hits = sum(1 for t in tris if crosses_axis(*t))
assert hits == 0, f"{hits} core triangles cross the spindle axis"
# Every section fits the bed in the pose it is printed in (its STL lies on a cut face).
for c in m["core"][1:]:
    vs = [v for t in triangles(os.path.join(out, c.get("stl", "stl/" + c["name"] + ".stl"))) for v in t]
    size = sorted(max(v[a] for v in vs) - min(v[a] for v in vs) for a in range(3))
    assert size[0] <= 210 and size[1] <= 200 and size[2] <= 240, (c["name"], size)
print("solidify ok:", len(tris), "core triangles, sections add up, axis clear")
PY
