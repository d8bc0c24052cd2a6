#!/usr/bin/env bash
# sherd against Blender's Cell Fracture, side by side, on this machine:
#   bash scripts/bench/vs_blender.sh [SHERD=build/src/app/sherd] [RUNS=3] [SIZES="60000 1300000"]
# For each urn size: `sherd build` (default engine, 16 Voronoi pieces, rendered
# and verified) RUNS times (median wall, per piece, watertight, peak memory via
# /usr/bin/time -v; then, in one more run, all its processes at once with
# tree_peak_rss.py); one CGAL piece at the first size; Blender Cell Fracture
# (FAST and EXACT, 2 threads, the same centroids, cells by the add-on itself,
# see blender_cell_fracture.py) when `blender` is installed. Then the ratios.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
SHERD="${SHERD:-$root/build/src/app/sherd}"
RUNS="${RUNS:-3}"
SIZES="${SIZES:-60000 1300000}"
work="${WORK:-/tmp/sherd-vs-blender}"
mkdir -p "$work"
rows="$work/rows.tsv"
: > "$rows"

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }

# How fast this machine is right now (shared machines vary by 2x): one thread
# of a fixed arithmetic loop, and two at once; about 0.37 s on a quiet machine.
spin='s=0
for i in range(5000000): s+=i*i'
ref1=$( { /usr/bin/time -f %e python3 -c "$spin"; } 2>&1 )
ref2=$( { /usr/bin/time -f %e python3 -c "$spin" & /usr/bin/time -f %e python3 -c "$spin"; wait; } 2>&1 | sort -g | tail -1)

for t in $SIZES; do
  walls=()
  for r in $(seq "$RUNS"); do
    out="$work/sherd-$t"
    rm -rf "$out"
    /usr/bin/time -v -o "$work/time-$t-$r.txt" "$SHERD" build "$root/examples/saltdean-urn/puzzle.json" \
      --set mesh.triangles="$t" -o "$out" > "$work/sherd-$t-$r.log" 2>&1 || true
    walls+=("$(awk -F': ' '/Elapsed \(wall clock\)/ {n=split($2,p,":"); s=0; for(i=1;i<=n;i++) s=s*60+p[i]; print s}' "$work/time-$t-$r.txt")")
  done
  wall=$(printf '%s\n' "${walls[@]}" | median)
  rss=$(awk -F': ' '/Maximum resident/ {print $2}' "$work/time-$t-$RUNS.txt")
  # One more run, not timed: the peak of all sherd's processes together (sherd and its workers).
  rm -rf "$out"
  tree=$(python3 "$root/scripts/bench/tree_peak_rss.py" "$SHERD" build "$root/examples/saltdean-urn/puzzle.json" \
    --set mesh.triangles="$t" -o "$out" 2> /dev/null | tail -1 | awk '{print $(NF-1)}')
  read -r pieces tight render <<<"$(python3 - "$work/sherd-$t" <<'EOF'
import json, sys
m = json.load(open(sys.argv[1] + "/manifest.json"))
r = json.load(open(sys.argv[1] + "/logs/render.json"))
ps = m["pieces"]
print(len(ps), sum(bool(p.get("closed")) for p in ps), r["wall_seconds"])
EOF
)"
  printf 'sherd (default engine)\t%s\t%s\t%.2f\t%.2f\t%s/%s\t%s MB\t%s\n' "$t" "$pieces" "$wall" "$(echo "$wall / $pieces" | bc -l)" \
    "$tight" "$pieces" "$((rss / 1024))" "median of $RUNS: ${walls[*]}; render stage $render s; all processes at once: $tree MB" >> "$rows"

  if [ "$t" = "$(echo "$SIZES" | awk '{print $1}')" ] && command -v openscad > /dev/null; then
    # One piece with OpenSCAD 2021.01 (CGAL), the paper's engine: as sherd writes
    # it (importing the piece's chunk of the shell), and importing the whole
    # shell as the paper's pipeline did (its Table 2).
    scad="$work/sherd-$t/scad/piece_01.scad"
    sed 's/^sherd_piece(chunk_file,/sherd_piece(shell_file,/' "$scad" > "$work/sherd-$t/scad/piece_01_whole_shell.scad"
    for variant in piece_01 piece_01_whole_shell; do
      s0=$(date +%s.%N)
      openscad -o "$work/cgal-$variant.stl" "$work/sherd-$t/scad/$variant.scad" > "$work/cgal-$t-$variant.log" 2>&1 || true
      s1=$(date +%s.%N)
      cg=$(echo "$s1 - $s0" | bc -l)
      label="sherd, CGAL engine (1 piece)"
      [ "$variant" = piece_01 ] || label="CGAL, whole shell (1 piece)"
      printf '%s\t%s\t1\t%.2f\t%.2f\t-\t-\topenscad 2021.01 on scad/%s.scad\n' "$label" "$t" "$cg" "$cg" "$variant" >> "$rows"
    done
  fi

  if command -v blender > /dev/null; then
    for solver in FAST EXACT; do
      s0=$(date +%s.%N)
      blender -b -t 2 --factory-startup --python "$root/scripts/bench/blender_cell_fracture.py" -- \
        --shell "$work/sherd-$t/mesh/shell.stl" --pattern "$work/sherd-$t/pattern.json" --solver "$solver" \
        > "$work/blender-$t-$solver.log" 2>&1 || true
      s1=$(date +%s.%N)
      line=$(grep '^SHERD_BENCH ' "$work/blender-$t-$solver.log" | sed 's/^SHERD_BENCH //' || true)
      if [ -z "$line" ]; then
        printf 'Blender Cell Fracture %s\t%s\t-\t-\t-\t-\t-\tfailed: see %s\n' "$solver" "$t" "$work/blender-$t-$solver.log" >> "$rows"
        continue
      fi
      python3 - "$line" "$solver" "$t" "$(echo "$s1 - $s0" | bc -l)" >> "$rows" <<'EOF'
import json, sys
b = json.loads(sys.argv[1])
n = max(b["pieces"], 1)
print(f"Blender Cell Fracture {sys.argv[2]}\t{sys.argv[3]}\t{b['pieces']}\t{b['seconds']:.2f}\t{b['seconds']/n:.2f}\t"
      f"{b['watertight']}/{b['cells']}\t-\tcells+booleans only ({b['empty']} empty); process {float(sys.argv[4]):.1f} s with import")
EOF
    done
  else
    printf 'Blender Cell Fracture\t%s\t-\t-\t-\t-\t-\tblender not installed (apt-get install -y blender)\n' "$t" >> "$rows"
  fi
done

printf '\n%-32s %9s %6s %9s %9s %10s %9s  %s\n' "tool" "triangles" "pieces" "wall s" "s/piece" "watertight" "peak mem" "notes"
while IFS=$'\t' read -r tool t n wall per tight mem note; do
  printf '%-32s %9s %6s %9s %9s %10s %9s  %s\n' "$tool" "$t" "$n" "$wall" "$per" "$tight" "$mem" "$note"
done < "$rows"
echo
echo "Machine reference: a fixed loop took ${ref1} s on one thread, ${ref2} s on two at once (0.37 s quiet)."
echo
echo "Ratios (tool wall / sherd wall, same size):"
awk -F'\t' '$1 ~ /^sherd \(default/ {s[$2]=$4} {r[NR]=$0} END {
  for (i = 1; i <= NR; i++) { split(r[i], f, "\t"); if (f[1] !~ /^sherd \(default/ && f[4] != "-" && s[f[2]] > 0)
    printf "  %-32s %9s  %.1fx sherd\n", f[1], f[2], f[4] / s[f[2]] } }' "$rows"
