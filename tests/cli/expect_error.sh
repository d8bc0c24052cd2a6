#!/usr/bin/env bash
# expect_error.sh REGEX COMMAND...: passes when COMMAND exits non-zero and its
# stderr is one line "sherd: error: ..." matching REGEX.
regex=$1; shift
err=$("$@" 2>&1 >/dev/null); code=$?
lines=$(printf '%s\n' "$err" | grep -c "sherd: error:")
if [ "$code" -eq 0 ]; then echo "expected a non-zero exit, got 0; stderr: $err"; exit 1; fi
if [ "$lines" -ne 1 ]; then echo "expected one 'sherd: error:' line, got: $err"; exit 1; fi
if ! printf '%s\n' "$err" | grep -E -q -- "$regex"; then echo "stderr does not match /$regex/: $err"; exit 1; fi
echo "ok: exit $code: $(printf '%s\n' "$err" | grep 'sherd: error:')"
