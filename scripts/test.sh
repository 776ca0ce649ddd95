#!/usr/bin/env bash
# The test command: installs dependencies, builds, runs every test suite (CTest: engine, analysis,
# daemon, client, page, Slurm), then the sanitizer suites and a bounded fuzzing run
# (scripts/test-sanitize.sh, docs/testing.md). Long studies and benchmarks are separate commands (see README).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
"$ROOT/scripts/install-deps.sh"
BUILD_DIR=${BUILD_DIR:-$ROOT/build} "$ROOT/scripts/build.sh"
(cd "${BUILD_DIR:-$ROOT/build}" && ctest --output-on-failure -j"$(nproc)" --timeout 900)
"$ROOT/scripts/test-sanitize.sh"
