#!/usr/bin/env bash
# pattern.seed "auto" end to end on the low-resolution urn: the search picks a
# candidate, the resolved puzzle.json records it, and the search's estimate of
# every piece's area and size across agrees with the rendered STLs within 2 %.
#   e2e_search.sh SHERD WORKDIR
set -euo pipefail
sherd=$1 work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$work"
cat > "$work/puzzle.json" <<JSON
{ "name": "search", "input": "$root/examples/saltdean-urn/profile.json", "output": "$work/out",
  "mesh": { "triangles": 20000 }, "pattern": { "pieces": 16, "seed": "auto" },
  "search": { "candidates": 100 }, "render": { "jobs": 2 } }
JSON
"$sherd" build "$work/puzzle.json" 2> "$work/build.log" || { cat "$work/build.log"; exit 1; }
python3 - "$work/out" <<'PY'
import json, sys, os
out = sys.argv[1]
m = json.load(open(os.path.join(out, "manifest.json")))
resolved = json.load(open(os.path.join(out, "puzzle.json")))
chosen = json.load(open(os.path.join(out, "search", "candidates.json")))["chosen"]
assert m["ok"], m["problems"]
assert resolved["pattern"]["seed"] == chosen["seed"] == m["pattern"]["seed"], (resolved["pattern"], chosen["seed"])
assert isinstance(resolved["pattern"]["rotation"], list), resolved["pattern"]["rotation"]
worst = 0
for p in m["pieces"]:
    e = p["search_estimate"]
    assert e["area_error"] < 0.02 and e["size_error"] < 0.02, (p["name"], e, p["size_across_mm"], p["outer_area_mm2"])
    assert p["size_across_mm"] >= 50.8, (p["name"], p["size_across_mm"])
    worst = max(worst, e["area_error"], e["size_error"])
print(f"search ok: seed {chosen['seed']}, worst estimate error {100*worst:.2f} %")
PY
# The recorded choice reproduces the same pattern.
"$sherd" pattern "$work/out/puzzle.json" -o "$work/again" 2>/dev/null
python3 - "$work/out/pattern.json" "$work/again/pattern.json" <<'PY'
import json, sys
a, b = (json.load(open(f))["fragments"] for f in sys.argv[1:3])
assert len(a) == len(b)
d = max(abs(x - y) for fa, fb in zip(a, b) for va, vb in zip(fa["outline"], fb["outline"]) for x, y in zip(va, vb))
assert d < 1e-9, f"the recorded seed and rotation give another pattern (max difference {d})"
PY
echo "e2e search ok"
