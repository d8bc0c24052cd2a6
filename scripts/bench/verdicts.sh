#!/usr/bin/env bash
# How fast `sherd build` says what it gives, on the dev cases of the fast verdicts (not a test):
# slim figures too large for the bed once grown, figures of several parts, a thin-walled bowl.
# One build at a time, niced; each line: the case, the exit code, the wall time, the seconds
# after the read, the exact checks and prepares the log reports, and the last line (the verdict).
#   scripts/bench/verdicts.sh [CASE...]   (SHERD=path, BENCH_DIR=dir; default: every case)
# Cases: faerie human dwarf sydney spider man scarecrow stickman bowl (assimp-testmodels, libcgal-demo).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
sherd=${SHERD:-$root/build/src/app/sherd}
work=${BENCH_DIR:-/tmp/sherd-verdicts}
cases=("$@"); [ ${#cases[@]} -gt 0 ] || cases=(faerie human dwarf sydney spider man scarecrow stickman bowl)
mkdir -p "$work"
models=/usr/share/assimp/models

input() {  # CASE -> "file up"
  case $1 in
    faerie) echo "$models/MD2/faerie.md2 y" ;;
    human) echo "$models/BLEND/HUMAN.blend z" ;;
    dwarf) echo "$models/COB/dwarf.cob z" ;;
    sydney) echo "$models/MD2/sydney.md2 y" ;;
    spider) echo "$models/OBJ/spider.obj y" ;;
    man)
      [ -f "$work/man.off" ] || tar xzf /usr/share/doc/libcgal-dev/data.tar.gz -O \
        data/meshes/man.off > "$work/man.off"
      echo "$work/man.off z" ;;
    scarecrow)
      python3 "$root/tests/cli/stick_figure.py" scarecrow "$work/scarecrow.obj"
      echo "$work/scarecrow.obj z" ;;
    stickman)
      python3 "$root/tests/cli/stick_figure.py" stickman "$work/stickman.obj"
      echo "$work/stickman.obj z" ;;
    bowl)
      cat > "$work/bowl.json" <<'JSON'
{ "name": "bowl", "wall_thickness": 3,
  "profile": [[40, 0], [60, 6], [90, 25], [120, 55], [142, 90], [155, 125], [160, 150]] }
JSON
      echo "$work/bowl.json z" ;;
    *) echo "verdicts.sh: unknown case $1" >&2; exit 2 ;;
  esac
}

printf '%-10s %4s %8s %10s %7s %8s  %s\n' case exit wall_s after_read checks prepares verdict
for name in "${cases[@]}"; do
  read -r file up < <(input "$name")
  dir=$work/$name
  rm -rf "$dir"; mkdir -p "$dir"
  extra=""
  [ "$name" = bowl ] && extra=', "surface": "outer", "triangles": 20000'
  cat > "$dir/puzzle.json" <<JSON
{ "name": "$name", "input": "$file", "output": "$dir/out", "viewer": { "enabled": false },
  "mesh": { "up": "$up"$extra } }
JSON
  # Each line of the log with the seconds since the start.
  set +e
  SHERD_ROOT="$root" nice "$sherd" build "$dir/puzzle.json" 2>&1 | python3 -u -c '
import sys, time
t0 = time.monotonic()
for line in sys.stdin:
    sys.stdout.write("%8.2f %s" % (time.monotonic() - t0, line))' > "$dir/build.log"
  code=${PIPESTATUS[0]}
  set -e
  wall=$(tail -1 "$dir/build.log" | awk '{print $1}')
  read_at=$( (grep -m1 ' prepare: read ' "$dir/build.log" || true) | awk '{print $1}')
  after=$(echo "$wall - ${read_at:-0}" | bc)
  checks=$( (grep -oE '[0-9]+ checked exactly' "$dir/build.log" || true) | awk '{s += $1} END {print s + 0}')
  prepares=$(grep -c ' prepare: shell ' "$dir/build.log" || true)
  verdict=$( (grep -E 'sherd: error:|^ *[0-9.]+ verify: (PASS|FAIL)' "$dir/build.log" || true) | tail -1 |
    cut -c10- | cut -c1-160)
  printf '%-10s %4s %8s %10s %7s %8s  %s\n' "$name" "$code" "$wall" "$after" "$checks" \
    "$prepares" "$verdict"
done
