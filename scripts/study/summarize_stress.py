#!/usr/bin/env python3
"""The tables of the stress-control study (scripts/study-stress.sh, docs/validation.md, Stress control), from
a running wgserverd: per point sigma_y and sigma_a^stress with their brackets (GET /v1/stress-flow, the
critical force's rule at the longest hold), the rate-controlled sigma_a (GET /v1/fits), their ratio, whether
each bracket has converged, the CPU spent; then the flow curve under stress control (the long held runs from
rest) beside the rate-controlled sigma_xy(shear rate) (the Fit document's points and a + b shear_rate^2) and
the shear-band probability per rate (GET /v1/shear-bands).

Writes DOC/stress-table.md and DOC/stress.json. --check (the smoke form): exit 1 unless both thresholds of
every point are bracketed.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from stress_study import START_FLOW, START_REST, Threshold, all_runs, arg_parser, trajectory_cpu, wetgran  # noqa: E402


def bracket_text(b):
    if b["below"] is None and b["above"] is None:
        return "-"
    side = lambda v: "?" if v is None else "%.4g" % v  # noqa: E731
    value = "%.4g ± %.2g " % (b["value"], b["err"]) if b["value"] is not None else ""
    return "%s(%s, %s]" % (value, side(b["below"]), side(b["above"]))


def level_of(lv):
    return {"stress": lv["stress"], "shear_rate": lv["shear_rate"], "shear_rate_err": lv["shear_rate_err"],
            "flowing": lv["flowing"], "arrested": len(lv["arrested"])}


def main():
    p = arg_parser()
    p.add_argument("--out", required=True)
    p.add_argument("--doc", required=True)
    p.add_argument("--check", action="store_true")
    a = p.parse_args()
    c = wetgran.Client(a.server, timeout=600)
    points, ok = [], True
    for pt in a.point:
        phi, eps, L, ref, priority = (float(x) for x in pt.split(":"))
        entry = {"phi": phi, "eps": eps, "L": L, "sigma_ref": ref}
        for start in (START_REST, START_FLOW):
            t = Threshold(a, c, phi, eps, L, ref, int(priority), start)
            doc = t.document()
            b = doc[t.key] if doc else {"below": None, "above": None, "value": None, "err": None, "hold": None,
                                        "converged": False, "changed": [], "trajectories": []}
            b = {k: v for k, v in b.items() if k != "trajectories"} | {"trajectories": len(b["trajectories"])}
            # the held levels of the threshold's runs: their mean rate over the hold, transient included
            b["levels"] = [level_of(lv) for lv in (doc or {}).get("from_rest" if start == START_REST else "after_flow", [])]
            b["cpu_seconds"] = trajectory_cpu(t.runs())
            entry[t.key] = b
            ok &= b["below"] is not None and b["above"] is not None
        y, s = entry["sigma_y"], entry["sigma_a_stress"]
        entry["ratio"] = y["value"] / s["value"] if y["value"] and s["value"] else None
        entry["hysteresis"] = (y["below"] is not None and s["above"] is not None and y["below"] >= s["above"])
        try:
            fit = c.fit(phi, eps, L)
        except wetgran.ApiError as e:
            fit = {"sigma_a": None, "error": str(e)}
        entry["sigma_a"], entry["sigma_a_err"] = fit.get("sigma_a"), fit.get("sigma_a_err")
        entry["fit_points"] = [{"shear_rate": q["shear_rate"], "sigma_xy": q["mean"], "err": q["stderr"]}
                               for q in ((fit.get("components") or {}).get("xy") or {}).get("points", [])]
        xy = (fit.get("components") or {}).get("xy") or {}
        entry["fit_a"], entry["fit_b"] = xy.get("a"), xy.get("b")
        try:
            flow = c.stress_flow(phi, eps, L, time_skip=a.flow_skip) if a.flow else None
        except wetgran.ApiError:
            flow = None
        entry["stress_flow"] = [level_of(lv) for lv in (flow or {}).get("from_rest", [])]
        try:
            bands = c.bands(eps, L, phi=phi)["points"]
            entry["band_probability"] = {str(r["shear_rate"]): r["probability"] for r in bands[0]["by_shear_rate"]} \
                if bands else {}
        except wetgran.ApiError:
            entry["band_probability"] = {}
        entry["cpu_seconds"] = trajectory_cpu(all_runs(c, phi=phi, eps=eps, L=L))
        points.append(entry)

    os.makedirs(a.doc, exist_ok=True)
    with open(os.path.join(a.doc, "stress.json"), "w") as f:
        json.dump({"points": points}, f, indent=1)
    num = lambda v, f="%.4g": "-" if v is None else f % v  # noqa: E731
    lines = ["| φ | σ_y [bracket] | σ_a^stress [bracket] | σ_a (rate control) | σ_y/σ_a^stress | converged (σ_y, σ_a^stress; hold τ) | CPU s |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for e in points:
        y, s = e["sigma_y"], e["sigma_a_stress"]
        conv = "%s (%s), %s (%s)" % ("yes" if y["converged"] else "no", num(y["hold"], "%g"),
                                     "yes" if s["converged"] else "no", num(s["hold"], "%g"))
        sa = "%.4f ± %.4f" % (e["sigma_a"], e["sigma_a_err"]) if e["sigma_a"] is not None else "-"
        lines.append("| %g | %s | %s | %s | %s | %s | %.0f |" % (e["phi"], bracket_text(y), bracket_text(s), sa,
                                                               num(e["ratio"], "%.3g"), conv, e["cpu_seconds"]))
    lines += ["", "Flow curve under stress control beside the rate-controlled fit a + b γ̇² at the same γ̇ (the "
              "1000 τ runs measured from 300 τ; the thresholds' runs over their hold, at its longest):", "",
              "| φ | runs | σ held | γ̇ (stress control) | flowing / arrested | a + b γ̇² at that γ̇ |",
              "| --- | --- | --- | --- | --- | --- |"]
    for e in points:
        rows = [("1000 τ from rest", lv) for lv in e["stress_flow"]]
        rows += [("threshold, from rest", lv) for lv in e["sigma_y"]["levels"]]
        rows += [("threshold, after flow", lv) for lv in e["sigma_a_stress"]["levels"]]
        for kind, lv in rows:
            g = lv["shear_rate"]
            pred = e["fit_a"] + e["fit_b"] * g * g if g is not None and e["fit_a"] is not None else None
            rate = "-" if g is None else ("%.4g ± %.2g" % (g, lv["shear_rate_err"]) if lv["shear_rate_err"]
                                          else "%.4g" % g)
            lines.append("| %g | %s | %.4g | %s | %d / %d | %s |" % (e["phi"], kind, lv["stress"], rate, lv["flowing"],
                                                                   lv["arrested"], num(pred)))
    lines += ["", "Rate control: σ_xy(γ̇) (Fit document points) and the shear-band probability per rate:", "",
              "| φ | γ̇ | σ_xy | band probability |", "| --- | --- | --- | --- |"]
    for e in points:
        for q in e["fit_points"]:
            bp = e["band_probability"].get(str(q["shear_rate"]))
            lines.append("| %g | %g | %.4f ± %.4f | %s |" % (e["phi"], q["shear_rate"], q["sigma_xy"], q["err"],
                                                            num(bp, "%.2f")))
    with open(os.path.join(a.doc, "stress-table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    if a.check and not ok:
        print("summarize_stress: a threshold is not bracketed", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
