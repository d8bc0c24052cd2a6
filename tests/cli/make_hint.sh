#!/usr/bin/env bash
# make_hint.sh SHERD GOOD WORK: the hint a build prints, "render without sherd:
# make -C OUT -j2 ...", works as printed, pasted into a shell with no sherd on
# PATH, for a folder whose name holds a space, a quote and a ';' (it renders the
# parts again), and runs nothing else.
set -u
sherd=$1 good=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
out="$work/it's a puzzle; touch injected"
cp -a "$good" "$out"
"$sherd" scad "$out" > "$work/scad.log" 2>&1 || { echo "sherd scad failed"; tail -3 "$work/scad.log"; exit 1; }
hint=$(sed -n 's/.*(render without sherd: \(.*\))$/\1/p' "$work/scad.log")
[ -n "$hint" ] || { echo "no make hint printed"; cat "$work/scad.log"; exit 1; }
rm "$out"/stl/piece_0[12].stl
(cd "$work" && env -i PATH=/usr/local/bin:/usr/bin:/bin HOME="$HOME" bash -c "$hint" > "$work/make.log" 2>&1) \
  || { echo "the hint failed as printed: $hint"; tail -5 "$work/make.log"; exit 1; }
[ ! -e "$work/injected" ] || { echo "the hint ran a command of the folder's name: $hint"; exit 1; }
[ -s "$out/stl/piece_01.stl" ] && [ -s "$out/stl/piece_02.stl" ] || { echo "make did not render the pieces: $hint"; exit 1; }
echo "ok: $hint"
