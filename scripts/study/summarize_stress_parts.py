#!/usr/bin/env python3
"""Which part of sigma_xy grows near phi_rcp: the repulsive (Hertz), capillary and kinetic parts of the
shear stress, extrapolated to zero shear rate like sigma_a, from study-collapse.sh's raw runs.
Per run: the mean of each part over the run's snapshots (all of them, no shear-band filter: the parts are
compared with each other at the same snapshots). Per (phi, eps): the quadratic law a + b rate^2 fitted to
the rate means, weighted by their standard errors across runs; a is the part's value at rate -> 0.
Parts: kinetic = stress.kinetic, capillary = stress.capillary, repulsive = stress.contact - stress.capillary
(docs/result-format.md). Runs without stress.capillary (older builds) are left out.
Usage: summarize_stress_parts.py OUT_DIR DOC_DIR [--phi-min 0.7]"""
import glob
import json
import os
import re
import sys
from collections import defaultdict

import numpy as np

PARTS = ("repulsive", "capillary", "kinetic", "total")


def run_means(path):
    r = json.load(open(path))
    snaps = r.get("snapshots") or []
    if r.get("status") != "ok" or not snaps or "capillary" not in snaps[0]["stress"]:
        return None
    vals = defaultdict(list)
    for s in snaps:
        st = s["stress"]
        vals["kinetic"].append(st["kinetic"]["xy"])
        vals["capillary"].append(st["capillary"]["xy"])
        vals["repulsive"].append(st["contact"]["xy"] - st["capillary"]["xy"])
        vals["total"].append(st["xy"])
    return {k: float(np.mean(v)) for k, v in vals.items()}


def quadratic_offset(rates, means, errs):
    """a and its standard error of the weighted fit m = a + b rate^2."""
    x = np.asarray(rates) ** 2
    w = 1.0 / np.maximum(np.asarray(errs), 1e-12) ** 2
    A = np.vstack([np.ones_like(x), x]).T
    cov = np.linalg.inv(A.T @ (A * w[:, None]))
    coef = cov @ (A.T @ (w * np.asarray(means)))
    return float(coef[0]), float(np.sqrt(cov[0, 0]))


def main():
    out, doc = sys.argv[1], sys.argv[2]
    phi_min = float(sys.argv[sys.argv.index("--phi-min") + 1]) if "--phi-min" in sys.argv else 0.7
    by_point = defaultdict(lambda: defaultdict(list))  # (phi, eps) -> rate -> [run means]
    skipped = 0
    for path in sorted(glob.glob(os.path.join(out, "co_*.json"))):
        m = re.match(r"co_phi([0-9.]+)_eps([0-9.]+)_gd([0-9.]+)_s\d+\.json", os.path.basename(path))
        if not m or float(m.group(1)) < phi_min:
            continue
        means = run_means(path)
        if means is None:
            skipped += 1
            continue
        by_point[(float(m.group(1)), float(m.group(2)))][float(m.group(3))].append(means)
    rows = []
    for (phi, eps), per_rate in sorted(by_point.items()):
        rates = sorted(r for r in per_rate if len(per_rate[r]) >= 2)
        if len(rates) < 2:
            continue
        row = {"phi": phi, "eps": eps, "runs": sum(len(per_rate[r]) for r in rates)}
        for part in PARTS:
            ms = [np.mean([x[part] for x in per_rate[r]]) for r in rates]
            es = [np.std([x[part] for x in per_rate[r]], ddof=1) / np.sqrt(len(per_rate[r])) for r in rates]
            row[part], row[part + "_err"] = quadratic_offset(rates, ms, es)
        rows.append(row)
    json.dump(rows, open(os.path.join(doc, "stress-parts.json"), "w"), indent=1)
    lines = ["σ_xy parts at γ̇ → 0 (a of a + b γ̇², rates 0.01–0.07, all snapshots, F_c/D); "
             "repulsive = contact − capillary.", "",
             "| ε | φ | repulsive | capillary | kinetic | total | runs |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in sorted(rows, key=lambda r: (r["eps"], r["phi"])):
        cells = " | ".join(f"{r[p]:.4f} ± {r[p + '_err']:.4f}" for p in PARTS)
        lines.append(f"| {r['eps']} | {r['phi']} | {cells} | {r['runs']} |")
    if skipped:
        lines.append(f"\n{skipped} runs without stress.capillary left out.")
    open(os.path.join(doc, "stress-parts-table.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
