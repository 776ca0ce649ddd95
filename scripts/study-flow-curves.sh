#!/usr/bin/env bash
# Study 1 (docs/validation.md §1): flow curves at phi = 0.78, eps = 0.05, L = 20 with the paper's
# protocol (strain 10, measuring from 4, 150 snapshots), 6 shear rates x 8 seeds; fits with
# instantaneous and window-averaged snapshots. About 7 CPU-minutes (4 minutes on 2 cores).
#   scripts/study-flow-curves.sh [--smoke]     (--smoke: L = 10, 3 rates x 2 seeds, short strain: ~10 s)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SMOKE=0; [ "${1:-}" = "--smoke" ] && SMOKE=1
WGSIM=${WGSIM:-$ROOT/build/common/wgsim}
if [ $SMOKE = 1 ]; then
  OUT=${OUT:-$ROOT/out/smoke/flow-curves}; DOC=$OUT
  RATES="0.05 0.1 0.2"; SEEDS="1 2"; PROTO="--L 10 --strain 2 --strain-skip 0.5 --snapshots 20"
else
  OUT=${OUT:-$ROOT/out/studies/flow-curves}; DOC=$ROOT/docs/validation
  RATES="0.005 0.01 0.02 0.04 0.07 0.1"; SEEDS="1 2 3 4 5 6 7 8"; PROTO="--L 20 --strain 10 --strain-skip 4 --snapshots 150"
fi
mkdir -p "$OUT" "$DOC"
for r in $RATES; do for s in $SEEDS; do
  echo "fc_phi0.78_eps0.05_gd${r}_s${s} --phi 0.78 --eps 0.05 --shear-rate $r --seed $s $PROTO"
done; done | OUT=$OUT WGSIM=$WGSIM "$ROOT/scripts/study/run-grid.sh"
# Both readings of the paper's uniform-shear filter, on instantaneous and on window-averaged snapshots.
for f in local amplitude; do
  "$WGSIM" fit --skip-sparse --filter $f "$OUT"/fc_*.json > "$DOC/flow-curves-fit-$f.json" || true
  "$WGSIM" fit --skip-sparse --filter $f --window "$OUT"/fc_*.json > "$DOC/flow-curves-fit-$f-window.json" || true
  "$WGSIM" fit --skip-sparse --filter $f --table "$OUT"/fc_*.json 2>&1 >/dev/null | tee "$DOC/flow-curves-table-$f.txt" || true
done
if [ $SMOKE = 0 ]; then
  PY=${PYTHON:-/usr/bin/python3}
  for f in local amplitude; do
    if [ -s "$DOC/flow-curves-fit-$f.json" ]; then
      "$PY" "$ROOT/scripts/study/plot_flow_curves.py" "$DOC/flow-curves-fit-$f.json" "$DOC/flow-curves-$f.png" || true
    fi
  done
fi
echo "study-flow-curves: fits in $DOC" >&2
