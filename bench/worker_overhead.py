#!/usr/bin/env python3
"""CPU cost of computing a run in a worker process (wgsim --job, as the daemon's local executor does)
against the engine's own CPU time for the same run (what an in-process call costs).

    python3 bench/worker_overhead.py [--wgsim build/common/wgsim] [--repeat 9]

For each case it runs the worker `repeat` times and prints, per run: the child's CPU time (rusage: user +
system, everything the process did: start-up, reading the job, the run, writing the result) and the
engine's cpu_seconds from the result (thread CPU time of run_simulation), with minimum and median of the
difference. The daemon's own cost per worker (fork, polling the child every 50 ms, reading the result
file) is measured separately as the daemon's CPU time while a worker runs idle (see docs/server.md).
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import tempfile

CASES = {
    "tiny (L 8, strain 1)": {"phi": 0.7, "eps": 0.05, "shear_rate": 0.1, "L": 8, "strain": 1,
                             "strain_skip": 0.5, "snapshots": 5},
    "L 20 (strain 2, 20 snapshots)": {"phi": 0.78, "eps": 0.05, "shear_rate": 0.05, "L": 20, "strain": 2,
                                      "strain_skip": 1, "snapshots": 20},
}


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--wgsim", default=os.path.join(os.path.dirname(__file__), "..", "build", "common", "wgsim"))
    ap.add_argument("--repeat", type=int, default=9)
    a = ap.parse_args()
    for name, params in CASES.items():
        totals, engines = [], []
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "job.json"), "w") as f:
                json.dump(params, f)
            for seed in range(1, a.repeat + 1):
                params["seed"] = seed
                with open(os.path.join(d, "job.json"), "w") as f:
                    json.dump(params, f)
                before = child_cpu()
                subprocess.run([a.wgsim, "--job", "job.json", "--out", "result.json", "--progress-file",
                                "progress.json", "--quiet"], cwd=d, check=True)
                totals.append(child_cpu() - before)
                with open(os.path.join(d, "result.json")) as f:
                    engines.append(json.load(f)["cpu_seconds"])
        over = [t - e for t, e in zip(totals, engines)]
        print(f"{name}: worker process CPU median {statistics.median(totals):.4f} s, engine "
              f"{statistics.median(engines):.4f} s; overhead min {min(over) * 1e3:.1f} ms, median "
              f"{statistics.median(over) * 1e3:.1f} ms ({100 * statistics.median(over) / statistics.median(engines):.1f} %"
              f" of the engine's time), {a.repeat} runs")


if __name__ == "__main__":
    main()
