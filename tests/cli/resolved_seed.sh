#!/usr/bin/env bash
# resolved_seed.sh SHERD CONFIG OUT: `sherd pattern --seed 5` after a prepare
# with the file's seed records 5 in OUT/puzzle.json (the value the pattern was made with).
set -eu
sherd=$1 config=$2 out=$3
rm -rf "$out"
"$sherd" prepare "$config" -o "$out" >/dev/null
"$sherd" pattern "$config" -o "$out" --seed 5 >/dev/null
python3 - "$out/puzzle.json" "$out/pattern.json" <<'PY'
import json, sys
resolved, pattern = (json.load(open(p)) for p in sys.argv[1:3])
assert resolved["pattern"]["seed"] == 5, f"puzzle.json says seed {resolved['pattern']['seed']}"
assert pattern["seed"] == 5, f"pattern.json says seed {pattern['seed']}"
print("ok: puzzle.json and pattern.json say seed 5")
PY
