#!/usr/bin/env bash
# Study 5 (docs/validation.md §3): sigma_a at phi = 0.78, eps = 0.05, L = 20 against the hardness C
# (1e3, 1e4, 1e5): is the default C = 1e4 within the error bar of the harder C = 1e5? Shear rates
# {0.01, 0.02, 0.04, 0.07}, 4 seeds, the paper's protocol. About 6 CPU-minutes.
#   scripts/study-hardness.sh [--smoke]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SMOKE=0; [ "${1:-}" = "--smoke" ] && SMOKE=1
WGSIM=${WGSIM:-$ROOT/build/common/wgsim}
if [ $SMOKE = 1 ]; then
  OUT=${OUT:-$ROOT/out/smoke/hardness}; DOC=$OUT; CS="1e3 1e5"; RATES="0.05 0.1 0.2"; SEEDS="1 2"
  PROTO="--L 10 --strain 1 --strain-skip 0.3 --snapshots 10"
else
  OUT=${OUT:-$ROOT/out/studies/hardness}; DOC=$ROOT/docs/validation; CS="1e3 1e4 1e5"; RATES="0.01 0.02 0.04 0.07"
  SEEDS="1 2 3 4"; PROTO="--L 20 --strain 10 --strain-skip 4 --snapshots 150"
fi
mkdir -p "$OUT" "$DOC"
for c in $CS; do for r in $RATES; do for s in $SEEDS; do
  echo "hd_C${c}_gd${r}_s${s} --phi 0.78 --eps 0.05 --shear-rate $r --seed $s --C $c $PROTO"
done; done; done | OUT=$OUT WGSIM=$WGSIM "$ROOT/scripts/study/run-grid.sh"
: > "$DOC/hardness-table.md"
echo "| C | filter | σ_a | a_xx | a_yy | σ_a/(n_a ν ε) |" >> "$DOC/hardness-table.md"
echo "| --- | --- | --- | --- | --- | --- |" >> "$DOC/hardness-table.md"
for c in $CS; do for f in local amplitude; do
  if "$WGSIM" fit --skip-sparse --bootstrap 0 --filter $f "$OUT"/hd_C${c}_*.json > "$OUT/fit-C$c-$f.json" 2> "$OUT/fit-C$c-$f.err"; then
    ${PYTHON:-/usr/bin/python3} - "$OUT/fit-C$c-$f.json" "$c" "$f" >> "$DOC/hardness-table.md" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); c = d["components"]; t = d["theory"]
print(f"| {sys.argv[2]} | {sys.argv[3]} | {d['sigma_a']:.4f} ± {d['sigma_a_err']:.4f} | {c['xx']['a']:.4f} ± {c['xx']['a_err']:.4f} | "
      f"{c['yy']['a']:.4f} ± {c['yy']['a_err']:.4f} | {t['ratio_na']:.2f} ± {t['ratio_na_err']:.2f} |")
PY
  else
    echo "| $c | $f | fit failed: $(tail -1 "$OUT/fit-C$c-$f.err" | cut -c1-100) | | | |" >> "$DOC/hardness-table.md"
  fi
done; done
cat "$DOC/hardness-table.md"
