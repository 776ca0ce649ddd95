#!/usr/bin/env bash
# Runs a grid of wgsim runs in parallel, resumably: each line of the grid file on stdin is
#   NAME  wgsim-options...
# and produces $OUT/NAME.json (skipped when it exists, so an interrupted study resumes; a result that
# says "cancelled" -- the study was interrupted while it ran -- is run again).
# Env: OUT (result dir, required), JOBS (parallel runs, default: cores), WGSIM (binary).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
WGSIM=${WGSIM:-$ROOT/build/common/wgsim}
JOBS=${JOBS:-$(nproc)}
: "${OUT:?set OUT to the result directory}"
mkdir -p "$OUT"
export WGSIM OUT
# (trailing blanks are stripped: xargs -L would join such a line with the next one)
grep -v '^\s*\(#\|$\)' | sed 's/[[:space:]]*$//' | xargs -r -P "$JOBS" -L 1 bash -c '
  name=$0
  [ -s "$OUT/$name.json" ] && ! grep -q "\"status\": *\"cancelled\"" "$OUT/$name.json" && exit 0
  "$WGSIM" "$@" -q --no-frame --out "$OUT/$name.json" || echo "run $name: exit $? (see $OUT/$name.json)" >&2
  exit 0'
