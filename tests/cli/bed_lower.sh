#!/usr/bin/env bash
# The bundled urn's open outer wall with mesh.height "auto" on a print bed a little smaller than
# its largest piece at 300 mm: `sherd build` says so, lowers the height to one whose pieces fit,
# and gives a puzzle that verify passes with every part on the bed. With the height fixed at 300
# it stops with the bed's one line instead.
#   bed_lower.sh SHERD WORKDIR SHERD_ROOT
set -euo pipefail
sherd=$1 work=$2 root=$3
rm -rf "$work"; mkdir -p "$work"
urn="$root/examples/saltdean-urn/puzzle.json"
bed='print.bed=[150, 150, 150]'

status=0
SHERD_ROOT="$root" "$sherd" build "$urn" -o "$work/auto" --set mesh.height=auto --set pattern.seed=auto --set "$bed" \
  --set viewer.enabled=false > "$work/auto.log" 2>&1 || status=$?
[ "$status" = 0 ] || { echo "the lowered build failed (exit $status):"; tail -5 "$work/auto.log"; exit 1; }
grep -q 'its pieces are larger than print.bed; lowering it to [0-9]* mm' "$work/auto.log" \
  || { echo "the log does not say the height was lowered for the bed"; exit 1; }
height=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['mesh']['height'])" "$work/auto/puzzle.json")
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < 300 else 1)" "$height" \
  || { echo "puzzle.json records $height mm, not a lower height"; exit 1; }
grep -q '^verify: PASS' "$work/auto.log" || { echo "verify did not pass"; exit 1; }
echo "auto: lowered to $height mm, verify PASS"

status=0
SHERD_ROOT="$root" "$sherd" build "$urn" -o "$work/fixed" --set pattern.seed=auto --set "$bed" --set viewer.enabled=false \
  > "$work/fixed.log" 2>&1 || status=$?
[ "$status" != 0 ] || { echo "the urn at a fixed 300 mm passed on a bed its pieces outgrow"; exit 1; }
grep -q 'every pattern wide enough has a piece too large for the 150 x 150 x 150 mm print.bed' "$work/fixed.log" \
  || { echo "the fixed height does not end on the bed's line"; tail -3 "$work/fixed.log"; exit 1; }
! grep -q 'lowering it to' "$work/fixed.log" || { echo "a fixed height was lowered"; exit 1; }
echo "fixed: the bed's line"
echo bed-lower-ok
