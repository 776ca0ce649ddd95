#!/usr/bin/env bash
# Study 6 (docs/validation.md §1.5): the paper's "strain 10" read as 10 L (200 at L = 20, measuring from
# 4 L = 80) instead of 10, at phi = 0.78, eps = 0.05, L = 20, shear rates {0.02, 0.04, 0.07, 0.1},
# 3 seeds, 150 snapshots, next to strain-10 runs of the same rates and seeds. About 14 CPU-minutes.   scripts/study-strain.sh [--smoke]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SMOKE=0; [ "${1:-}" = "--smoke" ] && SMOKE=1
WGSIM=${WGSIM:-$ROOT/build/common/wgsim}
if [ $SMOKE = 1 ]; then
  OUT=${OUT:-$ROOT/out/smoke/strain}; DOC=$OUT; RATES="0.05 0.1 0.2"; SEEDS="1 2"
  SHORT="--L 10 --strain 1 --strain-skip 0.4 --snapshots 10"; LONG="--L 10 --strain 3 --strain-skip 1.2 --snapshots 10"
else
  OUT=${OUT:-$ROOT/out/studies/strain}; DOC=$ROOT/docs/validation; RATES="0.02 0.04 0.07 0.1"; SEEDS="1 2 3"
  SHORT="--L 20 --strain 10 --strain-skip 4 --snapshots 150"; LONG="--L 20 --strain 200 --strain-skip 80 --snapshots 150"
fi
mkdir -p "$OUT" "$DOC"
for r in $RATES; do for s in $SEEDS; do
  echo "st_short_gd${r}_s${s} --phi 0.78 --eps 0.05 --shear-rate $r --seed $s $SHORT"
  echo "st_long_gd${r}_s${s} --phi 0.78 --eps 0.05 --shear-rate $r --seed $s $LONG"
done; done | OUT=$OUT WGSIM=$WGSIM "$ROOT/scripts/study/run-grid.sh"
table=$DOC/strain-table.md
: > "$table"
echo "| strain | filter | σ_a | a_xx | a_yy | b_xy | σ_a/(n_a ν ε) | CPU s |" >> "$table"
echo "| --- | --- | --- | --- | --- | --- | --- | --- |" >> "$table"
for kind in short long; do for f in amplitude local; do
  if "$WGSIM" fit --skip-sparse --bootstrap 0 --filter $f "$OUT"/st_${kind}_*.json > "$OUT/fit-$kind-$f.json" 2> "$OUT/fit-$kind-$f.err"; then
    ${PYTHON:-/usr/bin/python3} - "$OUT/fit-$kind-$f.json" "$kind" "$f" "$OUT" >> "$table" <<'PY'
import glob, json, sys
d = json.load(open(sys.argv[1])); c = d["components"]; t = d["theory"]
cpu = sum(json.load(open(p))["cpu_seconds"] for p in glob.glob(f"{sys.argv[4]}/st_{sys.argv[2]}_*.json"))
strain = "10" if sys.argv[2] == "short" else "10 L"
print(f"| {strain} | {sys.argv[3]} | {d['sigma_a']:.4f} ± {d['sigma_a_err']:.4f} | {c['xx']['a']:.4f} ± {c['xx']['a_err']:.4f} | "
      f"{c['yy']['a']:.4f} ± {c['yy']['a_err']:.4f} | {c['xy']['b']:.2f} ± {c['xy']['b_err']:.2f} | "
      f"{t['ratio_na']:.2f} ± {t['ratio_na_err']:.2f} | {cpu:.0f} |")
PY
  else
    echo "| $kind | $f | fit failed: $(tail -1 "$OUT/fit-$kind-$f.err" | cut -c1-100) | | | | | |" >> "$table"
  fi
done; done
cat "$table"
