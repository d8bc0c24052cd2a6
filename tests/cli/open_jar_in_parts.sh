#!/usr/bin/env bash
# A jar modelled inside and out whose two faces (4 mm apart at 300 mm) are open sheets not
# joined at the rim, in 6 parts: the two sheets, two handles 2 mm into its shoulder, a foot ring
# and a lid sunk in its mouth. shell.mode "auto" builds the shell 10 mm in from the outer sheet,
# the handles and the foot in it, the inner sheet and the sunk lid dropped (logged), the mouth
# open, and the build passes.
#   open_jar_in_parts.sh SHERD WORKDIR SOURCE_DIR
set -euo pipefail
sherd=$1 work=$2 src=$3
rm -rf "$work"; mkdir -p "$work"
python3 "$src/scripts/scan-corpus/thin_vessels.py" "$work" jar-two-sheet-handles-foot-lid-in > /dev/null
cat > "$work/puzzle.json" <<JSON
{ "name": "open-jar", "input": "jar-two-sheet-handles-foot-lid-in.stl", "output": "$work/out",
  "mesh": { "up": "z" }, "shell": { "voxel": 2 }, "pattern": { "pieces": 8 },
  "search": { "candidates": 60 } }
JSON
"$sherd" build "$work/puzzle.json" > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
grep "^prepare: the wall is .*its faces apart at the rim" "$work/build.log" ||
  { cat "$work/build.log"; echo "the two sheets were not taken for a thin wall"; exit 1; }
grep -q "3 other parts kept whole" "$work/build.log" || { cat "$work/build.log"; echo "the handles and the foot were not kept"; exit 1; }
grep -q "1 part inside the vessel dropped" "$work/build.log" || { echo "the sunk lid was not dropped"; exit 1; }
grep -q "mouth left open" "$work/build.log" || { echo "the mouth was closed"; exit 1; }
grep -q "^verify: PASS" "$work/build.log" || { cat "$work/build.log"; exit 1; }
python3 "$src/scripts/scan-corpus/check_stls.py" "$work/out" --quiet || { echo "check_stls failed"; exit 1; }
python3 - "$src/scripts/scan-corpus" "$work/out/mesh" <<'PY'
import sys
sys.path.insert(0, sys.argv[1]); import meshkit as m
shell = m.read_mesh(sys.argv[2] + "/shell.stl")
(lo, hi) = m.bbox(shell[0])
# The jar is 230 mm wide at its shoulder; the handles stand 60 mm out on either side.
assert hi[0] - lo[0] > 300, ("the handles are not in the shell", lo, hi)
assert hi[1] - lo[1] < 240, ("the shell is wider than the jar across the handles", lo, hi)
wall = 2 * m.signed_volume(*shell) / m.surface_area(*shell)
assert wall > 8, ("the shell is no thicker than the thin wall", wall)
print(f"shell mean wall {wall:.1f} mm, {hi[0] - lo[0]:.0f} mm wide with its handles")
PY
echo open-jar-ok
