#!/usr/bin/env python3
"""Tables of scripts/study-fig2.sh from the daemon's own documents (standard library only).

  summarize_fig2.py [--check] OUT DOC POINT...   (POINT = phi:eps:L[:C:alpha]; the daemon's URL in $WGSERVER)

Reads each point's critical-force study (GET /v1/studies/{id}, its id in OUT/studies/), the service's
critical-force documents (GET /v1/critical-forces at the point's C and alpha) and B (GET /v1/universality
at the default C and alpha, per box size and over all), and writes
DOC/fig2-table.md: the studies, the ratio nu_cosine/nu_shear, B with both errors, F_c L against L,
start-up from rest against the sustaining force, and nu against the hardness C. Nothing is computed here that the service does not
report, apart from F_c L and the force ratios of the hysteresis table. --check: exit 1 unless every
point's study has ended with an F_c and the service reports a sustained F_c there.
"""
import json
import os
import sys
import urllib.request

args = sys.argv[1:]
CHECK = bool(args) and args[0] == "--check"
rest = args[1:] if CHECK else args
OUT, DOC, POINTS = rest[0], rest[1], rest[2:]
URL = os.environ["WGSERVER"]


def get(path):
    with urllib.request.urlopen(URL + path, timeout=600) as r:
        return json.load(r)


# The run-parameter table's defaults of C and alpha, as the daemon serves them.
_table = {q["name"]: q.get("default") for q in get("/v1/defaults")["run_parameters"]}
DEFAULT_C, DEFAULT_ALPHA = f"{_table['C']:g}", f"{_table['alpha']:g}"


def tag(p, e, L, C=None, A=None):
    return f"phi{p}_eps{e}_L{L}" + (f"_C{C}_alpha{A}" if C else "")


def num(x, digits=4):
    return "—" if x is None else f"{x:.{digits}g}"


def pm(x, err, digits=3):
    if x is None:
        return "—"
    return f"{x:.{digits}g} ± {err:.2g}" if err is not None else f"{x:.{digits}g}"


def same(a, b):
    return abs(float(a) - float(b)) <= 1e-12 * max(1.0, abs(float(b)))


points = [tuple((pt.split(":") + [None, None])[:5]) for pt in POINTS]  # (phi, eps, L, C, alpha)
studies = {}
for pt in points:
    path = f"{OUT}/studies/{tag(*pt)}.id"
    if os.path.exists(path):
        studies[pt] = get(f"/v1/studies/{open(path).read().strip()}")

DEFAULTS = f"C={DEFAULT_C}&alpha={DEFAULT_ALPHA}"
sizes = sorted({float(pt[2]) for pt in points if pt[3] is None})
universality = {L: get(f"/v1/universality?L={L:g}&{DEFAULTS}") for L in sizes}
overall = get(f"/v1/universality?{DEFAULTS}")
service = {}
for pt in points:
    p, e, L, C, A = pt
    doc = get(f"/v1/critical-forces?phi={p}&eps={e}&L={L}&C={C or DEFAULT_C}&alpha={A or DEFAULT_ALPHA}")
    service[pt] = doc["points"][0] if doc.get("points") else None


def service_point(*pt):
    return service.get(tuple(pt))


lines = ["# Fig. 2 with the sustained critical force (scripts/study-fig2.sh)", ""]
lines += ["## Per point: the critical-force study and the service's reading", "",
          "| φ | ε | L | study | F_c (study) | bracket | hold (τ) | converged at (τ) | CPU (s) | runs | "
          "F_c (service, sustained) | F_c_ramp | ν_cosine | ν_shear | ratio | ν_theory |",
          "| --- " * 16 + "|"]
total_cpu = 0.0
for pt in points:
    p, e, L, C, A = pt
    if C is not None:
        continue  # the hardness table below
    s = studies.get(pt)
    d = service_point(*pt)
    if s is None:
        lines.append(f"| {p} | {e} | {L} | not created | " + "| " * 12)
        continue
    total_cpu += s.get("cpu_spent") or 0.0
    b = s.get("bracket") or {}
    counts = s.get("counts") or {}
    nruns = len(s.get("runs") or [])
    row = [p, e, L, s["state"], pm(s.get("F_c"), s.get("F_c_err")),
           f"{num(b.get('lo'))} – {num(b.get('hi'))}" if b else "—", num(s.get("hold")),
           num(s.get("converged_hold")), f"{s.get('cpu_spent') or 0:.0f}", str(nruns)]
    if d is None:
        row += ["—"] * 6
    else:
        row += [f"{pm(d.get('F_c'), d.get('F_c_err'))} ({d.get('reading')})",
                pm(d.get("F_c_ramp"), d.get("F_c_ramp_err")), pm(d.get("nu_cosine"), d.get("nu_cosine_err")),
                pm(d.get("nu_shear"), d.get("nu_shear_err")), pm(d.get("ratio"), d.get("ratio_err")),
                pm(d.get("nu_theory"), d.get("nu_theory_err"))]
    lines.append("| " + " | ".join(str(x) for x in row) + " |")
lines += ["", f"CPU of the studies: {total_cpu:.0f} s in all.", ""]

lines += ["## B (the service's fit, sustained points only)", "",
          "| box | points used | B | B_err (statistical) | B_err scaled | shown | χ²/dof | paper |",
          "| --- | --- | --- | --- | --- | --- | --- | --- |"]
for name, u in [(f"L = {L:g}", universality[L]) for L in sizes] + [("all sizes", overall)]:
    lines.append(f"| {name} | {u.get('points_used')} | {num(u.get('B'))} | {num(u.get('B_err'), 2)} | "
                 f"{num(u.get('B_err_scaled'), 2)} | {u.get('B_err_shown')} | {num(u.get('chi2_dof'), 3)} | "
                 f"{u.get('B_paper')} ± {u.get('B_paper_err')} |")
warnings = sorted({w for u in list(universality.values()) + [overall] for w in u.get("warnings", [])})
if warnings:
    lines += ["", "Warnings of the fits:"] + [f"- {w}" for w in warnings]
lines.append("")

lines += ["## F_c L against L (ε = 0.01)", "", "| φ | L | F_c L (sustained) | F_c L (ramp) |", "| --- | --- | --- | --- |"]
for pt in sorted(points, key=lambda t: (float(t[0]), float(t[2]))):
    p, e, L, C, _ = pt
    if not same(e, 0.01) or C is not None:
        continue
    d = service_point(*pt)
    if d is None or d.get("F_c") is None:
        continue
    fl = float(L)
    ramp = d.get("F_c_ramp")
    ramp_err = d.get("F_c_ramp_err")  # null with one ramp run (the study's range ramp)
    lines.append(f"| {p} | {L} | {pm(d['F_c'] * fl, (d.get('F_c_err') or 0) * fl)} | "
                 f"{pm(ramp * fl if ramp else None, ramp_err * fl if ramp_err is not None else None)} |")
lines.append("")

lines += ["## Start-up from rest against the sustaining force", "",
          "| φ | ε | L | F_c (study) | force from rest | F / F_c | runs | arrested (never started or stopped) | V_mean |",
          "| --- " * 9 + "|"]
for pt in points:
    p, e, L, C, _ = pt
    if C is not None or not os.path.exists(f"{OUT}/studies/rest_{tag(p, e, L)}.id"):
        continue
    s, d = studies.get(pt), service_point(*pt)
    fc = s.get("F_c") if s else None
    for ff in (d or {}).get("fixed_force", []):
        if ff.get("start") != "rest" or not fc:
            continue
        lines.append(f"| {p} | {e} | {L} | {num(fc)} | {num(ff['force'])} | {ff['force'] / fc:.2f} | "
                     f"{ff['runs']} | {ff['arrested']} | {pm(ff.get('V_mean'), ff.get('V_mean_err'))} |")
lines.append("")

hardness = [pt for pt in points if pt[3] is not None]
if hardness:
    lines += ["## ν against the hardness C (φ 0.70, L 18)", "",
              "| ε | C | α | study | F_c (study) | CPU (s) | ν_cosine (service) | ν_shear | ratio |",
              "| --- " * 9 + "|"]
    base = [(p, e, L, DEFAULT_C, DEFAULT_ALPHA, (p, e, L, None, None)) for p, e, L, C, A in hardness]
    rows = {(p, e, L, C, A, pt) for p, e, L, C, A, pt in base if pt in studies}
    rows |= {(*pt, pt) for pt in hardness}
    for p, e, L, C, A, pt in sorted(rows, key=lambda r: (float(r[1]), float(r[4]), float(r[3]))):
        s, d = studies.get(pt) or {}, service_point(*pt) or {}
        lines.append(f"| {e} | {C} | {A} | {s.get('state', '—')} | {pm(s.get('F_c'), s.get('F_c_err'))} | "
                     f"{s.get('cpu_spent') or 0:.0f} | {pm(d.get('nu_cosine'), d.get('nu_cosine_err'))} | "
                     f"{pm(d.get('nu_shear'), d.get('nu_shear_err'))} | {pm(d.get('ratio'), d.get('ratio_err'))} |")
    lines.append("")

os.makedirs(DOC, exist_ok=True)
with open(f"{DOC}/fig2-table.md", "w") as f:
    f.write("\n".join(lines))
print("\n".join(lines))
if CHECK:
    bad = [":".join(x for x in pt if x) for pt in points
           if (studies.get(pt) or {}).get("state") in (None, "running")
           or (studies.get(pt) or {}).get("F_c") is None
           or (service_point(*pt) or {}).get("reading") != "sustained"]
    if bad:
        sys.exit("summarize_fig2: no ended study with a sustained F_c at " + ", ".join(bad))
