#!/usr/bin/env bash
# The sanitizer suites (docs/testing.md): a clang tree with AddressSanitizer + UBSan (UBSan halts on the
# first error) and the libFuzzer targets; the engine, analysis and server test suites and the replay of
# the fuzz corpora in it (CTest); then the fixed fuzz step (scripts/fuzz-fixed.sh: every target from the
# committed corpus and regressions, a fixed seed and a fixed number of inputs, so that the same tree gets
# the same verdict on every machine). Exits non-zero on any failure or finding. Run by scripts/test.sh
# after the normal suites; can be run alone (after scripts/install-deps.sh).
#   scripts/test-sanitize.sh                  build, test, fuzz
#   scripts/test-sanitize.sh --build T...     only configure and build targets T in the sanitizer tree
# Environment: SANITIZE_BUILD_DIR (default build-sanitize), FUZZ_RUNS (inputs per fuzz target, default
# scripts/fuzz-fixed.sh's; 0 skips fuzzing), FUZZ_SEED (default 1).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${SANITIZE_BUILD_DIR:-$ROOT/build-sanitize}

# What the tests and the fuzz targets need, nothing else (the client, the page and Slurm are not here).
TARGETS=(test_engine test_wgsim_cli wgsim test_analysis test_server wgserverd wg_openapi_documents fuzz_http_api
  fuzz_json_readers)
# CTest names: engine.*, wgsim.* (the wgsim CLI), analysis.*, server.*, fuzz.replay.*. The studies'
# smoke runs (studies.smoke.*) are engine runs of several minutes each, too slow under ASan. The response
# check (server.responses_match_the_openapi_document) runs server tests of this tree again to record their
# answers and checks the schema, which the normal tree does: it is left out here.
TESTS='^(engine|wgsim|analysis|server|fuzz)\.'
NOT_TESTS='^server\.responses_match_the_openapi_document$'

# Sanitizer reports are failures: UBSan halts (-fno-sanitize-recover), ASan and LeakSanitizer exit
# non-zero; child processes (wgserverd, wgsim) inherit these.
ASAN_DEFAULTS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1
export ASAN_OPTIONS=${ASAN_OPTIONS:-$ASAN_DEFAULTS}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

configure() {
  local launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # -O1 with line tables: readable stack traces, asserts on (no NDEBUG), a tolerable build time. A unity build
  # (16 sources a chunk): the instrumented code of the headers every file includes (JSON, GoogleTest, the
  # standard library) is compiled once a chunk instead of once a file, 2.5x less compile time; the engine's
  # sources and the files with flags of their own are compiled alone (common/CMakeLists.txt).
  cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DWETGRAN_SANITIZE=ON -DWETGRAN_FUZZ=ON \
    -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=16 "${launcher[@]}" >/dev/null
}

if [ "${1:-}" = "--build" ]; then
  shift
  configure
  cmake --build "$BUILD_DIR" -j"$(nproc)" --target "$@"
  exit 0
fi

start=$(date +%s)
configure
cmake --build "$BUILD_DIR" -j"$(nproc)" --target "${TARGETS[@]}"
built=$(date +%s)
echo "test-sanitize: sanitizer tree built in $((built - start)) s" >&2
(cd "$BUILD_DIR" && ctest --output-on-failure -j"$(nproc)" --timeout 900 -R "$TESTS" -E "$NOT_TESTS")
tested=$(date +%s)
echo "test-sanitize: sanitizer suites ran in $((tested - built)) s" >&2
if [ "${FUZZ_RUNS:-}" != 0 ]; then
  BUILD_DIR="$BUILD_DIR" "$ROOT/scripts/fuzz-fixed.sh"
  echo "test-sanitize: fuzzing took $(($(date +%s) - tested)) s" >&2
fi
