#!/usr/bin/env bash
# Study 3 (docs/validation.md §2): integrator accuracy against cost. gear5 and verlet at auto dt x
# {0.25, 0.5, 1, 2, 4}, phi = 0.78, eps = 0.05, shear rate 0.05, L = 20, strain 3 (measuring from 1),
# seeds 1-3: energy-ledger error per unit strain, sigma_xy against the smallest-dt gear5 runs, CPU
# seconds per unit strain. About 35 CPU-seconds.   scripts/study-work-precision.sh [--smoke]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SMOKE=0; [ "${1:-}" = "--smoke" ] && SMOKE=1
WGSIM=${WGSIM:-$ROOT/build/common/wgsim}
PY=${PYTHON:-/usr/bin/python3}
if [ $SMOKE = 1 ]; then
  OUT=${OUT:-$ROOT/out/smoke/work-precision}; DOC=$OUT; FACTORS="0.5 1 2"; SEEDS="1"
  PROTO="--L 10 --strain 0.5 --strain-skip 0.2 --snapshots 10"
else
  OUT=${OUT:-$ROOT/out/studies/work-precision}; DOC=$ROOT/docs/validation; FACTORS="0.25 0.5 1 2 4"; SEEDS="1 2 3"
  PROTO="--L 20 --strain 3 --strain-skip 1 --snapshots 60"
fi
mkdir -p "$OUT" "$DOC"
for i in gear5 verlet; do for f in $FACTORS; do for s in $SEEDS; do
  echo "wp_${i}_f${f}_s${s} --phi 0.78 --eps 0.05 --shear-rate 0.05 --seed $s --integrator $i --dt-factor $f --energy-tol 1e3 $PROTO"
done; done; done | OUT=$OUT WGSIM=$WGSIM "$ROOT/scripts/study/run-grid.sh"
"$PY" "$ROOT/scripts/study/summarize_work_precision.py" "$OUT" "$DOC" $([ $SMOKE = 1 ] && echo --no-plot)
