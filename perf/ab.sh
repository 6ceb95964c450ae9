#!/usr/bin/env bash
# A/B timing of two builds of molten_bench, for differences smaller than the
# machine's drift. The benchmark VMs swing about 1.4x between a fast and a slow
# state from minute to minute (docs/performance.md), so two records taken
# minutes apart cannot tell a 5 % change from the weather. ab.sh runs the two
# binaries in K rounds of A B B A: both see the same states, and a drift that
# is linear within a round cancels. It then compares each benchmark's A and B
# runs that sat side by side (perf/ab_summary.py): the median of their time
# ratios, and an exact sign test over the pairs; and how much of the CPUs other
# processes took during the rounds (beyond 5 %, the timings are suspect).
# One-thread benchmarks run pinned to one CPU (molten_bench --molten_pin_1thread),
# since this VM's two vCPUs differ in speed; the 2-thread ones are not pinned.
#
# usage: perf/ab.sh [--rounds K] [--repetitions R] [--sizes LIST] [--filter REGEX]
#                   [--threshold PCT] [--no-pin] [--quick] [--out DIR] A B
#   A, B             a molten_bench binary, or a git commit (built once into
#                    build/ab/<commit>/molten_bench from a worktree, release preset)
#   --rounds K       rounds of A B B A (default 4: 8 pairs; the sign test needs 6 pairs
#                    or more to reach p < 0.05)
#   --repetitions R  repetitions per run, of which the median is used (default 3)
#   --sizes LIST     FCC cells per side (default 20,40: 32k and 256k particles)
#   --filter REGEX   benchmarks to run (default: the kernel and the whole step with heat)
#   --threshold PCT  a slowdown of B beyond PCT with p < 0.05 fails (default 5)
#   --no-pin         leave the one-thread benchmarks unpinned; they are also unpinned, with
#                    a warning, when A or B is a molten_bench from before --molten_pin_1thread
#   --quick          proves the script runs: 1 round, 32k, 20 steps, min time 0.01 s (CI);
#                    it sets the rounds, repetitions and sizes, so it refuses those options
#   --out DIR        where the runs' JSON and summary.md go (default perf/results/ab-<UTC time>)
# Exit status: 0 no significant slowdown of B, 1 B significantly slower, 2 usage or input error.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
source "$root/perf/cpu_accounting.sh"
rounds=4
repetitions=3
sizes=20,40
filter='^(kernel_parallel/force_heat/|step/verlet_heat/)'
threshold=5
quick=0
pin=1
out=""
binaries=()
declare -A given=()  # the options --quick would override, each once
while (($#)); do
  case "$1" in
    --rounds) rounds=${2:?--rounds needs a number}; given[$1]=1; shift ;;
    --repetitions) repetitions=${2:?--repetitions needs a number}; given[$1]=1; shift ;;
    --sizes) sizes=${2:?--sizes needs a list such as 20,40}; given[$1]=1; shift ;;
    --filter) filter=${2:?--filter needs a regular expression}; shift ;;
    --threshold) threshold=${2:?--threshold needs a percentage}; shift ;;
    --no-pin) pin=0 ;;
    --quick) quick=1 ;;
    --out) out=${2:?--out needs a directory}; shift ;;
    -h|--help) sed -n '2,29p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "ab.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
    *) binaries+=("$1") ;;
  esac
  shift
done
if ((quick && ${#given[@]})); then
  echo "ab.sh: --quick sets its own rounds, repetitions and sizes, so it cannot take ${!given[*]}" >&2
  exit 2
fi
((${#binaries[@]} == 2)) || { echo "ab.sh: give two builds, A and B (try --help)" >&2; exit 2; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "ab.sh: --rounds must be a positive integer" >&2; exit 2; }
[[ "$repetitions" =~ ^[1-9][0-9]*$ ]] || { echo "ab.sh: --repetitions must be a positive integer" >&2; exit 2; }
[[ "$threshold" =~ ^[0-9]+(\.[0-9]+)?$ ]] || { echo "ab.sh: --threshold must be a percentage" >&2; exit 2; }
need_python3 ab.sh

# Prints the path of build $1's molten_bench: the file itself, or a commit's,
# built from a throwaway worktree the first time it is asked for.
resolve() {
  if [[ -f "$1" ]]; then
    [[ -x "$1" ]] || { echo "ab.sh: '$1' is not executable" >&2; exit 2; }
    echo "$1"
    return
  fi
  local sha
  sha=$(git -C "$root" rev-parse --verify --quiet "$1^{commit}") ||
    { echo "ab.sh: '$1' is neither a molten_bench binary nor a commit" >&2; exit 2; }
  local dir="$root/build/ab/${sha:0:12}"
  if [[ ! -x "$dir/molten_bench" ]]; then
    echo "== building molten_bench at ${sha:0:12} in $dir (a few minutes)" >&2
    rm -rf "$dir"
    git -C "$root" worktree prune
    git -C "$root" worktree add --detach --quiet "$dir/src" "$sha" >&2
    cmake -S "$dir/src" --preset release -B "$dir/build" >/dev/null
    cmake --build "$dir/build" --target molten_bench >&2
    cp "$dir/build/perf/molten_bench" "$dir/molten_bench"
    git -C "$root" worktree remove --force "$dir/src"
    rm -rf "$dir/build"
  fi
  echo "$dir/molten_bench"
}

# Both sides before anything runs (a path is taken from the caller's folder).
a_bench=$(resolve "${binaries[0]}") || exit 2
b_bench=$(resolve "${binaries[1]}") || exit 2
a_bench=$(realpath "$a_bench")
b_bench=$(realpath "$b_bench")
[[ -n "$out" ]] || out="$root/perf/results/ab-$(date -u +%Y%m%dT%H%M%SZ)"
out=$(realpath -m "$out")
if compgen -G "$out/round*.json" >/dev/null; then
  echo "ab.sh: $out already holds rounds of another run: give a new --out" >&2
  exit 2
fi
mkdir -p "$out"
# Copies, so that a rebuild while the rounds run changes neither side.
cp "$a_bench" "$out/A.molten_bench"
cp "$b_bench" "$out/B.molten_bench"
cd "$root"

if ((quick)); then
  rounds=1
  args=(--molten_sizes=20 --molten_steps=20 --benchmark_min_time=0.01 --benchmark_repetitions=1)
else
  args=(--molten_sizes="$sizes" --benchmark_repetitions="$repetitions")
fi
args+=(--benchmark_filter="$filter" --benchmark_report_aggregates_only=true --benchmark_out_format=json)
# An older molten_bench rejects the option as an unrecognised flag: then
# neither side pins. Any other failure of the probe is an error.
if ((pin)); then
  for side in A B; do
    probe=$("$out/$side.molten_bench" --molten_pin_1thread --benchmark_list_tests=true --benchmark_filter='^$' 2>&1) && continue
    if grep -q "unrecognized command-line flag: --molten_pin_1thread" <<<"$probe"; then
      echo "ab.sh: warning: $side's molten_bench has no --molten_pin_1thread: no side pins its one-thread benchmarks" >&2
      pin=0
      break
    fi
    echo "$probe" >&2
    echo "ab.sh: $side's molten_bench failed its --molten_pin_1thread probe (above)" >&2
    exit 2
  done
fi
((pin)) && args+=(--molten_pin_1thread)

echo "== ab.sh: A = ${binaries[0]}, B = ${binaries[1]}; $rounds rounds of A B B A; $out"
began=$(date +%s)
done_runs=0
others_start
for ((r = 1; r <= rounds; ++r)); do
  for slot in A1 B1 B2 A2; do
    start=$(date +%s)
    log="$out/round$r-$slot.log"
    "$out/${slot:0:1}.molten_bench" "${args[@]}" --benchmark_out="$out/round$r-$slot.json" >"$log" 2>&1 ||
      { tail -n 20 "$log" >&2; echo "ab.sh: ${slot:0:1}'s molten_bench failed in round $r ($log)" >&2; exit 2; }
    done_runs=$((done_runs + 1))
    now=$(date +%s)
    left=$(((now - began) * (4 * rounds - done_runs) / done_runs))
    echo "   round $r/$rounds, $slot: $((now - start)) s; about $(((left + 30) / 60)) min left"
  done
done
others_stop

status=0
python3 perf/ab_summary.py --threshold "$threshold" --a "${binaries[0]}" --b "${binaries[1]}" "$out" |
  tee "$out/summary.md" || status=${PIPESTATUS[0]}
printf '\nOther processes took %s%% of the %d CPUs during the rounds (%s CPU-s in %s s).\n' \
  "$others_percent" "$(nproc)" "$others_cpu" "$others_wall" | tee -a "$out/summary.md"
if others_too_busy; then
  echo "ab.sh: warning: other processes took more than 5 % of the CPUs: the timings are suspect, rerun when the machine is quieter" |
    tee -a "$out/summary.md" >&2
fi
echo "== wrote $out/summary.md"
exit "$status"
