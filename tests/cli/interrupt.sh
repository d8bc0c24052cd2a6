#!/usr/bin/env bash
# interrupt.sh SHERD CONFIG OUT: SIGINT while the pieces render stops the run
# within 2 s with exit 130 and one "interrupted" line; verify does not run,
# no half-written STL is left, and the same command then finishes the puzzle:
# the paper's puzzle (CONFIG is the demo's), whose printed parts all fit the bed.
set -u
sherd=$1 config=$2 out=$3
rm -rf "$out"
args=(build "$config" -o "$out" --seed 1 -n 16 -j 1 --set mesh.triangles=60000)
# SIGINT as a terminal gives it (a script's &-job, as this build is, inherits it ignored).
python3 -c 'import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); os.execvp(sys.argv[1], sys.argv[1:])' \
  "$sherd" "${args[@]}" > "$out.log" 2>&1 &
pid=$!
# The pieces' render (after the scad stage; prepare renders the solidified shell first).
rendering() { awk '/^scad:/ { s = 1 } s && /^render: .* job\(s\)/ { f = 1 } END { exit !f }' "$out.log" 2>/dev/null; }
for _ in $(seq 3000); do rendering && break; sleep 0.1; done
rendering || { echo "the render never started"; kill $pid; cat "$out.log"; exit 1; }
sleep 0.5
kill -INT $pid
t0=$(date +%s.%N)
wait $pid; code=$?
took=$(echo "$(date +%s.%N) - $t0" | bc)
[ "$code" -eq 130 ] || { echo "expected exit 130 after SIGINT, got $code"; tail -5 "$out.log"; exit 1; }
(( $(echo "$took < 2" | bc) )) || { echo "took $took s to stop"; exit 1; }
grep -q "^sherd: render: interrupted" "$out.log" || { echo "no 'interrupted' line"; tail -5 "$out.log"; exit 1; }
! grep -q "^verify:" "$out.log" || { echo "verify ran after the cancel"; exit 1; }
[ -z "$(find "$out" -name '*.tmp*')" ] || { echo "half-written files left: $(find "$out" -name '*.tmp*')"; exit 1; }
"$sherd" "${args[@]}" > "$out.log2" 2>&1 || { echo "the re-run failed"; tail -5 "$out.log2"; exit 1; }
grep -q "verify: PASS" "$out.log2" || { echo "the re-run did not pass verify"; exit 1; }
# The demo configuration is the paper's puzzle: a core in 4 sections (2 tiers each, to fit the
# default bed), 16 pieces of which the lowest 7 are the base, guide lines on the core, and every
# printed part fits the bed (`sherd print`, without slicing).
python3 - "$out" <<'PY' || exit 1
import json, os, sys
out = sys.argv[1]
m = json.load(open(os.path.join(out, "manifest.json")))
core = [c["name"] for c in m["core"]]
assert core == ["core"] + [f"core_section_{n}" for n in range(1, 9)], core
assert all(c["ok"] and os.path.getsize(os.path.join(out, c.get("stl", "stl/" + c["name"] + ".stl"))) > 0 for c in m["core"]), m["core"]
assert len(m["pieces"]) == 16, len(m["pieces"])
base = [p["name"] for p in m["pieces"] if p["magnets"]["base"]]
assert len(base) == 7 and all(p["magnets"]["placed"] == 0 for p in m["pieces"] if p["magnets"]["base"]), base
assert all(p["magnets"]["placed"] >= 1 for p in m["pieces"] if not p["magnets"]["base"]), "a piece without magnets"
assert "grooves = " in open(os.path.join(out, "scad", "core.scad")).read(), "no guide lines on the core"
print("demo ok: core in", len(core) - 1, "sections, base", ", ".join(base))
PY
"$sherd" print "$out" --set print.slice=false > "$out.log3" 2>&1 || { echo "the demo's parts do not fit the bed"; tail -3 "$out.log3"; exit 1; }
echo "ok: stopped in $took s with exit 130; the re-run passed"
