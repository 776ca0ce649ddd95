#!/usr/bin/env bash
# Runs the libFuzzer targets (fuzz/, docs/testing.md) one after the other, each for SECONDS (default 60),
# starting from the committed seed corpus and regression inputs. New corpus entries and findings go to
# a scratch dir, never into the repo; copy a finding to fuzz/regressions/<target>/ by hand once it is
# understood. Exits non-zero if any target found something (crash, sanitizer report, 500, leak, timeout).
#   scripts/fuzz.sh [SECONDS] [TARGET...]      e.g.  scripts/fuzz.sh 600 fuzz_http_api
# Environment: BUILD_DIR (the sanitizer tree, default build-sanitize; the targets are built there if
# needed), FUZZ_WORK (scratch dir, default $BUILD_DIR/fuzz-work; kept between runs, so a long run resumes
# from what earlier ones found), FUZZ_ARGS (more libFuzzer flags).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build-sanitize}
WORK=${FUZZ_WORK:-$BUILD_DIR/fuzz-work}
SECONDS_EACH=${1:-60}
[ $# -gt 0 ] && shift
ALL=(fuzz_http_api fuzz_json_readers)
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=("${ALL[@]}")

# Largest input per target: a pipelined session of several requests; a result document (~5 kB).
declare -A MAX_LEN=([fuzz_http_api]=8192 [fuzz_json_readers]=16384)

SANITIZE_BUILD_DIR="$BUILD_DIR" "$ROOT/scripts/test-sanitize.sh" --build "${TARGETS[@]}" >/dev/null
# Sanitizer options: as given (scripts/test-sanitize.sh sets its own); UBSan halts in any case
# (-fno-sanitize-recover), and LeakSanitizer is on by default.

failed=()
for t in "${TARGETS[@]}"; do
  [ -n "${MAX_LEN[$t]:-}" ] || { echo "fuzz: unknown target '$t' (known: ${ALL[*]})" >&2; exit 2; }
  mkdir -p "$WORK/$t/corpus" "$WORK/$t/findings"
  inputs=("$WORK/$t/corpus" "$ROOT/fuzz/corpus/$t")  # new entries go to the first directory
  [ -d "$ROOT/fuzz/regressions/$t" ] && inputs+=("$ROOT/fuzz/regressions/$t")
  log="$WORK/$t/last.log"
  # With -fork=1 -ignore_crashes=1 the fuzzer exits 0 after findings: what it leaves in findings/ counts too.
  found_before=$(find "$WORK/$t/findings" -type f | wc -l)
  echo "fuzz: $t for ${SECONDS_EACH} s (log $log)" >&2
  # -timeout: one input taking 10 s is a finding (a hang); -rss_limit_mb: one input growing memory past 2 GiB.
  # shellcheck disable=SC2086
  if "$BUILD_DIR/fuzz/$t" -max_total_time="$SECONDS_EACH" -max_len="${MAX_LEN[$t]}" -timeout=10 \
       -rss_limit_mb=2048 -print_final_stats=1 -dict="$ROOT/fuzz/$t.dict" \
       -artifact_prefix="$WORK/$t/findings/" ${FUZZ_ARGS:-} "${inputs[@]}" >"$log" 2>&1 &&
     [ "$(find "$WORK/$t/findings" -type f | wc -l)" -eq "$found_before" ]; then
    grep -E '^(stat::number_of_executed_units|stat::new_units_added)' "$log" | sed "s/^/fuzz: $t /" >&2 || true
  else
    failed+=("$t")
    tail -n 60 "$log" >&2
    echo "fuzz: $t FOUND SOMETHING; the input is in $WORK/$t/findings/ (replay: $BUILD_DIR/fuzz/$t <file>)" >&2
  fi
done
[ ${#failed[@]} -eq 0 ] || { echo "fuzz: findings in ${failed[*]}" >&2; exit 1; }
echo "fuzz: no findings" >&2
