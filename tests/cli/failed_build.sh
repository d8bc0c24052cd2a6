#!/usr/bin/env bash
# failed_build.sh SHERD GOOD WORK: after a good build, builds that fail leave the
# good output as it was, byte for byte (but for logs/*.log), and `sherd verify`
# still passes: one that fails its last stage (verify, with an engine that renders
# the wrong solids), one stopped with Ctrl-C, and one killed (the next build puts
# the files back first).
set -u
sherd=$1 good=$2 work=$3
root=$(cd "$(dirname "$0")/../.." && pwd)
rm -rf "$work"; mkdir -p "$(dirname "$work")"; cp -a "$good" "$work"
sums() { (cd "$work" && find . -type f ! -path './logs/*.log' ! -name .sherd.lock ! -path './.sherd-last-good*' | sort | xargs sha1sum); }
sums > "$work.before"
same() {
  sums > "$work.after"
  diff -q "$work.before" "$work.after" > /dev/null || { echo "$1: the good output changed:"; diff "$work.before" "$work.after" | head; exit 1; }
  [ ! -e "$work/.sherd-last-good" ] || { echo "$1: .sherd-last-good left behind"; exit 1; }
}
args=(build "$work" --seed 2 -j 2)
# 1. Every stage runs, verify fails (the fake engine's tetrahedra are not the pieces).
"$sherd" "${args[@]}" --openscad "$root/tests/fake-openscad/fake-engine.sh" > "$work.log1" 2>&1; code=$?
[ "$code" -eq 1 ] || { echo "1: expected exit 1 from a build that fails verify, got $code"; tail "$work.log1"; exit 1; }
grep -q "verify: FAIL" "$work.log1" || { echo "1: the build did not reach verify"; tail "$work.log1"; exit 1; }
grep -q "back to its last good build" "$work.log1" || { echo "1: no word of the restored output"; tail "$work.log1"; exit 1; }
same "failed verify"
# 2. Ctrl-C while rendering, with an engine that takes its time.
slow="$work.slow-engine.sh"
printf '#!/bin/sh\ncase "$1" in --version) echo "OpenSCAD version 2021.01" >&2; exit 0;; --help) exit 0;; esac\necho $$ >> "%s"\nexec sleep 60\n' "$work.engines" > "$slow"
chmod +x "$slow"
# SIGINT as a terminal gives it (a script's &-job, as this one, inherits it ignored and keeps it so).
python3 -c 'import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); os.execvp(sys.argv[1], sys.argv[1:])' \
  "$sherd" "${args[@]}" --openscad "$slow" > "$work.log2" 2>&1 &
pid=$!
for _ in $(seq 600); do grep -q "^render: .* job(s)" "$work.log2" 2>/dev/null && break; sleep 0.1; done
sleep 0.5; kill -INT $pid; wait $pid; code=$?
[ "$code" -eq 130 ] || { echo "2: expected exit 130 after Ctrl-C, got $code"; tail "$work.log2"; exit 1; }
grep -q "interrupted; the output folder is back to its last good build" "$work.log2" || { echo "2: no word of the restored output"; tail "$work.log2"; exit 1; }
same "Ctrl-C"
rm -f "$work.engines"
# 3. Killed while rendering: the engines die with sherd, and the next build puts the good
# files back before it starts.
"$sherd" "${args[@]}" --openscad "$slow" > "$work.log3" 2>&1 &
pid=$!
for _ in $(seq 600); do grep -q "^render: .* job(s)" "$work.log3" 2>/dev/null && break; sleep 0.1; done
sleep 0.5; kill -KILL $pid; wait $pid 2>/dev/null
sleep 1
left=$(for p in $(cat "$work.engines"); do ps -o stat= -p "$p" | grep -qv Z && echo "$p"; done)  # not zombies
[ -z "$left" ] || { echo "3: the engines outlived the killed sherd: $left"; kill $left; exit 1; }
[ -d "$work/.sherd-last-good" ] || { echo "3: nothing kept for after a kill"; exit 1; }
"$sherd" "${args[@]}" --openscad "$root/tests/fake-openscad/fake-engine.sh" > "$work.log4" 2>&1
grep -q "stopped before it finished: its last good output is put back first" "$work.log4" || { echo "3: the next build did not put the files back"; head "$work.log4"; exit 1; }
same "SIGKILL"
# 4. Stopped while preparing (SIGTERM: a script's background job ignores SIGINT): exit 130,
# no render, and the good output is back at once; verify passes on it.
"$sherd" "${args[@]}" --openscad "$root/tests/fake-openscad/fake-engine.sh" > "$work.log5" 2>&1 &
pid=$!
for _ in $(seq 600); do grep -q "^prepare:" "$work.log5" 2>/dev/null && break; sleep 0.02; done
kill -TERM $pid; wait $pid; code=$?
[ "$code" -eq 130 ] || { echo "4: expected exit 130 after SIGTERM in prepare, got $code"; tail -3 "$work.log5"; exit 1; }
! grep -q "^render:" "$work.log5" || { echo "4: the build went on to render"; exit 1; }
same "SIGTERM in prepare"
log=$("$sherd" verify "$work" 2>&1) || { echo "verify fails on the restored output:"; printf '%s\n' "$log" | tail -3; exit 1; }
same "SIGTERM in prepare, then verify"
echo "ok: failed verify, Ctrl-C in render, SIGTERM in prepare and SIGKILL each left the good output byte-identical; $(printf '%s\n' "$log" | grep -o 'PASS.*apart')"
