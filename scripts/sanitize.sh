#!/usr/bin/env bash
# The sanitizer pass of CI (docs/RELIABILITY.md): one clang build with AddressSanitizer +
# UndefinedBehaviorSanitizer of every library, the program and the whole test suite, plus
# the libFuzzer targets (the same objects, coverage-instrumented), then
#   1. every test under the sanitizers (any report fails the test: no recovery), and
#   2. a short run of every fuzzer from its committed seeds and past findings.
#   bash scripts/sanitize.sh                   # what .ci/run does
#   bash scripts/sanitize.sh --fuzz-seconds 60 # longer fuzzing
# Build folder: build-asan/ (LOOKOUT_ASAN_BUILD_DIR overrides). Needs the packages of
# scripts/setup.sh (run it first) and clang's, which fuzz.sh installs.
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_seconds=10
fuzz_runs=20000
while (($#)); do
  case "$1" in
    --fuzz-seconds) fuzz_seconds="$2"; shift 2 ;;
    --fuzz-runs) fuzz_runs="$2"; shift 2 ;;
    -h|--help) sed -n 2,10p "$0"; exit 0 ;;
    *) echo "sanitize.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
build="${LOOKOUT_ASAN_BUILD_DIR:-build-asan}"
start=$(date +%s)

# fuzz.sh installs clang and libFuzzer, configures $build (tests on) and builds the
# fuzzers; it runs them last, after the tests, so a test failure is reported first.
export LOOKOUT_FUZZ_BUILD_DIR="$build" LOOKOUT_FUZZ_TESTS=ON
bash scripts/fuzz.sh --build-only
cmake --build "$build" -j "$(nproc)"
echo "sanitize: built in $(( $(date +%s) - start )) s"

# Leaks are reported (detect_leaks=1); a report or UB aborts the test that made it.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
t0=$(date +%s)
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 1500
echo "sanitize: tests passed under ASan+UBSan in $(( $(date +%s) - t0 )) s"

t0=$(date +%s)
bash scripts/fuzz.sh --runs "$fuzz_runs" --seconds "$fuzz_seconds"
echo "sanitize: fuzzers ran in $(( $(date +%s) - t0 )) s; whole sanitizer pass $(( $(date +%s) - start )) s"
