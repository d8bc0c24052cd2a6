#!/usr/bin/env bash
# A rod 50 mm across and 300 mm tall: a 10 mm shell leaves a core too thin for a magnet on
# any piece's inner face, at every count of pieces. `sherd build` with the defaults fails with
# one line that says so (the size of the core O sees: a thin figure).
#   thin_rod.sh SHERD WORKDIR SHERD_ROOT
set -euo pipefail
sherd=$1 work=$2 root=$3
rm -rf "$work"; mkdir -p "$work"
# A surface of revolution about z: radius 25 mm, ends rounded (half balls), 300 mm tall.
python3 "$root/tests/cli/revolved_stl.py" "$work/rod.stl" \
  "sqrt(max(0, 25 ** 2 - (25 - min(z, 300 - z)) ** 2)) if min(z, 300 - z) < 25 else 25" 120 48
cat > "$work/puzzle.json" <<JSON
{ "name": "rod", "input": "$work/rod.stl", "output": "$work/out" }
JSON
status=0
SHERD_ROOT="$root" "$sherd" build "$work/puzzle.json" > "$work/build.log" 2> "$work/stderr.txt" || status=$?
cat "$work/stderr.txt"
[ "$status" != 0 ] || { echo "expected a non-zero exit"; exit 1; }
[ "$(grep -c 'sherd: error:' "$work/stderr.txt")" = 1 ] || { echo "expected one error line"; exit 1; }
# At most 300 characters besides the path of the whole message in logs/.
line=$(grep 'sherd: error:' "$work/stderr.txt" | sed 's/ (whole message: [^)]*)$//')
[ "${#line}" -le 300 ] || { echo "the error line has ${#line} characters, more than 300"; exit 1; }
grep -E -q "no count of pieces passes: the core O sees is only [0-9]+ x [0-9]+ x [0-9]+ mm \(a thin figure, shell.thickness 10 mm\): no room for magnets" "$work/stderr.txt" ||
  { echo "the error does not name the thin core"; exit 1; }
echo thin-rod-ok
