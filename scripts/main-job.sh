#!/usr/bin/env bash
# The README's main job, run from the repo root on a fresh Debian 12 machine (as root or with sudo):
#   1. installs the dependencies and builds (scripts/install-deps.sh, scripts/build.sh -> build/);
#   2. starts wgserverd on ./wetgran.db at 127.0.0.1:8080 in the background, unless a daemon already
#      answers /v1/health there (its PID goes to build/wgserverd.pid, its log to build/wgserverd.log);
#   3. runs a small sweep at phi = 0.78, eps = 0.05, L = 20 over 3 shear rates x 4 seeds (the paper's
#      protocol shortened to 50 snapshots; about a minute of CPU time), waiting with a progress bar;
#   4. prints the arrest-stress fit next to the paper's value (sigma_a = 0.09; theory n_a nu eps ~ 0.094);
#   5. leaves the daemon running and says where the results page is and how to stop the daemon.
# Run again, it reuses the stored runs (the daemon deduplicates identical runs) and finishes at once.
#
# Environment: WETGRAN_LISTEN (default 127.0.0.1:8080), WETGRAN_DB (./wetgran.db), BUILD_DIR (build),
# WETGRAN_WORKERS (nproc), SKIP_INSTALL=1 / SKIP_BUILD=1 to reuse what is there.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
LISTEN=${WETGRAN_LISTEN:-127.0.0.1:8080}
DB=${WETGRAN_DB:-$ROOT/wetgran.db}
WORKERS=${WETGRAN_WORKERS:-$(nproc)}
URL="http://$LISTEN"
PID_FILE="$BUILD_DIR/wgserverd.pid"
LOG_FILE="$BUILD_DIR/wgserverd.log"

# The sweep: 3 shear rates (the fit a + b*gd^2 needs 3) x 4 seeds. A run's cost scales as
# strain / shear_rate (L = 20, strain 10: ~4 CPU s at gd = 0.05, ~10 s at 0.02).
PHI=0.78 EPS=0.05 L=20
RATES=0.02,0.05,0.1
SEEDS=4
PROTOCOL=(--strain 10 --strain-skip 4 --snapshots 50)

say() { printf '\n== %s\n' "$*" >&2; }

if [ "${SKIP_INSTALL:-0}" != 1 ]; then
  say "installing dependencies (scripts/install-deps.sh)"
  "$ROOT/scripts/install-deps.sh"
fi
if [ "${SKIP_BUILD:-0}" != 1 ]; then
  say "building into $BUILD_DIR (scripts/build.sh)"
  BUILD_DIR="$BUILD_DIR" "$ROOT/scripts/build.sh"
fi
WGSERVERD="$BUILD_DIR/server/wgserverd"
WGCLIENT="$BUILD_DIR/client/wgclient"
for exe in "$WGSERVERD" "$WGCLIENT"; do
  [ -x "$exe" ] || { echo "main-job: $exe was not built" >&2; exit 1; }
done
client() { "$WGCLIENT" --server "$URL" "$@"; }

# A daemon already answering is reused (its store may be another file than $DB).
if client -q health >/dev/null 2>&1; then
  say "a wetgran daemon already answers at $URL: using it"
  client health
  STARTED=0
else
  say "starting wgserverd on $DB at $URL with $WORKERS workers"
  # setsid + nohup: the daemon outlives this script and the terminal it runs in.
  setsid nohup "$WGSERVERD" --db "$DB" --listen "$LISTEN" --workers "$WORKERS" \
    >"$LOG_FILE" 2>&1 </dev/null &
  echo $! >"$PID_FILE"
  for _ in $(seq 1 150); do
    client -q health >/dev/null 2>&1 && break
    if ! kill -0 "$(cat "$PID_FILE")" 2>/dev/null; then
      echo "main-job: wgserverd exited at start; its log ($LOG_FILE):" >&2
      cat "$LOG_FILE" >&2
      exit 1
    fi
    sleep 0.2
  done
  client health
  STARTED=1
fi

say "sweep: phi=$PHI eps=$EPS L=$L shear rates $RATES, $SEEDS seeds, ${PROTOCOL[*]}"
client sweep --phi "$PHI" --eps "$EPS" --L "$L" --shear-rate "$RATES" --seeds "$SEEDS" "${PROTOCOL[@]}" --wait

say "arrest-stress fit at phi=$PHI eps=$EPS L=$L (paper, PRE 91, 062201: sigma_a = 0.09; theory n_a nu eps ~ 0.094)"
fit_rc=0
FIT=$(client fit --phi "$PHI" --eps "$EPS" --L "$L") || fit_rc=$?
printf '%s\n' "$FIT"

say "sigma_a under the two readings of the uniform-shear filter (docs/analysis.md), instantaneous and window-averaged"
for reading in "--filter local" "--filter amplitude" "--filter local --window" "--filter amplitude --window"; do
  # shellcheck disable=SC2086
  line=$(client fit --phi "$PHI" --eps "$EPS" --L "$L" $reading 2>/dev/null | grep -m1 '^sigma_a = ' | cut -d'(' -f1) || true
  printf '  %-28s %s\n' "$reading" "${line:-no fit}"
done

say "done"
SIGMA_LINE=$(printf '%s\n' "$FIT" | grep -m1 '^sigma_a = ' || true)
[ -n "$SIGMA_LINE" ] && echo "Arrest stress: $SIGMA_LINE"
echo "Results page:  $URL/"
echo "Command line:  $WGCLIENT --server $URL status | fit --phi $PHI --eps $EPS --L $L | bands --eps $EPS --L $L"
if [ "$STARTED" = 1 ]; then
  echo "The daemon keeps running (PID $(cat "$PID_FILE"), saved in $PID_FILE; log $LOG_FILE)."
  echo "Stop it with:  kill \$(cat $PID_FILE)"
elif [ -f "$PID_FILE" ] && kill -0 "$(cat "$PID_FILE")" 2>/dev/null; then
  echo "The daemon was already running (PID $(cat "$PID_FILE"), saved in $PID_FILE)."
  echo "Stop it with:  kill \$(cat $PID_FILE)"
else
  echo "The daemon was already running and was not started by this script; stop it where it was started."
fi
exit "$fit_rc"
