#!/usr/bin/env python3
"""The engine against the LAMMPS baseline, interleaved on one machine.

Each round runs the LAMMPS baseline (bench/lammps/baseline.sh: bidisperse Hertz disks, repulsion only,
sheared at 0.02, one core; it prints ns per particle-step at L = 20 and 200) and then bench_engine's
one-thread shear step at the same sizes, dry (DryStep: eps 0, repulsion only, as LAMMPS) and wet
(ProtocolStep: eps 0.05, with bridges), on the best pair kernel this CPU runs. Alternating the programs
round by round exposes both to the same load. Prints, per case, the minimum and median over the rounds of
ns per particle-step, and the ratios LAMMPS / wetgran of the minima and of the medians.

  python3 bench/vs_lammps.py [--rounds 7] [--baseline bench/lammps/baseline.sh] [--bench build/bench/bench_engine]

Needs lmp (apt-get install -y lammps). The baseline caches its prepared states in /tmp/lammps-baseline.
"""
import argparse
import json
import re
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def lammps_round(baseline):
    out = subprocess.run(["bash", str(baseline)], check=True, capture_output=True, text=True).stdout
    got = {}
    for n, ns in re.findall(r"lammps N=(\d+) ns_per_particle_step=([0-9.]+)", out):
        got[int(n)] = float(ns)
    if len(got) != 2:
        sys.exit(f"the baseline printed no two sizes:\n{out}")
    small, large = sorted(got)
    return {20: got[small], 200: got[large]}


def wetgran_round(bench):
    cases = {}
    for name, flt in (("dry", "DryStep/L:(20|200)/verlet:0/"), ("wet", "ProtocolStep/L:(20|200)/verlet:0/kernel:-1/threads:1/")):
        out = subprocess.run([str(bench), f"--benchmark_filter={flt}", "--benchmark_format=json"], check=True,
                             capture_output=True, text=True).stdout
        for b in json.loads(out)["benchmarks"]:
            L = int(re.search(r"L:(\d+)", b["name"]).group(1))
            cases[(name, L)] = b["ns_per_particle_step"]
    return cases


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--baseline", default=str(ROOT / "bench/lammps/baseline.sh"))
    ap.add_argument("--bench", default=str(ROOT / "build/bench/bench_engine"))
    a = ap.parse_args()
    series = {}
    for r in range(a.rounds):
        for L, ns in lammps_round(a.baseline).items():
            series.setdefault(("lammps", L), []).append(ns)
        for key, ns in wetgran_round(a.bench).items():
            series.setdefault(key, []).append(ns)
        print(f"round {r + 1}/{a.rounds}: " + ", ".join(f"{k[0]} L {k[1]} {v[-1]:.1f}" for k, v in sorted(series.items())),
              file=sys.stderr, flush=True)
    print(f"ns per particle-step over {a.rounds} interleaved rounds (min / median):")
    for key in sorted(series):
        v = series[key]
        print(f"  {key[0]:7s} L {key[1]:4d}: {min(v):6.1f} / {statistics.median(v):6.1f}")
    print("ratio LAMMPS / wetgran (of the minima, of the medians):")
    for case in ("dry", "wet"):
        for L in (20, 200):
            lm, us = series[("lammps", L)], series[(case, L)]
            print(f"  {case} L {L:4d}: {min(lm) / min(us):.2f}, {statistics.median(lm) / statistics.median(us):.2f}")


if __name__ == "__main__":
    main()
