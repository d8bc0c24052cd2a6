#!/usr/bin/env bash
# A figure whose bounding-box centre lies inside it but close to its surface: a body 160 mm
# across with a thin neck and a head on top; the box centre lies 14 mm from the top of the
# body, beside the neck, so a 10 mm shell leaves a core around it too thin for any magnet (as
# the armadillo's box centre, 11 mm under its belly). With the defaults, `sherd build` moves O
# to the interior point farthest from the surface, says why, and gives a puzzle whose STLs pass
# the independent checker (one component each, >= 50.8 mm across, a magnet in every non-base
# piece).
#   thin_core_centre.sh SHERD WORKDIR SHERD_ROOT
set -euo pipefail
sherd=$1 work=$2 root=$3
rm -rf "$work"; mkdir -p "$work"
# A surface of revolution about z, 300 mm tall: r(z) the largest of a body (a ball of radius
# 80 at z = 80), a neck (radius 10) and a head (a ball of radius 35 at z = 265).
python3 "$root/tests/cli/revolved_stl.py" "$work/figure.stl" \
  "max(sqrt(max(0, 80 ** 2 - (z - 80) ** 2)), sqrt(max(0, 35 ** 2 - (z - 265) ** 2)), 10 if 150 <= z <= 250 else 0)" \
  150 64
cat > "$work/puzzle.json" <<JSON
{ "name": "figure", "input": "$work/figure.stl", "output": "$work/out" }
JSON
status=0
SHERD_ROOT="$root" "$sherd" build "$work/puzzle.json" > "$work/build.log" 2>&1 || status=$?
grep -v '^\[' "$work/build.log" | cut -c1-400
[ "$status" = 0 ] || { echo "sherd build exited $status"; exit 1; }
grep -q "centre O moved .*the box centre lies .* from the surface, so the core around it would be too thin for magnets" "$work/build.log" ||
  { echo "O was not moved for the core's sake"; exit 1; }
grep -q "verify: PASS" "$work/build.log" || { echo "verify did not pass"; exit 1; }
python3 "$root/scripts/scan-corpus/check_stls.py" "$work/out" --quiet || { echo "the independent checker failed"; exit 1; }
echo thin-core-centre-ok
