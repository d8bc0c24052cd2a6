#!/usr/bin/env bash
# A slim figure 60 mm across and 300 mm tall (a statuette of revolution: a base, legs, a torso
# around the box centre, a neck and a head): even at 3 pieces, the fewest the search falls back to, every pattern has a
# piece narrower than 50.8 mm. `sherd build` with the defaults says so in one line, from a sample
# of 3 pieces right after the first count fails (no search of the counts between), and names a
# larger mesh.height; at that height the search finds a pattern that passes its gates.
#   slim_figure.sh SHERD WORKDIR SHERD_ROOT
set -euo pipefail
sherd=$1 work=$2 root=$3
rm -rf "$work"; mkdir -p "$work"
python3 "$root/tests/cli/revolved_stl.py" "$work/figure.stl" \
  "max(28 if z < 15 else 0, 12 if 10 <= z <= 115 else 0, 24 * sqrt(max(0, 1 - ((z - 160) / 55) ** 2)), 8 if 205 <= z <= 250 else 0, sqrt(max(0, 18 ** 2 - (z - 262) ** 2)))" \
  150 64
cat > "$work/puzzle.json" <<JSON
{ "name": "figure", "input": "$work/figure.stl", "output": "$work/out" }
JSON
status=0
SHERD_ROOT="$root" "$sherd" build "$work/puzzle.json" > "$work/build.log" 2> "$work/stderr.txt" || status=$?
cat "$work/stderr.txt"
[ "$status" != 0 ] || { echo "expected a non-zero exit"; exit 1; }
[ "$(grep -c 'sherd: error:' "$work/stderr.txt")" = 1 ] || { echo "expected one error line"; exit 1; }
line=$(grep 'sherd: error:' "$work/stderr.txt" | sed 's/ (whole message: [^)]*)$//')
[ "${#line}" -le 300 ] || { echo "the error line has ${#line} characters, more than 300"; exit 1; }
re='search: no count of pieces passes: at 300 mm tall the shape is too small: at 3 pieces \(the fewest the search uses\) the widest narrowest piece is ([0-9.]+) mm \(need 50.8\) and more pieces are narrower; try --height ([0-9]+)'
[[ "$line" =~ $re ]] || { echo "the error does not say the figure is too small at 300 mm"; exit 1; }
narrowest=${BASH_REMATCH[1]} height=${BASH_REMATCH[2]}
python3 -c "import sys; sys.exit(not 0 < $narrowest < 50.8)" || { echo "$narrowest mm is no reason"; exit 1; }
[ "$height" -gt 300 ] && [ "$height" -le 3000 ] || { echo "--height $height is no fix"; exit 1; }
# The verdict came from the sample of 3 pieces, without a search of the counts between.
grep -q '^search: 3 pieces: the widest narrowest piece of [0-9]* candidates' "$work/build.log" ||
  { echo "no sample of 3 pieces in the log"; exit 1; }
! grep -qE '^search: [0-9]+ pieces: [0-9]+ of [0-9]+ candidates pass the estimate' "$work/build.log" ||
  { echo "the counts between were searched before the verdict"; exit 1; }
# The fix works: at that height the search finds a pattern that passes its gates.
SHERD_ROOT="$root" "$sherd" prepare "$work/puzzle.json" -o "$work/taller" --height "$height" > "$work/taller.log" 2>&1 ||
  { echo "prepare at --height $height failed"; tail -3 "$work/taller.log"; exit 1; }
SHERD_ROOT="$root" "$sherd" search "$work/puzzle.json" -o "$work/taller" --height "$height" >> "$work/taller.log" 2>&1 ||
  { echo "the search at --height $height found nothing"; tail -3 "$work/taller.log"; exit 1; }
grep -q "search: chosen seed" "$work/taller.log" || { echo "no pattern chosen at --height $height"; exit 1; }
echo slim-figure-ok
