#!/usr/bin/env bash
# Regenerates the regression reference (tests/regression/reference/*.json) with the wgsim of a Release
# build: after a bump of kEngineVersion (common/include/wetgran/run/run_spec.h) when results change on purpose,
# or after a change of tests/regression/cases.json. docs/testing.md, Regression.
#   scripts/update-regression-reference.sh [BUILD_DIR]   (default: build)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
cmake --build "$build" -j2 --target wgsim
python3 "$root/tests/regression/check.py" --wgsim "$build/common/wgsim" --update
