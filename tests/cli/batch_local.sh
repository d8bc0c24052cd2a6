#!/usr/bin/env bash
# batch_local.sh SHERD WORK: `sherd batch` on a small collection (3 real scans and the urn,
# 4 pieces, and a point cloud that must fail): Ctrl-C after the first puzzle stops it with
# exit 130; the re-run skips what finished (its status, log and STLs untouched) and does
# the rest; the broken scan's one-line reason is in the index and the others pass; a
# changed collection.json re-runs only the puzzles it changes.
set -u
sherd=$1 work=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$work"
coll=$work/collection
# Small and quick: 150 mm tall, 3 mm voxels, 2 core sections (the urn keeps its 300 mm).
# This tests the batch, not the puzzles: quarters of a bunny wrap around its core, which
# verify.pull_off rightly refuses (its own tests are StarCore.*, PullOff.*), so it only warns.
# A 400 mm print bed: a quarter of the 300 mm urn is larger than the default one (bed_gate.sh).
small='{"mesh": {"height": 150}, "shell": {"voxel": 3}, "core": {"sections": 2}, "verify": {"pull_off": false}, "print": {"bed": [400, 400, 400]}}'
fail() { echo "FAIL: $*"; for f in "$work"/run*.log; do echo "== $f"; tail -8 "$f"; done; exit 1; }
python3 "$root/scripts/batch/make_collection.py" "$coll" --scans bunny,head --broken kitten-520-points \
  --urn 1500 --sherd "$sherd" --variants 4 --candidates 40 --defaults "$small" || fail "cannot make the collection"
status_of() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" "$coll/batch/status/$1.json" 2>/dev/null; }

# 1. Interrupted once the first puzzle (bunny-4) has passed.
"$sherd" batch "$coll" > "$work/run1.log" 2>&1 &
pid=$!
for _ in $(seq 1200); do [ "$(status_of bunny-4)" = ok ] && break; kill -0 $pid 2>/dev/null || break; sleep 0.1; done
[ "$(status_of bunny-4)" = ok ] || fail "bunny-4 did not pass"
sleep 1
kill -INT $pid
t0=$(date +%s.%N)
wait $pid; code=$?
took=$(echo "$(date +%s.%N) - $t0" | bc)
[ "$code" -eq 130 ] || fail "expected exit 130 after SIGINT, got $code"
(( $(echo "$took < 5" | bc) )) || fail "took $took s to stop"
grep -q "^sherd: batch: interrupted after 1 of 4 puzzles" "$work/run1.log" || fail "no 'interrupted' line"
[ "$(status_of head-4)" = interrupted ] || fail "head-4 is $(status_of head-4), not interrupted"
[ -z "$(find "$coll/out" -name '*.tmp*')" ] || fail "half-written files left"
stamp() { stat -c %Y.%N "$coll/batch/status/bunny-4.json" "$coll/batch/logs/bunny-4.log" "$coll"/out/bunny-4/stl/*.stl | md5sum; }
before=$(stamp)

# 2. The re-run resumes: bunny-4 up to date, the others built; kitten-520-points fails alone.
"$sherd" batch "$coll" > "$work/run2.log" 2>&1; code=$?
[ "$code" -eq 1 ] || fail "the re-run: expected exit 1 (kitten-520-points fails), got $code"
grep -q "batch: 4 puzzles in .*: 1 up to date, 3 to run" "$work/run2.log" || fail "the re-run did not skip bunny-4"
[ "$(stamp)" = "$before" ] || fail "bunny-4 was redone"
python3 - "$coll/index.json" <<'PY' || fail "index.json"
import json, sys
idx = json.load(open(sys.argv[1]))
rows = {r["name"]: r for r in idx["puzzles"]}
assert sorted(rows) == ["bunny-4", "head-4", "kitten-520-points-4", "urn-4"], sorted(rows)
for n in ("bunny-4", "head-4", "urn-4"):
    r = rows[n]
    assert r["status"] == "ok", (n, r["status"], r.get("reason"))
    g = r["gates"]
    assert g["verify"] and g["pieces"]["pass"] and g["size_across"]["pass"] and g["magnets"]["pass"], (n, g)
    assert len(r["checksums"]["pieces"]) == g["pieces"]["printed"] > 0, (n, r["checksums"])
    assert r["links"]["thumbnail"].endswith("pattern.svg") and "assembly" in r["links"], r["links"]
bad = rows["kitten-520-points-4"]
assert bad["status"] == "failed" and "point" in bad["reason"] and "\n" not in bad["reason"], bad
assert idx["summary"]["statuses"] == {"ok": 3, "failed": 1}, idx["summary"]
print("index ok:", idx["summary"]["statuses"])
PY
grep -q "kitten-520-points-4" "$coll/index.html" || fail "index.html lacks kitten-520-points-4"

# 3. A change to one scan's entry re-runs that scan's puzzles only (and the failed one).
python3 - "$coll/collection.json" <<'PY'
import json, sys
spec = json.load(open(sys.argv[1]))
spec["scans"]["head"]["sector"] = {"kerf": 0.1}
json.dump(spec, open(sys.argv[1], "w"), indent=2)
PY
"$sherd" batch "$coll" --dry-run > "$work/run3.log" 2>&1
grep -q "head-4: would run: its configuration or scan changed" "$work/run3.log" || fail "head-4 not out of date"
grep -q "urn-4: up to date" "$work/run3.log" || fail "urn-4 not up to date"
grep -q "batch: 4 puzzles in .*: 2 up to date, 2 to run" "$work/run3.log" || fail "the dry run counts"
echo "ok: interrupted in $took s with exit 130, resumed without redoing bunny-4; 3 ok, 1 failed with its reason"
