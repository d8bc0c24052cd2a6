#!/usr/bin/env bash
# A rod 50 mm across and 300 mm tall: even at 3 pieces (the fewest the search falls back to)
# every pattern has a piece narrower than 50.8 mm, which a sample of them says at once.
# `sherd build` with the height fixed at 300 mm (mesh.height "auto" would grow it: see
# slim_figure.sh) fails with one line that names the real cause (too small at this height, not
# a piece locked onto the core) and a larger mesh.height; at that height the search finds a
# pattern that passes its gates (the fix works).
#   thin_rod.sh SHERD WORKDIR SHERD_ROOT
set -euo pipefail
sherd=$1 work=$2 root=$3
rm -rf "$work"; mkdir -p "$work"
# A surface of revolution about z: radius 25 mm, ends rounded (half balls), 300 mm tall.
python3 "$root/tests/cli/revolved_stl.py" "$work/rod.stl" \
  "sqrt(max(0, 25 ** 2 - (25 - min(z, 300 - z)) ** 2)) if min(z, 300 - z) < 25 else 25" 120 48
cat > "$work/puzzle.json" <<JSON
{ "name": "rod", "input": "$work/rod.stl", "output": "$work/out", "mesh": { "height": 300 } }
JSON
status=0
SHERD_ROOT="$root" "$sherd" build "$work/puzzle.json" > "$work/build.log" 2> "$work/stderr.txt" || status=$?
cat "$work/stderr.txt"
[ "$status" != 0 ] || { echo "expected a non-zero exit"; exit 1; }
[ "$(grep -c 'sherd: error:' "$work/stderr.txt")" = 1 ] || { echo "expected one error line"; exit 1; }
# At most 300 characters besides the path of the whole message in logs/.
line=$(grep 'sherd: error:' "$work/stderr.txt" | sed 's/ (whole message: [^)]*)$//')
[ "${#line}" -le 300 ] || { echo "the error line has ${#line} characters, more than 300"; exit 1; }
re='no count of pieces passes: at 300 mm tall the shape is too small: even at ([0-9]+) pieces the widest narrowest piece is ([0-9.]+) mm \(need 50.8\); try --height ([0-9]+) \('
[[ "$line" =~ $re ]] || { echo "the error does not say the rod is too small at 300 mm"; exit 1; }
pieces=${BASH_REMATCH[1]} narrowest=${BASH_REMATCH[2]} height=${BASH_REMATCH[3]}
[ "$pieces" = 3 ] && python3 -c "import sys; sys.exit(not $narrowest < 50.8)" || { echo "at $pieces pieces $narrowest mm is no reason"; exit 1; }
[ "$height" -gt 300 ] && [ "$height" -le 3000 ] || { echo "--height $height is no fix"; exit 1; }
! grep -q "cannot be pulled off" <<< "$line" || { echo "the error names a lock"; exit 1; }
# The fix works: at that height the search finds a pattern that passes (exit 0).
SHERD_ROOT="$root" "$sherd" prepare "$work/puzzle.json" -o "$work/taller" --height "$height" > "$work/taller.log" 2>&1 ||
  { echo "prepare at --height $height failed"; tail -3 "$work/taller.log"; exit 1; }
SHERD_ROOT="$root" "$sherd" search "$work/puzzle.json" -o "$work/taller" --height "$height" >> "$work/taller.log" 2>&1 ||
  { echo "the search at --height $height found nothing"; tail -3 "$work/taller.log"; exit 1; }
grep -q "search: chosen seed" "$work/taller.log" || { echo "no pattern chosen at --height $height"; exit 1; }
echo thin-rod-ok
