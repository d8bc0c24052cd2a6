#!/usr/bin/env bash
# interrupt.sh SHERD CONFIG OUT: SIGINT while the pieces render stops the run
# within 2 s with exit 130 and one "interrupted" line; verify does not run,
# no half-written STL is left, and the same command then finishes the puzzle.
set -u
sherd=$1 config=$2 out=$3
rm -rf "$out"
args=(build "$config" -o "$out" --seed 1 -n 16 -j 1 --set mesh.triangles=60000)
"$sherd" "${args[@]}" > "$out.log" 2>&1 &
pid=$!
for _ in $(seq 600); do grep -q "^render: .* job(s)" "$out.log" 2>/dev/null && break; sleep 0.1; done
grep -q "^render: .* job(s)" "$out.log" || { echo "the render never started"; kill $pid; cat "$out.log"; exit 1; }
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
echo "ok: stopped in $took s with exit 130; the re-run passed"
