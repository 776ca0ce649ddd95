#!/usr/bin/env python3
"""Reruns the regression cases (cases.json) with wgsim and compares them with the committed reference
(reference/*.json), or writes that reference (--update). docs/testing.md, Regression, says why and how.

Every number is compared with a relative tolerance of 1e-9 (and 1e-15 absolute, for values that are zero
up to round-off); strings, booleans, nulls, key sets and array lengths must match exactly. Fields named
after CPU or wall time (any key containing "cpu" or "wall") and the provenance (build, host, times) are not
physics and are skipped.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

REL_TOL = 1e-9
ABS_TOL = 1e-15
MAX_LISTED = 10  # mismatches printed per case

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = os.path.join(HERE, "cases.json")
REFERENCE = os.path.join(HERE, "reference")

CHANGED = """results changed for the same inputs.
If the change is intended, bump kEngineVersion (common/include/wetgran/run/run_spec.h) and regenerate the
reference with scripts/update-regression-reference.sh. Stored runs are deduplicated by a hash that
includes the engine version, so a change without a bump would serve old results as if they were new."""


def skipped(key):
    k = key.lower()
    return "cpu" in k or "wall" in k or k == "provenance"


def compare(ref, new, path, out):
    """Appends to out a line for every difference of new from ref below path."""
    if isinstance(ref, dict) and isinstance(new, dict):
        keys = [k for k in sorted(set(ref) | set(new)) if not skipped(k)]
        for k in keys:
            where = f"{path}.{k}" if path else k
            if k not in new:
                out.append(f"{where}: missing (reference {json.dumps(ref[k])[:60]})")
            elif k not in ref:
                out.append(f"{where}: not in the reference (now {json.dumps(new[k])[:60]})")
            else:
                compare(ref[k], new[k], where, out)
    elif isinstance(ref, list) and isinstance(new, list):
        if len(ref) != len(new):
            out.append(f"{path}: {len(new)} elements, reference {len(ref)}")
        for i, (a, b) in enumerate(zip(ref, new)):
            compare(a, b, f"{path}[{i}]", out)
    elif is_number(ref) and is_number(new):
        if not close(ref, new):
            out.append(f"{path}: {new!r}, reference {ref!r} (relative difference {rel_diff(ref, new):.3g})")
    elif ref != new or type(ref) is not type(new):
        out.append(f"{path}: {json.dumps(new)[:60]}, reference {json.dumps(ref)[:60]}")


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def close(a, b):
    if not (math.isfinite(a) and math.isfinite(b)):
        return a == b
    d = abs(a - b)
    return d <= ABS_TOL or d <= REL_TOL * max(abs(a), abs(b))


def rel_diff(a, b):
    s = max(abs(a), abs(b))
    return abs(a - b) / s if s > 0 else 0.0


def run_wgsim(wgsim, job, out_path, workdir):
    job_path = out_path + ".job.json"
    with open(job_path, "w") as f:
        json.dump(job, f)
    p = subprocess.run([wgsim, "-q", "--job", job_path, "--out", out_path], cwd=workdir,
                       capture_output=True, text=True)
    if p.returncode != 0 or not os.path.exists(out_path):
        raise SystemExit(f"wgsim failed on {job_path} (exit {p.returncode}): {p.stderr.strip()}")
    with open(out_path) as f:
        return json.load(f)


def compute(wgsim, cases, workdir):
    """{case name: document} for every case, as the reference stores it."""
    docs = {}
    for name, job in cases["runs"].items():
        docs[name] = run_wgsim(wgsim, job, os.path.join(workdir, name + ".json"), workdir)
    for name, fit in cases["fits"].items():
        files, version = [], None
        for rate in fit["shear_rates"]:
            for seed in fit["seeds"]:
                job = dict(fit["base"], shear_rate=rate, seed=seed)
                # Relative names: the fit document lists them as run ids.
                file = f"{name}-rate{rate}-seed{seed}.json"
                version = run_wgsim(wgsim, job, os.path.join(workdir, file), workdir)["engine_version"]
                files.append(file)
        p = subprocess.run([wgsim, "fit", *fit["args"], *files], cwd=workdir, capture_output=True, text=True)
        if p.returncode != 0:
            raise SystemExit(f"wgsim fit failed for {name} (exit {p.returncode}): {p.stderr.strip()}")
        docs[name] = {"engine_version": version, "fit": json.loads(p.stdout)}
    return docs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--wgsim", required=True, help="the wgsim binary of the build under test")
    ap.add_argument("--update", action="store_true", help="write the reference instead of comparing")
    args = ap.parse_args()
    wgsim = os.path.abspath(args.wgsim)
    with open(CASES) as f:
        cases = json.load(f)

    with tempfile.TemporaryDirectory(prefix="wetgran-regression-") as work:
        docs = compute(wgsim, cases, work)

    if args.update:
        os.makedirs(REFERENCE, exist_ok=True)
        for name, doc in docs.items():
            with open(os.path.join(REFERENCE, name + ".json"), "w") as f:
                json.dump(doc, f, indent=1, sort_keys=True)
                f.write("\n")
        print(f"wrote {len(docs)} reference files to {REFERENCE} (engine {next(iter(docs.values()))['engine_version']})")
        return 0

    failed = []
    for name, doc in docs.items():
        path = os.path.join(REFERENCE, name + ".json")
        if not os.path.exists(path):
            failed.append(f"{name}: no reference file {path}")
            continue
        with open(path) as f:
            ref = json.load(f)
        if ref.get("engine_version") != doc["engine_version"]:
            failed.append(f"{name}: the reference was made by engine {ref.get('engine_version')!r}, "
                          f"this build is engine {doc['engine_version']!r}")
            continue
        diffs = []
        compare(ref, doc, "", diffs)
        if diffs:
            more = f"\n    ... and {len(diffs) - MAX_LISTED} more" if len(diffs) > MAX_LISTED else ""
            failed.append(f"{name}: {len(diffs)} fields differ:\n    " + "\n    ".join(diffs[:MAX_LISTED]) + more)
        else:
            print(f"{name}: same as the reference")
    if failed:
        print("REGRESSION: " + CHANGED + "\n\n" + "\n".join(failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
