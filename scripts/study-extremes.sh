#!/usr/bin/env bash
# Study 4 (docs/validation.md §3): stiff and extreme cases, one parameter at a time from the base point
# phi = 0.78, eps = 0.05, shear rate 0.05, L = 20, C = 1e4, alpha = 1.5 (strain 0.5, measuring from 0.25; shorter where dt is tiny),
# plus the hardest combinations. Reports auto dt, stability, ledger error and stress. ~10 CPU-minutes.
#   scripts/study-extremes.sh [--smoke]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SMOKE=0; [ "${1:-}" = "--smoke" ] && SMOKE=1
WGSIM=${WGSIM:-$ROOT/build/common/wgsim}
PY=${PYTHON:-/usr/bin/python3}
if [ $SMOKE = 1 ]; then
  OUT=${OUT:-$ROOT/out/smoke/extremes}; DOC=$OUT; BASE="--phi 0.78 --eps 0.05 --shear-rate 0.1 --L 10 --seed 1 --strain 0.3 --strain-skip 0.1 --snapshots 5"
  CASES="base:|alpha0.5:--alpha 0.5|phi0.86:--phi 0.86|dry:--eps 0|dt_too_large:--dt 0.05"
else
  OUT=${OUT:-$ROOT/out/studies/extremes}; DOC=$ROOT/docs/validation
  BASE="--phi 0.78 --eps 0.05 --shear-rate 0.05 --L 20 --seed 1 --strain 0.5 --strain-skip 0.25 --snapshots 10"
  CASES="base:|alpha0.5:--alpha 0.5 --strain 0.1 --strain-skip 0.05|C1e3:--C 1e3|C1e5:--C 1e5|C1e6:--C 1e6|phi0.30:--phi 0.3|phi0.84:--phi 0.84"
  CASES+="|phi0.86:--phi 0.86|eps1e-4:--eps 1e-4|eps0.2:--eps 0.2|dry:--eps 0|gd1e-3:--shear-rate 1e-3 --strain 0.1 --strain-skip 0.05|gd0.5:--shear-rate 0.5"
  CASES+="|L6:--L 6|L100:--L 100|alpha0.5_C1e3:--alpha 0.5 --C 1e3 --strain 0.1 --strain-skip 0.05|alpha0.5_C1e6:--alpha 0.5 --C 1e6 --strain 0.02 --strain-skip 0.01"
  CASES+="|C1e3_gd0.5:--C 1e3 --shear-rate 0.5|C1e6_gd0.5:--C 1e6 --shear-rate 0.5|phi0.86_C1e3:--phi 0.86 --C 1e3"
  CASES+="|eps0.2_gd0.5:--eps 0.2 --shear-rate 0.5|phi0.30_gd1e-3:--phi 0.3 --shear-rate 1e-3 --strain 0.1 --strain-skip 0.05"
  CASES+="|dt_x4_gd0.5:--shear-rate 0.5 --dt-factor 4|dt_too_large:--dt 0.05"
fi
mkdir -p "$OUT" "$DOC"
IFS='|' read -ra LIST <<< "$CASES"
for c in "${LIST[@]}"; do echo "ex_${c%%:*} $BASE ${c#*:}"; done | OUT=$OUT WGSIM=$WGSIM "$ROOT/scripts/study/run-grid.sh" 2>/dev/null
"$PY" "$ROOT/scripts/study/summarize_extremes.py" "$OUT" "$DOC"
