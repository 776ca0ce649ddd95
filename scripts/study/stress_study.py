#!/usr/bin/env python3
"""One planning pass of the stress-control study (scripts/study-stress.sh, docs/validation.md, Stress control)
against a running wgserverd: per point, the held-stress runs that bracket sigma_y (held from rest) and
sigma_a^stress (held after a flowing start), the long held runs of the flow curve under stress control, and
the rate-controlled shear sweep beside them.

The pass is stateless: it reads what the daemon has (GET /v1/stress-flow, GET /v1/runs) and submits what is
missing; identical runs are served by the daemon, not run twice, so a rerun after a restart continues. The
brackets are the daemon's (the critical force's rule, held_bracket.h, at the longest hold of the runs); this
pass drives them as a critical-force study's planner does: a starting grid of held stresses with `seeds`
seeds each at the first hold T, the bracket grown (x 2 or / 2) while an end is missing, bisected while its
relative width is above the target, the trajectories whose verdict at the hold H is unknown and that can move
the bracket extended to H, and, once the width is met, the ends' flowing trajectories extended to 2H until
the daemon says the bracket has converged (no verdict at its ends changed from hold H/2 to H). A converged
bracket read at a shorter hold than the other start's has its ends' flowing trajectories extended to that hold:
a flow started from rest can still arrest after the doubling rule is satisfied (a slow arrest the doubling did
not reach), and hysteresis is a comparison at one hold. A threshold stops at its CPU budget or at hold_max.

Prints one JSON line {"pending": n, "thresholds": {...}} (n: runs submitted or still in flight).
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import wetgran  # noqa: E402

START_REST, START_FLOW = "rest", "flow"


def arg_parser():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--server", default=os.environ.get("WETGRAN_SERVER"))
    p.add_argument("--point", action="append", required=True,
                   help="phi:eps:L:sigma_ref:priority (sigma_ref sets the grid's scale, F_c/D)")
    p.add_argument("--grid", default="0.5,0.71,1,1.41,2", help="the starting stresses in units of sigma_ref")
    p.add_argument("--seeds", type=int, default=3)
    p.add_argument("--hold", type=float, required=True, help="the first hold T (tau)")
    p.add_argument("--hold-max", type=float, required=True, help="no hold beyond this (tau)")
    p.add_argument("--hold-ramp", type=float, required=True, help="the flowing start's ramp (tau)")
    p.add_argument("--start-factor", type=float, default=4.0,
                   help="the flowing start's stress_start in units of sigma_ref")
    p.add_argument("--width", type=float, default=0.1, help="target relative width of a bracket")
    p.add_argument("--budget", type=float, required=True, help="CPU seconds per threshold")
    p.add_argument("--snapshots", type=int, required=True, help="snapshots of a held run at hold T")
    p.add_argument("--arrest-window", type=float, default=None)
    p.add_argument("--flow", default="", help="flow-curve stresses in units of sigma_ref (held from rest)")
    p.add_argument("--flow-time", type=float, default=0)
    p.add_argument("--flow-skip", type=float, default=0)
    p.add_argument("--flow-seeds", type=int, default=2)
    p.add_argument("--shear-rates", default="")
    p.add_argument("--shear-seeds", type=int, default=4)
    p.add_argument("--shear-opts", default="{}", help="JSON: strain, strain_skip, snapshots of the shear runs")
    return p


def rounded(x):
    return float("%.4g" % x)


def all_runs(c, **filters):
    """Every run record GET /v1/runs selects with the filters, page by page."""
    out, cursor = [], None
    while True:
        page = c.runs(limit=1000, cursor=cursor, **filters)
        out += page["runs"]
        cursor = page.get("next_cursor")
        if not cursor:
            return out


def trajectory_cpu(runs):
    """CPU seconds of the finished runs, each trajectory once (an extension's CPU time includes its parent's)."""
    parents = {r.get("parent") for r in runs if r.get("parent") and r.get("cpu_seconds") is not None}
    return sum(r.get("cpu_seconds") or 0 for r in runs if r["id"] not in parents and r["state"] != "cancelled")


class Threshold:
    """One threshold of one point: its runs are selected by the held runs' time_skip (the hold's start)."""

    def __init__(self, a, client, phi, eps, L, sigma_ref, priority, start):
        self.a, self.c = a, client
        self.phi, self.eps, self.L, self.ref, self.priority, self.start = phi, eps, L, sigma_ref, priority, start
        self.held_from = a.hold_ramp if start == START_FLOW else 0.0
        self.key = "sigma_y" if start == START_REST else "sigma_a_stress"

    def params(self, stresses, seeds, hold):
        p = dict(protocol="stress", phi=self.phi, eps=self.eps, L=self.L, stress=stresses, seeds=seeds,
                 time=self.held_from + hold, time_skip=self.held_from,
                 snapshots=int(round((self.a.snapshots - 1) * hold / self.a.hold)) + 1, priority=self.priority)
        if self.start == START_FLOW:
            p.update(stress_start=rounded(self.a.start_factor * self.ref), ramp_time=self.a.hold_ramp)
        if self.a.arrest_window:
            p["arrest_window"] = self.a.arrest_window
        return p

    def runs(self):
        return all_runs(self.c, protocol="stress", phi=self.phi, eps=self.eps, L=self.L, time_skip=self.held_from)

    def document(self):
        try:
            return self.c.stress_flow(self.phi, self.eps, self.L, time_skip=self.held_from)
        except wetgran.ApiError as e:
            if e.status == 404:
                return None
            raise

    def hold(self):
        """The hold this threshold's bracket is read at now (0 before its first runs)."""
        doc = self.document()
        return doc[self.key]["hold"] if doc and doc[self.key].get("hold") else 0.0

    def step(self, hold_floor=0.0):
        """Submits this threshold's next runs; returns (runs submitted or in flight, the state). A converged
        bracket read at a hold below hold_floor (the other start's hold) has its ends' flowing trajectories
        extended to it, so that both thresholds of a point are compared at the same hold."""
        runs = [r for r in self.runs() if r["state"] != "cancelled"]
        if self.start == START_REST:  # the flowing start's runs have a ramp; from rest none
            runs = [r for r in runs if not r["params"].get("ramp_time")]
        in_flight = sum(r["state"] in ("queued", "running") for r in runs)
        cpu = trajectory_cpu(runs)
        state = {"cpu_seconds": cpu, "runs": len(runs)}
        if in_flight:
            return in_flight, dict(state, state="waiting")
        failed = [r["id"] for r in runs if r["state"] == "failed"]
        if failed:
            return 0, dict(state, state="out_of_reach", reason="runs failed: " + ", ".join(failed))
        if not runs:
            grid = [rounded(float(k) * self.ref) for k in self.a.grid.split(",")]
            return self.submit_grid(grid, self.a.hold, "the starting grid"), dict(state, state="running")
        doc = self.document()
        b = doc[self.key]
        H = b["hold"]
        state.update(hold=H, below=b["below"], above=b["above"], value=b["value"], err=b["err"],
                     converged=b["converged"])
        trajectories = b["trajectories"]
        levels = sorted({t["stress"] for t in trajectories})
        # 1. verdicts at H unknown where they can move the bracket
        lo, hi = b["below"], b["above"]
        unknown = sorted({t["stress"] for t in trajectories if t["verdict"] == "unknown"
                          and (lo is None or t["stress"] > lo) and (hi is None or t["stress"] < hi)})
        if lo is not None and hi is None:
            unknown = unknown[:1]
        elif hi is not None and lo is None:
            unknown = unknown[-1:]
        todo = [t for t in trajectories if t["verdict"] == "unknown" and t["stress"] in unknown]
        if todo:
            return self.extend(todo, H, cpu, state, "verdicts at hold %g unknown" % H)
        if cpu >= self.a.budget:
            return 0, dict(state, state="budget_spent")
        # 2. an open end
        if hi is None:
            if levels and max(levels) >= 64 * self.ref:
                return 0, dict(state, state="out_of_reach", reason="every held stress arrests")
            return self.submit_grid([rounded(2 * max(levels))], H, "no flowing stress"), dict(state, state="running")
        if lo is None:
            if min(levels) <= self.ref / 64:
                return 0, dict(state, state="out_of_reach", reason="every held stress flows")
            return self.submit_grid([rounded(min(levels) / 2)], H, "no arrested stress"), dict(state, state="running")
        # 3. bisection
        rel = (hi - lo) / ((hi + lo) / 2)
        mid = rounded((lo + hi) / 2)
        if rel > self.a.width and lo < mid < hi:
            return self.submit_grid([mid], H, "relative width %.3g" % rel), dict(state, state="running")
        # 4. the hold
        floor = min(hold_floor, self.a.hold_max)
        if b["converged"] and H < floor:
            ends = [t for t in trajectories if t["stress"] in (lo, hi) and t["verdict"] == "flowing"]
            if ends:
                return self.extend(ends, floor, cpu, state, "the other start's hold")
        if b["converged"]:
            return 0, dict(state, state="met")
        if 2 * H > self.a.hold_max:
            return 0, dict(state, state="out_of_reach", reason="the hold would pass hold_max")
        ends = [t for t in trajectories if t["stress"] in (lo, hi) and t["verdict"] == "flowing"]
        if not ends:
            return 0, dict(state, state="out_of_reach", reason="no flowing trajectory at the ends to extend")
        return self.extend(ends, 2 * H, cpu, state, "doubling the hold")

    def submit_grid(self, stresses, hold, why):
        s = self.c.sweep(**self.params(stresses, list(range(1, self.a.seeds + 1)), hold))
        print("stress-study: phi %g %s: %s: stresses %s at hold %g (sweep %s)" %
              (self.phi, self.start, why, stresses, hold, s["id"]), file=sys.stderr)
        return len(s["runs"])

    def extend(self, trajectories, hold, cpu, state, why):
        n = 0
        for t in trajectories:
            self.c.extend(t["run"], time=self.held_from + hold, priority=self.priority)
            n += 1
        print("stress-study: phi %g %s: %s: %d trajectories extended to hold %g" %
              (self.phi, self.start, why, n, hold), file=sys.stderr)
        return n, dict(state, state="running")


def flow_and_shear(a, c, phi, eps, L, ref, priority):
    """The flow-curve runs and the shear sweep of a point (submitted once; the daemon serves repeats)."""
    pending = 0
    if a.flow:
        s = c.sweep(idempotency_key="stress-study-flow-%g-%g-%g" % (phi, eps, L), protocol="stress", phi=phi, eps=eps, L=L, stress=[rounded(float(k) * ref) for k in a.flow.split(",")],
                    seeds=a.flow_seeds, time=a.flow_time, time_skip=a.flow_skip, snapshots=a.snapshots,
                    priority=priority - 1, **({"arrest_window": a.arrest_window} if a.arrest_window else {}))
        pending += sum(r["state"] in ("queued", "running") for r in s["runs"])
    if a.shear_rates:
        s = c.sweep(idempotency_key="stress-study-shear-%g-%g-%g" % (phi, eps, L), phi=phi, eps=eps, L=L, shear_rate=[float(r) for r in a.shear_rates.split(",")],
                    seeds=a.shear_seeds, priority=priority - 2, **json.loads(a.shear_opts))
        pending += sum(r["state"] in ("queued", "running") for r in s["runs"])
    return pending


def main():
    a = arg_parser().parse_args()
    c = wetgran.Client(a.server, timeout=600)  # a daemon at nice 19 on a loaded machine answers slowly
    pending, out = 0, {}
    for pt in a.point:
        phi, eps, L, ref, priority = (float(x) for x in pt.split(":"))
        priority = int(priority)
        thresholds = [Threshold(a, c, phi, eps, L, ref, priority, start) for start in (START_REST, START_FLOW)]
        floor = max(t.hold() for t in thresholds)
        for t, start in zip(thresholds, (START_REST, START_FLOW)):
            n, state = t.step(floor)
            pending += n
            out["%g:%g:%g:%s" % (phi, eps, L, start)] = state
        pending += flow_and_shear(a, c, phi, eps, L, ref, priority)
    print(json.dumps({"pending": pending, "thresholds": out}))


if __name__ == "__main__":
    main()
