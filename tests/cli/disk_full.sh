#!/usr/bin/env bash
# disk_full.sh SHERD GOOD WORK: `sherd render` into a real full file system (a small
# tmpfs; skipped, exit 77, where mounting is not permitted): one line saying which
# STL did not fit and what to do, no half-written STL left, the pieces that
# finished kept (the same solids as in the good output: tests/cli/same_stl.py).
set -u
sherd=$1 good=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
cleanup() { umount "$work" 2>/dev/null; }
trap cleanup EXIT
base=$(du -sb --exclude=stl --exclude=logs "$good" | cut -f1)
stls=$(cat "$good"/stl/*.stl | wc -c)
# Room for the inputs, a quarter of the STLs, and sherd's 1 MiB margin.
size=$(( (base + stls / 4 + 1536 * 1024) / 4096 * 4096 ))
mount -t tmpfs -o size=$size tmpfs "$work" 2>/dev/null || { echo "skipped: cannot mount a tmpfs here (not root?)"; exit 77; }
out="$work/out"
(cd "$good" && tar cf - --exclude=./stl --exclude=./logs .) | (mkdir -p "$out" && cd "$out" && tar xf -) \
  || { echo "the inputs do not fit the tmpfs ($size bytes)"; exit 1; }
log=$("$sherd" render "$out" -j 2 2>&1); code=$?
[ "$code" -ne 0 ] || { echo "render passed on a full disk"; printf '%s\n' "$log" | tail -3; exit 1; }
line=$(printf '%s\n' "$log" | grep -m1 "disk full while writing [a-z_0-9]*\.stl; free space on .* and run again") \
  || { echo "no disk-full message:"; printf '%s\n' "$log" | tail -5; exit 1; }
! printf '%s\n' "$log" | grep -q "Status: *NoError" || { echo "the engine's 'Status: NoError' reached the user"; exit 1; }
left=$(find "$out" -name '*.tmp*')
[ -z "$left" ] || { echo "half-written files left: $left"; exit 1; }
kept=0
for f in "$out"/stl/*.stl; do
  [ -e "$f" ] || continue
  python3 "$(dirname "$0")/same_stl.py" "$f" "$good/stl/$(basename "$f")" > /dev/null \
    || { echo "$(basename "$f") is not the finished piece"; exit 1; }
  kept=$((kept + 1))
done
[ "$kept" -gt 0 ] || { echo "no finished piece kept (tmpfs of $size bytes)"; exit 1; }
echo "ok: $kept parts kept; $line"
