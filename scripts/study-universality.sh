#!/usr/bin/env bash
# Study 7 (docs/validation.md §4): the cosine protocol's critical force F_c = 8 eps nu / L and the
# universality of nu (paper §II, Eq. 2, Fig. 2). Three families:
#   (a) eps = 0.01, phi in {0.70, 0.82}, L in {12, 18, 24, 36}
#   (b) L = 18, eps in {0.01, 0.05}, phi in {0.60, 0.65, 0.70, 0.75, 0.82}
#   (c) L = 18, phi = 0.70, eps in {1e-4, 1e-3, 1e-2, 0.05, 0.1}
# Per point, SEEDS decreasing ramps from F0 = 3 F_pred to 0 over RAMP x L/18 tau (the flow's inertia grows
# with L), F_pred = 8 eps nu_theory / L with nu_theory of Eq. 2 (B = 0.20): the formula only sets the scan
# range; a ramp that never flows, or does not arrest by its end, is reported and not used.
# Checks: a second ramp rate (2 x RAMP) at two points; fixed-force runs at one point, from a flowing start
# (a ramp from F0 down to k F_c within RAMP/10, then held) and from rest (hysteresis), k around the
# measured F_c; held forces k x F_c(ramp) for QS_TIME at three points (stage 3, the sustained bracket); shear runs at six (phi, eps) points of L = 18 for nu_shear (the gamma-dot -> 0 value of
# the shear runs' nu).
# Resumable (each run is a file; an existing result is kept). About 81 CPU-minutes (45 minutes on 2 cores;
# the held runs of stage 3 are 33 of them).
#   scripts/study-universality.sh [--smoke]     (--smoke: 2 points at L = 10, short ramps: ~30 s)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SMOKE=0; [ "${1:-}" = "--smoke" ] && SMOKE=1
WGSIM=${WGSIM:-$ROOT/build/common/wgsim}
PY=${PYTHON:-/usr/bin/python3}
if [ $SMOKE = 1 ]; then
  OUT=${OUT:-$ROOT/out/smoke/universality}; DOC=$OUT
  POINTS="0.75:0.05:10 0.80:0.05:10"        # phi:eps:L
  CHECK_RATE="0.80:0.05:10"; FIXED="0.80:0.05:10"; SHEAR_POINTS="0.80:0.05:10"
  RAMP=400; SEEDS="1 2"; SNAP=20; FIXED_TIME=300; WINDOW=10
  SHEAR_RATES="0.05 0.1 0.2"; SHEAR_PROTO="--L 10 --strain 2 --strain-skip 0.5 --snapshots 10"
  QS_POINTS="0.80:0.05:10"; QS_K="1.3 2"; QS_SEEDS="1"; QS_TIME=400
else
  OUT=${OUT:-$ROOT/out/studies/universality}; DOC=$ROOT/docs/validation
  POINTS=""
  for L in 12 18 24 36; do for p in 0.70 0.82; do POINTS="$POINTS $p:0.01:$L"; done; done
  for e in 0.01 0.05; do for p in 0.60 0.65 0.70 0.75 0.82; do POINTS="$POINTS $p:$e:18"; done; done
  for e in 0.0001 0.001 0.01 0.05 0.1; do POINTS="$POINTS 0.70:$e:18"; done
  POINTS=$(echo $POINTS | tr ' ' '\n' | awk '!seen[$0]++' | tr '\n' ' ')
  CHECK_RATE="0.70:0.01:18 0.82:0.01:18"; FIXED="0.70:0.01:18"
  SHEAR_POINTS="0.70:0.01:18 0.70:0.05:18 0.82:0.01:18 0.60:0.05:18 0.75:0.05:18 0.65:0.05:18"
  RAMP=2000; SEEDS="1 2 3"; SNAP=100; FIXED_TIME=1500; WINDOW=20
  SHEAR_RATES="0.01 0.02 0.04"; SHEAR_PROTO="--L 18 --strain 10 --strain-skip 4 --snapshots 150"
  QS_POINTS="0.70:0.01:18 0.82:0.01:18 0.70:0.01:36"; QS_K="1.3 1.6 2 2.5"; QS_SEEDS="1 2"; QS_TIME=6000
fi
mkdir -p "$OUT" "$DOC"
GRID="$ROOT/scripts/study/run-grid.sh"
tag() { echo "phi$1_eps$2_L$3"; }
# F_pred of a point (scan range only; the formula is analysis/theory.h's: nu = -B sqrt(phi/(0.84-phi)) ln(4 eps/3)).
f_pred() { "$PY" -c 'import math,sys
phi,eps,L=map(float,sys.argv[1:4])
print(repr(8*eps*0.2*math.sqrt(phi/(0.84-phi))*-math.log(4*eps/3)/L))' "$1" "$2" "$3"; }
# The mean arrest force of the ramp results given (empty when none arrested after flowing).
mean_arrest() { "$PY" -c 'import json,sys
f=[]
for p in sys.argv[1:]:
    try: a=json.load(open(p)).get("summary",{}).get("arrest") or {}
    except (OSError,ValueError): continue
    if a.get("arrested") and a.get("time"): f.append(a["force"])
print(repr(sum(f)/len(f)) if f else "")' "$@"; }
mul() { "$PY" -c "import sys; print(repr(float(sys.argv[1]) * float(sys.argv[2])))" "$1" "$2"; }
ramp_len() { echo $(( $1 * $2 / 18 )); }  # RAMP x L / 18 (integer tau)
base() { echo "--protocol cosine --phi $1 --eps $2 --L $3 --snapshots $SNAP --arrest-window $WINDOW"; }
# Sets, for the point phi:eps:L, t (its tag), f0 (the ramps' start force) and T (the measuring ramps' length).
point() { IFS=: read -r p e L <<<"$1"; t=$(tag $p $e $L); f0=$(mul "$(f_pred $p $e $L)" 3); T=$(ramp_len $RAMP ${L%.*}); }

# Stage 1: the measuring ramps, and the second ramp rate.
for pt in $POINTS; do point "$pt"
  for s in $SEEDS; do
    echo "ramp_${t}_T${T}_s$s $(base $p $e $L) --seed $s --force-start $f0 --force-amplitude 0 --ramp-time $T --time $T --time-skip 0"
  done
  if [[ " $CHECK_RATE " == *" $pt "* ]]; then
    for s in $SEEDS; do
      echo "ramp_${t}_T$((2 * T))_s$s $(base $p $e $L) --seed $s --force-start $f0 --force-amplitude 0 --ramp-time $((2 * T)) --time $((2 * T)) --time-skip 0"
    done
  fi
done | OUT=$OUT WGSIM=$WGSIM "$GRID"

# Stage 2: fixed forces around the measured F_c.
for pt in $FIXED; do point "$pt"
  fc=$(mean_arrest "$OUT"/ramp_${t}_T${T}_s*.json)
  if [ -z "$fc" ]; then echo "study-universality: no ramp at $t arrested; no fixed-force runs" >&2; continue; fi
  for k in 0.8 1.2; do  # from a flowing start: F0 down to k F_c within RAMP/10, then held
    f=$(mul "$fc" $k)
    for s in 1 2; do
      echo "flowing_${t}_k${k}_s$s $(base $p $e $L) --seed $s --force-start $f0 --force-amplitude $f --ramp-time $((FIXED_TIME / 10)) --time $FIXED_TIME --time-skip $((FIXED_TIME / 2))"
    done
  done
  for k in 1.2 1.5 2 3; do  # from rest: does the packing start to flow at k F_c?
    f=$(mul "$fc" $k)
    echo "rest_${t}_k${k}_s1 $(base $p $e $L) --seed 1 --force-amplitude $f --time $FIXED_TIME --time-skip $((FIXED_TIME / 2))"
  done
done | OUT=$OUT WGSIM=$WGSIM "$GRID"

# Stage 3: the quasi-static critical force. A ramp's arrest force depends on its rate (a slower ramp
# arrests at a larger force), so fixed forces k x F_c(ramp) are held, after a fast ramp down from F0, for
# QS_TIME: the largest force at which a held run arrests and the smallest at which none does bracket the
# force that sustains flow indefinitely (as far as QS_TIME tells).
for pt in $QS_POINTS; do point "$pt"
  fc=$(mean_arrest "$OUT"/ramp_${t}_T${T}_s*.json)
  if [ -z "$fc" ]; then echo "study-universality: no ramp at $t arrested; no held runs" >&2; continue; fi
  for k in $QS_K; do
    f=$(mul "$fc" $k)
    for s in $QS_SEEDS; do
      [ "${L%.*}" -gt 18 ] && [ "$s" != "${QS_SEEDS%% *}" ] && continue  # one seed at the large L
      echo "held_${t}_k${k}_s$s $(base $p $e $L) --seed $s --force-start $f0 --force-amplitude $f --ramp-time $((QS_TIME / 20)) --time $QS_TIME --time-skip $((QS_TIME / 2))"
    done
  done
done | OUT=$OUT WGSIM=$WGSIM "$GRID"

# Shear runs for nu_shear.
for pt in $SHEAR_POINTS; do IFS=: read -r p e L <<<"$pt"
  for r in $SHEAR_RATES; do for s in $SEEDS; do
    echo "shear_$(tag $p $e $L)_gd${r}_s$s --phi $p --eps $e --shear-rate $r --seed $s $SHEAR_PROTO"
  done; done
done | OUT=$OUT WGSIM=$WGSIM "$GRID"

# The service's own analysis: critical forces and the universality document with B fitted.
# (the fixed-force runs enter each point's fixed_force[] and sustained bracket, not F_c or B)
"$WGSIM" fit --universality "$OUT"/ramp_*.json "$OUT"/shear_*.json $(ls "$OUT"/flowing_*.json "$OUT"/rest_*.json "$OUT"/held_*.json 2>/dev/null) > "$OUT/universality.json"
WGSIM=$WGSIM "$PY" "$ROOT/scripts/study/summarize_universality.py" "$OUT" "$DOC" $([ $SMOKE = 1 ] && echo --no-plot)
echo "study-universality: tables in $DOC" >&2
