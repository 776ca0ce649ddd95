#!/usr/bin/env bash
# Study (docs/validation.md, Stress control): the thresholds of the stress protocol and its flow curve against
# the rate-controlled one, through a real wgserverd, at phi 0.78, eps 0.05, L 20 (the paper's point), then
# phi 0.70 and 0.83 (same eps, L). Per point (scripts/study/stress_study.py drives it; the brackets are the
# daemon's, GET /v1/stress-flow, the critical force's rule at the longest hold of the runs):
#   - sigma_y: held stresses from rest, sigma_a^stress: held stresses after a ramp from 4 sigma_ref down over
#     50 tau; a starting grid of 0.5 ... 2 sigma_ref (sigma_ref: the rate-controlled sigma_a of
#     docs/validation.md §1.1 and §1.2, only the grid's scale) x 3 seeds at hold 200 tau, grown, bisected to a
#     relative width of 0.1 and the ends' holds doubled until no verdict at the ends changes (at most 1600 tau);
#   - the flow curve under stress control: from rest at 1.25 ... 4 sigma_ref, 2 seeds, 1000 tau, measured
#     from 300 tau;
#   - the rate-controlled flow curve: study-flow-curves.sh's rates and protocol (strain 10 from 4, 150
#     snapshots), SHEAR_SEEDS seeds (default 4).
# The daemon (--workers 1, nice 19; the smoke form's: 2 workers at the caller's priority, a test) and the
# binaries it runs are copied into $OUT/bin at the first start, so a rebuild does not change a study under way. Resumable: rerun the script and the daemon restarts on its store;
# each pass reads what the store has and submits only what is missing (identical runs are served, not rerun).
# CPU: a budget of 600 CPU-s per threshold; expected about 0.15 CPU-hours per point with the shear sweep (a
# held run at L 20 costs 0.0076 CPU-s per tau).
#   scripts/study-stress.sh [--smoke] [--report-only]
#   --smoke: one point at L 10 with short holds (about 5 CPU-s); fails unless both thresholds are bracketed
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SMOKE=0; REPORT_ONLY=0
for a in "$@"; do case $a in
  --smoke) SMOKE=1 ;; --report-only) REPORT_ONLY=1 ;;
  *) echo "study-stress: unknown option $a (allowed: --smoke, --report-only)" >&2; exit 2 ;;
esac; done
PY=${PYTHON:-/usr/bin/python3}
BUILD=${BUILD:-$ROOT/build}
if [ $SMOKE = 1 ]; then
  OUT=${OUT:-$ROOT/out/smoke/stress}; DOC=$OUT
  POINTS="0.8:0.05:10:0.1:0"; WORKERS=2; NICE=0
  DRIVE="--grid 0.5,2 --seeds 2 --hold 40 --hold-max 160 --hold-ramp 10 --width 0.5 --budget 60 --snapshots 5
         --arrest-window 10 --flow 1,3 --flow-time 60 --flow-skip 20 --flow-seeds 1
         --shear-rates 0.05,0.1,0.2 --shear-seeds 2"
  SHEAR_OPTS='{"strain": 2, "strain_skip": 0.5, "snapshots": 10}'; POLL=1
else
  OUT=${OUT:-$ROOT/out/studies/stress}; DOC=$ROOT/docs/validation
  # phi:eps:L:sigma_ref:priority, the paper's point first
  POINTS="0.78:0.05:20:0.0885:30 0.70:0.05:20:0.0519:20 0.83:0.05:20:0.179:10"; WORKERS=1; NICE=19
  DRIVE="--grid 0.5,0.71,1,1.41,2 --seeds 3 --hold 200 --hold-max 12800 --hold-ramp 50 --width 0.1 --budget 600
         --snapshots 11 --flow 1.25,1.5,2,3,4 --flow-time 1000 --flow-skip 300 --flow-seeds 2
         --shear-rates 0.005,0.01,0.02,0.04,0.07,0.1 --shear-seeds ${SHEAR_SEEDS:-4}"
  SHEAR_OPTS='{"strain": 10, "strain_skip": 4, "snapshots": 150}'; POLL=30
fi
[ $SMOKE = 1 ] && rm -rf "$OUT"   # the smoke form starts afresh, with this build's binaries
mkdir -p "$OUT/bin" "$DOC"
DB="$OUT/stress.db"; PORT_FILE="$OUT/port"; PID_FILE="$OUT/wgserverd.pid"; LOG="$OUT/wgserverd.log"
for b in server/wgserverd client/wgclient common/wgsim; do
  [ -x "$OUT/bin/$(basename $b)" ] || cp "$BUILD/$b" "$OUT/bin/"
done

alive() { [ -f "$PID_FILE" ] && kill -0 "$(cat "$PID_FILE")" 2>/dev/null; }
STARTED=0
if ! alive; then
  STARTED=1
  rm -f "$PORT_FILE"
  nice -n $NICE "$OUT/bin/wgserverd" --db "$DB" --listen 127.0.0.1:0 --port-file "$PORT_FILE" --workers $WORKERS \
    --wgsim "$OUT/bin/wgsim" --log-level warn >> "$LOG" 2>&1 &
  echo $! > "$PID_FILE"
  # Under the kernel's autogroup scheduling nice acts within the caller's session: the study yields to the
  # caller's other work, and its session competes with other sessions as any session does (the session's
  # group is left as it is: lowering it would lower the caller's shell and builds too).
  for _ in $(seq 100); do [ -s "$PORT_FILE" ] && break; sleep 0.1; done
  [ -s "$PORT_FILE" ] || { echo "study-stress: wgserverd did not start; its log ($LOG):" >&2; tail -20 "$LOG" >&2; exit 1; }
fi
# A daemon this run started is stopped at its end (a rerun restarts it); one already running is left running.
[ $STARTED = 1 ] && trap 'kill "$(cat "$PID_FILE")" 2>/dev/null || true' EXIT
export WETGRAN_SERVER="http://127.0.0.1:$(cat "$PORT_FILE")"
echo "study-stress: daemon at $WETGRAN_SERVER (store $DB, log $LOG)" >&2

POINT_ARGS=""; for pt in $POINTS; do POINT_ARGS="$POINT_ARGS --point $pt"; done
if [ $REPORT_ONLY = 0 ]; then
  while :; do
    # shellcheck disable=SC2086
    # a pass that fails (a daemon too busy to answer in time) is tried again at the next poll
    line=$("$PY" "$ROOT/scripts/study/stress_study.py" $POINT_ARGS $DRIVE --shear-opts "$SHEAR_OPTS") ||
      { echo "study-stress: the pass failed; again in $POLL s" >&2; sleep $POLL; continue; }
    pending=$("$PY" -c 'import json,sys; print(json.loads(sys.argv[1])["pending"])' "$line")
    [ "$pending" = 0 ] && break
    echo "study-stress: $(date +%H:%M:%S) runs submitted or in flight: $pending" >&2
    sleep $POLL
  done
fi
# shellcheck disable=SC2086
"$PY" "$ROOT/scripts/study/summarize_stress.py" $([ $SMOKE = 1 ] && echo --check) --out "$OUT" --doc "$DOC" \
  $POINT_ARGS $DRIVE --shear-opts "$SHEAR_OPTS"
echo "study-stress: tables in $DOC" >&2
