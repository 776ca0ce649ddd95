#!/usr/bin/env bash
# Study 9 (docs/validation.md §4.2): is the cosine protocol's flow a cosine? F_c = 8 eps nu / L assumes
# v_y(x) = V cos(2 pi x / L), so that <|dv_y/dx|> = 4 |V| / L. Flowing cosine runs at eps = 0.01,
# phi 0.70 and 0.82, L 12, 18, 24, 36, with a fine profile of one stripe per D (fine_stripes = L: 24 and
# 36 stripes at the large boxes; summary.flow_shape, docs/result-format.md): the mean profile, the share of
# its variance in the first mode, <|dv_y/dx|> from the profile against 4 |V_mean| / L, and nu_flow from
# each. Held forces F = c / L after a 100 tau ramp down from 3 c / L, with c above the sustained F_c L of
# both sizes (0.25, 0.4 at phi 0.70; 0.7, 1.0 at 0.82), for 2000 L/18 tau, measured after 500 L/18 tau;
# two seeds. Resumable (each run is a file). About 15 CPU-minutes.
#   scripts/study-flow-shape.sh [--smoke]     (--smoke: L 10 and 12, short runs: ~10 s)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SMOKE=0; [ "${1:-}" = "--smoke" ] && SMOKE=1
WGSIM=${WGSIM:-$ROOT/build/common/wgsim}
PY=${PYTHON:-/usr/bin/python3}
if [ $SMOKE = 1 ]; then
  OUT=${OUT:-$ROOT/out/smoke/flow-shape}; DOC=$OUT
  SIZES="10 12"; CS_070="0.4"; CS_082="1.0"; SEEDS="1"; T18=200; SKIP18=50; SNAP=10
else
  OUT=${OUT:-$ROOT/out/studies/flow-shape}; DOC=$ROOT/docs/validation
  SIZES="12 18 24 36"; CS_070="0.25 0.4"; CS_082="0.7 1.0"; SEEDS="1 2"; T18=2000; SKIP18=500; SNAP=100
fi
mkdir -p "$OUT" "$DOC"
f_of() { "$PY" -c 'import sys; print("%.6g" % (float(sys.argv[1]) * float(sys.argv[2]) / float(sys.argv[3])))' "$@"; }  # k c / L
for L in $SIZES; do
  T=$(( T18 * L / 18 )); SKIP=$(( SKIP18 * L / 18 ))
  for p in 0.70 0.82; do
    cs=$CS_070; [ $p = 0.82 ] && cs=$CS_082
    for c in $cs; do for s in $SEEDS; do
      echo "shape_phi${p}_L${L}_c${c}_s$s --protocol cosine --phi $p --eps 0.01 --L $L --seed $s" \
           "--force-start $(f_of 3 $c $L) --force-amplitude $(f_of 1 $c $L) --ramp-time 100" \
           "--time $T --time-skip $SKIP --snapshots $SNAP --fine-stripes $L"
    done; done
  done
done | OUT=$OUT WGSIM=$WGSIM "$ROOT/scripts/study/run-grid.sh"
"$PY" "$ROOT/scripts/study/summarize_flow_shape.py" "$OUT" "$DOC"
echo "study-flow-shape: table in $DOC/flow-shape-table.md" >&2
