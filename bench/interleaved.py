#!/usr/bin/env python3
"""bench_engine cases in interleaved processes: min and median over rounds.

Each round runs every case (a --benchmark_filter of bench_engine) once, as its own process, in the order
given; alternating the cases round by round exposes them to the same load on a shared machine. Prints,
per case, the minimum and median over the rounds of the CPU ns per particle-step (all of the run's threads)
and of the wall-clock ns per particle-step, and each case's speed against the first case: the first case's
wall time over its own, the median over the rounds of each round's pair (the ratio of two runs side by side).

  python3 bench/interleaved.py [--rounds 7] [--bench build/bench/bench_engine] FILTER [FILTER ...]
  e.g. the kernels at L = 200:  'ProtocolStep/L:200/verlet:0/kernel:0/' '.../kernel:1/' '.../kernel:2/'
       the threads at L = 200:  'ProtocolStep/L:200/verlet:0/kernel:-1/threads:1/' '.../threads:2/'
"""
import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run_case(bench, flt):
    out = subprocess.run([str(bench), f"--benchmark_filter={flt}", "--benchmark_format=json"], check=True,
                         capture_output=True, text=True).stdout
    rows = [b for b in json.loads(out)["benchmarks"] if b.get("run_type", "iteration") == "iteration"]
    if len(rows) != 1:
        sys.exit(f"filter {flt!r} matched {len(rows)} benchmarks, not one")
    b = rows[0]
    return b["ns_per_particle_step"], b.get("wall_ns_per_particle_step", float("nan"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--bench", default=str(ROOT / "build/bench/bench_engine"))
    ap.add_argument("filters", nargs="+")
    a = ap.parse_args()
    cpu = {f: [] for f in a.filters}
    wall = {f: [] for f in a.filters}
    for r in range(a.rounds):
        for f in a.filters:
            c, w = run_case(a.bench, f)
            cpu[f].append(c)
            wall[f].append(w)
        print(f"round {r + 1}/{a.rounds}: " + ", ".join(f"{wall[f][-1]:.1f}" for f in a.filters), file=sys.stderr,
              flush=True)
    print(f"ns per particle-step over {a.rounds} interleaved rounds: CPU min / median, wall min / median, "
          "speed against the first case (median of the rounds' ratios)")
    first = wall[a.filters[0]]
    for f in a.filters:
        c, w = cpu[f], wall[f]
        speed = statistics.median(r / x for r, x in zip(first, w))
        print(f"  {f:55s} {min(c):6.1f} / {statistics.median(c):6.1f}   {min(w):6.1f} / {statistics.median(w):6.1f}"
              f"   {speed:.2f}")


if __name__ == "__main__":
    main()
