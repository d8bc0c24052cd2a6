#!/usr/bin/env bash
# Slim figures 60 mm across and 300 mm tall (statuettes of revolution: a base, legs, a torso, a
# neck and a head): even at 3 pieces, the fewest the search falls back to, every pattern has a
# piece narrower than 50.8 mm at 300 mm. With the defaults (mesh.height "auto") `sherd build`
# says so in one log line, prepares again at the height that works (with O kept at the interior
# point when it had to leave the box centre: the statuette's lies in its legs) and gives a
# puzzle whose STLs pass the independent checker; puzzle.json and mesh/report.json record that
# height. With the height fixed (--height 300) the build fails fast instead, in one line from a
# sample of 3 pieces (no search of the counts between), naming the same height as the fix.
# A print bed of 400 mm: grown, a slim figure's pieces are longer than the default bed (see
# bed_gate.sh); this test is about the height.
#   slim_figure.sh SHERD WORKDIR SHERD_ROOT
set -euo pipefail
sherd=$1 work=$2 root=$3
rm -rf "$work"; mkdir -p "$work"

# figure NAME PROFILE MOVED: MOVED is 1 when O must leave the box centre at 300 mm.
figure() {
  local name=$1 profile=$2 moved=$3 dir="$work/$1"
  mkdir -p "$dir"
  python3 "$root/tests/cli/revolved_stl.py" "$dir/figure.stl" "$profile" 150 64
  cat > "$dir/puzzle.json" <<JSON
{ "name": "$name", "input": "$dir/figure.stl", "output": "$dir/out", "viewer": { "enabled": false },
  "print": { "bed": [400, 400, 400] } }
JSON
  # The defaults: the build grows the height itself.
  local status=0
  SHERD_ROOT="$root" "$sherd" build "$dir/puzzle.json" > "$dir/build.log" 2>&1 || status=$?
  grep -v '^\[' "$dir/build.log" | grep -E '^prepare: (at|centre)|^search: 3 pieces|verify: PASS|error' | cut -c1-300 || true
  [ "$status" = 0 ] || { echo "$name: sherd build exited $status"; exit 1; }
  local re='^prepare: at 300 mm the shape is too small for 50.8 mm pieces; growing to ([0-9]+) mm \(mesh.height "auto", at most 600\)( with O at the interior point farthest from the surface)?$'
  local grew
  grew=$(grep -E '^prepare: at [0-9]+ mm ' "$dir/build.log" | head -1)
  [[ "$grew" =~ $re ]] || { echo "$name: no line says the build grew the height"; exit 1; }
  local height=${BASH_REMATCH[1]} interior=${BASH_REMATCH[2]}
  [ "$height" -gt 300 ] && [ "$height" -le 600 ] || { echo "$name: grew to $height mm"; exit 1; }
  if [ "$moved" = 1 ]; then
    [ -n "$interior" ] || { echo "$name: O moved at 300 mm, but not at $height mm"; exit 1; }
  else
    [ -z "$interior" ] || { echo "$name: O is the box centre, but the growth moves it"; exit 1; }
  fi
  grep -q "verify: PASS" "$dir/build.log" || { echo "$name: verify did not pass"; exit 1; }
  python3 "$root/scripts/scan-corpus/check_stls.py" "$dir/out" --quiet || { echo "$name: the independent checker failed"; exit 1; }
  python3 - "$dir/out" "$height" <<'PY' || { echo "$name: the height built is not recorded"; exit 1; }
import json, sys
out, height = sys.argv[1], float(sys.argv[2])
config = json.load(open(f"{out}/puzzle.json"))
report = json.load(open(f"{out}/mesh/report.json"))
assert config["mesh"]["height"] == height, config["mesh"]["height"]
assert report["height_mm"] == height, report["height_mm"]
assert abs(report["size_mm"][2] - height) < 0.5, report["size_mm"]
assert "growing to" in report["shape_note"], report["shape_note"]
PY
  echo "$name: grew to $height mm${interior:+ (O at the interior point)}, verify PASS, checker PASS"

  # A fixed height is kept: one line, right after the sample of 3 pieces, naming the same fix.
  status=0
  SHERD_ROOT="$root" "$sherd" build "$dir/puzzle.json" -o "$dir/fixed" --height 300 > "$dir/fixed.log" 2> "$dir/stderr.txt" || status=$?
  [ "$status" != 0 ] || { echo "$name: --height 300 passed"; exit 1; }
  [ "$(grep -c 'sherd: error:' "$dir/stderr.txt")" = 1 ] || { echo "$name: expected one error line"; exit 1; }
  local line
  line=$(grep 'sherd: error:' "$dir/stderr.txt" | sed 's/ (whole message: [^)]*)$//')
  [ "${#line}" -le 300 ] || { echo "$name: the error line has ${#line} characters, more than 300"; exit 1; }
  re='search: no count of pieces passes: at 300 mm tall the shape is too small: even at 3 pieces the widest narrowest piece is ([0-9.]+) mm \(need 50.8\); try (--height ([0-9]+)( --centre interior)?) \('
  [[ "$line" =~ $re ]] || { echo "$name: the error does not say the figure is too small at 300 mm: $line"; exit 1; }
  local narrowest=${BASH_REMATCH[1]} fix=${BASH_REMATCH[2]} named=${BASH_REMATCH[3]}
  python3 -c "import sys; sys.exit(not 0 < $narrowest < 50.8)" || { echo "$name: $narrowest mm is no reason"; exit 1; }
  [ "$named" = "$height" ] || { echo "$name: --height 300 names $named mm, the build grew to $height"; exit 1; }
  if [ "$moved" = 1 ]; then
    [[ "$fix" == *"--centre interior" ]] || { echo "$name: O moved, but the fix does not keep it there"; exit 1; }
  else
    [[ "$fix" != *"--centre"* ]] || { echo "$name: O is the box centre, but the fix moves it"; exit 1; }
  fi
  grep -q '^search: 3 pieces: the widest narrowest piece of [0-9]* candidates' "$dir/stderr.txt" ||
    { echo "$name: no sample of 3 pieces in the log"; exit 1; }
  ! grep -qE '^search: [0-9]+ pieces: [0-9]+ of [0-9]+ candidates pass the estimate' "$dir/stderr.txt" ||
    { echo "$name: the counts between were searched before the verdict"; exit 1; }
  ! grep -q '^prepare: at ' "$dir/stderr.txt" || { echo "$name: a fixed height grew"; exit 1; }
  echo "$name: --height 300 fails in one line naming $fix"
}

# A torso around the box centre: O stays there.
figure torso "max(28 if z < 15 else 0, 12 if 10 <= z <= 115 else 0, 24 * sqrt(max(0, 1 - ((z - 160) / 55) ** 2)), 8 if 205 <= z <= 250 else 0, sqrt(max(0, 18 ** 2 - (z - 262) ** 2)))" 0
# Long legs (28 mm across) around the box centre: O moves up into the torso.
figure legs "max(30 if z < 20 else 0, 14 if 10 <= z <= 180 else 0, sqrt(max(0, 26 ** 2 - (z - 195) ** 2)) * 0.95, 8 if 210 <= z <= 265 else 0, sqrt(max(0, 20 ** 2 - (z - 278) ** 2)))" 1
echo slim-figure-ok
