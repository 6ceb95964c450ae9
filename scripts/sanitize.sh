#!/usr/bin/env bash
# Sanitizers (docs/robustness.md):
#   1. the `asan` preset (GCC, AddressSanitizer + UndefinedBehaviorSanitizer) runs the whole test suite;
#   2. the `tsan` preset (clang + LLVM's libomp, ThreadSanitizer with the Archer
#      OpenMP tool) runs every OpenMP test (those run at several thread counts),
#      and test_simd as clang compiles it without AVX.
# Any report fails the script. Before the tests, each runs a canary with a planted
# bug (tests/sanitizer_canary) and fails unless the sanitizer reports it, so a
# clean run cannot come from a setup that sees nothing.
# Installs clang and libomp from Debian when missing.
# Build folders: ASAN_DIR (default build/asan) and TSAN_DIR (default build/tsan);
# TSAN_TESTS: a ctest regex for a smaller set of OpenMP tests (the SIMD tests always run).
# Usage: bash scripts/sanitize.sh [asan|tsan]   (default: both)
set -euo pipefail
cd "$(dirname "$0")/.."
asan_dir=${ASAN_DIR:-build/asan}
tsan_dir=${TSAN_DIR:-build/tsan}
jobs=$(nproc)
which=${1:-all}

bash scripts/install-deps.sh
# Any sanitizer report ends the test that raised it with a non-zero exit.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# canary PROGRAM REPORT: runs a program with a planted bug; fails the script
# unless it stops with the sanitizer's report REPORT (a grep pattern).
canary() {
  local program=$1 report=$2 log="$1.log" rc=0
  "$program" >"$log" 2>&1 || rc=$?
  if [ "$rc" -eq 0 ] || ! grep -q "$report" "$log"; then
    cat "$log" >&2
    echo "sanitize: $(basename "$program") exited $rc without the report '$report': this setup would miss such bugs" >&2
    exit 1
  fi
  echo "sanitize: $(basename "$program"): '$report' reported, as planted"
}

if [ "$which" = all ] || [ "$which" = asan ]; then
  start=$SECONDS
  cmake --preset asan -B "$asan_dir"
  cmake --build "$asan_dir" -j "$jobs"
  canary "$asan_dir/tests/sanitizer_canary/heap_overflow_canary" "ERROR: AddressSanitizer: heap-buffer-overflow"
  ctest --test-dir "$asan_dir" --output-on-failure -j "$jobs"
  echo "sanitize: asan: the whole suite is clean ($((SECONDS - start)) s with the build)"
fi

if [ "$which" = all ] || [ "$which" = tsan ]; then
  bash scripts/install-deps.sh clang-14 libomp-14-dev
  start=$SECONDS
  cmake --preset tsan -B "$tsan_dir"
  # The OpenMP tests: those registered at several thread counts (.ompN) and
  # test_thread_independence, which sets 1-4 threads itself; the rest runs on one
  # thread and has nothing to race. Besides them test_simd: this is CI's one
  # clang build that runs tests, and it has no AVX (MOLTEN_NATIVE=OFF), so it
  # checks the portable min / max and shuffles as clang compiles them
  # (`test.sh portable` checks GCC's).
  cmake --build "$tsan_dir" -j "$jobs" --target test_neighbours test_parallel_vs_reference test_heat \
    test_extended_physics test_thread_independence test_simd race_canary
  # Archer reports libomp's barriers, locks and tasks to TSan, so OpenMP's own
  # synchronisation is seen and needs no suppressions. Other libraries (fmt,
  # GoogleTest) are Debian's, not instrumented: their accesses are not checked.
  archer=$(find /usr/lib/llvm-14/lib -name libarcher.so | head -n 1)
  [ -n "$archer" ] || { echo "sanitize: libarcher.so not found (package libomp-14-dev)" >&2; exit 1; }
  export OMP_TOOL_LIBRARIES=$archer
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:ignore_noninstrumented_modules=1}
  canary "$tsan_dir/tests/sanitizer_canary/race_canary" "WARNING: ThreadSanitizer: data race"
  # .omp1 runs are left out: one thread has nothing to race. TSAN_TESTS narrows
  # the set further (e.g. '\.omp2$'). --no-tests=error: a renamed test must not
  # make this pass vacuously, so the SIMD tests run in a call of their own.
  ctest --test-dir "$tsan_dir" --output-on-failure --no-tests=error \
    -R "${TSAN_TESTS:-\.omp[2-9]\$|^ThreadIndependence\.}" -j "$jobs"
  ctest --test-dir "$tsan_dir" --output-on-failure --no-tests=error -R '^Simd\.' -j "$jobs"
  echo "sanitize: tsan: OpenMP tests race-free, SIMD tests pass ($((SECONDS - start)) s with the build)"
fi
