#!/usr/bin/env bash
# Slim figures 60 mm across and 300 mm tall (statuettes of revolution: a base, legs, a torso, a
# neck and a head): even at 3 pieces, the fewest the search falls back to, every pattern has a
# piece narrower than 50.8 mm. `sherd build` with the defaults says so in one line, from a sample
# of 3 pieces right after the first count fails (no search of the counts between), and names a
# fix: a larger mesh.height, and --centre interior when O had to leave the box centre (the
# statuette's lies in its legs). With that fix, word for word, the search finds a pattern that
# passes its gates.
#   slim_figure.sh SHERD WORKDIR SHERD_ROOT
set -euo pipefail
sherd=$1 work=$2 root=$3
rm -rf "$work"; mkdir -p "$work"

# figure NAME PROFILE MOVED: MOVED is 1 when O must leave the box centre at 300 mm.
figure() {
  local name=$1 profile=$2 moved=$3 dir="$work/$1"
  mkdir -p "$dir"
  python3 "$root/tests/cli/revolved_stl.py" "$dir/figure.stl" "$profile" 150 64
  cat > "$dir/puzzle.json" <<JSON
{ "name": "$name", "input": "$dir/figure.stl", "output": "$dir/out" }
JSON
  local status=0
  SHERD_ROOT="$root" "$sherd" build "$dir/puzzle.json" > "$dir/build.log" 2> "$dir/stderr.txt" || status=$?
  cat "$dir/stderr.txt"
  [ "$status" != 0 ] || { echo "$name: expected a non-zero exit"; exit 1; }
  [ "$(grep -c 'sherd: error:' "$dir/stderr.txt")" = 1 ] || { echo "$name: expected one error line"; exit 1; }
  local line
  line=$(grep 'sherd: error:' "$dir/stderr.txt" | sed 's/ (whole message: [^)]*)$//')
  [ "${#line}" -le 300 ] || { echo "$name: the error line has ${#line} characters, more than 300"; exit 1; }
  local re='search: no count of pieces passes: at 300 mm tall the shape is too small: even at 3 pieces the widest narrowest piece is ([0-9.]+) mm \(need 50.8\); try (--height ([0-9]+)( --centre interior)?) \('
  [[ "$line" =~ $re ]] || { echo "$name: the error does not say the figure is too small at 300 mm"; exit 1; }
  local narrowest=${BASH_REMATCH[1]} fix=${BASH_REMATCH[2]} height=${BASH_REMATCH[3]}
  python3 -c "import sys; sys.exit(not 0 < $narrowest < 50.8)" || { echo "$name: $narrowest mm is no reason"; exit 1; }
  [ "$height" -gt 300 ] && [ "$height" -le 3000 ] || { echo "$name: --height $height is no fix"; exit 1; }
  if [ "$moved" = 1 ]; then
    grep -q '^prepare: centre O moved' "$dir/stderr.txt" || { echo "$name: O stayed at the box centre"; exit 1; }
    [[ "$fix" == *"--centre interior" ]] || { echo "$name: O moved, but the fix does not keep it there"; exit 1; }
  else
    [[ "$fix" != *"--centre"* ]] || { echo "$name: O is the box centre, but the fix moves it"; exit 1; }
  fi
  # The verdict came from the sample of 3 pieces, without a search of the counts between.
  grep -q '^search: 3 pieces: the widest narrowest piece of [0-9]* candidates' "$dir/stderr.txt" ||
    { echo "$name: no sample of 3 pieces in the log"; exit 1; }
  ! grep -qE '^search: [0-9]+ pieces: [0-9]+ of [0-9]+ candidates pass the estimate' "$dir/stderr.txt" ||
    { echo "$name: the counts between were searched before the verdict"; exit 1; }
  # The fix works: with it the search finds a pattern that passes its gates.
  # shellcheck disable=SC2086
  SHERD_ROOT="$root" "$sherd" prepare "$dir/puzzle.json" -o "$dir/fixed" $fix > "$dir/fixed.log" 2>&1 ||
    { echo "$name: prepare with $fix failed"; tail -3 "$dir/fixed.log"; exit 1; }
  # shellcheck disable=SC2086
  SHERD_ROOT="$root" "$sherd" search "$dir/puzzle.json" -o "$dir/fixed" $fix >> "$dir/fixed.log" 2>&1 ||
    { echo "$name: the search with $fix found nothing"; tail -3 "$dir/fixed.log"; exit 1; }
  grep -q "search: chosen seed" "$dir/fixed.log" || { echo "$name: no pattern chosen with $fix"; exit 1; }
  echo "$name: $fix works"
}

# A torso around the box centre: O stays there.
figure torso "max(28 if z < 15 else 0, 12 if 10 <= z <= 115 else 0, 24 * sqrt(max(0, 1 - ((z - 160) / 55) ** 2)), 8 if 205 <= z <= 250 else 0, sqrt(max(0, 18 ** 2 - (z - 262) ** 2)))" 0
# Long legs (28 mm across) around the box centre: O moves up into the torso.
figure legs "max(30 if z < 20 else 0, 14 if 10 <= z <= 180 else 0, sqrt(max(0, 26 ** 2 - (z - 195) ** 2)) * 0.95, 8 if 210 <= z <= 265 else 0, sqrt(max(0, 20 ** 2 - (z - 278) ** 2)))" 1
echo slim-figure-ok
