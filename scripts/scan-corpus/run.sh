#!/usr/bin/env bash
# Runs sherd on the real-scan corpus (tests/corpus/corpus.json) and writes
# build/scan-corpus/table.md and table.json (scripts/scan-corpus/run.py does the work).
#   scripts/scan-corpus/run.sh [SMALL=1] [CHECK=1] [ONLY=a,b] [TIMEOUT=600] [SHERD=path] [WORK=dir]
# SMALL=1: only the scans marked small (the ctest scan_corpus); CHECK=1: exit 1 unless every
# scan meets its "expect". Offline: the scans come from packages scripts/bootstrap.sh installed.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
for arg in "$@"; do
  case "$arg" in
    SMALL=*|CHECK=*|ONLY=*|TIMEOUT=*|SHERD=*|WORK=*) export "${arg?}" ;;
    *) echo "run.sh: unknown argument $arg (use SMALL=1 CHECK=1 ONLY=a,b TIMEOUT=s SHERD=path WORK=dir)" >&2; exit 2 ;;
  esac
done
args=()
[ "${SMALL:-0}" = 1 ] && args+=(--small)
[ "${CHECK:-0}" = 1 ] && args+=(--check)
[ -n "${ONLY:-}" ] && args+=(--only "$ONLY")
[ -n "${TIMEOUT:-}" ] && args+=(--timeout "$TIMEOUT")
[ -n "${SHERD:-}" ] && args+=(--sherd "$SHERD")
[ -n "${WORK:-}" ] && args+=(--work "$WORK")
exec python3 "$here/run.py" "${args[@]}"
