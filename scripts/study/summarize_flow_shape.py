#!/usr/bin/env python3
"""Table of scripts/study-flow-shape.sh: per (phi, L, F L) the mean over seeds of each run's
summary.flow_shape (docs/result-format.md), with the runs' spread as the error (standard library only).

  summarize_flow_shape.py OUT DOC      -> DOC/flow-shape-table.md
"""
import glob
import json
import math
import os
import re
import sys

OUT, DOC = sys.argv[1], sys.argv[2]
groups = {}
for path in sorted(glob.glob(f"{OUT}/shape_*.json")):
    m = re.search(r"shape_phi([\d.]+)_L(\d+)_c([\d.]+)_s(\d+)\.json$", path)
    if not m:
        continue
    r = json.load(open(path))
    groups.setdefault((m[1], int(m[2]), m[3]), []).append(r)


def mean_err(values):
    v = [x for x in values if x is not None]
    if not v:
        return None, None
    mu = sum(v) / len(v)
    if len(v) < 2:
        return mu, None
    sd = math.sqrt(sum((x - mu) ** 2 for x in v) / (len(v) - 1))
    return mu, sd / math.sqrt(len(v))


def pm(mu, err, d=3):
    if mu is None:
        return "—"
    return f"{mu:.{d}g} ± {err:.1g}" if err is not None else f"{mu:.{d}g}"


lines = ["# The shape of the cosine protocol's flow (scripts/study-flow-shape.sh)", "",
         "Flowing cosine runs held at F = c / L (ε = 0.01), one fine stripe per D; per point the mean over "
         "the runs that kept flowing (± the standard error of the seeds).", "",
         "| φ | L | c = F L | runs (flowing) | V_mean (D/τ) | first-mode share | ⟨\\|∂v/∂x\\|⟩ measured (1/τ) | "
         "4 \\|V\\| / L (1/τ) | measured / cosine | ν_flow (cosine) | ν_flow (measured gradient) | CPU (s) |",
         "| --- " * 12 + "|"]
for (phi, L, c), runs in sorted(groups.items(), key=lambda t: (t[0][0], t[0][1], float(t[0][2]))):
    ok = [r for r in runs if r.get("status") == "ok"]
    flowing = [r for r in ok if not r["summary"]["arrest"]["arrested"] and r["summary"].get("flow_shape")]
    shapes = [r["summary"]["flow_shape"] for r in flowing]
    col = lambda key: mean_err([s.get(key) for s in shapes])
    ratio = mean_err([s["mean_abs_gradient"] / s["mean_abs_gradient_cosine"] for s in shapes
                      if s.get("mean_abs_gradient") and s.get("mean_abs_gradient_cosine")])
    cpu = sum(r.get("cpu_seconds", 0) for r in runs)
    lines.append(f"| {phi} | {L} | {c} | {len(runs)} ({len(flowing)}) | "
                 f"{pm(*mean_err([r['summary']['V_mean'] for r in flowing]))} | {pm(*col('first_mode_fraction'))} | "
                 f"{pm(*col('mean_abs_gradient'))} | {pm(*col('mean_abs_gradient_cosine'))} | {pm(*ratio)} | "
                 f"{pm(*mean_err([r['summary'].get('nu_flow') for r in flowing]))} | {pm(*col('nu_flow_gradient'))} | "
                 f"{cpu:.0f} |")
lines += ["", "Mean profiles (D/τ, one value per stripe of 1 D from x = 0, first seed that kept flowing):", ""]
for (phi, L, c), runs in sorted(groups.items(), key=lambda t: (t[0][0], t[0][1], float(t[0][2]))):
    for r in runs:
        s = r.get("summary", {}).get("flow_shape")
        if r.get("status") == "ok" and s and not r["summary"]["arrest"]["arrested"]:
            lines.append(f"- φ {phi}, L {L}, c {c}: " + " ".join(f"{v:.2f}" for v in s["profile"]))
            break
lines.append("")
os.makedirs(DOC, exist_ok=True)
open(f"{DOC}/flow-shape-table.md", "w").write("\n".join(lines))
print("\n".join(lines))
