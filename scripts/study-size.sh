#!/usr/bin/env bash
# Study (docs/validation.md §1.6): is sigma_a intensive? phi = 0.78, eps = 0.05 at L in {10, 20, 40, 80},
# shear rates {0.02, 0.04, 0.07, 0.1}, the paper's protocol (strain 10, measuring from 4, 150 snapshots),
# seeds 8 / 4 / 3 / 2 (fewer at the large L: a run at L = 80 costs 16 runs at L = 20). About 10 CPU-minutes.
#   scripts/study-size.sh [--smoke]      (--smoke: L 6 and 10, short strain: ~15 s)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
SMOKE=0; [ "${1:-}" = "--smoke" ] && SMOKE=1
WGSIM=${WGSIM:-$ROOT/build/common/wgsim}
PY=${PYTHON:-/usr/bin/python3}
if [ $SMOKE = 1 ]; then
  OUT=${OUT:-$ROOT/out/smoke/size}; DOC=$OUT
  SIZES="6:2 10:2"; RATES="0.05 0.1 0.2"; PROTO="--strain 2 --strain-skip 0.5 --snapshots 20"
else
  OUT=${OUT:-$ROOT/out/studies/size}; DOC=$ROOT/docs/validation
  SIZES="10:8 20:4 40:3 80:2"; RATES="0.02 0.04 0.07 0.1"; PROTO="--strain 10 --strain-skip 4 --snapshots 150"
fi
mkdir -p "$OUT" "$DOC"
# Small boxes first: the study's cheap half is done before the L = 80 runs start.
for ls in $SIZES; do L=${ls%%:*}; n=${ls##*:}; for r in $RATES; do for s in $(seq 1 "$n"); do
  echo "sz_L${L}_gd${r}_s${s} --phi 0.78 --eps 0.05 --L $L --shear-rate $r --seed $s $PROTO"
done; done; done | OUT=$OUT WGSIM=$WGSIM "$ROOT/scripts/study/run-grid.sh"
for ls in $SIZES; do L=${ls%%:*}
  "$WGSIM" fit --skip-sparse --bootstrap 0 "$OUT"/sz_L${L}_*.json > "$OUT/fit-L$L.json" 2> "$OUT/fit-L$L.err" || true
done
"$WGSIM" fit --bands "$OUT"/sz_L*.json > "$OUT/bands.json"
"$PY" - "$OUT" "$DOC/size-table.md" $SIZES <<'PY'
import glob, json, sys
out, table, sizes = sys.argv[1], sys.argv[2], [s.split(":") for s in sys.argv[3:]]
bands = {p["L"]: p for p in json.load(open(f"{out}/bands.json"))["points"]}
lines = ["| L | N | seeds | σ_a | χ²/dof | σ_a/(n_a ν ε) | b_xy | rejected | CPU s |",
         "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
for L, n in sizes:
    runs = [json.load(open(p)) for p in glob.glob(f"{out}/sz_L{L}_*.json")]
    cpu = sum(r.get("cpu_seconds", 0) for r in runs)
    N = runs[0].get("N", "–") if runs else "–"
    b = bands.get(float(L))
    rej = f"{b['probability']:.1%}" if b else "–"
    try:
        d = json.load(open(f"{out}/fit-L{L}.json"))
        c, t = d["components"]["xy"], d["theory"]
        chi = f"{c['chi2'] / c['dof']:.2f}" if c.get("dof") else "–"
        lines.append(f"| {L} | {N} | {n} | {d['sigma_a']:.4f} ± {d['sigma_a_err']:.4f} | {chi} | "
                     f"{t['ratio_na']:.2f} ± {t['ratio_na_err']:.2f} | {c['b']:.2f} ± {c['b_err']:.2f} | {rej} | {cpu:.0f} |")
    except (OSError, KeyError, json.JSONDecodeError, TypeError):
        err = open(f"{out}/fit-L{L}.err").read().strip().splitlines()
        lines.append(f"| {L} | {N} | {n} | fit failed: {(err or ['?'])[-1][:80]} | | | | {rej} | {cpu:.0f} |")
open(table, "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
echo "study-size: table in $DOC/size-table.md" >&2
