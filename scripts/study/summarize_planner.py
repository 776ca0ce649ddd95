#!/usr/bin/env python3
"""The planner against the uniform design, from study-planner.sh: for each study (OUT/<strategy>-r<r>/study.json)
the CPU seconds at which sigma_a's relative error (err / |sigma_a| of the study's history, one point per planned
batch) first reached each level; per repetition the ratio planned / uniform, and its min and median; a table
(DOC/planner-table.md), the numbers (DOC/planner.json) and a plot (DOC/planner.png: error against CPU seconds,
log-log).   Usage: summarize_planner.py OUT DOC [--levels 0.02,0.01] [--no-plot]"""
import argparse
import glob
import json
import os
import re
import statistics

STRATEGIES = ("planned", "uniform")


def first_cpu_at(history, level):
    """CPU seconds of the first history point whose relative error is at or below level; None if none is."""
    for h in history:
        if h.get("err") is not None and h.get("sigma_a") and h["err"] / abs(h["sigma_a"]) <= level:
            return h["cpu_seconds"]
    return None


def rates_used(study):
    counts = {}
    for r in study.get("runs", []):
        rate = r["params"]["shear_rate"]
        counts[rate] = counts.get(rate, 0) + 1
    return counts


def design_cost(study):
    """var(sigma_a) x CPU of the study's final design at unit relative variance: the weighted fit a + b gd^2 with
    var(m_i) = m_i^2 / n_i (m_i from the study's fit, n_i its done runs at rate i) times the CPU of those runs.
    At equal relative variance, the CPU two designs need for the same error is in the ratio of this number, so
    it compares designs without the scatter of the error estimate itself."""
    est = study.get("estimate") or {}
    if not est.get("defined"):
        return None
    n, cpu = {}, 0.0
    for r in study.get("runs", []):
        if r["state"] == "done":
            n[r["params"]["shear_rate"]] = n.get(r["params"]["shear_rate"], 0) + 1
        if r["state"] != "cancelled":
            cpu += r.get("cpu_seconds") or 0
    s0 = s1 = s2 = 0.0
    for gd, k in n.items():
        m = est["sigma_a"] + est["b"] * gd * gd
        w = k / (m * m)
        x = gd * gd
        s0, s1, s2 = s0 + w, s1 + w * x, s2 + w * x * x
    det = s0 * s2 - s1 * s1
    return s2 / det * cpu if det > 0 else None


def fmt(v, spec=".0f"):
    return "–" if v is None else format(v, spec)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("doc")
    ap.add_argument("--levels", default="0.02,0.01", help="relative errors, comma-separated")
    ap.add_argument("--no-plot", action="store_true")
    a = ap.parse_args()
    levels = [float(x) for x in a.levels.split(",")]
    os.makedirs(a.doc, exist_ok=True)

    studies = {}
    for path in sorted(glob.glob(os.path.join(a.out, "*-r*", "study.json"))):
        m = re.fullmatch(r"(planned|uniform)-r(\d+)", os.path.basename(os.path.dirname(path)))
        if m:
            studies[(m.group(1), int(m.group(2)))] = json.load(open(path))
    if not studies:
        raise SystemExit(f"summarize_planner: no study.json under {a.out}")
    reps = sorted({r for _, r in studies})

    rows = []
    for (strategy, rep), s in sorted(studies.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        hist = s.get("history", [])
        rows.append({"strategy": strategy, "repetition": rep, "first_seed": s["request"]["design"].get("first_seed", 1),
                     "state": s["state"], "runs": len(s.get("runs", [])), "cpu_spent": s.get("cpu_spent"),
                     "sigma_a": s.get("sigma_a"), "sigma_a_err": s.get("sigma_a_err"),
                     "rates": {str(k): v for k, v in sorted(rates_used(s).items())},
                     "cpu_at": {str(l): first_cpu_at(hist, l) for l in levels},
                     "design_cost": design_cost(s),
                     "history": [[h["cpu_seconds"], h["err"] / abs(h["sigma_a"]) if h.get("sigma_a") else None]
                                 for h in hist]})
    ratios = {}
    for l in levels:
        per_rep = {}
        for rep in reps:
            p = next((r for r in rows if r["strategy"] == "planned" and r["repetition"] == rep), None)
            u = next((r for r in rows if r["strategy"] == "uniform" and r["repetition"] == rep), None)
            if p and u and p["cpu_at"][str(l)] and u["cpu_at"][str(l)]:
                per_rep[rep] = p["cpu_at"][str(l)] / u["cpu_at"][str(l)]
        vals = list(per_rep.values())
        ratios[str(l)] = {"per_repetition": per_rep, "min": min(vals) if vals else None,
                          "median": statistics.median(vals) if vals else None}
    per_rep = {}
    for rep in reps:
        p = next((r for r in rows if r["strategy"] == "planned" and r["repetition"] == rep), None)
        u = next((r for r in rows if r["strategy"] == "uniform" and r["repetition"] == rep), None)
        if p and u and p["design_cost"] and u["design_cost"]:
            per_rep[rep] = p["design_cost"] / u["design_cost"]
    vals = list(per_rep.values())
    ratios["design"] = {"per_repetition": per_rep, "min": min(vals) if vals else None,
                        "median": statistics.median(vals) if vals else None}
    json.dump({"levels": levels, "studies": rows, "ratios": ratios}, open(os.path.join(a.doc, "planner.json"), "w"),
              indent=1)

    pct = [f"{l * 100:g} %" for l in levels]
    lines = ["| repetition | first seed | strategy | state | runs | CPU s spent | σ_a ± err | runs per shear rate | "
             + " | ".join(f"CPU s to {p}" for p in pct) + " |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | " + " | ".join("---" for _ in levels) + " |"]
    for r in rows:
        sig = f"{r['sigma_a']:.4f} ± {r['sigma_a_err']:.4f}" if r["sigma_a"] is not None else "–"
        per_rate = ", ".join(f"{float(k):g}: {v}" for k, v in r["rates"].items())
        lines.append(f"| {r['repetition']} | {r['first_seed']} | {r['strategy']} | {r['state']} | {r['runs']} | "
                     f"{fmt(r['cpu_spent'])} | {sig} | {per_rate} | "
                     + " | ".join(fmt(r["cpu_at"][str(l)]) for l in levels) + " |")
    keys = [str(l) for l in levels] + ["design"]
    lines += ["", "| ratio planned / uniform | " + " | ".join(f"CPU s to {p}" for p in pct) +
              " | var(σ_a) × CPU of the final design |",
              "| --- | " + " | ".join("---" for _ in keys) + " |"]
    for rep in reps:
        lines.append(f"| repetition {rep} | " + " | ".join(fmt(ratios[k]["per_repetition"].get(rep), ".2f")
                                                          for k in keys) + " |")
    for what in ("min", "median"):
        lines.append(f"| {what} | " + " | ".join(fmt(ratios[k][what], ".2f") for k in keys) + " |")
    open(os.path.join(a.doc, "planner-table.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))

    if not a.no_plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        style = {"planned": ("C0", "o-"), "uniform": ("C1", "s--")}
        for r in rows:
            pts = [(c, e) for c, e in r["history"] if e is not None and c > 0]
            if not pts:
                continue
            color, mk = style[r["strategy"]]
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], mk, color=color, ms=3, lw=1,
                      alpha=0.4 + 0.2 * (r["repetition"] % 3),
                      label=f"{r['strategy']} r{r['repetition']}")
        for l in levels:
            ax.axhline(l, color="gray", lw=0.8, ls=":")
            ax.annotate(f"{l * 100:g} %", (ax.get_xlim()[0], l), fontsize=8, va="bottom", color="gray")
        ax.set_xlabel("CPU seconds spent by the study")
        ax.set_ylabel("σ_a relative error (err / |σ_a|)")
        ax.set_title("Study planner against a uniform design (φ = 0.78, ε = 0.05, L = 20)", fontsize=9)
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        fig.savefig(os.path.join(a.doc, "planner.png"), dpi=120)


if __name__ == "__main__":
    main()
