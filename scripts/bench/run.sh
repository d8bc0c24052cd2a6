#!/usr/bin/env bash
# Wall-time benchmark of whole puzzles (not a test): the bundled urn at ~60 k and
# ~1.3 M triangles, 16 Voronoi pieces, rendered and verified with the default
# engine; beside it, the CGAL engine on one piece at ~60 k (the paper's Table 2 trend).
#   scripts/bench/run.sh [TRIANGLES...]     (default: 60000 1300000)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
sherd=${SHERD:-$root/build/src/app/sherd}
work=${BENCH_DIR:-/tmp/sherd-bench}
sizes=("$@"); [ ${#sizes[@]} -gt 0 ] || sizes=(60000 1300000)
mkdir -p "$work"

peak() { awk '/Maximum resident/ {printf "%.2f", $6/1048576}' "$1"; }

printf '%-12s %-22s %9s %9s %11s %8s  %s\n' triangles engine wall_s per_piece peak_GiB pieces verify
for t in "${sizes[@]}"; do
  dir=$work/urn-$t
  rm -rf "$dir"; mkdir -p "$dir"
  cat > "$dir/puzzle.json" <<JSON
{ "name": "bench", "input": "$root/examples/saltdean-urn/profile.json", "output": "$dir/out",
  "mesh": { "triangles": $t }, "pattern": { "kind": "voronoi", "pieces": 16, "seed": 1 } }
JSON
  start=$(date +%s.%N)
  set +e
  /usr/bin/time -v "$sherd" build "$dir/puzzle.json" > "$dir/build.out" 2> "$dir/build.log"
  code=$?
  set -e
  end=$(date +%s.%N)
  wall=$(echo "$end - $start" | bc)
  verdict=$([ $code -eq 0 ] && echo PASS || echo "FAIL (exit $code, see $dir/build.log)")
  engine=$(python3 -c "import json;print(json.load(open('$dir/out/logs/render.json'))['engine'])" 2>/dev/null || echo '?')
  printf '%-12s %-22s %9.1f %9.2f %11s %8s  %s\n' "$(grep -o 'prepare: [0-9]* triangles' "$dir/build.log" | grep -o '[0-9]*' | head -1)" \
    "$engine" "$wall" "$(echo "$wall / 16" | bc -l)" "$(peak "$dir/build.log")" 16 "$verdict"
  if [ "$t" -le 100000 ] && command -v openscad >/dev/null; then
    # The paper's engine: CGAL on one piece of the same puzzle.
    start=$(date +%s.%N)
    (cd "$dir/out/scad" && /usr/bin/time -v openscad -o "$dir/cgal_piece_01.stl" piece_01.scad > /dev/null 2> "$dir/cgal.log") || true
    end=$(date +%s.%N)
    cw=$(echo "$end - $start" | bc)
    printf '%-12s %-22s %9.1f %9.2f %11s %8s  %s\n' "" "openscad 2021.01 (CGAL)" "$cw" "$cw" "$(peak "$dir/cgal.log")" 1 \
      "$( [ -s "$dir/cgal_piece_01.stl" ] && echo 'rendered' || echo 'FAILED')"
    echo "  ratio: CGAL one piece / default engine per piece = $(echo "$cw / ($wall / 16)" | bc -l | xargs printf '%.1f')x"
  fi
done
