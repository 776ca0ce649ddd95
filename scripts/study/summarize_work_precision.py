#!/usr/bin/env python3
"""Work-precision table and figure from study-work-precision.sh. Usage: summarize_work_precision.py OUT DOC [--no-plot]"""
import glob
import json
import math
import os
import re
import statistics
import sys


def main():
    out, doc = sys.argv[1], sys.argv[2]
    runs = {}
    for path in glob.glob(os.path.join(out, "wp_*.json")):
        m = re.match(r"wp_(gear5|verlet)_f([0-9.]+)_s(\d+)\.json", os.path.basename(path))
        r = json.load(open(path))
        runs.setdefault((m.group(1), float(m.group(2))), []).append(r)
    rows = []
    ref_key = min((k for k in runs if k[0] == "gear5"), key=lambda k: k[1])
    ref = statistics.mean(r["summary"]["window_stress_mean"]["xy"] for r in runs[ref_key] if r["status"] == "ok")
    for (integ, f), rs in sorted(runs.items()):
        ok = [r for r in rs if r["status"] == "ok"]
        row = {"integrator": integ, "dt_factor": f, "dt": rs[0].get("dt"), "runs": len(rs), "failed": len(rs) - len(ok)}
        if ok:
            strain = ok[0]["params"]["strain"]
            # Ledger error per unit strain: |residual| at the end, per disk, per unit strain (F_c D).
            err = [abs(r["snapshots"][-1]["energy"]["residual"]) / (r["N"] * strain) for r in ok]
            sxy = [r["summary"]["window_stress_mean"]["xy"] for r in ok]
            cpu = [r["cpu_seconds"] / strain for r in ok]
            row.update(energy_error_per_strain=statistics.mean(err), energy_error_max=max(r["summary"]["energy_error_max"] for r in ok),
                       sigma_xy=statistics.mean(sxy),
                       sigma_xy_err=(statistics.stdev(sxy) / math.sqrt(len(sxy)) if len(sxy) > 1 else None),
                       sigma_xy_dev=statistics.mean(sxy) - ref, cpu_per_strain=statistics.median(cpu))
        else:
            row["error"] = rs[0].get("error")
        rows.append(row)
    json.dump(rows, open(os.path.join(doc, "work-precision.json"), "w"), indent=1)
    lines = ["| integrator | dt factor | dt | ledger error / disk / strain [F_c D] | max rel. ledger error | σ_xy (window) | σ_xy − ref | CPU s / strain | failed |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        if "error" in r:
            lines.append(f"| {r['integrator']} | {r['dt_factor']} | {r['dt']:.3g} | failed: {r['error']} ||||| {r['failed']}/{r['runs']} |")
            continue
        se = f" ± {r['sigma_xy_err']:.4f}" if r["sigma_xy_err"] else ""
        lines.append(f"| {r['integrator']} | {r['dt_factor']} | {r['dt']:.3g} | {r['energy_error_per_strain']:.2e} | {r['energy_error_max']:.2e} | "
                     f"{r['sigma_xy']:.4f}{se} | {r['sigma_xy_dev']:+.4f} | {r['cpu_per_strain']:.3f} | {r['failed']}/{r['runs']} |")
    open(os.path.join(doc, "work-precision-table.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
    if "--no-plot" not in sys.argv:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4.2))
        for integ, mk in (("gear5", "o-"), ("verlet", "s--")):
            sel = [r for r in rows if r["integrator"] == integ and "error" not in r]
            ax.loglog([r["cpu_per_strain"] for r in sel], [max(r["energy_error_per_strain"], 1e-16) for r in sel], mk, label=integ)
            for r in sel:
                ax.annotate(f"×{r['dt_factor']:g}", (r["cpu_per_strain"], r["energy_error_per_strain"]), fontsize=7)
        ax.set_xlabel("CPU seconds per unit strain (N = 386)")
        ax.set_ylabel(r"energy-ledger error per disk per unit strain [$F_c D$]")
        ax.set_title("work-precision (labels: dt / auto dt)", fontsize=10)
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(doc, "work-precision.png"), dpi=110)


if __name__ == "__main__":
    main()
