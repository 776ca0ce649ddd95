#!/usr/bin/env bash
# Study 2 (docs/validation.md §1): the collapse sigma_a / (n_a nu eps) against phi (paper Fig. 5a) and the
# shear-band rejection (Fig. 5b, §III.C), at five capillary energies eps in {0.01, 0.02, 0.05, 0.1, 0.2}, L = 20,
# with both filter readings.
# phi in {0.52, 0.60, 0.65, 0.70, 0.75, 0.80, 0.82, 0.83}, shear rates {0.01, 0.02, 0.04, 0.07}, 4 seeds,
# the paper's protocol: 640 runs. About 45 CPU-minutes. Also the split of sigma_xy into its repulsive,
# capillary and kinetic parts (phi >= 0.7) and the shear-band rejection under several readings (lowest and
# highest phi).
#   scripts/study-collapse.sh [--smoke]      (--smoke: 2 phi, L = 10, short strain: ~20 s)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SMOKE=0; [ "${1:-}" = "--smoke" ] && SMOKE=1
WGSIM=${WGSIM:-$ROOT/build/common/wgsim}
PY=${PYTHON:-/usr/bin/python3}
if [ $SMOKE = 1 ]; then
  OUT=${OUT:-$ROOT/out/smoke/collapse}; DOC=$OUT
  PHIS="0.7 0.8"; EPSS="0.05"; RATES="0.05 0.1 0.2"; SEEDS="1 2"; PROTO="--L 10 --strain 2 --strain-skip 0.5 --snapshots 20"
else
  OUT=${OUT:-$ROOT/out/studies/collapse}; DOC=$ROOT/docs/validation
  PHIS="0.52 0.6 0.65 0.7 0.75 0.8 0.82 0.83"; EPSS="0.01 0.02 0.05 0.1 0.2"; RATES="0.01 0.02 0.04 0.07"; SEEDS="1 2 3 4"
  PROTO="--L 20 --strain 10 --strain-skip 4 --snapshots 150"
fi
mkdir -p "$OUT" "$DOC"
for p in $PHIS; do for e in $EPSS; do for r in $RATES; do for s in $SEEDS; do
  echo "co_phi${p}_eps${e}_gd${r}_s${s} --phi $p --eps $e --shear-rate $r --seed $s $PROTO"
done; done; done; done | OUT=$OUT WGSIM=$WGSIM "$ROOT/scripts/study/run-grid.sh"
mkdir -p "$OUT/fits"
for f in local amplitude; do
  for w in "" "--window"; do
    tag=$f${w:+-window}
    for e in $EPSS; do for p in $PHIS; do
      "$WGSIM" fit --skip-sparse --bootstrap 100 --filter $f $w "$OUT"/co_phi${p}_eps${e}_*.json \
        > "$OUT/fits/$tag-phi$p-eps$e.json" 2> "$OUT/fits/$tag-phi$p-eps$e.err" || true
    done; done
  done
done
WGSIM=$WGSIM "$PY" "$ROOT/scripts/study/summarize_collapse.py" "$OUT" "$DOC" $([ $SMOKE = 1 ] && echo --no-plot)
"$PY" "$ROOT/scripts/study/summarize_stress_parts.py" "$OUT" "$DOC"
WGSIM=$WGSIM "$PY" "$ROOT/scripts/study/summarize_band_readings.py" "$OUT" "$DOC" --phis $(echo $PHIS | awk '{print $1, $NF}')
echo "study-collapse: tables in $DOC" >&2
