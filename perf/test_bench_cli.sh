#!/usr/bin/env bash
# molten_bench's own options: bad values are refused with a message that names
# the option, and --molten_pin_1thread pins only where this process may run.
# Usage: test_bench_cli.sh MOLTEN_BENCH (ctest runs it; no timing is checked).
set -u
bench=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0
expect() {  # expect CODE DESCRIPTION MESSAGE-REGEX COMMAND...: exit CODE, and stdout+stderr match MESSAGE-REGEX
  local want=$1 what=$2 message=$3
  shift 3
  "$@" >"$work/out" 2>&1
  local got=$?
  if [ "$got" -ne "$want" ] || ! grep -Eq -- "$message" "$work/out"; then
    echo "FAIL: $what: exit $got (expected $want), output:"; cat "$work/out"; failures=$((failures + 1))
  else
    echo "ok: $what"; passes=$((passes + 1))
  fi
}
list=(--benchmark_list_tests=true)

expect 0 "the suite lists its benchmarks" '^step/verlet_heat/N:32000/omp:1/' "$bench" "${list[@]}" --molten_sizes=20
expect 2 "a size that is no number" "--molten_sizes: 'x' is not a whole number" \
  "$bench" "${list[@]}" --molten_sizes=20,x
expect 2 "an empty size list" "--molten_sizes=: give a list such as 20,40" "$bench" "${list[@]}" --molten_sizes=
expect 2 "a size list ending in a comma" "--molten_sizes=20,40,: give a list" "$bench" "${list[@]}" --molten_sizes=20,40,
expect 2 "an empty item" "--molten_sizes: '' is not a whole number" "$bench" "${list[@]}" --molten_sizes=20,,40
expect 2 "a size past the 32-bit indices" "--molten_sizes: 1024 is outside 1..1023" \
  "$bench" "${list[@]}" --molten_sizes=1024
expect 2 "zero threads" "--molten_threads: 0 is outside 1..4096" "$bench" "${list[@]}" --molten_threads=0
expect 2 "steps with trailing text" "--molten_steps: '20s' is not a whole number" "$bench" "${list[@]}" --molten_steps=20s
expect 2 "steps past a long" "--molten_steps: 99999999999999999999 is outside" \
  "$bench" "${list[@]}" --molten_steps=99999999999999999999
expect 2 "a CPU that is no number" "--molten_pin_1thread: 'a' is not a whole number" \
  "$bench" "${list[@]}" --molten_pin_1thread=a
expect 2 "a CPU past the CPU set" "--molten_pin_1thread: 5000 is outside 0.." \
  "$bench" "${list[@]}" --molten_pin_1thread=5000
expect 2 "a CPU outside the process's mask" "--molten_pin_1thread=1023: this process may run only on CPUs " \
  "$bench" "${list[@]}" --molten_pin_1thread=1023
expect 1 "an unknown option still goes to Google Benchmark" "unrecognized command-line flag" \
  "$bench" "${list[@]}" --molten_pin
expect 0 "the skin study lists one benchmark per skin" '^step_skin/skin:0.3/N:32000/omp:1/' \
  "$bench" "${list[@]}" --molten_sizes=20 --molten_threads=1 --molten_skins=0.1,0.3
expect 0 "... the first one too" '^step_skin/skin:0.1/N:32000/omp:1/' \
  "$bench" "${list[@]}" --molten_sizes=20 --molten_threads=1 --molten_skins=0.1,0.3
expect 2 "a skin given twice" "--molten_skins: 0.1 is given twice" "$bench" "${list[@]}" --molten_skins=0.1,0.3,0.10
expect 2 "a skin that is NaN" "--molten_skins: nan is outside" "$bench" "${list[@]}" --molten_skins=nan
expect 2 "a skin past 1" "--molten_skins: 1.5 is outside" "$bench" "${list[@]}" --molten_skins=1.5
expect 2 "a skin below the smallest double" "--molten_skins: 1e-400 is outside" "$bench" "${list[@]}" --molten_skins=1e-400
expect 2 "a skin that is no number" "--molten_skins: '0.1x' is not a decimal number" \
  "$bench" "${list[@]}" --molten_skins=0.1x
expect 2 "a skin of zero" "--molten_skins: 0 is outside \\(0, 1\\]" "$bench" "${list[@]}" --molten_skins=0.2,0
expect 2 "a skin list ending in a comma" "--molten_skins=0.2,: give a list" "$bench" "${list[@]}" --molten_skins=0.2,
expect 2 "a negative warm-up" "--molten_skin_warmup: -1 is outside 0.." "$bench" "${list[@]}" --molten_skin_warmup=-1
if [ "$(nproc)" -ge 2 ] && command -v taskset >/dev/null; then
  expect 2 "CPU 0 from a process confined to CPU 1" "may run only on CPUs 1$" \
    taskset -c 1 "$bench" "${list[@]}" --molten_pin_1thread=0
fi

# A pinned run: the one-thread benchmarks run, and the context says where.
expect 0 "a pinned one-thread run" 'machine/fma' "$bench" --molten_pin_1thread --molten_threads=1 \
  --benchmark_filter='^machine/fma/' --benchmark_min_time=0.01 --benchmark_repetitions=1 \
  --benchmark_out="$work/pinned.json" --benchmark_out_format=json
expect 0 "its JSON names the CPU" '"molten_pin_1thread": "CPU [0-9]+"' cat "$work/pinned.json"
# The JSON goes to a file of its own: written to /dev/stdout, it went through a
# second descriptor onto the same file as the console output, each at its own
# offset, and the console's lines sometimes overwrote it.
expect 0 "an unpinned run" 'machine/fma' "$bench" --molten_threads=1 \
  --benchmark_filter='^machine/fma/' --benchmark_min_time=0.01 --benchmark_repetitions=1 \
  --benchmark_out="$work/unpinned.json" --benchmark_out_format=json
expect 0 "its JSON says it is unpinned" '"molten_pin_1thread": "off"' cat "$work/unpinned.json"

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
