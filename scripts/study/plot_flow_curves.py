#!/usr/bin/env python3
"""Flow curves (paper Fig. 4): sigma_xx, sigma_yy, sigma_xy against shear rate with error bars and the
fitted a + b gd^2, and sigma - a on log-log axes. Usage: plot_flow_curves.py FIT.json OUT.png [TITLE]"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PAPER = {"xx": (0.095, 27.0), "yy": (0.097, 27.0), "xy": (0.09, 6.0)}
COLORS = {"xx": "tab:red", "yy": "tab:green", "xy": "tab:blue"}


def main():
    fit = json.load(open(sys.argv[1]))
    out = sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else ""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.4))
    for c in ("xx", "yy", "xy"):
        comp = fit["components"][c]
        pts = comp["points"]
        g = np.array([p["shear_rate"] for p in pts])
        m = np.array([p["mean"] for p in pts])
        e = np.array([p["stderr"] for p in pts])
        gg = np.linspace(0, g.max() * 1.05, 200)
        lab = f"$\\sigma_{{{c}}}$: {comp['a']:.4f}$\\pm${comp['a_err']:.4f} + {comp['b']:.1f}$\\pm${comp['b_err']:.1f} $\\dot\\gamma^2$"
        ax1.errorbar(g, m, e, fmt="o", color=COLORS[c], ms=4, capsize=2, label=lab)
        ax1.plot(gg, comp["a"] + comp["b"] * gg**2, color=COLORS[c], lw=1)
        pa, pb = PAPER[c]
        ax1.plot(gg, pa + pb * gg**2, color=COLORS[c], lw=1, ls=":")
        d = m - comp["a"]
        ok = d > 0
        ax2.errorbar(g[ok], d[ok], e[ok], fmt="o", color=COLORS[c], ms=4, capsize=2, label=f"$\\sigma_{{{c}}} - a_{{{c}}}$")
        ax2.plot(gg[1:], comp["b"] * gg[1:] ** 2, color=COLORS[c], lw=1)
    ax1.plot([], [], "k:", lw=1, label="paper (Fig. 4 fits)")
    ax1.set_xlabel(r"shear rate $\dot\gamma$ [$1/\tau$]")
    ax1.set_ylabel(r"stress $\sigma$ [$F_c/D$]")
    ax1.set_xlim(0, None)
    ax1.legend(fontsize=7.5, loc="upper left")
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    ax2.set_xlabel(r"shear rate $\dot\gamma$ [$1/\tau$]")
    ax2.set_ylabel(r"$\sigma - a$ [$F_c/D$]")
    ax2.legend(fontsize=8)
    ax2.set_title(r"lines: $b\,\dot\gamma^2$ (Bagnold)", fontsize=9)
    filt = fit.get("filter", {})
    sub = f"phi={fit['phi']}, eps={fit['eps']}, L={fit['L']}; filter {filt.get('mode', '?')}, {filt.get('profiles', '')} profiles"
    fig.suptitle((title + "  " if title else "") + sub, fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
