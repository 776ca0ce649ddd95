#!/usr/bin/env python3
"""Readings of the paper's shear-band rejection (§III.C: a snapshot is rejected when a stripe's velocity
deviates from the linear profile by more than 30 %), applied to study-collapse.sh's raw runs at the lowest
and highest phi, to see which reading gives both the paper's ≈ 72 % at phi = 0.52 and ≈ 3 % at 0.83.
The stripe test mirrors common/src/analysis/filter.cpp (docs/analysis.md, Uniform-shear filter): stripe k of
10 has centre x_k = (k + 1/2) L/10, ideal velocity w_k = rate (x_k - L/2), u_k its mean v_y; a snapshot is
rejected when max_k |u_k - w_k| / s_k > 0.3. Readings (one variable changed at a time from the service's
default, amplitude-instantaneous-all-rates):
  local / amplitude              s_k = |w_k| / s_k = rate L/2
  window                         the window-averaged profile instead of the instantaneous one
  full-width scale               s_k = rate L (the velocity difference across the box)
  5 stripes                      neighbouring stripes merged (density-weighted means), 5 stripes (amplitude
                                 only: the middle merged stripe is centred at L/2, where w = 0)
  rates >= 0.04 / rate 0.01      only some of the shear rates counted
  time-averaged profile          a run is banded when its profile averaged over all its snapshots fails
                                 (fraction of runs, not of snapshots)
Check: the default reading's numbers equal `wgsim fit --bands` (the service's filter).
Usage: summarize_band_readings.py OUT DOC [--phis 0.52 0.83]"""
import glob
import json
import os
import re
import subprocess
import sys
from collections import defaultdict

import numpy as np

THRESHOLD = 0.3


def profile_ok(u, rate, L, mode, nstripes=10):
    x = (np.arange(nstripes) + 0.5) * L / nstripes
    w = rate * (x - L / 2)
    if mode == "local":
        s = np.abs(w)
    elif mode == "amplitude":
        s = np.full(nstripes, rate * L / 2)
    else:  # full width
        s = np.full(nstripes, rate * L)
    u = np.asarray(u, dtype=float)
    return bool(np.all(np.isfinite(u)) and np.max(np.abs(u - w) / s) <= THRESHOLD)


def merged(u, rho):
    u, rho = np.asarray(u, float), np.asarray(rho, float)
    m = rho.reshape(5, 2)
    return (u.reshape(5, 2) * m).sum(1) / np.maximum(m.sum(1), 1e-300)


def readings(run):
    p = run["params"]
    rate, L = p["shear_rate"], p["L"]
    snaps = run["snapshots"]
    inst = [s["stripes"]["v_y"] for s in snaps]
    win = [s["window"]["v_y"] for s in snaps if "window" in s and s["window"].get("steps", 0) > 0]
    rej = lambda profs, mode, n=10: [not profile_ok(u, rate, L, mode, n) for u in profs]
    out = {
        "local": rej(inst, "local"),
        "local, window": rej(win, "local"),
        "amplitude (default)": rej(inst, "amplitude"),
        "amplitude, window": rej(win, "amplitude"),
        "full-width scale": rej(inst, "full"),
        "5 stripes": [not profile_ok(merged(s["stripes"]["v_y"], s["stripes"]["density"]), rate, L, "amplitude", 5)
                      for s in snaps],
    }
    mean_u = np.mean(np.asarray(inst, float), axis=0)
    out["time-averaged profile (runs)"] = [not profile_ok(mean_u, rate, L, "amplitude")]
    out["time-averaged profile, local (runs)"] = [not profile_ok(mean_u, rate, L, "local")]
    return out


def main():
    out, doc = sys.argv[1], sys.argv[2]
    phis = [float(x) for x in sys.argv[sys.argv.index("--phis") + 1:]] if "--phis" in sys.argv else [0.52, 0.83]
    acc = defaultdict(list)  # (phi, eps, reading, rate) -> per-run rejected fractions
    for path in sorted(glob.glob(os.path.join(out, "co_*.json"))):
        m = re.match(r"co_phi([0-9.]+)_eps([0-9.]+)_gd([0-9.]+)_s\d+\.json", os.path.basename(path))
        if not m or float(m.group(1)) not in phis:
            continue
        run = json.load(open(path))
        if run.get("status") != "ok":
            continue
        phi, eps, rate = float(m.group(1)), float(m.group(2)), float(m.group(3))
        for name, flags in readings(run).items():
            if flags:
                acc[(phi, eps, name, rate)].append(float(np.mean(flags)))
    # The default reading must be the service's own filter: compare with `wgsim fit --bands`.
    wgsim = os.environ.get("WGSIM", os.path.join(os.path.dirname(__file__), "../../build/common/wgsim"))
    for phi in phis:
        for eps in sorted({k[1] for k in acc if k[0] == phi}):
            files = sorted(glob.glob(os.path.join(out, f"co_phi{phi:g}_eps{eps:g}_*.json")))
            doc_ = json.loads(subprocess.run([wgsim, "fit", "--bands"] + files, check=True, capture_output=True,
                                             text=True).stdout)
            for b in doc_["points"][0]["by_shear_rate"]:
                mine = acc.get((phi, eps, "amplitude (default)", b["shear_rate"]), [])
                pooled = np.mean(mine) if mine else float("nan")
                if abs(pooled - b["probability"]) > 1e-9:
                    sys.exit(f"band readings: phi {phi} eps {eps} rate {b['shear_rate']}: this script's default "
                             f"reading gives {pooled}, the service's filter {b['probability']}")
    names = list(dict.fromkeys(k[2] for k in acc))
    epss = sorted({k[1] for k in acc})
    rates = sorted({k[3] for k in acc})

    def frac(phi, eps, name, sel):
        v = [x for r in rates if sel(r) for x in acc.get((phi, eps, name, r), [])]
        return np.mean(v) if v else float("nan")

    lines = ["Rejected fraction (mean over runs of each run's rejected fraction of snapshots; the time-averaged "
             "readings: fraction of runs). Paper: ≈ 72 % at φ = 0.52, ≈ 3 % at φ = 0.83.", "",
             "| reading | rates | " + " | ".join(f"φ {p}, ε {e}" for p in phis for e in epss) + " |",
             "| --- | --- | " + " | ".join("---" for _ in phis for _ in epss) + " |"]
    table = []
    for name in names:
        for rlab, sel in (("all", lambda r: True), ("≥ 0.04", lambda r: r >= 0.04), (f"{rates[0]:g}", lambda r: r == rates[0])):
            if rlab != "all" and name != "amplitude (default)":
                continue
            vals = [frac(p, e, name, sel) for p in phis for e in epss]
            table.append({"reading": name, "rates": rlab, "values": vals})
            lines.append(f"| {name} | {rlab} | " + " | ".join(f"{v:.1%}" for v in vals) + " |")
    open(os.path.join(doc, "band-readings.md"), "w").write("\n".join(lines) + "\n")
    json.dump({"phis": phis, "eps": epss, "rows": table}, open(os.path.join(doc, "band-readings.json"), "w"), indent=1)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
