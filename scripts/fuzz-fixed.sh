#!/usr/bin/env bash
# The fixed fuzz step of the test command (scripts/test-sanitize.sh, docs/testing.md): every libFuzzer target
# replays the committed corpus and regression inputs, then tries a fixed number of mutations from a fixed
# seed, in one process. The same tree gives the same inputs, so the same verdict, on every machine: nothing
# depends on time (no -max_total_time, no -fork or -jobs, no corpus reload), and the feedback is made
# reproducible (edges only, no hit counts and no comparison operands, which vary with timestamps; address
# randomisation off, since addresses steer some paths). Open-ended fuzzing is scripts/fuzz.sh.
#   scripts/fuzz-fixed.sh [TARGET...]
# Environment: BUILD_DIR (the sanitizer tree, default build-sanitize; the targets are built there if needed),
# FUZZ_RUNS (inputs per target, replayed ones included; default: each target's below), FUZZ_SEED (default 1),
# FUZZ_WORK (scratch dir, default $BUILD_DIR/fuzz-fixed; emptied first).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build-sanitize}
WORK=${FUZZ_WORK:-$BUILD_DIR/fuzz-fixed}
SEED=${FUZZ_SEED:-1}
ALL=(fuzz_http_api fuzz_json_readers)
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=("${ALL[@]}")

# Inputs per target: about 60 s each under ASan on one core of the reference machine (docs/testing.md).
declare -A RUNS=([fuzz_http_api]=100000 [fuzz_json_readers]=60000)
# Largest input per target, as scripts/fuzz.sh.
declare -A MAX_LEN=([fuzz_http_api]=8192 [fuzz_json_readers]=16384)

SANITIZE_BUILD_DIR="$BUILD_DIR" "$ROOT/scripts/test-sanitize.sh" --build "${TARGETS[@]}" >/dev/null

# Address randomisation off for the targets (setarch -R); where that is not permitted the step still runs,
# but its feedback, and so the inputs it tries, may differ from run to run.
norandom=(setarch "$(uname -m)" -R)
if ! "${norandom[@]}" true 2>/dev/null; then
  echo "fuzz-fixed: cannot switch address randomisation off (setarch -R): the inputs tried may vary" >&2
  norandom=()
fi

failed=()
for t in "${TARGETS[@]}"; do
  [ -n "${MAX_LEN[$t]:-}" ] || { echo "fuzz-fixed: unknown target '$t' (known: ${ALL[*]})" >&2; exit 2; }
  runs=${FUZZ_RUNS:-${RUNS[$t]}}
  rm -rf "${WORK:?}/$t"
  mkdir -p "$WORK/$t/corpus" "$WORK/$t/findings" "$WORK/$t/seeds"
  # The committed inputs in one fixed order (byte order of their paths in the repository: a directory's listing
  # order depends on the file system), copied to numbered files and given as a list (-seed_inputs); the scratch
  # corpus starts empty. The fuzzer then runs in the work directory with relative paths only, the program
  # linked there, and a fixed environment: with address randomisation off, the sizes of its arguments and
  # environment move the stack, and addresses steer some paths, so they must not depend on where the tree is.
  n=0
  names=()
  while IFS= read -r f; do
    n=$((n + 1))
    printf -v name 'seeds/%05d' "$n"
    cp "$f" "$WORK/$t/$name"
    names+=("$name")
  done < <(cd "$ROOT" && find "fuzz/corpus/$t" "fuzz/regressions/$t" -type f 2>/dev/null | LC_ALL=C sort)
  # No newline at the end: libFuzzer would take it as part of the last file's name.
  (IFS=,; printf '%s' "${names[*]}") >"$WORK/$t/inputs.txt"
  cp "$ROOT/fuzz/$t.dict" "$WORK/$t/dict"
  ln -sf "$BUILD_DIR/fuzz/$t" "$WORK/$t/target"
  log="$WORK/$t/log"
  echo "fuzz-fixed: $t, seed $SEED, $runs inputs (log $log)" >&2
  # -timeout: one input taking 10 s is a finding (a hang); -rss_limit_mb: one input growing memory past 2 GiB.
  if (cd "$WORK/$t" && env -i PATH=/usr/bin:/bin LC_ALL=C ASAN_OPTIONS="${ASAN_OPTIONS:-}" \
        UBSAN_OPTIONS="${UBSAN_OPTIONS:-}" "${norandom[@]}" ./target -seed="$SEED" -runs="$runs" -reload=0 \
        -use_counters=0 -use_cmp=0 -max_len="${MAX_LEN[$t]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
        -dict=dict -artifact_prefix=findings/ -seed_inputs=@inputs.txt corpus) >"$log" 2>&1; then
    grep -E '^(stat::number_of_executed_units|stat::new_units_added)' "$log" | sed "s/^/fuzz-fixed: $t /" >&2 || true
  else
    failed+=("$t")
    tail -n 60 "$log" >&2
    echo "fuzz-fixed: $t FOUND SOMETHING; the input is in $WORK/$t/findings/ (replay: $BUILD_DIR/fuzz/$t <file>)" >&2
  fi
done
[ ${#failed[@]} -eq 0 ] || { echo "fuzz-fixed: findings in ${failed[*]}" >&2; exit 1; }
echo "fuzz-fixed: no findings" >&2
