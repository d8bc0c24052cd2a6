#!/usr/bin/env bash
# A small real puzzle (8 pieces, 2 of them base pieces), then its puzzle.glb read by an
# independent GLB reader and the Khronos validator, and its viewer.html played in headless chromium (browser_test.mjs).
#   browser_e2e.sh SHERD WORKDIR [SHOT_DIR]
# Exit 77 (a ctest skip) when chromium cannot start here; browser_test.mjs says why.
set -euo pipefail
sherd=$1 work=$2 shots=${3:-$2/shots}
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$work"
cat > "$work/puzzle.json" <<JSON
{ "name": "viewer-e2e", "input": "$root/examples/saltdean-urn/profile.json", "output": "$work/out",
  "mesh": { "triangles": 3000 }, "pattern": { "pieces": 8 }, "base": { "pieces": 2 },
  "search": { "candidates": 60 }, "render": { "jobs": 2 } }
JSON
"$sherd" build "$work/puzzle.json" 2> "$work/build.log" || { cat "$work/build.log"; exit 1; }
grep "^viewer:" "$work/build.log"
python3 "$root/tests/viewer/check_glb.py" "$work/out"
node "$root/tests/viewer/validate_glb.mjs" "$work/out/puzzle.glb"
node "$root/tests/viewer/browser_test.mjs" "$work/out/viewer.html" "$shots"
