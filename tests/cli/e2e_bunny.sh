#!/usr/bin/env bash
# A real scan: the Stanford bunny (npm package `bunny`), y up, solidified into
# a shell and a core, cut into 6 pieces with magnets; checks the manifest.
#   e2e_bunny.sh SHERD WORKDIR
set -euo pipefail
sherd=$1 work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$work"
node "$root/scripts/bunny-obj.cjs" "$work/bunny.obj"
cat > "$work/puzzle.json" <<JSON
{ "name": "bunny", "input": "bunny.obj", "output": "$work/out", "mesh": { "up": "y", "height": 200 },
  "shell": { "mode": "solidify", "voxel": 2 }, "pattern": { "pieces": 6 }, "search": { "candidates": 60 }, "base": { "pieces": 2 } }
JSON
"$sherd" build "$work/puzzle.json" 2> "$work/build.log" || { cat "$work/build.log"; exit 1; }
python3 - "$work/out" <<'PY'
import json, sys, os
m = json.load(open(os.path.join(sys.argv[1], "manifest.json")))
assert m["ok"], m["problems"]
assert [c["name"] for c in m["core"]][0] == "core" and all(c["ok"] for c in m["core"]), m["core"]
base = [p["name"] for p in m["pieces"] if p["magnets"]["base"]]
assert len(base) == 2 and all(p["magnets"]["placed"] == 0 for p in m["pieces"] if p["magnets"]["base"]), base
print("bunny ok:", len(m["pieces"]), "pieces,", len(m["core"]), "core parts, base", base)
PY
