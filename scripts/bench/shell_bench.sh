#!/bin/sh
# Shell and core of the 1.3 M-triangle urn outer wall: wall time and peak memory.
# Bar (issue 4): under 60 s and 4 GiB on a 2-core machine. Prints figures; not a test.
# Usage: scripts/bench/shell_bench.sh [build-dir] [triangles] [voxel]
set -eu
build=${1:-build}
triangles=${2:-1300000}
voxel=${3:-0}
bench="$build/scripts/bench/sherd_shell_bench"
[ -x "$bench" ] || { echo "shell_bench: build the target sherd_shell_bench in $build first" >&2; exit 1; }
log=$(mktemp)
/usr/bin/time -v "$bench" "$triangles" "$voxel" 2>"$log"
awk -F': ' '/Elapsed \(wall clock\)/ {print "wall time: " $2} /Maximum resident set size/ {printf "peak memory: %.2f GiB\n", $2 / 1048576}' "$log"
rm -f "$log"
