#!/usr/bin/env bash
# Two sherd builds side by side, interleaved so that a shared machine's drift
# hits both alike: median wall and CPU of `sherd build` of the bundled urn.
#   bash scripts/bench/ab_build.sh OLD_SHERD NEW_SHERD [N=9] [TRIANGLES=60000]
# e.g. an older commit: git worktree add /tmp/old <rev> && ln -s "$PWD/node_modules" /tmp/old/ &&
#   cmake -S /tmp/old -B /tmp/old/build -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/old/build --target sherd -j2
# Each binary renders with the engine of its own source tree.
set -euo pipefail
old=$1 new=$2 n=${3:-9} t=${4:-60000}
work="${WORK:-/tmp/sherd-ab}"
rm -rf "$work"; mkdir -p "$work"
for i in $(seq "$n"); do
  for v in old new; do
    bin=${!v}
    cfg="$(cd "$(dirname "$bin")/../../.." && pwd)/examples/saltdean-urn/puzzle.json"
    rm -rf "$work/out-$v"
    /usr/bin/time -f "$v %e %U %S" -a -o "$work/times.txt" "$bin" build "$cfg" --set mesh.triangles="$t" \
      -o "$work/out-$v" > "$work/$v.log" 2>&1 || { echo "$v failed: see $work/$v.log"; exit 1; }
  done
done
python3 - "$work/times.txt" <<'PY'
import collections, statistics as st, sys
runs = collections.defaultdict(list)
for line in open(sys.argv[1]):
    v, wall, user, sys_ = line.split()
    runs[v].append((float(wall), float(user) + float(sys_)))
for v in ("old", "new"):
    w = [a for a, _ in runs[v]]
    print(f"{v}: wall median {st.median(w):.2f} s (min {min(w):.2f}, max {max(w):.2f}), "
          f"CPU median {st.median(c for _, c in runs[v]):.2f} s, {len(w)} builds")
print(f"old / new: {st.median(a for a, _ in runs['old']) / st.median(a for a, _ in runs['new']):.2f}x")
PY
