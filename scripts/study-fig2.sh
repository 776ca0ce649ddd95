#!/usr/bin/env bash
# Study 8 (docs/validation.md §4): the paper's Fig. 2 families with the service's own critical force, the
# sustaining force of held runs, measured by critical-force studies through a real wgserverd:
#   (b) L = 18, eps in {0.01, 0.05}, phi in {0.60, 0.65, 0.70, 0.75, 0.82}
#   (c) L = 18, phi = 0.70, eps in {1e-4, 1e-3, 1e-2, 0.05, 0.1}
#   (a) eps = 0.01, phi in {0.70, 0.82}, L in {12, 18, 24, 36}
# (in that order: the L = 18 points first, the large boxes last), and with --hardness
#   (d) L = 18, phi = 0.70, eps in {1e-4, 1e-3}, C in {1e3, 1e5, 1e6} beside the C = 1e4 of (c); eps = 1e-2 at
#       C = 1e6 as a control; the seed's literal exponent alpha = 1/2 at C = 1e4, eps 1e-4 and 1e-3
# (a point phi:eps:L[:C:alpha]; without C and alpha the defaults 1e4 and 3/2). Per point one critical-force study
# (docs/analysis.md, Critical-force studies): range ramp from 4 F_pred to 0 over 2000 L/18 tau, held runs
# after a 200 tau ramp down from there, first hold 1000 tau (doubled until no verdict at the bracket's ends
# changes), 3 seeds at the ends, target width 0.1, arrest_window 50 tau (a flow below 0.02 D/tau is
# arrested). F_pred = 8 eps nu_theory / L (Eq. 2, B = 0.20) only sets the range. Shear runs at the L = 18
# points (gamma-dot 0.01, 0.02, 0.04 x 3 seeds, strain 10, the paper's protocol) give nu_shear. At three
# points, forces held from rest (k x the study's F_c, k = 0.8 ... 2) test hysteresis: start-up against
# sustaining (submitted as soon as the point's study has ended).
# The daemon and the binaries it runs are copied into $OUT/bin at the first start, so a rebuild of the tree
# does not change a study under way; the daemon runs at nice 19 in a session of its own, whose autogroup is lowered too.
# Resumable: rerun the script and the daemon restarts on its store, every study continues from its stored
# runs, nothing is submitted twice (a study per point is created once, its id kept in $OUT/studies/; runs
# already stored are served, not rerun).
#   scripts/study-fig2.sh [--smoke] [--hardness] [--submit-only] [--report-only]
#   --smoke: two points at L = 10 with short holds (~10 CPU-s, 40 s); fails unless every study ended with an F_c
#   --submit-only: start the daemon and submit, do not wait   --report-only: only write the tables
# CPU: a budget per point, 1500 CPU-s at L <= 18, 4000 at L = 24, 10000 at L = 36, times (C/1e4)^0.4 (the
# collision time, hence dt, goes as C^-0.4 for Hertz disks) (what each spent is in the table); the shear
# runs about 600 CPU-s, more with --hardness.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SMOKE=0; SUBMIT_ONLY=0; REPORT_ONLY=0; HARDNESS=0
for a in "$@"; do case $a in
  --smoke) SMOKE=1 ;; --hardness) HARDNESS=1 ;; --submit-only) SUBMIT_ONLY=1 ;; --report-only) REPORT_ONLY=1 ;;
  *) echo "study-fig2: unknown option $a (allowed: --smoke, --hardness, --submit-only, --report-only)" >&2; exit 2 ;;
esac; done
PY=${PYTHON:-/usr/bin/python3}
BUILD=${BUILD:-$ROOT/build}
if [ $SMOKE = 1 ]; then
  OUT=${OUT:-$ROOT/out/smoke/fig2}; DOC=$OUT
  POINTS="0.80:0.05:10 0.75:0.05:10"
  [ $HARDNESS = 1 ] && POINTS="$POINTS 0.80:0.05:10:3e4:1.5"
  SHEAR_POINTS="0.80:0.05:10"; SHEAR_RATES="0.05,0.1,0.2"; SHEAR_OPTS="--strain 2 --strain-skip 0.5 --snapshots 10"
  REST_POINTS="0.80:0.05:10"; REST_K="1 2"
  RAMP=200; HOLD=60; HOLD_RAMP=20; WINDOW=10; SEEDS=2; WIDTH=0.5; SNAP=5; BUDGET_SCALE=0.02
else
  OUT=${OUT:-$ROOT/out/studies/fig2}; DOC=$ROOT/docs/validation
  POINTS=""
  for e in 0.01 0.05; do for p in 0.60 0.65 0.70 0.75 0.82; do POINTS="$POINTS $p:$e:18"; done; done
  for e in 0.0001 0.001 0.1; do POINTS="$POINTS 0.70:$e:18"; done
  for L in 12 24 36; do for p in 0.70 0.82; do POINTS="$POINTS $p:0.01:$L"; done; done
  if [ $HARDNESS = 1 ]; then
    for e in 0.0001 0.001; do for c in 1e3 1e5 1e6; do POINTS="$POINTS 0.70:$e:18:$c:1.5"; done; done
    POINTS="$POINTS 0.70:0.01:18:1e6:1.5 0.70:0.0001:18:1e4:0.5 0.70:0.001:18:1e4:0.5"
  fi
  SHEAR_POINTS=$(for pt in $POINTS; do IFS=: read -r _ _ L _ <<<"$pt"; if [ "$L" = 18 ]; then echo "$pt"; fi; done | tr '\n' ' ')
  SHEAR_RATES="0.01,0.02,0.04"; SHEAR_OPTS="--strain 10 --strain-skip 4 --snapshots 150"
  REST_POINTS="0.70:0.01:18 0.75:0.01:18 0.70:0.05:18"; REST_K="0.8 1 1.1 1.25 1.5 2"
  RAMP=2000; HOLD=1000; HOLD_RAMP=200; WINDOW=50; SEEDS=3; WIDTH=0.1; SNAP=20; BUDGET_SCALE=1
fi
[ $SMOKE = 1 ] && rm -rf "$OUT"   # the smoke form starts afresh, with this build's binaries
mkdir -p "$OUT/studies" "$OUT/bin" "$DOC"
DB="$OUT/fig2.db"; PORT_FILE="$OUT/port"; PID_FILE="$OUT/wgserverd.pid"; LOG="$OUT/wgserverd.log"

# The binaries of this study (copied once; delete $OUT/bin to take a new build, with a new store).
for b in server/wgserverd client/wgclient common/wgsim; do
  [ -x "$OUT/bin/$(basename $b)" ] || cp "$BUILD/$b" "$OUT/bin/"
done
WGC="$OUT/bin/wgclient"

alive() { [ -f "$PID_FILE" ] && kill -0 "$(cat "$PID_FILE")" 2>/dev/null; }
STARTED=0
start_daemon() {
  alive && return 0
  STARTED=1
  rm -f "$PORT_FILE"
  # With the kernel's autogroup scheduling, nice acts only within a session: the daemon has a session of its
  # own (setsid), whose group it lowers itself, so that the study takes only what other sessions leave -- and
  # the caller's session (a shell, CTest) keeps its priority. The new session writes its own pid and group:
  # under job control setsid forks, and $! would be a parent still in the caller's session.
  setsid bash -c 'echo $$ > "$1"; echo 19 > /proc/self/autogroup 2>/dev/null || true; shift; exec nice -n 19 "$@"' \
    _ "$PID_FILE" "$OUT/bin/wgserverd" --db "$DB" --listen 127.0.0.1:0 --port-file "$PORT_FILE" --workers 2 \
    --wgsim "$OUT/bin/wgsim" --web-root "$ROOT/web" --log-level warn >> "$LOG" 2>&1 &
  for _ in $(seq 100); do [ -s "$PORT_FILE" ] && return 0; sleep 0.1; done
  echo "study-fig2: wgserverd did not start; its log ($LOG):" >&2; tail -20 "$LOG" >&2; exit 1
}
start_daemon
# A daemon this run started is stopped at its end (a rerun restarts it); one already running is left running.
[ $STARTED = 1 ] && trap 'kill "$(cat "$PID_FILE")" 2>/dev/null || true' EXIT
export WETGRAN_SERVER="http://127.0.0.1:$(cat "$PORT_FILE")"
echo "study-fig2: daemon at $WETGRAN_SERVER (store $DB, log $LOG)" >&2

tag() { echo "phi$1_eps$2_L$3${4:+_C$4_alpha$5}"; }
# The range of a point: 4 F_pred, F_pred = 8 eps nu_theory / L (theory.h's formula, B = 0.20).
f_range() { "$PY" -c 'import math,sys
phi,eps,L=map(float,sys.argv[1:4])
print("%.6g" % (4*8*eps*0.2*math.sqrt(phi/(0.84-phi))*-math.log(4*eps/3)/L))' "$1" "$2" "$3"; }
budget() { "$PY" -c 'import sys; L=float(sys.argv[1]); s=float(sys.argv[2]); c=float(sys.argv[3] or 1e4)
print("%.0f" % (s*(1500 if L <= 18 else 4000 if L <= 24 else 10000)*(c/1e4)**0.4))' "$1" "$BUDGET_SCALE" "${2:-}"; }
point_opts() { echo "--phi $1 --eps $2 --L $3 --snapshots $SNAP --arrest-window $WINDOW${4:+ --C $4 --alpha $5}"; }

submit_all() {
  for pt in $POINTS; do IFS=: read -r p e L C A <<<"$pt"
    local f="$OUT/studies/$(tag $p $e $L $C $A).id"
    [ -s "$f" ] && continue
    local T=$(( RAMP * ${L%.*} / 18 ))
    # the hardness points (d) after the Fig. 2 families: their runs are the dearest
    "$WGC" -q study create --kind critical-force --priority "$([ -n "$C" ] && echo -1 || echo 0)" \
      $(point_opts $p $e $L $C $A) --budget-cpu "$(budget $L $C)" \
      --target-width $WIDTH --seeds $SEEDS --ramp-force-start "$(f_range $p $e $L)" --ramp-time $T \
      --hold-time $HOLD --hold-ramp-time $HOLD_RAMP > "$f.tmp"
    mv "$f.tmp" "$f"
    echo "study-fig2: $(tag $p $e $L $C $A): study $(cat "$f")" >&2
  done
  local sp=""; for pt in $SHEAR_POINTS; do sp="$sp $pt"; done
  for pt in $sp; do IFS=: read -r p e L C A <<<"$pt"
    local f="$OUT/studies/shear_$(tag $p $e $L $C $A).id"
    [ -s "$f" ] && continue
    "$WGC" -q sweep --priority "$([ -n "$C" ] && echo -1 || echo 0)" --phi $p --eps $e --L $L \
      ${C:+--C $C --alpha $A} --shear-rate $SHEAR_RATES --seeds 3 $SHEAR_OPTS > "$f.tmp"
    mv "$f.tmp" "$f"
  done
}

# Forces held from rest at k x the study's F_c, once the study has ended with an F_c.
submit_rest() {
  for pt in $REST_POINTS; do IFS=: read -r p e L <<<"$pt"
    local f="$OUT/studies/rest_$(tag $p $e $L).id"
    [ -s "$f" ] && continue
    local id; id=$(cat "$OUT/studies/$(tag $p $e $L).id")
    local doc; doc=$("$WGC" --json study status "$id" 2>/dev/null || true)
    local fc; fc=$("$PY" -c 'import json,sys
d=json.loads(sys.argv[1] or "{}")
print(d["F_c"] if d.get("state") not in (None,"running") and d.get("F_c") else "")' "$doc")
    [ -n "$fc" ] || continue
    local forces; forces=$("$PY" -c 'import sys; fc=float(sys.argv[1]); print(",".join("%.6g" % (fc*float(k)) for k in sys.argv[2:]))' "$fc" $REST_K)
    local T=$(( HOLD * 4 ))
    "$WGC" -q sweep --protocol cosine $(point_opts $p $e $L) --force-amplitude "$forces" --seeds 2 \
      --param time=$T --param time_skip=$((T / 2)) > "$f.tmp"
    mv "$f.tmp" "$f"
    echo "study-fig2: $(tag $p $e $L): from rest at $forces (sweep $(cat "$f"))" >&2
  done
}

running() { "$WGC" --json study list | "$PY" -c 'import json,sys
print(sum(1 for s in json.load(sys.stdin) if s.get("state") == "running"))'; }
queued() { "$PY" -c 'import json,os,urllib.request
h=json.load(urllib.request.urlopen(os.environ["WETGRAN_SERVER"]+"/v1/health"))
r=h.get("runs") or {}; print(int(r.get("queued",0))+int(r.get("running",0)))'; }

if [ $REPORT_ONLY = 0 ]; then
  submit_all
  submit_rest
  [ $SUBMIT_ONLY = 1 ] && { echo "study-fig2: submitted; rerun without --submit-only to wait and report" >&2; exit 0; }
  while :; do
    r=$(running); q=$(queued)
    # the forces from rest of every point whose study has ended with an F_c, once
    submit_rest
    # every study has ended and every run is in (a rest point without its sweep ended without F_c)
    [ "$r" = 0 ] && [ "$(queued)" = 0 ] && break
    echo "study-fig2: $(date +%H:%M:%S) studies running $r, runs queued or running $q" >&2
    sleep $([ $SMOKE = 1 ] && echo 2 || echo 60)
  done
fi

WGSERVER=$WETGRAN_SERVER "$PY" "$ROOT/scripts/study/summarize_fig2.py" $([ $SMOKE = 1 ] && echo --check) "$OUT" "$DOC" $POINTS
echo "study-fig2: tables in $DOC" >&2
