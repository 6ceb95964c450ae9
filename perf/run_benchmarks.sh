#!/usr/bin/env bash
# Builds molten_bench with the release preset, runs the whole suite (about 6-8
# minutes on 2 cores), writes <results>/<UTC timestamp>.json and prints the
# parallel/reference kernel ratio and the headline figures from it
# (perf/summarise_results.py; docs/performance.md explains each figure). It also
# prints how much CPU other processes took during the run: on a shared machine
# a busy neighbour slows the 2-thread benchmarks most.
#
# usage: perf/run_benchmarks.sh [--quick] [--results DIR] [--build-dir DIR] [--no-build] [-- ARGS...]
#   --quick          only the 32k sizes, --benchmark_min_time=0.01, 1 repetition, 20 steps: proves the suite runs
#   --results DIR    where the JSON goes (default: results/, git-ignored)
#   --build-dir DIR  configure the release preset into DIR with tests off, instead of build/release
#                    (useful while tests/ does not configure)
#   --no-build       use the molten_bench already built in the build directory
#   -- ARGS          passed to molten_bench, e.g. -- --benchmark_filter=kernel --molten_step_2m
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
quick=0
build=1
results=results
build_dir=""
extra=()
while (($#)); do
  case "$1" in
    --quick) quick=1 ;;
    --results) results=${2:?--results needs a directory}; shift ;;
    --build-dir) build_dir=${2:?--build-dir needs a directory}; shift ;;
    --no-build) build=0 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,15p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run_benchmarks.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
  shift
done

source "$root/perf/cpu_accounting.sh"
need_python3 run_benchmarks.sh

cd "$root"
if [[ -z "$build_dir" ]]; then
  bin_dir=build/release
  configure=(cmake --preset release)
else
  bin_dir=$build_dir
  configure=(cmake --preset release -B "$build_dir" -DMOLTEN_BUILD_TESTS=OFF)
fi
if ((build)); then
  "${configure[@]}" >/dev/null
  cmake --build "$bin_dir" --target molten_bench
fi
bench="$bin_dir/perf/molten_bench"
[[ -x "$bench" ]] || { echo "run_benchmarks.sh: $bench not found (build it or drop --no-build)" >&2; exit 1; }

mkdir -p "$results"
out="$results/$(date -u +%Y%m%dT%H%M%SZ).json"
args=(--benchmark_out="$out" --benchmark_out_format=json)
if ((quick)); then
  args+=(--benchmark_filter='N:32000/|^machine/' --benchmark_min_time=0.01 --benchmark_repetitions=1 --molten_steps=20)
fi

echo "== $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) CPUs; load average: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== $bench ${args[*]} ${extra[*]}"
others_start
"$bench" "${args[@]}" "${extra[@]}"
others_stop
echo "== molten_bench took $others_wall s, $others_own CPU-s of its own;" \
  "other processes used $others_cpu CPU-s ($others_percent% of the $(nproc) CPUs)"
echo "== load average now: $(cut -d' ' -f1-3 /proc/loadavg); results in $out"
python3 "$root/perf/summarise_results.py" "$out"
