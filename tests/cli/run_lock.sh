#!/usr/bin/env bash
# run_lock.sh SHERD CONFIG OUT: while another process holds OUT's lock (as a
# running sherd does), a second run refuses at once with one line naming the
# folder and the holder's PID, and leaves the holder's files alone; once the
# lock is free the same command runs.
set -u
sherd=$1 config=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
exec 9>"$out/.sherd.lock"
flock -x 9 || { echo "cannot take the lock for the test"; exit 1; }
echo 4242 >&9
echo "the other run's file" > "$out/keep.txt"
err=$("$sherd" pattern "$config" -o "$out" --seed 1 2>&1 >/dev/null); code=$?
[ "$code" -eq 2 ] || { echo "expected exit 2 while the folder is in use, got $code: $err"; exit 1; }
printf '%s\n' "$err" | grep -q "sherd: error: $out is in use by PID 4242" || { echo "unexpected message: $err"; exit 1; }
[ ! -e "$out/pattern.json" ] || { echo "the refused run wrote pattern.json"; exit 1; }
grep -q "other run" "$out/keep.txt" || { echo "the refused run touched the holder's files"; exit 1; }
exec 9>&-   # the holder ends: the lock is free
"$sherd" pattern "$config" -o "$out" --seed 1 >/dev/null 2>&1 || { echo "the run after the lock was freed failed"; exit 1; }
[ -e "$out/pattern.json" ] || { echo "no pattern.json after the lock was freed"; exit 1; }
echo "ok: $err"
