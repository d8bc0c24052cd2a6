#!/usr/bin/env bash
# End-to-end print plan: a real puzzle (8 pieces of the 300 mm urn at low
# resolution, its core in 4 sections, 290 mm long: a 360 mm bed) built with
# print.enabled, so `sherd build` slices its plates with PrusaSlicer; then the
# output folder is moved and `sherd print` plans it again from the folder alone
# (without slicing, to save time), piece 03 is reprinted from it byte-identical,
# and a bed too small for a piece is refused by name.
#   e2e_print.sh SHERD WORKDIR
set -euo pipefail
sherd=$1 work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$work"
cat > "$work/puzzle.json" <<JSON
{ "name": "e2e-print", "input": "$root/examples/saltdean-urn/profile.json", "output": "$work/out",
  "mesh": { "triangles": 3000 }, "pattern": { "pieces": 8 }, "search": { "candidates": 60 },
  "render": { "jobs": 2 }, "print": { "enabled": true, "bed": [360, 360, 360] } }
JSON
"$sherd" build "$work/puzzle.json" 2> "$work/build.log" || { tail -n 20 "$work/build.log"; exit 1; }
check() {
python3 - "$1" "$2" <<'PY'
import json, os, sys
out, sliced = sys.argv[1], sys.argv[2] == "sliced"
m = json.load(open(os.path.join(out, "manifest.json")))
j = json.load(open(os.path.join(out, "print", "print.json")))
assert j["ok"], j["errors"]
printed = [p["name"] for p in m["pieces"] if p["print"]] + [c["name"] for c in m["core"] if "section" in c["name"]]
on_plates = [n for p in j["plates"] for n in p["parts"]]
assert sorted(on_plates) == sorted(printed), (on_plates, printed)   # every part on exactly one plate
for key in ("seconds", "filament_g", "filament_m") if sliced else ():
    total = sum(p[key] for p in j["plates"])
    assert abs(total - j["totals"][key]) < 1e-6 * max(1, total), (key, total, j["totals"][key])
for p in j["plates"] if sliced else ():
    assert os.path.getsize(os.path.join(out, p["gcode"])) > 0 and os.path.exists(os.path.join(out, p["3mf"]))
    assert p["seconds"] > 0 and p["filament_g"] > 0, p
    assert p["layer_height_mm"] == (0.4 if p["group"] == "core" else 0.2), p
for p in j["plates"]:
    assert os.path.exists(os.path.join(out, p["3mf"])), p["3mf"]
magnets = sum(p["magnets"]["found"] for p in m["pieces"] if p["print"]) + m["core_magnet_holes"]["count"]
assert j["bill"]["magnets"]["count"] == magnets, (j["bill"]["magnets"], magnets)
html = open(os.path.join(out, "print", "print.html")).read()
assert "Bill of materials" in html and "plate_1" in html
print("print-ok: %d plates, %.1f h, %.0f g, %d magnets" % (j["totals"]["plates"], j["totals"]["hours"],
      j["totals"]["filament_g"], j["bill"]["magnets"]["count"]))
PY
}
check "$work/out" sliced
# The output folder alone, moved: `sherd print OUT` reads OUT/puzzle.json.
mv "$work/out" "$work/moved"
"$sherd" print "$work/moved" --set print.slice=false 2> "$work/print.log" || { tail -n 20 "$work/print.log"; exit 1; }
check "$work/moved" plates-only
# A lost piece, reprinted from the moved folder alone: the same STL bytes, a plate of its own.
"$sherd" reprint "$work/moved" 3 2> "$work/reprint.log" || { tail -n 20 "$work/reprint.log"; exit 1; }
grep -q "reprint: piece_03 is byte-identical to stl/piece_03.stl" "$work/reprint.log" || { cat "$work/reprint.log"; exit 1; }
cmp "$work/moved/stl/piece_03.stl" "$work/moved/print/reprint_piece_03/piece_03.stl"
test -s "$work/moved/print/reprint_piece_03/plate_1.gcode"
python3 -c "import json,sys; j=json.load(open(sys.argv[1])); assert [p['name'] for p in j['parts']] == ['piece_03'], j['parts']" \
  "$work/moved/print/reprint_piece_03/print.json"
echo "reprint-ok"
bash "$root/tests/cli/expect_error.sh" "no piece piece_99 in this puzzle; its parts: piece_01, " "$sherd" reprint "$work/moved" 99
bash "$root/tests/cli/expect_error.sh" "piece_0[1-8] \(stl/piece_0[1-8].stl, .*\) does not fit the bed 40 × 40 × 40 mm" \
  "$sherd" print "$work/moved" --set "print.bed=[40,40,40]" --set print.slice=false
