#!/usr/bin/env bash
# Study (docs/validation.md §1.5): the paper's "strain 10" read as 10 (measuring from 4) or as 10 L (200 at
# L = 20, measuring from 4 L = 80), at phi = 0.78, eps = 0.05, L = 20, shear rates {0.02, 0.04, 0.07, 0.1}.
#   short: strain 10 from 4, 150 snapshots, SEEDS_SHORT seeds (default 20, the paper's statistics);
#   long:  strain 200 with snapshots every 0.8 from strain 4 (246 snapshots), SEEDS_LONG seeds (default 8).
#          The 10 L reading is the subset from strain 80 (151 snapshots, the paper's 150); the subsets from
#          other starting strains give the offsets' convergence with the strain at which measuring starts.
# Then the uncertainty budget of sigma_a (with study-size.sh's runs in SIZE_OUT when present).
# About 35 CPU-minutes at the defaults (a long run costs 20 short ones). Resumable; raise SEEDS_LONG to add seeds.
#   scripts/study-strain.sh [--smoke]      (--smoke: L 10, short strains: ~20 s)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SMOKE=0; [ "${1:-}" = "--smoke" ] && SMOKE=1
WGSIM=${WGSIM:-$ROOT/build/common/wgsim}
PY=${PYTHON:-/usr/bin/python3}
if [ $SMOKE = 1 ]; then
  OUT=${OUT:-$ROOT/out/smoke/strain}; DOC=$OUT; RATES="0.05 0.1 0.2"; NS=2; NL=2
  SHORT="--L 10 --strain 2 --strain-skip 0.5 --snapshots 20"; LONG="--L 10 --strain 4 --strain-skip 0.5 --snapshots 36"
  STARTS="0.5 1 2"; LONG_SKIP=2
else
  OUT=${OUT:-$ROOT/out/studies/strain}; DOC=$ROOT/docs/validation; RATES="0.02 0.04 0.07 0.1"
  NS=${SEEDS_SHORT:-20}; NL=${SEEDS_LONG:-8}
  SHORT="--L 20 --strain 10 --strain-skip 4 --snapshots 150"; LONG="--L 20 --strain 200 --strain-skip 4 --snapshots 246"
  STARTS="4 10 20 40 80 120 160"; LONG_SKIP=80
fi
mkdir -p "$OUT" "$DOC"
{
  for r in $RATES; do for s in $(seq 1 "$NS"); do
    echo "st_short_gd${r}_s${s} --phi 0.78 --eps 0.05 --shear-rate $r --seed $s $SHORT"; done; done
  for s in $(seq 1 "$NL"); do for r in $RATES; do
    echo "st_long_gd${r}_s${s} --phi 0.78 --eps 0.05 --shear-rate $r --seed $s $LONG"; done; done
} | OUT=$OUT WGSIM=$WGSIM "$ROOT/scripts/study/run-grid.sh"
WGSIM=$WGSIM "$PY" "$ROOT/scripts/study/summarize_strain.py" "$OUT" "$DOC" --starts $STARTS --long-skip $LONG_SKIP \
  $([ $SMOKE = 1 ] && echo --no-plot)
# The uncertainty budget of sigma_a (docs/validation.md §1.7) from these runs and study-size.sh's (if present).
SIZE_OUT=${SIZE_OUT:-$ROOT/out/studies/size}
WGSIM=$WGSIM "$PY" "$ROOT/scripts/study/uncertainty_budget.py" "$OUT" "$SIZE_OUT" "$DOC" --long-skip $LONG_SKIP
echo "study-strain: tables in $DOC" >&2
