#!/usr/bin/env bash
# A scarecrow of 4 separate closed parts (a pole, a crossbar off to one side, a head, a hat;
# stick_figure.py): small and slim, its box centre beside the pole, outside the body. At 300 mm
# its pieces are too narrow for 50.8 mm even at 3; grown for the size rule, every pattern wide
# enough has a piece longer than the default print.bed. `sherd build` with the defaults must end
# (it used to prepare again, grown, and check every pattern exactly: minutes on end) at the first
# height, in one line naming print.bed and the fix, with a bounded number of exact checks, and
# without preparing again.
#   stick_scarecrow.sh SHERD WORKDIR SHERD_ROOT
set -euo pipefail
sherd=$1 work=$2 root=$3
rm -rf "$work"; mkdir -p "$work"
python3 "$root/tests/cli/stick_figure.py" scarecrow "$work/scarecrow.obj"
cat > "$work/puzzle.json" <<JSON
{ "name": "scarecrow", "input": "$work/scarecrow.obj", "output": "$work/out", "mesh": { "up": "z" },
  "viewer": { "enabled": false } }
JSON
status=0
SHERD_ROOT="$root" "$sherd" build "$work/puzzle.json" > "$work/build.log" 2> "$work/stderr.txt" || status=$?
cat "$work/build.log" "$work/stderr.txt" > "$work/all.log"
grep -E '^prepare: at|^search: at|sherd: error' "$work/all.log" | cut -c1-300 || true
[ "$status" != 0 ] || { echo "the build passed with pieces larger than the bed"; exit 1; }
[ "$(grep -c 'sherd: error:' "$work/stderr.txt")" = 1 ] || { echo "expected one error line"; exit 1; }
line=$(grep 'sherd: error:' "$work/stderr.txt" | sed 's/ (whole message: [^)]*)$//')
[ "${#line}" -le 300 ] || { echo "the error line has ${#line} characters: $line"; exit 1; }
# Either verdict before growing: a sample of patterns (before prepare, or on the shell after it) or
# the search with the bed and the size rule scaled (exact checks).
re='at 300 mm tall the shape is too small for 50.8 mm pieces, and at ([0-9]+) mm, where [0-9]+ pieces would be, each has a piece too large for the 250 x 210 x 210 mm print.bed \(at best [0-9]+ x [0-9]+ x [0-9]+ mm\): set print.bed to your printer'
sample='no height fits both: at ([0-9]+) mm, where 3 pieces would be 50.8 mm across, the best pattern has a piece of about [0-9]+ x [0-9]+ x [0-9]+ mm lying its best way, larger than the 250 x 210 x 210 mm print.bed; set print.bed to your printer'
[[ "$line" =~ $re || "$line" =~ $sample ]] || { echo "the error does not say the grown pieces outgrow the bed: $line"; exit 1; }
[ "${BASH_REMATCH[1]}" -gt 300 ] || { echo "no taller height named: $line"; exit 1; }
! grep -q 'growing to' "$work/all.log" || { echo "the build prepared again at a height its pieces outgrow"; exit 1; }
[ "$(grep -c '^prepare: shell ' "$work/all.log")" = 1 ] || { echo "more than one prepare"; exit 1; }
# The exact checks the log reports (each search's "N checked exactly") add up to a few dozen.
checks=$(grep -oE '[0-9]+ checked exactly' "$work/all.log" | awk '{s += $1} END {print s + 0}')
[ "$checks" -le 60 ] || { echo "$checks exact checks"; exit 1; }
echo "one prepare, $checks exact checks: $line"
echo stick-scarecrow-ok
