#!/usr/bin/env bash
# stale_stl.sh SHERD CONFIG OUT: an STL older than its .scad (a hand edit not yet
# rendered, or a render that failed) fails verify, naming both files; after
# `sherd render` the same verify passes again.
set -u
sherd=$1 config=$2 out=$3
rm -rf "$out"
"$sherd" build "$config" -o "$out" --seed 1 -n 6 --set mesh.triangles=8000 >/dev/null 2>&1 \
  || { echo "the first build failed"; exit 1; }
sleep 1.1 && echo "// edited by hand" >> "$out/scad/piece_03.scad"
log=$("$sherd" verify "$config" -o "$out" --seed 1 -n 6 --set mesh.triangles=8000 2>&1); code=$?
[ "$code" -ne 0 ] || { echo "verify passed with an STL older than its .scad: $log"; exit 1; }
printf '%s\n' "$log" | grep -q "piece_03.stl is older than piece_03.scad: run \`sherd render\`" \
  || { echo "verify does not name the stale STL: $log"; exit 1; }
"$sherd" render "$config" -o "$out" --seed 1 -n 6 --set mesh.triangles=8000 >/dev/null 2>&1 || { echo "render failed"; exit 1; }
"$sherd" verify "$config" -o "$out" --seed 1 -n 6 --set mesh.triangles=8000 >/dev/null 2>&1 \
  || { echo "verify fails after the render"; exit 1; }
# An STL that is no part of the plan (an earlier plan's piece) fails verify too, by name,
# until `sherd render` removes it.
cp "$out/stl/piece_03.stl" "$out/stl/piece_07.stl"
log2=$("$sherd" verify "$config" -o "$out" --seed 1 -n 6 --set mesh.triangles=8000 2>&1) \
  && { echo "verify passed with an STL of no planned piece: $log2"; exit 1; }
printf '%s\n' "$log2" | grep -q "stl/piece_07.stl is no part of this plan" \
  || { echo "verify does not name the unplanned STL: $log2"; exit 1; }
"$sherd" render "$config" -o "$out" --seed 1 -n 6 --set mesh.triangles=8000 >/dev/null 2>&1 || { echo "render failed"; exit 1; }
[ ! -e "$out/stl/piece_07.stl" ] || { echo "render left the unplanned STL"; exit 1; }
"$sherd" verify "$config" -o "$out" --seed 1 -n 6 --set mesh.triangles=8000 >/dev/null 2>&1 \
  || { echo "verify fails after the render removed the unplanned STL"; exit 1; }
echo "ok: $(printf '%s\n' "$log" | grep -m1 'older than'); $(printf '%s\n' "$log2" | grep -m1 'no part of')"
