#!/usr/bin/env bash
# Study (docs/validation.md §2, Target-precision studies): does the study planner save CPU against a uniform
# design? At phi = 0.78, eps = 0.05, L = 20 with the default protocol (strain 10, measuring from 4, 150
# snapshots), a study to sigma_a_rel_err 0.01 within 3000 CPU s from the starting design {0.02, 0.05, 0.1} x 3
# seeds, run with design.strategy "planned" and "uniform" for repetitions r = 1..3, the seeds of repetition r
# from first_seed = 1000 r (the same block for both strategies). Each study gets a fresh wgserverd (its own
# store in $OUT/<strategy>-r<r>/, 2 workers); its document is saved as study.json there. Then
# scripts/study/summarize_planner.py: the CPU at which the error first reached 2 % and 1 %, the ratio
# planned/uniform, a table and a plot in docs/validation/. About 700 CPU seconds (30 minutes on 2 busy cores).
#   scripts/study-planner.sh [--smoke]
# Resumable: a study whose study.json exists (and has ended) is not run again; a store with a running study
# is resumed by its daemon. The full study runs copies of wgserverd and wgsim ($OUT/bin) so that a rebuild
# while it runs changes nothing.
# Env: WGSIM, WGSERVERD (binaries), OUT (result dir), PYTHON.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SMOKE=0; [ "${1:-}" = "--smoke" ] && SMOKE=1
WGSIM=${WGSIM:-$ROOT/build/common/wgsim}
WGSERVERD=${WGSERVERD:-$ROOT/build/server/wgserverd}
PY=${PYTHON:-/usr/bin/python3}
STRATEGIES="planned uniform"
if [ $SMOKE = 1 ]; then
  OUT=${OUT:-$ROOT/out/smoke/planner}; DOC=$OUT; REPS="1"
  POINT='{"phi": 0.7, "eps": 0.05, "L": 8, "strain": 1, "strain_skip": 0.5, "snapshots": 10}'
  RATES="[0.05, 0.1, 0.2]"; TARGET=0.2; BUDGET=200; LEVELS=0.3,0.2
  ANALYSIS='{"threshold": 1000}'  # every snapshot accepted: at L = 8 the filter would reject most
else
  OUT=${OUT:-$ROOT/out/studies/planner}; DOC=$ROOT/docs/validation; REPS="1 2 3"
  POINT='{"phi": 0.78, "eps": 0.05, "L": 20, "strain": 10, "strain_skip": 4, "snapshots": 150}'
  RATES='[0.02, 0.05, 0.1]'; TARGET=0.01; BUDGET=3000; LEVELS=0.02,0.01
  ANALYSIS='{}'
fi
WORKERS=2
mkdir -p "$OUT" "$DOC"
for exe in "$WGSIM" "$WGSERVERD"; do [ -x "$exe" ] || { echo "study-planner: $exe is not built" >&2; exit 1; }; done
if [ $SMOKE = 0 ]; then
  if [ ! -x "$OUT/bin/wgserverd" ] || [ ! -x "$OUT/bin/wgsim" ]; then
    mkdir -p "$OUT/bin"
    cp "$WGSERVERD" "$OUT/bin/wgserverd.tmp" && mv "$OUT/bin/wgserverd.tmp" "$OUT/bin/wgserverd"
    cp "$WGSIM" "$OUT/bin/wgsim.tmp" && mv "$OUT/bin/wgsim.tmp" "$OUT/bin/wgsim"
  fi
  WGSIM=$OUT/bin/wgsim WGSERVERD=$OUT/bin/wgserverd
fi

say() { printf '%s %s\n' "$(date +%H:%M:%S)" "$*"; }
DAEMON_PID=
stop_daemon() {
  if [ -n "$DAEMON_PID" ] && kill -0 "$DAEMON_PID" 2>/dev/null; then
    kill "$DAEMON_PID"
    wait "$DAEMON_PID" 2>/dev/null || true
  fi
  DAEMON_PID=
}
trap stop_daemon EXIT

# One study: a fresh daemon on $dir's store, the study posted (or found there), waited for, saved.
run_study() {
  local strategy=$1 rep=$2 dir=$OUT/$1-r$2 first_seed=$((1000 * $2))
  if [ -s "$dir/study.json" ] && [ "$(jq -r .state "$dir/study.json")" != running ]; then
    say "$strategy r$rep: done before ($(jq -r '.state + ", " + (.cpu_spent|tostring) + " CPU s"' "$dir/study.json"))"
    return
  fi
  mkdir -p "$dir"
  rm -f "$dir/port"
  "$WGSERVERD" --db "$dir/wetgran.db" --listen 127.0.0.1:0 --port-file "$dir/port" --workers $WORKERS \
    --work-dir "$dir/work" --wgsim "$WGSIM" --web-root "$ROOT/web" --log-level info \
    >>"$dir/daemon.log" 2>&1 </dev/null &
  DAEMON_PID=$!
  for _ in $(seq 1 300); do
    [ -s "$dir/port" ] && break
    if ! kill -0 "$DAEMON_PID" 2>/dev/null; then
      echo "study-planner: wgserverd exited; $dir/daemon.log:" >&2
      tail "$dir/daemon.log" >&2
      exit 1
    fi
    sleep 0.1
  done
  local url="http://127.0.0.1:$(cat "$dir/port")" id
  id=$(curl -sf "$url/v1/studies" | jq -r '.studies[0].id // empty')
  if [ -z "$id" ]; then
    local body
    body=$(jq -n --argjson point "$POINT" --argjson rates "$RATES" --argjson analysis "$ANALYSIS" \
      --arg strategy "$strategy" --argjson first_seed $first_seed --argjson target $TARGET --argjson budget $BUDGET \
      '{point: $point, target: {sigma_a_rel_err: $target}, budget: {cpu_seconds: $budget},
        design: {shear_rates: $rates, seeds_per_rate: 3, strategy: $strategy, first_seed: $first_seed},
        analysis: $analysis}')
    id=$(curl -sf -X POST -H 'Content-Type: application/json' -d "$body" "$url/v1/studies" | jq -r .id)
    say "$strategy r$rep: study $id posted (seeds from $first_seed)"
  else
    say "$strategy r$rep: study $id resumed from $dir/wetgran.db"
  fi
  local doc state last=
  while :; do
    doc=$(curl -sf "$url/v1/studies/$id")
    state=$(jq -r .state <<<"$doc")
    local line
    line=$(jq -r '"\(.state): \(.counts.done) done, \(.counts.running) running, \(.cpu_spent|floor) CPU s, err " +
      (if .sigma_a_err then "\(.sigma_a_err / (.sigma_a | if . < 0 then -. else . end) * 1e4 | round / 100) %"
       else "-" end)' <<<"$doc")
    [ "$line" != "$last" ] && say "$strategy r$rep: $line"
    last=$line
    [ "$state" != running ] && break
    sleep 2
  done
  printf '%s\n' "$doc" >"$dir/study.json.tmp" && mv "$dir/study.json.tmp" "$dir/study.json"
  stop_daemon
}

START=$(date +%s)
for rep in $REPS; do
  for strategy in $STRATEGIES; do run_study "$strategy" "$rep"; done
done
say "studies done in $(($(date +%s) - START)) s wall"
"$PY" "$ROOT/scripts/study/summarize_planner.py" "$OUT" "$DOC" --levels "$LEVELS" $([ $SMOKE = 1 ] && echo --no-plot)
