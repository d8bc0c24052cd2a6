#!/bin/sh
# A stand-in for openscad, for the driver's tests: fake-engine.sh [flags] -o OUT IN.scad
# What it does is chosen by a line "// fake: MODE" in IN.scad:
#   ok (default)  write a tiny valid ASCII STL        slow   sleep ${FAKE_SLOW_S:-30}, then ok
#   crash         print an ERROR line, exit 1         segv   kill itself with SIGSEGV
#   hang          sleep forever (in a child process)  empty  exit 0 without writing anything
#   half          write half an STL, then SIGKILL itself
#   stall         write half an STL, then sleep ${FAKE_SLOW_S:-30} (to be interrupted)
# --version prints FAKE_VERSION; --help mentions Manifold only if FAKE_MANIFOLD=1.
# If FAKE_ARGS_LOG is set, each render appends "start ARGS" and, if it succeeds, "end IN" to it.
out=""
in=""
args="$*"
while [ $# -gt 0 ]; do
  case "$1" in
    -o) out="$2"; shift 2 ;;
    --version|-v) echo "OpenSCAD version ${FAKE_VERSION:-2021.01}" >&2; exit 0 ;;
    --help|-h)
      echo "Usage: openscad [options] file.scad" >&2
      [ "${FAKE_MANIFOLD:-0}" = 1 ] && echo "  --backend arg   3D rendering backend: 'CGAL' or 'Manifold'" >&2
      exit 0 ;;
    -*) shift ;;
    *) in="$1"; shift ;;
  esac
done
if [ -z "$in" ] || [ ! -f "$in" ]; then echo "ERROR: Can't open input file '$in'!" >&2; exit 1; fi
mode=$(sed -n 's|^// fake: *\([a-z]*\).*|\1|p' "$in" | head -n 1)
echo "fake openscad: rendering $in ($mode)" >&2
[ -n "$FAKE_ARGS_LOG" ] && echo "start $args" >> "$FAKE_ARGS_LOG"

stl() {
  echo "solid fake"
  for f in "0 0 0  0 1 0  1 0 0" "0 0 0  1 0 0  0 0 1" "0 0 0  0 0 1  0 1 0" "1 0 0  0 1 0  0 0 1"; do
    set -- $f
    printf ' facet normal 0 0 0\n  outer loop\n   vertex %s %s %s\n   vertex %s %s %s\n   vertex %s %s %s\n  endloop\n endfacet\n' "$@"
  done
  echo "endsolid fake"
}

case "$mode" in
  slow) sleep "${FAKE_SLOW_S:-30}"; stl > "$out" ;;
  full) echo "Error: ENOSPC: no space left on device, write" >&2; echo "Status: NoError" >&2; exit 1 ;;
  crash) echo "ERROR: Parser error in file \"$in\", line 2: syntax error" >&2; exit 1 ;;
  segv) kill -SEGV $$ ;;
  hang) sleep 1000; exit 0 ;;
  empty) echo "WARNING: Current top level object is empty." >&2; exit 0 ;;
  half) stl | head -c 200 > "$out"; kill -KILL $$ ;;
  stall) stl | head -c 200 > "$out"; sleep "${FAKE_SLOW_S:-30}"; exit 1 ;;
  *) stl > "$out" ;;
esac
[ -n "$FAKE_ARGS_LOG" ] && echo "end $in" >> "$FAKE_ARGS_LOG"
exit 0
