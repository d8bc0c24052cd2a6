#!/usr/bin/env bash
# A slim statuette (the torso of slim_figure.sh, 60 mm across, 300 mm tall) and a print bed too
# small for its pieces. With mesh.height "auto" the size rule needs it taller, where a sample of
# patterns has every piece wide enough larger than the bed: `sherd build` stops before it
# prepares again (before it prepares at all), in one line naming the height, the piece and the
# fixes. With the height fixed and a bed smaller still, the search stops at once the same way.
#   bed_gate.sh SHERD WORKDIR SHERD_ROOT
set -euo pipefail
sherd=$1 work=$2 root=$3
rm -rf "$work"; mkdir -p "$work"
python3 "$root/tests/cli/revolved_stl.py" "$work/figure.stl" \
  "max(28 if z < 15 else 0, 12 if 10 <= z <= 115 else 0, 24 * sqrt(max(0, 1 - ((z - 160) / 55) ** 2)), 8 if 205 <= z <= 250 else 0, sqrt(max(0, 18 ** 2 - (z - 262) ** 2)))" 150 64

# one_line LOG: the one error line, at most 300 characters.
one_line() {
  [ "$(grep -c 'sherd: error:' "$1")" = 1 ] || { echo "expected one error line in $1"; exit 1; }
  local line
  line=$(grep 'sherd: error:' "$1" | sed 's/ (whole message: [^)]*)$//')
  [ "${#line}" -le 300 ] || { echo "the error line has ${#line} characters: $line"; exit 1; }
  echo "$line"
}

# Its run at 300 mm is about 124 mm, at the 400 mm the size rule names about 165 mm: a bed whose
# diagonal (less the margins) is 145 mm takes the first and not the second.
cat > "$work/grow.json" <<JSON
{ "name": "torso", "input": "$work/figure.stl", "output": "$work/grow", "viewer": { "enabled": false },
  "print": { "bed": [90, 90, 90] } }
JSON
status=0
SHERD_ROOT="$root" "$sherd" build "$work/grow.json" > "$work/grow.log" 2>&1 || status=$?
[ "$status" != 0 ] || { echo "the build passed with pieces larger than the bed"; exit 1; }
line=$(one_line "$work/grow.log")
re='no height fits both: at ([0-9]+) mm, where 3 pieces would be 50.8 mm across, the best pattern has a piece of about ([0-9]+) x ([0-9]+) x ([0-9]+) mm lying its best way, larger than the 90 x 90 x 90 mm print.bed; set print.bed to your printer'
[[ "$line" =~ $re ]] || { echo "the error does not say the pieces outgrow the bed: $line"; exit 1; }
height=${BASH_REMATCH[1]} long=${BASH_REMATCH[4]}
[ "$height" -gt 300 ] && [ "$long" -gt 90 ] || { echo "no reason: $line"; exit 1; }
! grep -q 'growing to' "$work/grow.log" || { echo "the build grew past the bed"; exit 1; }
echo "auto height: stops before growing to $height mm (a piece $long mm long on a 90 mm bed)"

# At a fixed 300 mm on a bed whose diagonal is 110 mm: the search stops before it searches.
status=0
SHERD_ROOT="$root" "$sherd" build "$work/grow.json" -o "$work/fixed" --height 300 \
  --set 'print.bed=[70, 70, 70]' > "$work/fixed.log" 2>&1 || status=$?
[ "$status" != 0 ] || { echo "--height 300 passed on a 70 mm bed"; exit 1; }
line=$(one_line "$work/fixed.log")
re='at 300 mm tall the shell runs ([0-9]+) mm straight out from O, one piece whatever the pattern, longer than the 70 x 70 x 70 mm print.bed takes corner to corner'
[[ "$line" =~ $re ]] || { echo "the error does not say the pieces outgrow the bed: $line"; exit 1; }
! grep -q 'candidates of' "$work/fixed.log" || { echo "the search ran before the verdict"; exit 1; }
echo "fixed height: $line"
echo bed-gate-ok
