#!/usr/bin/env bash
# A low-poly cup modelled as one closed surface with a 20 mm wall (its inside a deep concavity
# open at the top) and a handle through its wall as a separate
# closed part (closed_shapes.py). Its mean wall 2V/A (25 mm at 300 mm) reads as a closed
# solid; O then moved into the wall and the core cut to what O sees had no room for magnets.
# `sherd build` must take it as a vessel: O in the cavity (the box centre, widened by the
# handle, lies in the wall: O moves onto the cup's axis), the shell is built 10 mm in
# from the outer wall with the handle in it, and the puzzle passes.
#   thick_cup.sh SHERD WORKDIR SOURCE_DIR
set -euo pipefail
sherd=$1 work=$2 src=$3
rm -rf "$work"; mkdir -p "$work"
python3 "$src/scripts/scan-corpus/closed_shapes.py" "$work" cup-w20-h210-handle-lowpoly > /dev/null
cat > "$work/puzzle.json" <<JSON
{ "name": "thick-cup", "input": "cup-w20-h210-handle-lowpoly.stl", "output": "$work/out",
  "mesh": { "up": "z" }, "shell": { "voxel": 2 }, "pattern": { "pieces": 8 },
  "search": { "candidates": 60 }, "viewer": { "enabled": false } }
JSON
"$sherd" build "$work/puzzle.json" > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
grep "^prepare: a closed vessel, O in its cavity" "$work/build.log" | cut -c1-200 ||
  { grep "^prepare" "$work/build.log"; echo "the cup was not read as a vessel"; exit 1; }
grep -q "1 other parts kept whole" "$work/build.log" || { echo "the handle was not kept"; exit 1; }
# The handle widens the box: its centre lies in the wall, and O moves into the cavity.
grep "^prepare: centre O moved by .* into the vessel's cavity" "$work/build.log" | cut -c1-200 ||
  { grep "^prepare" "$work/build.log"; echo "O did not move into the cavity"; exit 1; }
! grep -q "interior point farthest" "$work/build.log" || { echo "O moved into the wall"; exit 1; }
grep -q "^verify: PASS" "$work/build.log" || { cat "$work/build.log"; exit 1; }
python3 "$src/scripts/scan-corpus/check_stls.py" "$work/out" --quiet || { echo "check_stls failed"; exit 1; }
python3 - "$src/scripts/scan-corpus" "$work/out/mesh" <<'PY'
import sys
sys.path.insert(0, sys.argv[1]); import meshkit as m
d = sys.argv[2]
shell = m.read_mesh(d + "/shell.stl"); core = m.read_mesh(d + "/core_surface.stl")
(slo, shi), (clo, chi) = m.bbox(shell[0]), m.bbox(core[0])
# O (the origin) lies in the core, in the cup's cavity; the handle makes the shell wider along x
# than along y.
assert clo[0] < 0 < chi[0] and clo[1] < 0 < chi[1] and clo[2] < 0 < chi[2], ("O not in the core", clo, chi)
assert (shi[0] - slo[0]) - (shi[1] - slo[1]) > 40, ("the handle is not in the shell", slo, shi)
print("core", [round(x) for x in clo], [round(x) for x in chi], "shell", [round(x) for x in slo], [round(x) for x in shi])
PY
echo thick-cup-ok
