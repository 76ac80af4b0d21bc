#!/usr/bin/env bash
# The libFuzzer campaign (docs/RELIABILITY.md): builds fuzz/ with clang + ASan + UBSan in
# build-fuzz/ and runs every target (or the ones named), each from its committed seeds in
# fuzz/corpus/<name>/ and its past findings in fuzz/regressions/<name>/, for a number of executions or seconds, whichever ends first.
#   bash scripts/fuzz.sh                      # 1e6 executions per target, at most 30 min each
#   bash scripts/fuzz.sh --runs 20000 --seconds 10     # CI's short run
#   bash scripts/fuzz.sh --runs 1000000 ros_bag laser_log
#   bash scripts/fuzz.sh --build-only          # configure and build, run nothing
# LOOKOUT_FUZZ_BUILD_DIR names the build folder; LOOKOUT_FUZZ_TESTS=ON builds the test
# suite there too (scripts/sanitize.sh runs it under the sanitizers).
# Prints one line per target: executions, seconds, findings. Findings (crash-*, leak-*,
# timeout-*, oom-* inputs) are kept in build-fuzz/findings/<name>/; exit status 1 when any.
set -euo pipefail
cd "$(dirname "$0")/.."
runs=1000000
seconds=1800
build_only=0
targets=()
while (($#)); do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --build-only) build_only=1; shift ;;
    -h|--help) sed -n 2,12p "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done

need=(clang-14 libfuzzer-14-dev libclang-rt-14-dev)
. scripts/lib/ensure_packages.sh
ensure_packages fuzz.sh "${need[@]}"

build="${LOOKOUT_FUZZ_BUILD_DIR:-build-fuzz}"
CXX=clang++-14 cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DLOOKOUT_FUZZ=ON -DLOOKOUT_BUILD_TESTS="${LOOKOUT_FUZZ_TESTS:-OFF}" -DLOOKOUT_NATIVE=OFF \
  -DLOOKOUT_ROS=OFF >/dev/null  # the ROS libraries are not instrumented (and leak at exit)
if ((${#targets[@]} == 0)); then
  for f in fuzz/*_fuzzer.cc; do n=$(basename "$f" _fuzzer.cc); targets+=("$n"); done
fi
cmake --build "$build" -j "$(nproc)" --target "${targets[@]/%/_fuzzer}"
((build_only)) && exit 0

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
printf '%-16s %12s %8s %9s\n' target executions seconds findings
for t in "${targets[@]}"; do
  work="$build/corpus/$t"; found="$build/findings/$t"
  mkdir -p "$work" "$found"
  seeds=""
  for d in "fuzz/corpus/$t" "fuzz/regressions/$t"; do [ -d "$d" ] && seeds="$seeds $d"; done
  log="$build/findings/$t.log"
  # The longest input tried. The YAML parser costs per byte (yaml-cpp scans character by
  # character, and every node is an allocation under ASan): with 64 KiB allowed, the
  # corpus grows to multi-KiB configurations and robot_config fell from 3 000 to about
  # 200 executions/s. Every key fits in 1 KiB (the seeds: one per section and all.yml).
  case "$t" in
    robot_config) max_len=1024 ;;
    *) max_len=65536 ;;
  esac
  start=$(date +%s)
  set +e
  "$build/fuzz/${t}_fuzzer" -runs="$runs" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len="$max_len" -artifact_prefix="$found/" -print_final_stats=1 \
    "$work" $seeds >"$log" 2>&1
  rc=$?
  set -e
  secs=$(( $(date +%s) - start ))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  n=$(find "$found" -maxdepth 1 -type f | wc -l)
  printf '%-16s %12s %8s %9s\n' "$t" "${execs:-?}" "$secs" "$n"
  if ((rc != 0 || n > 0)); then status=1; echo "  see $log" >&2; fi
done
exit $status
