#!/usr/bin/env bash
# The figures of `sherd batch` on this machine: a collection of 6 scans (5 real scans of the
# corpus and the urn) in 3 variants (4, 6 and 9 pieces) = 18 puzzles, built here (Ctrl-C once
# STOP_AFTER puzzles have finished, then the re-run that resumes it) and through a one-node
# Slurm cluster (scripts/slurm/one-node.sh, as root; CPUS_PER_TASK CPUs a task); the two
# indexes must match (statuses and STL checksums). Prints wall times and puzzles per hour.
#   bash scripts/batch/measure.sh [WORK] [SHERD]   (env: SCANS, VARIANTS, DEFAULTS,
#                                                   STOP_AFTER=5, CPUS_PER_TASK=1)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
work=${1:-/tmp/sherd-batch-measure-$$}
sherd=$(cd "$(dirname "${2:-$root/build/src/app/sherd}")" && pwd)/$(basename "${2:-sherd}")
scans=${SCANS:-bunny,head,nefertiti,lion-head,mannequin}
variants=${VARIANTS:-4,6,9}
defaults=${DEFAULTS:-'{"mesh": {"height": 200}, "shell": {"voxel": 2}, "search": {"candidates": 100}}'}
stop_after=${STOP_AFTER:-5}
cpt=${CPUS_PER_TASK:-1}
rm -rf "$work"; mkdir -p "$work"
cluster=/tmp/sherd-batch-measure-slurm-$$
trap 'bash "$root/scripts/slurm/one-node.sh" stop "$cluster"' EXIT
bash "$root/scripts/slurm/one-node.sh" start "$cluster"
export SLURM_CONF=$cluster/slurm.conf

here=$work/here slurm=$work/slurm
python3 "$root/scripts/batch/make_collection.py" "$here" --scans "$scans" --urn 20000 --sherd "$sherd" \
  --variants "$variants" --defaults "$defaults"
cp -a "$here" "$slurm"
now() { date +%s.%N; }
finished() { grep -l '"status": "\(ok\|failed\)"' "$here"/batch/status/*.json 2>/dev/null | wc -l; }

echo "== here, interrupted after $stop_after puzzles"
t0=$(now)
"$sherd" batch "$here" > "$work/here-1.log" 2>&1 &
pid=$!
while kill -0 $pid 2>/dev/null && [ "$(finished)" -lt "$stop_after" ]; do sleep 0.5; done
sleep 3
kill -INT $pid
wait $pid || true
t1=$(now)
done1=$(finished)
tail -2 "$work/here-1.log"
echo "== here, resumed"
"$sherd" batch "$here" > "$work/here-2.log" 2>&1 || true
t2=$(now)
head -1 "$work/here-2.log"; tail -1 "$work/here-2.log"
echo "== Slurm, $cpt CPU(s) a task"
t3=$(now)
"$sherd" batch "$slurm" --slurm --sbatch=--cpus-per-task="$cpt" > "$work/slurm.log" 2>&1 || true
t4=$(now)
tail -1 "$work/slurm.log"
python3 "$root/scripts/batch/compare_index.py" "$here/index.json" "$slurm/index.json"
python3 - "$here/index.json" "$slurm/index.json" "$t0" "$t1" "$t2" "$t3" "$t4" "$done1" <<'PY'
import json, sys
here, slurm = (json.load(open(p)) for p in sys.argv[1:3])
t0, t1, t2, t3, t4 = map(float, sys.argv[3:8])
done1 = int(sys.argv[8])
n = len(here["puzzles"])
local = (t1 - t0) + (t2 - t1)
print("puzzles: %d, %s" % (n, here["summary"]["statuses"]))
print("here:  %.0f s in all (%.0f s until Ctrl-C with %d finished, %.0f s resumed): %.1f puzzles an hour"
      % (local, t1 - t0, done1, t2 - t1, n * 3600 / local))
print("        busy %.0f s (sum of the puzzles' times)" % sum(r.get("seconds", 0) for r in here["puzzles"]))
print("Slurm: %.0f s (submit to index): %.1f puzzles an hour; span of the tasks %.0f s, busy %.0f s"
      % (t4 - t3, n * 3600 / (t4 - t3), slurm["summary"].get("span_seconds", 0), slurm["summary"].get("busy_seconds", 0)))
PY
echo "indexes: $here/index.html $slurm/index.html"
