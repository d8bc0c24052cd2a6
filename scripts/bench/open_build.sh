#!/usr/bin/env bash
# The open-scan path against the closed one (issue 14.2): `sherd build` of the
# bundled urn's outer wall, open at the mouth (solidified: shell, core,
# sections, 16 pieces, magnets, verify), and of the closed two-walled urn,
# interleaved so that a shared machine's drift hits both alike. Prints the
# median wall time of each, their ratio and the peak memory.
#   bash scripts/bench/open_build.sh [SHERD=build/src/app/sherd] [N=3] [OPEN_TRIANGLES=50000] [CLOSED_TRIANGLES=60000]
# Bars: open ~50 k within 3x the closed 60 k and <= 5 s on a quiet 2-core machine; peak <= 4 GiB.
# The closed urn is the two-walled one (mesh.surface solid, shell.mode auto: kept as the shell,
# its core in the cavity), with the same core, sections, pieces and magnets. OLD=path/to/sherd
# adds "open-old", the open build by another binary, interleaved with the rest (A/B).
# Each build's stage times are in WORK/stages.txt. CPU is user + system of sherd and the engine
# processes it waits for: on a shared machine the steadier measure.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
sherd=${1:-$root/build/src/app/sherd} n=${2:-3} open_t=${3:-50000} closed_t=${4:-60000}
work="${WORK:-/tmp/sherd-open-build}"
rm -rf "$work"; mkdir -p "$work"
cfg="$root/examples/saltdean-urn/puzzle.json"
variants=(closed open)
[ -n "${OLD:-}" ] && variants+=(open-old)
export SHERD_ROOT="${SHERD_ROOT:-$root}"  # the engine of this tree, for OLD too
for i in $(seq "$n"); do
  for v in "${variants[@]}"; do
    bin=$sherd
    if [ "$v" = closed ]; then
      set -- --set mesh.triangles="$closed_t" --set mesh.surface=solid --set shell.mode=auto
    else set -- --set mesh.triangles="$open_t" --set mesh.surface=outer; fi
    [ "$v" = open-old ] && bin=$OLD
    rm -rf "$work/out-$v"
    /usr/bin/time -f "$v %e %M %U %S" -a -o "$work/times.txt" "$bin" build "$cfg" "$@" -o "$work/out-$v" \
      > "$work/$v.log" 2>&1 || { echo "$v failed: see $work/$v.log"; exit 1; }
    grep -q "verify: PASS" "$work/$v.log" || { echo "$v did not verify: see $work/$v.log"; exit 1; }
    grep -E "written to|^render: .* rendered in|pictures/" "$work/$v.log" | sed "s/^/$v $i: /" \
      >> "$work/stages.txt" || true
  done
done
grep "offset surfaces" "$work/open.log" || true
python3 - "$work/times.txt" <<'PY'
import collections, statistics as st, sys
runs = collections.defaultdict(list)
for line in open(sys.argv[1]):
    v, wall, rss, user, sys_ = line.split()
    runs[v].append((float(wall), int(rss), float(user) + float(sys_)))
for v in runs:
    w = [r[0] for r in runs[v]]
    print(f"{v}: wall median {st.median(w):.1f} s (min {min(w):.1f}, max {max(w):.1f}), "
          f"CPU median {st.median(r[2] for r in runs[v]):.1f} s, "
          f"peak {max(r[1] for r in runs[v]) / 1048576:.2f} GiB, {len(w)} builds")
for v in [v for v in runs if v.startswith("open")]:
    ratio = lambda k: st.median(r[k] for r in runs[v]) / st.median(r[k] for r in runs["closed"])
    print(f"{v} / closed: wall {ratio(0):.2f}x, CPU {ratio(2):.2f}x")
PY
