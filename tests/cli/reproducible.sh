#!/usr/bin/env bash
# reproducible.sh SHERD WORK: an open scan solidified (shell, core in pinned sections and
# tiers, guide-line grooves, magnets, base pieces) built twice with the same seed gives
# byte-identical STLs; its output folder, copied elsewhere without the files' times, re-renders
# every part with `make -B` byte-identical to what sherd rendered, keeping the chunks.
set -u
sherd=$1 work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$work"
for run in a b; do
  cat > "$work/$run.json" <<JSON
{ "name": "repro", "input": "$root/examples/saltdean-urn/profile.json", "output": "$work/$run",
  "mesh": { "triangles": 4000, "surface": "outer" }, "shell": { "voxel": 3 },
  "pattern": { "pieces": 8, "seed": 2 }, "viewer": { "enabled": false } }
JSON
  "$sherd" build "$work/$run.json" > "$work/$run.log" 2>&1 || { echo "build $run failed"; tail -n 20 "$work/$run.log"; exit 1; }
done
grep -q "grooves = \[\[" "$work/a/scad/core.scad" || { echo "the core has no guide-line grooves"; exit 1; }
ls "$work/a/mesh/chunks/"*.stl > /dev/null 2>&1 || { echo "no chunks: the test needs pieces that import them"; exit 1; }
# Every STL the two builds wrote, byte for byte.
differ=$(cd "$work/a" && for f in stl/*.stl mesh/*.stl mesh/chunks/*.stl; do cmp -s "$f" "$work/b/$f" || printf '%s ' "$f"; done)
[ -z "$differ" ] || { echo "two builds with the same seed wrote different STLs: $differ"; exit 1; }
echo "ok: two builds, $(ls "$work/a"/stl/*.stl | wc -l) STLs byte-identical"
# Copied elsewhere without the files' times, every part re-rendered by the folder's own Makefile.
mkdir -p "$work/moved" && cp -r "$work/a" "$work/moved/copy"; out=$work/moved/copy
PATH="$(dirname "$sherd"):$PATH" make -s -C "$out" -B -j2 > "$work/make.log" 2>&1 || { echo "make -B failed"; tail "$work/make.log"; exit 1; }
grep -q "a copy of the whole shell" "$work/make.log" && { echo "make replaced chunks cut from this very shell:"; cat "$work/make.log"; exit 1; }
rendered=$(grep -c '^render ' "$work/make.log")
differ=$(cd "$work/a" && for f in stl/*.stl mesh/shell.stl; do cmp -s "$f" "$out/$f" || printf '%s ' "$f"; done)
[ -z "$differ" ] || { echo "make -B rendered other bytes: $differ"; for f in $differ; do python3 "$root/tests/cli/same_stl.py" "$work/a/$f" "$out/$f"; done; exit 1; }
echo "ok: make -B in a copy rendered $rendered parts, all byte-identical to sherd's"
