#!/usr/bin/env bash
# A closed thin-walled hollow shell around O (a hollowed bust open at its base, a pot
# scanned inside and out) has no room for magnets in its wall: shell.mode "auto" solidifies
# its outer side into a shell.thickness shell and a core, as the paper does with an open
# scan of the outer wall. Here the procedural urn with 3 mm walls (inner wall included).
#   thin_hollow.sh SHERD WORKDIR SOURCE_DIR
set -euo pipefail
sherd=$1 work=$2 src=$3
rm -rf "$work"; mkdir -p "$work"
python3 - "$src/examples/saltdean-urn/profile.json" "$work/profile.json" <<'PY'
import json, sys
p = json.load(open(sys.argv[1])); p["wall_thickness"] = 3; json.dump(p, open(sys.argv[2], "w"))
PY
cat > "$work/puzzle.json" <<JSON
{ "name": "thin-urn", "input": "$work/profile.json", "output": "$work/out",
  "mesh": { "up": "z", "height": 300, "triangles": 20000, "surface": "solid" } }
JSON
"$sherd" prepare "$work/puzzle.json" > "$work/prepare.log" 2>&1 || { cat "$work/prepare.log"; exit 1; }
cat "$work/prepare.log"
grep -q "^prepare: the wall is 3.0 mm thick" "$work/prepare.log" ||
  { echo "the 3 mm wall was not taken as a thin-walled hollow shell"; exit 1; }
python3 - "$src/scripts/scan-corpus" "$work/out/mesh" <<'PY'
import sys
sys.path.insert(0, sys.argv[1]); import meshkit as m
d = sys.argv[2]
art = m.read_mesh(d + "/artefact.stl"); shell = m.read_mesh(d + "/shell.stl"); core = m.read_mesh(d + "/core_surface.stl")
for name, (v, f) in (("shell", shell), ("core", core)):
    t = m.topology(v, f)
    assert t["boundary_edges"] == 0 and t["nonmanifold_edges"] == 0, (name, t)
area = m.surface_area
# artefact.stl is now the outer side; the shell is 10 mm of it, not the 3 mm wall.
outer, sv, cv = area(*art), m.signed_volume(*shell), m.signed_volume(*core)
assert sv > 7.5 * outer, ("shell no thicker than the thin wall", sv / outer)
(alo, ahi), (slo, shi) = m.bbox(art[0]), m.bbox(shell[0])
assert all(abs(a - b) < 1.0 for a, b in zip(alo + ahi, slo + shi)), ("outer side moved", alo, ahi, slo, shi)
assert cv > 0, "no core"
print(f"outer side {outer / 100:.0f} cm2, mean shell {sv / outer:.1f} mm, shell {sv / 1e3:.0f} cm3, core {cv / 1e3:.0f} cm3")
PY
echo thin-hollow-ok
