#!/usr/bin/env python3
"""Collapse (Fig. 5a) and shear-band (Fig. 5b) tables and figures from study-collapse.sh's fits.
Usage: summarize_collapse.py OUT_DIR DOC_DIR [--no-plot]"""
import glob
import json
import os
import re
import subprocess
import sys


def load_fits(out):
    rows = []
    for path in sorted(glob.glob(os.path.join(out, "fits", "*.json"))):
        m = re.match(r"(local|amplitude)(-window)?-phi([0-9.]+)-eps([0-9.]+)\.json", os.path.basename(path))
        if not m:
            continue
        row = {"filter": m.group(1), "window": bool(m.group(2)), "phi": float(m.group(3)), "eps": float(m.group(4))}
        try:
            fit = json.load(open(path))
        except (json.JSONDecodeError, OSError):
            fit = None
        if isinstance(fit, dict) and "sigma_a" in fit:
            th = fit.get("theory", {})
            row.update(sigma_a=fit["sigma_a"], sigma_a_err=fit["sigma_a_err"], ratio_na=th.get("ratio_na"),
                       ratio_na_err=th.get("ratio_na_err"), ratio_phi=th.get("ratio_phi"),
                       ratio_phi_err=th.get("ratio_phi_err"), nu=th.get("nu"), nu_measured=th.get("nu_measured"),
                       pred=th.get("sigma_a_pred"), band=fit.get("shear_band_probability"),
                       band_err=fit.get("shear_band_probability_err"), runs=fit.get("runs"),
                       rates=len(fit.get("shear_rates", [])))
        else:
            err = open(path[:-5] + ".err").read().strip() if os.path.exists(path[:-5] + ".err") else "no output"
            row["error"] = err.splitlines()[-1] if err else "fit failed"
        rows.append(row)
    return rows


def band_fractions(out):
    """Rejected fraction per (phi, eps) for both filters, instantaneous profiles, from the service's own
    filter (`wgsim fit --bands`, the document GET /v1/shear-bands serves)."""
    wgsim = os.environ.get("WGSIM", os.path.join(os.path.dirname(__file__), "../../build/common/wgsim"))
    files = sorted(glob.glob(os.path.join(out, "co_*.json")))
    res = {}
    for mode in ("local", "amplitude"):
        doc = json.loads(subprocess.run([wgsim, "fit", "--bands", "--filter", mode] + files, check=True,
                                        capture_output=True, text=True).stdout)
        for p in doc["points"]:
            res[(p["phi"], p["eps"], mode)] = (p["probability"], p["runs"])
    return res


def fmt(v, e=None, nd=3):
    if v is None:
        return "–"
    return f"{v:.{nd}f} ± {e:.{nd}f}" if e is not None else f"{v:.{nd}f}"


def main():
    out, doc = sys.argv[1], sys.argv[2]
    plot = "--no-plot" not in sys.argv
    rows = load_fits(out)
    json.dump(rows, open(os.path.join(doc, "collapse.json"), "w"), indent=1)
    lines = ["| filter | profiles | eps | phi | σ_a | n_a ν ε | σ_a/(n_a ν ε) | σ_a/(φ ν ε) | ν formula | ν measured | band prob. |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in sorted(rows, key=lambda r: (r["filter"], r["window"], r["eps"], r["phi"])):
        prof = "window" if r["window"] else "instant."
        if "error" in r:
            lines.append(f"| {r['filter']} | {prof} | {r['eps']} | {r['phi']} | fit failed: {r['error'][:80]} |||||||")
            continue
        lines.append(f"| {r['filter']} | {prof} | {r['eps']} | {r['phi']} | {fmt(r['sigma_a'], r['sigma_a_err'], 4)} | "
                     f"{fmt(r['pred'], None, 4)} | {fmt(r['ratio_na'], r['ratio_na_err'], 2)} | "
                     f"{fmt(r['ratio_phi'], r['ratio_phi_err'], 2)} | {fmt(r['nu'], None, 2)} | {fmt(r['nu_measured'], None, 2)} | "
                     f"{fmt(r['band'], r['band_err'], 2)} |")
    open(os.path.join(doc, "collapse-table.md"), "w").write("\n".join(lines) + "\n")
    bands = band_fractions(out)
    bl = ["| eps | phi | rejected (local) | rejected (amplitude) | runs |", "| --- | --- | --- | --- | --- |"]
    for (phi, eps, mode) in sorted(k for k in bands if k[2] == "local"):
        (loc, runs), (amp, _) = bands[(phi, eps, "local")], bands[(phi, eps, "amplitude")]
        bl.append(f"| {eps} | {phi} | {loc:.1%} | {amp:.1%} | {runs} |")
    open(os.path.join(doc, "rejection-table.md"), "w").write("\n".join(bl) + "\n")
    print("\n".join(lines))
    print("\n".join(bl))
    ranges = collapse_ranges(rows)
    open(os.path.join(doc, "collapse-range.md"), "w").write("\n".join(ranges) + "\n")
    print("\n".join(ranges))
    if plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
        # The service's default reading (amplitude filter, instantaneous snapshots), one series per eps.
        for i, eps in enumerate(sorted({r["eps"] for r in rows})):
            sel = sorted((r for r in rows if r["filter"] == "amplitude" and not r["window"] and r["eps"] == eps
                          and "error" not in r), key=lambda r: r["phi"])
            if not sel:
                continue
            style = dict(fmt="os^Dv"[i % 5] + "-", ms=4, capsize=2, color=f"C{i}", label=f"ε = {eps}")
            axes[0].errorbar([r["phi"] for r in sel], [r["ratio_na"] for r in sel], [r["ratio_na_err"] for r in sel], **style)
            axes[1].errorbar([r["phi"] for r in sel], [r["band"] for r in sel], [r["band_err"] for r in sel], **style)
        axes[0].axhline(1.0, color="k", lw=0.8)
        axes[0].axhspan(0.9, 1.1, color="0.9", zorder=0)
        axes[0].set_xlabel(r"packing fraction $\phi$")
        axes[0].set_ylabel(r"$\sigma_a / (n_a \nu \varepsilon)$")
        axes[0].set_title("collapse (paper Fig. 5a); grey: within 10 % of 1", fontsize=10)
        axes[0].legend(fontsize=7)
        axes[1].set_xlabel(r"packing fraction $\phi$")
        axes[1].set_ylabel("shear-band probability (rejected fraction)")
        axes[1].set_title("shear bands (paper Fig. 5b)", fontsize=10)
        axes[1].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(doc, "collapse.png"), dpi=110)


def collapse_ranges(rows):
    """Per eps (amplitude filter, instantaneous snapshots): the ratio's range for 0.6 <= phi <= 0.8 and the
    phi at which the ratio is within 10 % of 1 (within its statistical error)."""
    out = ["| ε | ratio range, 0.6 ≤ φ ≤ 0.8 | φ within 10 % of 1 | φ = 0.52 | φ = 0.83 |", "| --- | --- | --- | --- | --- |"]
    for eps in sorted({r["eps"] for r in rows}):
        sel = sorted((r for r in rows if r["filter"] == "amplitude" and not r["window"] and r["eps"] == eps
                      and "error" not in r and r["ratio_na"] is not None), key=lambda r: r["phi"])
        mid = [r["ratio_na"] for r in sel if 0.6 - 1e-9 <= r["phi"] <= 0.8 + 1e-9]
        within = [r["phi"] for r in sel if abs(r["ratio_na"] - 1) <= 0.1 + (r["ratio_na_err"] or 0)]
        at = {r["phi"]: f"{r['ratio_na']:.2f} ± {r['ratio_na_err']:.2f}" for r in sel}
        rng = f"{min(mid):.2f} … {max(mid):.2f}" if mid else "–"
        out.append(f"| {eps} | {rng} | {', '.join(f'{p:g}' for p in within) or '–'} | {at.get(0.52, '–')} | {at.get(0.83, '–')} |")
    return out


if __name__ == "__main__":
    main()
