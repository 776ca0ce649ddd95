#!/usr/bin/env python3
"""Tables and figures of study-universality.sh (docs/validation.md §4) from the service's universality
document (wgsim fit --universality) and the cosine results.
Usage: summarize_universality.py OUT_DIR DOC_DIR [--no-plot]"""
import glob
import json
import os
import sys


def load(path):
    try:
        return json.load(open(path))
    except (OSError, json.JSONDecodeError):
        return None


def fmt(v, e=None, nd=3):
    if v is None:
        return "–"
    if e is None:
        return f"{v:.{nd}g}"
    return f"{v:.{nd}g} ± {e:.2g}"


def families(points):
    """The paper's Fig. 2 families: (a) L varied, (b) phi varied, (c) eps varied."""
    a = sorted((p for p in points if abs(p["eps"] - 0.01) < 1e-12 and p["phi"] in (0.70, 0.82)),
               key=lambda p: (p["phi"], p["L"]))
    b = sorted((p for p in points if p["L"] == 18 and p["eps"] in (0.01, 0.05)), key=lambda p: (p["eps"], p["phi"]))
    c = sorted((p for p in points if p["L"] == 18 and abs(p["phi"] - 0.70) < 1e-12), key=lambda p: p["eps"])
    return a, b, c


def cosine_runs(out):
    runs = []
    for path in sorted(glob.glob(os.path.join(out, "*.json"))):
        name = os.path.basename(path)[:-5]
        if not name.startswith(("ramp_", "flowing_", "rest_", "held_")):
            continue
        r = load(path)
        if not r or r.get("status") != "ok":
            runs.append({"name": name, "status": (r or {}).get("status", "unreadable"), "error": (r or {}).get("error")})
            continue
        s, pa = r["summary"], r["params"]
        runs.append({"name": name, "status": "ok", "phi": pa["phi"], "eps": pa["eps"], "L": pa["L"],
                     "force_start": pa["force_start"], "force_amplitude": pa["force_amplitude"],
                     "ramp_time": pa["ramp_time"], "time": pa["time"], "N": r["N"], "cpu": r["cpu_seconds"],
                     "arrest": s.get("arrest") or {}, "V_mean": s.get("V_mean"), "nu_flow": s.get("nu_flow"),
                     "balance": s.get("energy_balance_residual"), "energy_error_max": s.get("energy_error_max"),
                     "result": r})
    return runs


def quasi_static(points, runs):
    """The held runs (stage 3) per point and force, and the service's bracket of the sustaining force
    (the critical-force document's `sustained`) against F_c of the slowest ramp."""
    held = {}
    for r in runs:
        if r["status"] == "ok" and r["name"].startswith("held_"):
            held.setdefault((r["phi"], r["eps"], r["L"]), []).append(r)
    if not held:
        return []
    lines = ["", "### Quasi-static critical force (held forces after a fast ramp down)", "",
             "| phi | eps | L | F held | F / F_c(ramp) | runs | arrested | arrest times (tau) | held for (tau) | V_mean (D/tau) |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for key in sorted(held):
        pt = next((p for p in points if (p["phi"], p["eps"], p["L"]) == key), {})
        fc = pt.get("F_c")
        by_force = {}
        for r in held[key]:
            by_force.setdefault(r["force_amplitude"], []).append(r)
        for f in sorted(by_force):
            rs = by_force[f]
            arr = [r for r in rs if r["arrest"].get("arrested")]
            lines.append(f"| {key[0]} | {key[1]} | {key[2]:g} | {fmt(f)} | {fmt(f / fc if fc else None)} | {len(rs)} | "
                         f"{len(arr)} | {', '.join(fmt(r['arrest'].get('time')) for r in arr) or '–'} | "
                         f"{fmt(rs[0]['time'] - rs[0]['ramp_time'])} | {', '.join(fmt(r['V_mean']) for r in rs)} |")
    lines += ["", "The service's bracket (`sustained` of each critical-force document, from every run held after a ramp):", "",
              "| phi | eps | L | F_c (slowest ramp) | sustained F_low – F_high | / F_c | nu_cosine (ramp) | nu sustained | nu_shear |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for p in points:
        s = p.get("sustained") or {}
        if s.get("F_low") is None and s.get("F_high") is None:
            continue
        fc = p.get("F_c")
        rel = f"{fmt(s['F_low'] / fc if s.get('F_low') and fc else None)} – {fmt(s['F_high'] / fc if s.get('F_high') and fc else None)}"
        lines.append(f"| {p['phi']} | {p['eps']} | {p['L']:g} | {fmt(fc, p.get('F_c_err'))} | {fmt(s.get('F_low'))} – "
                     f"{fmt(s.get('F_high'))} | {rel} | {fmt(p.get('nu_cosine'), p.get('nu_cosine_err'))} | "
                     f"{fmt(s.get('nu_low'))} – {fmt(s.get('nu_high'))} | {fmt(p.get('nu_shear'), p.get('nu_shear_err'))} |")
    return lines


def main():
    out, doc = sys.argv[1], sys.argv[2]
    plot = "--no-plot" not in sys.argv
    uni = load(os.path.join(out, "universality.json")) or {}
    points = uni.get("points", [])
    runs = cosine_runs(out)
    lines = ["# Critical force and universality (study-universality.sh)", ""]
    lines += [f"B fitted from these points: **{fmt(uni.get('B'), uni.get('B_err'))}** "
              f"(chi2/dof {fmt(uni.get('chi2_dof'))}, {uni.get('points_used', 0)} points); the paper: "
              f"{uni.get('B_paper', 0.2)} ± {uni.get('B_paper_err', 0.02)}.", ""]
    head = ("| phi | eps | L | F_c | F_c L | nu_cosine | nu_theory | nu_shear | nu_cosine / nu_shear | runs | warnings |\n"
            "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for title, fam in zip(("(a) eps = 0.01, L varied", "(b) L = 18, phi varied", "(c) L = 18, phi = 0.70, eps varied"),
                          families(points)):
        lines += [f"### {title}", "", head]
        for p in fam:
            fcl = p["F_c"] * p["L"] if p.get("F_c") is not None else None
            fcl_err = p["F_c_err"] * p["L"] if p.get("F_c_err") is not None else None
            lines.append(f"| {p['phi']} | {p['eps']} | {p['L']:g} | {fmt(p.get('F_c'), p.get('F_c_err'))} | "
                         f"{fmt(fcl, fcl_err)} | {fmt(p.get('nu_cosine'), p.get('nu_cosine_err'))} | "
                         f"{fmt(p.get('nu_theory'), p.get('nu_theory_err'))} | "
                         f"{fmt(p.get('nu_shear'), p.get('nu_shear_err'))} | {fmt(p.get('ratio'), p.get('ratio_err'))} | "
                         f"{p.get('runs_used', 0)} | {'; '.join(p.get('warnings', [])) or '–'} |")
        lines.append("")
    lines += ["### Ramp rates (F_c per ramp rate, F_c per tau)", "", "| phi | eps | L | rate | F_c | runs | arrested |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    for p in points:
        for r in p.get("ramps", []):
            lines.append(f"| {p['phi']} | {p['eps']} | {p['L']:g} | {fmt(r.get('rate'))} | "
                         f"{fmt(r.get('F_c'), r.get('F_c_err'))} | {r.get('runs')} | {r.get('arrested')} |")
    lines += ["", "### Fixed forces at phi 0.70 (from a flowing start, and from rest)", "",
              "| run | F | arrested | arrest time (tau) | V_mean (D/tau) | nu_flow |", "| --- | --- | --- | --- | --- | --- |"]
    for r in runs:
        if r["status"] == "ok" and r["name"].startswith(("flowing_", "rest_")):
            a = r["arrest"]
            lines.append(f"| {r['name']} | {fmt(r['force_amplitude'])} | {a.get('arrested')} | {fmt(a.get('time'))} | "
                         f"{fmt(r['V_mean'])} | {fmt(r['nu_flow'])} |")
    lines += quasi_static(points, runs)
    ok = [r for r in runs if r["status"] == "ok"]
    bal = [abs(r["balance"]) for r in ok if r.get("balance") is not None]
    err = [r["energy_error_max"] for r in ok if r.get("energy_error_max") is not None]
    cpu = {}
    for r in ok:
        cpu.setdefault((r["phi"], r["eps"], r["L"]), 0.0)
        cpu[(r["phi"], r["eps"], r["L"])] += r["cpu"]
    lines += ["", "### Energy balance and cost", "",
              f"Cosine runs: {len(ok)} ok, {len(runs) - len(ok)} not ok. "
              f"|(W_field - eps R - dE) / W_field| over the measured interval: median {fmt(sorted(bal)[len(bal) // 2] if bal else None)}, "
              f"max {fmt(max(bal) if bal else None)}; largest ledger error seen {fmt(max(err) if err else None)}.", "",
              "| phi | eps | L | CPU s (all cosine runs of the point) |", "| --- | --- | --- | --- |"]
    for k in sorted(cpu):
        lines.append(f"| {k[0]} | {k[1]} | {k[2]:g} | {cpu[k]:.0f} |")
    lines.append(f"\nTotal cosine CPU: {sum(cpu.values()):.0f} s.")
    bad = [r for r in runs if r["status"] != "ok"]
    for r in bad:
        lines.append(f"- {r['name']}: {r['status']}: {r.get('error')}")
    with open(os.path.join(doc, "universality-table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    summary = {"B": uni.get("B"), "B_err": uni.get("B_err"), "chi2_dof": uni.get("chi2_dof"),
               "points": [{k: p.get(k) for k in ("phi", "eps", "L", "F_c", "F_c_err", "nu_cosine", "nu_cosine_err",
                                                 "nu_theory", "nu_shear", "nu_shear_err", "ratio", "ratio_err")}
                          for p in points]}
    with open(os.path.join(doc, "universality.json"), "w") as f:
        json.dump(summary, f, indent=1)
    if plot:
        draw(doc, points, uni, ok)


def draw(doc, points, uni, runs):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(14, 4.2))
    a, b, c = families(points)
    for phi, mk in ((0.70, "o"), (0.82, "s")):
        fam = [p for p in a if p["phi"] == phi and p.get("nu_cosine") is not None]
        ax[0].errorbar([p["L"] for p in fam], [p["nu_cosine"] for p in fam], [p.get("nu_cosine_err") or 0 for p in fam],
                       fmt=mk, label=f"cosine, phi {phi}", capsize=3)
        th = [p.get("nu_theory") for p in fam]
        if fam and th[0] is not None:
            ax[0].axhline(th[0], ls="--", lw=0.8, color=ax[0].lines[-1].get_color() if ax[0].lines else None)
    ax[0].set(xlabel="L (D)", ylabel="nu", title="(a) eps = 0.01")
    for eps, mk in ((0.01, "o"), (0.05, "s")):
        fam = [p for p in b if p["eps"] == eps and p.get("nu_cosine") is not None]
        ax[1].errorbar([p["phi"] for p in fam], [p["nu_cosine"] for p in fam], [p.get("nu_cosine_err") or 0 for p in fam],
                       fmt=mk, label=f"cosine, eps {eps}", capsize=3)
        ax[1].plot([p["phi"] for p in fam], [p["nu_theory"] for p in fam], "--", lw=0.8, label=f"Eq. 2, eps {eps}")
        sh = [p for p in fam if p.get("nu_shear") is not None]
        ax[1].errorbar([p["phi"] for p in sh], [p["nu_shear"] for p in sh], [p.get("nu_shear_err") or 0 for p in sh],
                       fmt="x", ms=9, label=f"shear, eps {eps}", capsize=3)
    ax[1].set(xlabel="phi", ylabel="nu", title="(b) L = 18")
    fam = [p for p in c if p.get("nu_cosine") is not None]
    ax[2].errorbar([p["eps"] for p in fam], [p["nu_cosine"] for p in fam], [p.get("nu_cosine_err") or 0 for p in fam],
                   fmt="o", label="cosine", capsize=3)
    ax[2].plot([p["eps"] for p in fam], [p["nu_theory"] for p in fam], "--", lw=0.8, label="Eq. 2, B = 0.20")
    ax[2].set(xscale="log", xlabel="eps (F_c D)", ylabel="nu", title="(c) L = 18, phi = 0.70")
    for x in ax:
        x.legend(fontsize=7)
    fig.suptitle(f"nu from the cosine protocol; B fitted = {fmt(uni.get('B'), uni.get('B_err'))} (paper 0.20 ± 0.02)")
    fig.tight_layout()
    fig.savefig(os.path.join(doc, "universality.png"), dpi=110)
    plt.close(fig)
    # One ramp run: F and V against time, the arrest marked.
    ramp = next((r for r in runs if r["name"].startswith("ramp_phi0.70_eps0.01_L18")), None) or \
        next((r for r in runs if r["name"].startswith("ramp_")), None)
    if ramp:
        snaps = ramp["result"]["snapshots"]
        fig, ax = plt.subplots(1, 2, figsize=(11, 4))
        t = [s["time"] for s in snaps]
        ax[0].plot(t, [s["V"] for s in snaps], label="V")
        ax2 = ax[0].twinx()
        ax2.plot(t, [s["force"] for s in snaps], color="C1", label="F")
        ax2.set_ylabel("F (F_c)")
        a = ramp["arrest"]
        if a.get("arrested"):
            ax[0].axvline(a["time"], color="k", ls=":", label=f"arrest, F = {a['force']:.3g}")
        ax[0].set(xlabel="t (tau)", ylabel="V (D/tau)", title=ramp["name"])
        ax[0].legend(fontsize=7)
        flowing = [s for s in snaps if s.get("window")] or snaps
        mid = flowing[len(flowing) // 4]
        vy = (mid.get("window") or {}).get("v_y") or mid["stripes"]["v_y"]
        L = ramp["L"]
        xs = [(k + 0.5) * L / len(vy) for k in range(len(vy))]
        import math
        num = sum(v * math.cos(2 * math.pi * x / L) for v, x in zip(vy, xs))
        den = sum(math.cos(2 * math.pi * x / L) ** 2 for x in xs)
        amp = num / den
        ax[1].plot(xs, vy, "o", label=f"stripes at t = {mid['time']:.0f}")
        fine = [L * k / 200 for k in range(201)]
        ax[1].plot(fine, [amp * math.cos(2 * math.pi * x / L) for x in fine], "-", label=f"{amp:.3g} cos(2 pi x / L)")
        ax[1].set(xlabel="x (D)", ylabel="v_y (D/tau)", title="stripe profile and the fitted cosine")
        ax[1].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(doc, "cosine-ramp.png"), dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    main()
