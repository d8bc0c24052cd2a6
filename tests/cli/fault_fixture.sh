#!/usr/bin/env bash
# fault_fixture.sh SHERD CONFIG OUT: the good output folder the fault tests start
# from (each works on a copy): a 6-piece closed urn with its core in the cavity, built with the engine
# sherd finds, verified.
set -u
sherd=$1 config=$2 out=$3
rm -rf "$out"
"$sherd" build "$config" -o "$out" --seed 1 -n 6 --set mesh.triangles=8000 --set viewer.enabled=false \
  --set mesh.surface=solid --set shell.mode=auto --set finish.guide_lines=false \
  > "$out.log" 2>&1 || { echo "the good build failed"; tail -n 20 "$out.log"; exit 1; }
grep -q "verify: PASS" "$out.log" && echo "ok: good build in $out"
