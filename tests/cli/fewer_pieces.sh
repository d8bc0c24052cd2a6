#!/usr/bin/env bash
# fewer_pieces.sh SHERD GOOD WORK: a build with fewer pieces into a folder that
# holds more (as a search that retries with fewer pieces does) leaves only the
# new plan's parts: stl/ and scad/ hold no piece_NN of the old count, and
# every STL in stl/ is a part manifest.json names.
set -u
sherd=$1 good=$2 work=$3
rm -rf "$work"; mkdir -p "$(dirname "$work")"; cp -a "$good" "$work"
before=$(ls "$work/stl" | grep -c '^piece_')
# A 400 mm bed: a quarter of the 300 mm urn is larger than the default one (bed_gate.sh).
"$sherd" build "$work" -n 4 --seed 1 --set 'print.bed=[400, 400, 400]' > "$work.log" 2>&1 || { echo "the build with 4 pieces failed"; tail "$work.log"; exit 1; }
python3 - "$work" "$before" <<'PY'
import json, os, sys
out, before = sys.argv[1], int(sys.argv[2])
m = json.load(open(os.path.join(out, "manifest.json")))
parts = {p["name"] for p in m["pieces"] if p.get("present", True)} | {c["name"] for c in m["core"]}
pieces = {p["name"] for p in m["pieces"]}
stl = {f[:-4] for f in os.listdir(os.path.join(out, "stl")) if f.endswith(".stl")}
scad = {f[:-5] for f in os.listdir(os.path.join(out, "scad")) if f.startswith("piece_") and f.endswith(".scad")}
assert len(pieces) < before, f"the new plan has {len(pieces)} pieces, the old {before}"
assert stl == parts, f"stl/ holds {sorted(stl - parts)} that manifest.json does not name (or lacks {sorted(parts - stl)})"
assert scad <= pieces, f"scad/ holds {sorted(scad - pieces)} of the old plan"
print(f"ok: {before} pieces, then {len(pieces)}: stl/ holds the {len(parts)} parts of the new plan only")
PY
