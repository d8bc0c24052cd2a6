#!/usr/bin/env bash
# A bowl twice as wide as tall, as a scan sees it (its outer wall, open at the mouth), with the
# defaults: at 300 mm it would be 640 mm wide and its pieces larger than the default print.bed.
# mesh.height "auto" says so before the shell is built, prepares once at a lower height, and
# gives a puzzle that verify passes (every printed part fits the bed) and the independent
# checker too. A slim rod whose pieces are too narrow at 300 mm, and too long for the bed once
# grown until they are wide enough, stops in one line naming both, without preparing again.
#   wide_bowl.sh SHERD WORKDIR SHERD_ROOT
set -euo pipefail
sherd=$1 work=$2 root=$3
rm -rf "$work"; mkdir -p "$work"

cat > "$work/bowl.json" <<'JSON'
{ "name": "bowl", "wall_thickness": 3,
  "profile": [[40, 0], [60, 6], [90, 25], [120, 55], [142, 90], [155, 125], [160, 150]] }
JSON
cat > "$work/puzzle.json" <<JSON
{ "name": "bowl", "input": "$work/bowl.json", "output": "$work/out", "viewer": { "enabled": false },
  "mesh": { "surface": "outer", "triangles": 20000 } }
JSON
status=0
SHERD_ROOT="$root" "$sherd" build "$work/puzzle.json" > "$work/build.log" 2>&1 || status=$?
grep -E '^prepare: mesh.height|^prepare: at |verify: |error' "$work/build.log" | cut -c1-300 || true
[ "$status" = 0 ] || { echo "the bowl did not build (exit $status)"; exit 1; }
re='^prepare: mesh.height "auto": ([0-9]+) mm, not 300: there the best pattern of [0-9]+ pieces has a piece of about [0-9]+ x [0-9]+ x [0-9]+ mm lying its best way, larger than the 250 x 210 x 210 mm print.bed'
line=$(grep -E '^prepare: mesh.height "auto"' "$work/build.log" | head -1)
[[ "$line" =~ $re ]] || { echo "no line says the height was lowered for the bed: $line"; exit 1; }
height=${BASH_REMATCH[1]}
[ "$(grep -c 'prepare: .* written to' "$work/build.log")" = 1 ] || { echo "prepared more than once"; exit 1; }
grep -q '^verify: PASS' "$work/build.log" || { echo "verify did not pass"; exit 1; }
python3 "$root/scripts/scan-corpus/check_stls.py" "$work/out" --quiet || { echo "the independent checker failed"; exit 1; }
python3 - "$work/out" "$height" <<'PY' || { echo "the height built is not recorded"; exit 1; }
import json, sys
out, height = sys.argv[1], float(sys.argv[2])
assert json.load(open(f"{out}/puzzle.json"))["mesh"]["height"] == height
report = json.load(open(f"{out}/mesh/report.json"))
assert report["height_mm"] == height and abs(report["size_mm"][2] - height) < 0.5, report["size_mm"]
PY
echo "bowl: lowered to $height mm before the search, verify PASS, checker PASS"

# A rod 34 mm across: grown for the size rule to about 580 mm, a piece of 3 is about 300 mm long.
python3 "$root/tests/cli/revolved_stl.py" "$work/rod.stl" "17 * min(1, z / 17, (300 - z) / 17) ** 0.5" 120 48
cat > "$work/rod.json" <<JSON
{ "name": "rod", "input": "$work/rod.stl", "output": "$work/rod", "viewer": { "enabled": false } }
JSON
status=0
SHERD_ROOT="$root" "$sherd" build "$work/rod.json" > "$work/rod.log" 2> "$work/rod.err" || status=$?
[ "$status" != 0 ] || { echo "the rod built on a bed its grown pieces outgrow"; exit 1; }
[ "$(grep -c 'sherd: error:' "$work/rod.err")" = 1 ] || { echo "expected one error line"; exit 1; }
line=$(grep 'sherd: error:' "$work/rod.err" | sed 's/ (whole message: [^)]*)$//')
[ "${#line}" -le 300 ] || { echo "the error line has ${#line} characters: $line"; exit 1; }
re='no height fits both: at ([0-9]+) mm, where 3 pieces would be 50.8 mm across, the best pattern has a piece of about [0-9]+ x [0-9]+ x [0-9]+ mm lying its best way, larger than the 250 x 210 x 210 mm print.bed'
[[ "$line" =~ $re ]] || { echo "the error does not say no height fits both: $line"; exit 1; }
[ "${BASH_REMATCH[1]}" -gt 300 ] || { echo "no growth named: $line"; exit 1; }
! grep -q 'growing to' "$work/rod.err" || { echo "the rod was prepared again to grow"; exit 1; }
echo "rod: $line"
echo wide-bowl-ok
