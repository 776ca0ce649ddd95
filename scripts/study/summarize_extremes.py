#!/usr/bin/env python3
"""Table of the extreme-case runs of study-extremes.sh. Usage: summarize_extremes.py OUT DOC"""
import glob
import json
import math
import os
import sys


def main():
    out, doc = sys.argv[1], sys.argv[2]
    lines = ["| case | phi | eps | γ̇ | L | C | α | N | auto dt | status | max rel. ledger error | σ_xx | σ_xy | reason |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    rows = []
    for path in sorted(glob.glob(os.path.join(out, "ex_*.json"))):
        r = json.load(open(path))
        p = r["params"]
        m = r.get("summary", {}).get("stress_mean", {})
        finite = all(isinstance(v, (int, float)) and math.isfinite(v) for v in m.values()) if m else True
        row = dict(case=os.path.basename(path)[3:-5], status=r["status"], error=r.get("error", ""), dt=r.get("dt"),
                   N=r.get("N"), emax=r.get("summary", {}).get("energy_error_max"), sxx=m.get("xx"), sxy=m.get("xy"),
                   finite=finite, **{k: p[k] for k in ("phi", "eps", "shear_rate", "L", "C", "alpha")})
        rows.append(row)
        f = lambda v, spec: "–" if v is None else format(v, spec)  # noqa: E731
        ok = r["status"] == "ok"
        lines.append(f"| {row['case']} | {row['phi']} | {row['eps']} | {row['shear_rate']} | {row['L']} | {row['C']:.0e} | {row['alpha']} | "
                     f"{row['N']} | {f(row['dt'], '.3g')} | {row['status']} | {f(row['emax'], '.1e')} | "
                     f"{f(row['sxx'] if ok else None, '.4f')} | {f(row['sxy'] if ok else None, '.4f')} | {row['error'][:110]} |")
    open(os.path.join(doc, "extremes-table.md"), "w").write("\n".join(lines) + "\n")
    json.dump(rows, open(os.path.join(doc, "extremes.json"), "w"), indent=1)
    print("\n".join(lines))
    bad = [r["case"] for r in rows if r["status"] == "ok" and not r["finite"]]
    if bad:
        print("NON-FINITE stress in ok runs:", bad)
        sys.exit(1)


if __name__ == "__main__":
    main()
