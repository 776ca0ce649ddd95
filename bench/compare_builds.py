#!/usr/bin/env python3
"""Two builds' bench_engine on the same cases, in interleaved processes: min and median over rounds.

Each round runs every case once per build, build A then build B, each as its own process, so both meet the
same load. Prints per case and build the minimum and median over the rounds of the CPU ns per particle-step
(all of the run's threads) and of the wall-clock ns per particle-step.

  python3 bench/compare_builds.py --a OLD/bench/bench_engine --b build/bench/bench_engine [--rounds 3] [CASE ...]
  (default cases: the wet shear step at L = 20, 200, 400, the cosine step at L = 20, 200, two threads at 200)
"""
import argparse
import json
import statistics
import subprocess
import sys

DEFAULT_CASES = [
    "ProtocolStep/L:20/verlet:0/kernel:-1/threads:1/",
    "ProtocolStep/L:200/verlet:0/kernel:-1/threads:1/",
    "ProtocolStep/L:400/verlet:0/kernel:-1/threads:1/",
    "CosineStep/L:20/verlet:0",
    "CosineStep/L:200/verlet:0",
    "ProtocolStep/L:200/verlet:0/kernel:-1/threads:2/",
]


def run_case(bench, case):
    out = subprocess.run([bench, f"--benchmark_filter={case}", "--benchmark_format=json"], check=True,
                         capture_output=True, text=True).stdout
    rows = [b for b in json.loads(out)["benchmarks"] if b.get("run_type", "iteration") == "iteration"]
    if len(rows) != 1:
        sys.exit(f"case {case!r} matched {len(rows)} benchmarks of {bench}, not one")
    return rows[0]["ns_per_particle_step"], rows[0]["wall_ns_per_particle_step"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--a", required=True, help="bench_engine of the first build")
    ap.add_argument("--b", required=True, help="bench_engine of the second build")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("cases", nargs="*", default=DEFAULT_CASES)
    args = ap.parse_args()
    got = {}
    for _ in range(args.rounds):
        for case in args.cases:
            for name, bench in (("A", args.a), ("B", args.b)):
                got.setdefault((case, name), []).append(run_case(bench, case))
    for case in args.cases:
        for name in ("A", "B"):
            cpu = [c for c, _ in got[(case, name)]]
            wall = [w for _, w in got[(case, name)]]
            print(f"{case:52s} {name}: cpu min {min(cpu):6.1f} median {statistics.median(cpu):6.1f}   "
                  f"wall min {min(wall):6.1f} median {statistics.median(wall):6.1f}")


if __name__ == "__main__":
    main()
