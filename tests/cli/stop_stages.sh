#!/usr/bin/env bash
# stop_stages.sh SHERD GOOD WORK: real signals at every stage. A build into a copy
# of a good output folder, of the bundled urn at 1 M triangles (prepare takes tens
# of seconds: repair, level sets, simplify), gets SIGINT during prepare; one with
# the pattern searched gets it during the search, one during plan (its chunks of
# the 1 M-triangle shell). Each stops within 2 s with exit 130, runs no verify,
# leaves no half-written file and the good output byte for byte as it was. Then
# a build started with `&` from this script (no job control: it inherits SIGINT
# ignored, as every background job of a non-interactive shell does) keeps
# SIGINT ignored, as the shell asked, and stops the same way on SIGTERM.
set -u
sherd=$1 good=$2 work=$3
rm -rf "$work"; mkdir -p "$(dirname "$work")"; cp -a "$good" "$work"
sums() { (cd "$work" && find . -type f ! -path './logs/*.log' ! -name .sherd.lock ! -path './.sherd-last-good*' | sort | xargs sha1sum); }
sums > "$work.before"
big=(--set mesh.triangles=1000000 --set mesh.surface=outer --set shell.mode=solidify --set viewer.enabled=false)
# The builds start with SIGINT as a terminal gives it (caught), or ignored as a script's
# &-job inherits it: set here, not inherited from whatever runs this test.
with_sigint() { exec python3 -c 'import os, signal, sys
signal.signal(signal.SIGINT, signal.SIG_IGN if sys.argv[1] == "ignored" else signal.SIG_DFL)
os.execvp(sys.argv[2], sys.argv[2:])' "$@"; }
# stop NAME SIGNAL PATTERN DELAY ARGS...: start the build, wait for PATTERN in its log, wait DELAY s,
# send SIGNAL; check the stop.
stop() {
  local name=$1 sig=$2 pattern=$3 delay=$4; shift 4
  local log="$work.$name.log"
  with_sigint "$([ "${IGNORED:-0}" = 1 ] && echo ignored || echo default)" "$sherd" build "$work" "$@" > "$log" 2>&1 &
  local pid=$!
  for _ in $(seq 12000); do grep -q -- "$pattern" "$log" && break; kill -0 $pid 2> /dev/null || break; sleep 0.05; done
  grep -q -- "$pattern" "$log" || { echo "$name: never reached \"$pattern\""; tail -5 "$log"; exit 1; }
  sleep "$delay"
  kill -0 $pid 2> /dev/null || { echo "$name: the build ended before the signal"; tail -5 "$log"; exit 1; }
  local t0; t0=$(date +%s.%N)
  kill -"$sig" $pid
  if [ "$sig" = INT ] && [ "${IGNORED:-0}" = 1 ]; then
    sleep 1
    kill -0 $pid 2> /dev/null || { echo "$name: SIGINT stopped a build started with SIGINT ignored"; tail -3 "$log"; exit 1; }
    t0=$(date +%s.%N); kill -TERM $pid
  fi
  wait $pid; local code=$?
  local took; took=$(echo "$(date +%s.%N) - $t0" | bc)
  [ "$code" -eq 130 ] || { echo "$name: expected exit 130 after SIG$sig, got $code"; tail -5 "$log"; exit 1; }
  (( $(echo "$took < 2" | bc) )) || { echo "$name: took $took s to stop"; tail -3 "$log"; exit 1; }
  grep -q "interrupted" "$log" || { echo "$name: no 'interrupted' line"; tail -3 "$log"; exit 1; }
  ! grep -q "^verify:" "$log" || { echo "$name: verify ran after the stop"; exit 1; }
  [ -z "$(find "$work" -name '*.tmp*')" ] || { echo "$name: half-written files left: $(find "$work" -name '*.tmp*')"; exit 1; }
  [ ! -e "$work/.sherd-last-good" ] || { echo "$name: .sherd-last-good left behind"; exit 1; }
  sums > "$work.after"
  diff -q "$work.before" "$work.after" > /dev/null || { echo "$name: the good output changed:"; diff "$work.before" "$work.after" | head; exit 1; }
  echo "ok: $name: SIG$sig, exit 130 in $took s ($(grep -m1 interrupted "$log" | cut -c1-90)...)"
}
stop prepare-repair INT "^prepare: .* triangles, .* vertices" 1 "${big[@]}"
stop prepare-level-sets INT "^prepare: solidifying" 5 "${big[@]}"
stop search INT "^search: " 0.3 --seed auto -n 8 --set mesh.triangles=8000
stop plan INT "^pattern: " 0.5 "${big[@]}" --set mesh.preview_triangles=0 --seed 1
IGNORED=1 stop background INT "^prepare: solidifying" 2 "${big[@]}"
