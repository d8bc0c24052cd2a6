#!/usr/bin/env bash
# batch_slurm.sh SHERD WORK: a real one-node Slurm cluster on this machine
# (scripts/slurm/one-node.sh: munged, slurmctld, slurmd as root), a collection of 4 small
# scans (3 real ones and the urn, 4 pieces) and a point cloud that must fail, built once here
# and once through Slurm as a job array (one CPU a task): the two indexes give the same
# statuses and the same checksum for every STL; the index is written by the job that
# depends on the array; --no-wait returns at once; Ctrl-C cancels the array. Exit 77 (skipped) with the reason when
# the cluster cannot start here.
set -u
sherd=$1 work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$work"
# The cluster's files under /tmp: a munge socket's path must stay short.
cluster=/tmp/sherd-batch-slurm-$$
trap 'bash "$root/scripts/slurm/one-node.sh" stop "$cluster"; rm -rf "$cluster"' EXIT
bash "$root/scripts/slurm/one-node.sh" start "$cluster"; code=$?
if [ "$code" -ne 0 ]; then
  echo "SKIP: no one-node Slurm cluster here (exit $code, the line above says why)"
  exit 77
fi
export SLURM_CONF=$cluster/slurm.conf
fail() {
  echo "FAIL: $*"
  for f in "$work"/*.log; do echo "== $f"; tail -8 "$f"; done
  tail -3 "$cluster"/slurmctld.log "$cluster"/slurmd.log
  exit 1
}
here=$work/here slurm=$work/slurm
# Small and quick: 150 mm tall, 3 mm voxels, 2 core sections (the urn keeps its 300 mm).
# This tests the batch, not the puzzles: quarters of a bunny wrap around its core, which
# verify.pull_off rightly refuses (its own tests are StarCore.*, PullOff.*), so it only warns.
# A 400 mm print bed: a quarter of the 300 mm urn is larger than the default one (bed_gate.sh).
small='{"mesh": {"height": 150}, "shell": {"voxel": 3}, "core": {"sections": 2}, "verify": {"pull_off": false}, "print": {"bed": [400, 400, 400]}}'
python3 "$root/scripts/batch/make_collection.py" "$here" --scans bunny,head,lion-head \
  --broken kitten-520-points --urn 1500 --sherd "$sherd" --variants 4 --candidates 40 --defaults "$small" || fail "cannot make the collection"
cp -a "$here" "$slurm"

t0=$(date +%s.%N)
"$sherd" batch "$here" > "$work/here.log" 2>&1; code=$?
t_here=$(echo "$(date +%s.%N) - $t0" | bc)
[ "$code" -eq 1 ] || fail "the local batch: expected exit 1 (kitten-520-points fails), got $code"

t0=$(date +%s.%N)
"$sherd" batch "$slurm" --slurm --sbatch=--cpus-per-task=1 > "$work/slurm.log" 2>&1; code=$?
t_slurm=$(echo "$(date +%s.%N) - $t0" | bc)
[ "$code" -eq 1 ] || fail "the Slurm batch: expected exit 1 (kitten-520-points fails), got $code"
grep -q "submitted to Slurm as job array" "$work/slurm.log" || fail "no job array submitted"
python3 "$root/scripts/batch/compare_index.py" "$here/index.json" "$slurm/index.json" || fail "the indexes differ"
python3 - "$slurm/index.json" <<'PY' || fail "the Slurm index"
import json, sys
idx = json.load(open(sys.argv[1]))
# The point is that Slurm gives what a local run gives; at least 3 puzzles must pass so that
# there are STLs to compare (a change to the geometry may fail one of these small scans).
ok = [r for r in idx["puzzles"] if r["status"] == "ok"]
assert len(ok) >= 3, [(r["name"], r["status"], r.get("reason")) for r in idx["puzzles"]]
assert idx["puzzles"][2]["status"] == "failed", idx["puzzles"][2]  # kitten-520-points: a point cloud
for r in idx["puzzles"]:
    assert r["slurm"]["job"] and r["slurm"]["task"] != "", r  # every puzzle ran as an array task
    assert r["jobs"] == 1, r  # render.jobs from the task's CPUs
PY
# The index job (afterany on the array) wrote the index too.
grep -l "batch: index of 5 puzzles" "$slurm"/batch/slurm/index_*.out > /dev/null || fail "the index job did not write the index"

# --no-wait: the failed puzzles are out of date; submitted, and the command returns at once.
t0=$(date +%s.%N)
"$sherd" batch "$slurm" --slurm --no-wait > "$work/nowait.log" 2>&1 || fail "--no-wait failed"
grep -q "batch: 5 puzzles in .*: [0-9] up to date, [0-9] to run on Slurm" "$work/nowait.log" || fail "--no-wait: nothing submitted"
grep -q "not waiting" "$work/nowait.log" || fail "--no-wait waited"
job=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['index'])" "$slurm/batch/slurm/jobs.json")
for _ in $(seq 600); do [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break; sleep 0.2; done
grep -q "batch: index of 5 puzzles" "$slurm/batch/slurm/index_$job.out" || fail "the --no-wait index job did not run"
# Ctrl-C while waiting cancels the array (scancel): exit 130, the puzzles it stopped say so.
"$sherd" batch "$slurm" --slurm --force > "$work/cancel.log" 2>&1 &
pid=$!
for _ in $(seq 600); do grep -q "^\[1/5\]" "$work/cancel.log" && break; sleep 0.2; done
grep -q "^\[1/5\]" "$work/cancel.log" || { kill $pid; fail "no puzzle finished through Slurm"; }
kill -INT $pid
wait $pid; code=$?
[ "$code" -eq 130 ] || fail "Ctrl-C while waiting: expected exit 130, got $code"
grep -q "^sherd: batch: interrupted: Slurm jobs .* cancelled" "$work/cancel.log" || fail "no 'cancelled' line"
[ -z "$(squeue -h 2>/dev/null)" ] || fail "jobs left in the queue: $(squeue -h)"
! grep -q '"status": "running"' "$slurm"/batch/status/*.json || fail "a puzzle still says running"
echo "ok: the same statuses and STL checksums here ($t_here s) and through Slurm ($t_slurm s)"
