#!/usr/bin/env bash
# reprint_engine.sh SHERD GOOD WORK: `sherd reprint OUT 3` with an engine whose
# version is not the one manifest.json records says so, still reprints, and checks
# the volume against the manifest; an engine that makes another solid is refused
# by that check.
set -u
sherd=$1 good=$2 work=$3
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$(dirname "$work")"; cp -a "$good" "$work"
other="$work.openscad-2021.02"
real=$(command -v openscad) || { echo "no openscad on PATH"; exit 1; }
printf '#!/bin/sh\ncase "$1" in --version) echo "OpenSCAD version 2021.02" >&2; exit 0;; esac\nexec %s "$@"\n' "$real" > "$other"
chmod +x "$other"
log=$("$sherd" reprint "$work" 3 --set "render.openscad=\"$other\"" --set print.slice=false 2>&1) \
  || { echo "reprint with another engine version failed:"; printf '%s\n' "$log" | tail -5; exit 1; }
printf '%s\n' "$log" | grep -q "reprint: piece_03 was rendered by .*; this machine has openscad 2021.02 (CGAL)" \
  || { echo "reprint did not say the engine differs:"; printf '%s\n' "$log"; exit 1; }
printf '%s\n' "$log" | grep -q "reprint: piece_03 ready to print" || { echo "no reprint:"; printf '%s\n' "$log"; exit 1; }
cmp -s "$good/stl/piece_03.stl" "$work/stl/piece_03.stl" || { echo "the original STL was not kept"; exit 1; }
echo "ok: $(printf '%s\n' "$log" | grep -m1 'was rendered by')"
echo "ok: $(printf '%s\n' "$log" | grep -m1 -e 'byte-identical' -e 'differs from')"
# An engine that renders something else: the volume check refuses it.
log=$("$sherd" reprint "$work" 3 --set "render.openscad=\"$root/tests/fake-openscad/fake-engine.sh\"" --set print.slice=false 2>&1); code=$?
[ "$code" -ne 0 ] || { echo "a reprint of another solid passed"; printf '%s\n' "$log" | tail -3; exit 1; }
printf '%s\n' "$log" | grep -q "reprint: piece_03 came out with .* mm³, the manifest has .* mm³" \
  || { echo "the volume check did not say why:"; printf '%s\n' "$log" | tail -3; exit 1; }
cmp -s "$good/stl/piece_03.stl" "$work/stl/piece_03.stl" || { echo "the refused reprint replaced the STL"; exit 1; }
echo "ok: $(printf '%s\n' "$log" | grep -m1 'came out with' | cut -c1-120)"
