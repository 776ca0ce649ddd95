#!/usr/bin/env python3
"""The uncertainty budget of sigma_a at the headline point (phi 0.78, eps 0.05, L 20; docs/validation.md §1.7),
from the runs of study-strain.sh (short: strain 10 from 4; long: strain 200) and study-size.sh, and the table
of study-hardness.sh. Every row is a fit by `wgsim fit` (amplitude filter, instantaneous snapshots unless the
row says otherwise) of a named set of runs; its shift is against the reference row (the short runs, all four
rates 0.02-0.1). Systematic rows are combined in quadrature with the statistical error.
Usage: uncertainty_budget.py STRAIN_OUT SIZE_OUT DOC [--long-skip 80]"""
import glob
import json
import os
import re
import subprocess
import sys

PAPER = (0.09, None)


def fit(files, *opts):
    wgsim = os.environ.get("WGSIM", "wgsim")
    p = subprocess.run([wgsim, "fit", "--skip-sparse", "--bootstrap", "0", *opts] + files, capture_output=True, text=True)
    if p.returncode != 0:
        return None, (p.stderr.strip().splitlines() or ["fit failed"])[-1]
    return json.loads(p.stdout), None


def rate_of(path):
    return float(re.search(r"_gd([0-9.]+)_", os.path.basename(path)).group(1))


def main():
    strain_out, size_out, doc = sys.argv[1:4]
    long_skip = float(sys.argv[sys.argv.index("--long-skip") + 1]) if "--long-skip" in sys.argv else 80.0
    short = sorted(glob.glob(os.path.join(strain_out, "st_short_*.json")))
    # summarize_strain.py's trimmed copies of the long runs, measuring from long_skip
    long_trimmed = sorted(glob.glob(os.path.join(strain_out, f"from{long_skip:g}", "st_long_*.json")))
    rows = []  # (source, description, sigma_a, err, command)
    ref, why = fit(short)
    if ref is None:
        sys.exit(f"uncertainty budget: the reference fit failed: {why}")
    a0, e0 = ref["sigma_a"], ref["sigma_a_err"]
    n_seeds = len({os.path.basename(p).rsplit("_s", 1)[1] for p in short})
    rates = sorted({rate_of(p) for p in short})
    stat = ("statistical", f"across runs: {n_seeds} seeds × {len(rates)} rates (standard error of the offset)", e0)
    cmd_strain = "scripts/study-strain.sh"

    def shift(source, desc, files, cmd, *opts, value=None):
        if value is None:
            d, why = fit(files, *opts)
            if d is None:
                rows.append((source, desc, None, None, cmd, why))
                return
            value = (d["sigma_a"], d["sigma_a_err"])
        rows.append((source, desc, value[0], value[1], cmd, None))

    shift("model: rate window", f"without the fastest rate ({rates[-1]:g})", [p for p in short if rate_of(p) != rates[-1]], cmd_strain)
    shift("model: rate window", f"without the slowest rate ({rates[0]:g})", [p for p in short if rate_of(p) != rates[0]], cmd_strain)
    hb = ref["components"]["xy"].get("herschel_bulkley") or {}
    if hb.get("converged") and not hb.get("flagged"):
        shift("model: flow law", "Herschel-Bulkley a + K γ̇ⁿ instead of a + b γ̇²", [], cmd_strain, value=(hb["a"], hb["a_err"]))
    shift("filter reading", "window-averaged snapshots", short, cmd_strain, "--window")
    shift("filter reading", "the literal local filter", short, cmd_strain, "--filter", "local")
    if long_trimmed:
        shift("strain reading", f"the 10 L reading (measuring from {long_skip:g})", long_trimmed, cmd_strain)
    # System size: the shift of sigma_a from L = 20 to L within study-size.sh (same rates, its own seeds),
    # applied to the reference.
    base, _ = fit(sorted(glob.glob(os.path.join(size_out, "sz_L20_*.json"))))
    for L in (40, 80):
        files = sorted(glob.glob(os.path.join(size_out, f"sz_L{L}_*.json")))
        d, why = fit(files) if files else (None, "no runs")
        if base is not None and d is not None:
            rows.append(("system size", f"L = {L} instead of 20 (shift within study-size.sh)",
                         a0 + d["sigma_a"] - base["sigma_a"], (d["sigma_a_err"] ** 2 + base["sigma_a_err"] ** 2) ** 0.5,
                         "scripts/study-size.sh", None))
    # Hardness: the C = 1e5 row of study-hardness.sh's table against its own C = 1e4 row (other seeds/rates),
    # applied as a shift.
    ht = os.path.join(doc, "hardness-table.md")
    if os.path.exists(ht):
        vals = {}
        for line in open(ht):
            m = re.match(r"\| (1e[345]) \| amplitude \| ([0-9.]+) ± ([0-9.]+)", line)
            if m:
                vals[m.group(1)] = (float(m.group(2)), float(m.group(3)))
        if "1e4" in vals and "1e5" in vals:
            d = vals["1e5"][0] - vals["1e4"][0]
            rows.append(("hardness C", "C = 1e5 instead of 1e4 (shift within study-hardness.sh)", a0 + d,
                         (vals["1e5"][1] ** 2 + vals["1e4"][1] ** 2) ** 0.5, "scripts/study-hardness.sh", None))
    # Each source's systematic: the largest |shift| among its rows, less nothing (shifts smaller than their
    # own error are counted as they are: the budget is conservative).
    by_source = {}
    for source, _, v, _, _, _ in rows:
        if v is not None:
            by_source[source] = max(by_source.get(source, 0.0), abs(v - a0))
    sys_total = sum(x * x for x in by_source.values()) ** 0.5
    total = (sys_total ** 2 + e0 ** 2) ** 0.5
    lines = [f"Reference: {n_seeds} seeds × rates {', '.join(f'{r:g}' for r in rates)}, strain 10 from 4, amplitude "
             f"filter, instantaneous: σ_a = {a0:.4f} ± {e0:.4f} (paper 0.09).", "",
             "| source | variant | σ_a | shift | command |", "| --- | --- | --- | --- | --- |",
             f"| {stat[0]} | {stat[1]} | {a0:.4f} | ± {e0:.4f} | {cmd_strain} |"]
    for source, desc, v, e, cmd, why in rows:
        if v is None:
            lines.append(f"| {source} | {desc} | fit failed: {why[:60]} | | {cmd} |")
        else:
            lines.append(f"| {source} | {desc} | {v:.4f} ± {e:.4f} | {v - a0:+.4f} | {cmd} |")
    lines += ["", "| source | systematic (largest shift) |", "| --- | --- |"]
    lines += [f"| {s} | {x:.4f} |" for s, x in by_source.items()]
    lines += [f"| **all systematic (quadrature)** | **{sys_total:.4f}** |", f"| statistical | {e0:.4f} |",
              f"| **total** | **{total:.4f}** ({total / a0:.1%}) |", "",
              f"σ_a = {a0:.4f} ± {total:.4f} against the paper's 0.09: difference {0.09 - a0:+.4f} "
              f"= {(0.09 - a0) / total:.1f} × the total uncertainty."]
    open(os.path.join(doc, "budget-table.md"), "w").write("\n".join(lines) + "\n")
    json.dump({"reference": [a0, e0], "rows": rows, "systematic": by_source, "total": total},
              open(os.path.join(doc, "budget.json"), "w"), indent=1)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
