#!/usr/bin/env python3
"""The strain reading (docs/validation.md §1.5) from study-strain.sh's runs: fits of the short runs
(strain 10 from 4) and of the long runs' snapshots from each starting strain s0 (the subset of snapshots at
strain >= s0, written to trimmed copies of the results with strain_skip = s0 and fitted by `wgsim fit`,
amplitude filter, instantaneous snapshots). Tables: strain-table.md (the two readings against the paper's
offsets) and strain-convergence.md (+ .png): sigma_a, a_xx, a_yy against s0.
Usage: summarize_strain.py OUT DOC --starts S0 S1 ... --long-skip S [--no-plot]"""
import glob
import json
import os
import subprocess
import sys

PAPER = {"xy": 0.09, "xx": 0.095, "yy": 0.097}  # the paper's offsets at phi 0.78, eps 0.05 (Fig. 4)


def fit(files, wgsim):
    p = subprocess.run([wgsim, "fit", "--skip-sparse", "--bootstrap", "0"] + files, capture_output=True, text=True)
    if p.returncode != 0:
        return {"error": (p.stderr.strip().splitlines() or ["fit failed"])[-1]}
    return json.loads(p.stdout)


def trimmed(paths, s0, tmp):
    out = []
    os.makedirs(tmp, exist_ok=True)
    for path in paths:
        r = json.load(open(path))
        if r.get("status") != "ok":
            continue
        r["snapshots"] = [s for s in r["snapshots"] if s["strain"] >= s0 - 1e-9]
        r["params"]["strain_skip"] = s0
        dst = os.path.join(tmp, os.path.basename(path))
        json.dump(r, open(dst, "w"))
        out.append(dst)
    return out


def cells(d):
    if "error" in d:
        return None
    c = d["components"]
    return {"sigma_a": (d["sigma_a"], d["sigma_a_err"]), "xx": (c["xx"]["a"], c["xx"]["a_err"]),
            "yy": (c["yy"]["a"], c["yy"]["a_err"]), "b_xy": (c["xy"]["b"], c["xy"]["b_err"]),
            "ratio": (d["theory"]["ratio_na"], d["theory"]["ratio_na_err"]), "runs": d.get("runs")}


def pm(v, nd=4):
    return f"{v[0]:.{nd}f} ± {v[1]:.{nd}f}"


def main():
    out, doc = sys.argv[1], sys.argv[2]
    a = sys.argv
    starts = [float(x) for x in a[a.index("--starts") + 1:a.index("--long-skip")]]
    long_skip = float(a[a.index("--long-skip") + 1])
    wgsim = os.environ.get("WGSIM", "wgsim")
    short = sorted(glob.glob(os.path.join(out, "st_short_*.json")))
    long_ = sorted(glob.glob(os.path.join(out, "st_long_*.json")))
    cpu = lambda ps: sum(json.load(open(p)).get("cpu_seconds", 0) for p in ps)
    seeds = lambda ps: len({os.path.basename(p).rsplit("_s", 1)[1] for p in ps})
    rows = [("10 (from 4)", cells(fit(short, wgsim)), seeds(short), cpu(short)),
            (f"10 L (from {long_skip:g})", cells(fit(trimmed(long_, long_skip, os.path.join(out, f"from{long_skip:g}")), wgsim)),
             seeds(long_), cpu(long_))]
    lines = ["| strain reading | seeds per rate | σ_a (paper 0.09) | a_xx (paper 0.095) | a_yy (paper 0.097) | b_xy | "
             "σ_a/(n_a ν ε) | CPU s |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, c, n, t in rows:
        if c is None:
            lines.append(f"| {name} | {n} | fit failed | | | | | {t:.0f} |")
            continue
        off = {k: c[k][0] - PAPER[{"sigma_a": "xy"}.get(k, k)] for k in ("sigma_a", "xx", "yy")}
        lines.append(f"| {name} | {n} | {pm(c['sigma_a'])} ({off['sigma_a']:+.4f}) | {pm(c['xx'])} ({off['xx']:+.4f}) | "
                     f"{pm(c['yy'])} ({off['yy']:+.4f}) | {pm(c['b_xy'], 2)} | {pm(c['ratio'], 2)} | {t:.0f} |")
    open(os.path.join(doc, "strain-table.md"), "w").write("\n".join(lines) + "\n")
    conv = []
    for s0 in starts:
        c = cells(fit(trimmed(long_, s0, os.path.join(out, f"from{s0:g}")), wgsim))
        if c:
            conv.append((s0, c))
    cl = ["| measuring from strain | σ_a | a_xx | a_yy | b_xy |", "| --- | --- | --- | --- | --- |"]
    cl += [f"| {s0:g} | {pm(c['sigma_a'])} | {pm(c['xx'])} | {pm(c['yy'])} | {pm(c['b_xy'], 2)} |" for s0, c in conv]
    open(os.path.join(doc, "strain-convergence.md"), "w").write(
        f"Long runs (strain 200), snapshots from the starting strain to 200, {seeds(long_)} seeds per rate.\n\n"
        + "\n".join(cl) + "\n")
    print("\n".join(lines) + "\n\n" + "\n".join(cl))
    json.dump({"readings": [(n, c) for n, c, _, _ in rows], "convergence": conv},
              open(os.path.join(doc, "strain.json"), "w"), indent=1)
    if "--no-plot" not in a and conv:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        for key, lab, col in (("sigma_a", r"$\sigma_a$ (xy)", "C0"), ("xx", r"$a_{xx}$", "C1"), ("yy", r"$a_{yy}$", "C2")):
            ax.errorbar([s for s, _ in conv], [c[key][0] for _, c in conv], [c[key][1] for _, c in conv], fmt="o-",
                        color=col, capsize=2, ms=4, label=lab)
            ax.axhline(PAPER[{"sigma_a": "xy"}.get(key, key)], color=col, ls=":", lw=1)
        ax.set_xscale("log")
        ax.set_xlabel("strain at which measuring starts (runs to strain 200)")
        ax.set_ylabel(r"offset at $\dot\gamma \to 0$ [$F_c/D$]")
        ax.set_title("offsets against the start of measuring (dotted: paper)", fontsize=10)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(doc, "strain-convergence.png"), dpi=110)


if __name__ == "__main__":
    main()
