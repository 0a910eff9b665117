#!/usr/bin/env bash
# Sets up (scripts/setup.sh) and runs every test:
#   1. the GoogleTest suites and the contract checks (ctest) on the Release build;
#   2. the same under AddressSanitizer + UndefinedBehaviorSanitizer (clang, build-sanitize/);
#   3. each libFuzzer target, from the same build, on its seed corpus: the G-code and plot
#      parsers for MMPRINT_FUZZ_SECONDS (default 60), the three small decoders (config keys,
#      joint plans, wire frames: millions of runs a minute) for half of it.
# Ends with one line "tests: N passed, M failed, K skipped"; exits non-zero on any failure —
# and, with CI=true (.ci/run sets it), on any skip: a test skipped there means a package or
# a file the setup should have provided is missing, not that all is well.
set -uo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
fuzz_seconds=${MMPRINT_FUZZ_SECONDS:-60}
half_seconds=$((fuzz_seconds / 2 > 0 ? fuzz_seconds / 2 : 1))  # libFuzzer: 0 would be forever
passed=0 failed=0 skipped=0

ctest_run() {  # ctest_run BUILD_DIR LABEL
  local log
  log=$(mktemp)
  ctest --test-dir "$1" --output-on-failure -j "$jobs" 2>&1 | tee "$log"
  local line total fails skips
  line=$(grep -E 'tests passed, [0-9]+ tests failed out of [0-9]+' "$log" | tail -1)
  if [ -z "$line" ]; then
    echo "test: $2: ctest did not finish" >&2
    failed=$((failed + 1))
  else
    total=$(sed -E 's/.*out of ([0-9]+).*/\1/' <<<"$line")
    fails=$(sed -E 's/.* ([0-9]+) tests failed.*/\1/' <<<"$line")
    # ctest counts a skipped test among the passed ones; it lists them apart.
    skips=$(grep -cE '^[[:space:]]+[0-9]+ - .* \(Skipped\)$' "$log")
    grep -E '^[[:space:]]+[0-9]+ - .* \(Skipped\)$' "$log" | sed "s/^[[:space:]]*/test: $2: skipped: /" >&2
    passed=$((passed + total - fails - skips))
    failed=$((failed + fails))
    skipped=$((skipped + skips))
  fi
  rm -f "$log"
}

echo "== setup and Release build"
scripts/setup.sh || { echo "tests: 0 passed, 1 failed, 0 skipped"; exit 1; }
echo "== tests (Release)"
ctest_run build release

echo "== tests under ASan + UBSan"
# One clang build serves the suites under the sanitizers and the fuzz targets (libFuzzer's
# coverage instrumentation, fuzzer-no-link, costs the suites little): -O1 and line tables only
# (-g1), what the sanitizers' reports need, at a fraction of the compile time of -O2 -g.
sanitize_ok=0
if cmake -S . -B build-sanitize -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
      -DMMPRINT_SANITIZE=ON -DMMPRINT_BUILD_FUZZ=ON -DMMPRINT_BUILD_BENCH=OFF >/dev/null &&
   cmake --build build-sanitize; then
  sanitize_ok=1
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer \
    LSAN_OPTIONS=suppressions=$PWD/scripts/lsan.supp ctest_run build-sanitize sanitizers
else
  echo "test: the sanitizer build failed" >&2
  failed=$((failed + 1))
fi

fuzz_one() {  # fuzz_one TARGET SECONDS: its seeds, then fuzzing; "fuzz_TARGET: ok (…)"
  local target=$1 seconds=$2 work
  work=$(mktemp -d)
  mkdir "$work/corpus"
  if [ "$target" = gcode ]; then  # the golden cases and the bad corpus are the seeds
    cp tests/gcode/*.gcode tests/gcode/bad/*.gcode "$work/corpus/"
  else
    cp fuzz/corpus/"$target"/* "$work/corpus/"
  fi
  if (cd "$work" && LSAN_OPTIONS=suppressions="$OLDPWD/scripts/lsan.supp" \
        "$OLDPWD/build-sanitize/fuzz/fuzz_$target" -max_total_time="$seconds" \
        -timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 corpus) >"$work/log" 2>&1; then
    echo "fuzz_$target: ok ($(grep -Eo 'Done [0-9]+ runs in [0-9]+ second' "$work/log" | tail -1))"
    rm -rf "$work"
  else
    tail -60 "$work/log"
    echo "fuzz_$target: FAILED (the crashing input is above; artifacts in $work)"
    return 1
  fi
}

echo "== fuzzing (${fuzz_seconds} s for the parsers, $half_seconds s for the decoders)"
if [ "$sanitize_ok" -eq 1 ]; then
  # The targets $jobs at a time (each is one process on one core), the longest first.
  results=$(mktemp -d)
  targets=(gcode:$fuzz_seconds plot:$fuzz_seconds config:$half_seconds
           joint_plan:$half_seconds frame:$half_seconds)
  for ((i = 0; i < ${#targets[@]}; i += jobs)); do
    pids=()
    for entry in "${targets[@]:i:jobs}"; do
      fuzz_one "${entry%%:*}" "${entry#*:}" >"$results/${entry%%:*}" 2>&1 &
      pids+=("$!:${entry%%:*}")
    done
    for entry in "${pids[@]}"; do
      if wait "${entry%%:*}"; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
      cat "$results/${entry#*:}"
    done
  done
  rm -rf "$results"
else
  echo "test: no fuzzing without the sanitizer build" >&2
  failed=$((failed + 1))
fi

echo "tests: ${passed} passed, ${failed} failed, ${skipped} skipped"
if [ "${CI:-}" = true ] && [ "$skipped" -gt 0 ]; then
  echo "test: CI: $skipped tests skipped — a skip here is a missing package or file, not a pass" >&2
  exit 1
fi
[ "$failed" -eq 0 ]
