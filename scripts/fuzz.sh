#!/usr/bin/env bash
# Fuzzing (docs/robustness.md): builds the libFuzzer targets of tests/fuzz with
# clang (the `fuzz` preset: ASan + UBSan, fuzzer coverage) and runs each for a
# bounded time from its seed corpus, printing the executions it ran. A finding
# fails the script and leaves the input as <build>/findings/<target>/crash-*:
# copy it into tests/fuzz/regressions/<target>/ (replayed by ctest) and fix the reader.
# Installs clang-14 and libfuzzer-14-dev from Debian when missing.
# Usage: bash scripts/fuzz.sh [SECONDS-PER-TARGET (default 60)] [TARGET...]
# Build folder: FUZZ_DIR (default build/fuzz).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene checkpoint lammps_data xyz)
dir=${FUZZ_DIR:-build/fuzz}

bash scripts/install-deps.sh clang-14 libfuzzer-14-dev libomp-14-dev
cmake --preset fuzz -B "$dir"
cmake --build "$dir" -j "$(nproc)" --target "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export OMP_NUM_THREADS=1  # the readers are serial; one thread keeps executions per second up
status=0
summary=()
for t in "${targets[@]}"; do
  work="$dir/corpus/$t"  # grows as libFuzzer finds new coverage; the seeds stay untouched
  findings="$dir/findings/$t"
  mkdir -p "$work" "$findings"
  log="$dir/fuzz-$t.log"
  echo "fuzz: $t for $seconds s"
  # -rss_limit_mb: a reader must not take gigabytes for a small hostile file.
  if "$dir/tests/fuzz/fuzz_$t" "$work" "tests/fuzz/corpus/$t" -max_total_time="$seconds" -rss_limit_mb=2048 \
    -max_len=65536 -timeout=10 -print_final_stats=1 -artifact_prefix="$findings/" >"$log" 2>&1; then
    result="no finding"
  else
    result="FINDING (see $log and $findings/)"
    status=1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  cover=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 || true)
  summary+=("$(printf '%-12s %10s executions in %s s, %s, %s' "$t" "$runs" "$seconds" "${cover:-cov: ?}" "$result")")
done
printf 'fuzz: %s\n' "${summary[@]}"
exit $status
