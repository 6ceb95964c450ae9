#!/usr/bin/env bash
# Records the benchmark suite for regression tracking: builds molten_bench, runs
# it with repetitions in random interleaving order (so that the machine's drift
# spreads over every benchmark instead of biasing the last ones), and writes
# Google Benchmark JSON to perf/results/<UTC time>-<commit>.json. The JSON's
# context names the commit, compiler, flags and CPU, and how much CPU other
# processes took during the run; perf/compare.sh compares two such files.
#
# usage: perf/record.sh [--quick] [--repetitions N] [--sizes LIST] [--build-dir DIR] [--no-build]
#                       [--out FILE] [-- ARGS...]
#   --quick          proves the suite runs: 32k only, 2 repetitions, min time 0.01 s, 20 steps
#                    (no timing is meaningful; CI runs this)
#   --repetitions N  repetitions per benchmark (default 9: compare.py's U test needs 9 or more)
#   --sizes LIST     FCC cells per side (default 20,40: 32k and 256k particles; 80 adds 2M)
#   --build-dir DIR  build directory (default build/release; configured with the release preset
#                    when it holds no CMakeCache.txt)
#   --no-build       use the molten_bench already built there (the commit recorded is HEAD's)
#   --out FILE       where the JSON goes (default perf/results/<UTC time>-<commit>.json)
#   -- ARGS          passed to molten_bench, e.g. -- --benchmark_filter=kernel
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
quick=0
build=1
repetitions=9
sizes=20,40
build_dir=build/release
out=""
extra=()
while (($#)); do
  case "$1" in
    --quick) quick=1 ;;
    --repetitions) repetitions=${2:?--repetitions needs a number}; shift ;;
    --sizes) sizes=${2:?--sizes needs a list such as 20,40}; shift ;;
    --build-dir) build_dir=${2:?--build-dir needs a directory}; shift ;;
    --no-build) build=0 ;;
    --out) out=${2:?--out needs a file name}; shift ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,20p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "record.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
  shift
done
[[ "$repetitions" =~ ^[1-9][0-9]*$ ]] || { echo "record.sh: --repetitions must be a positive integer" >&2; exit 2; }

source "$root/perf/cpu_accounting.sh"
need_python3 record.sh

cd "$root"
if ((build)); then
  [[ -f "$build_dir/CMakeCache.txt" ]] || cmake --preset release -B "$build_dir" >/dev/null
  cmake --build "$build_dir" --target molten_bench
fi
bench="$build_dir/perf/molten_bench"
[[ -x "$bench" ]] || { echo "record.sh: $bench not found (build it or drop --no-build)" >&2; exit 1; }

# What the results depend on besides the code: the commit (and whether the tree
# differs from it), the compiler and the flags molten_bench was compiled with
# (from compile_commands.json: what the build really ran), and the CPU.
commit=$(git -C "$root" rev-parse --short=12 HEAD 2>/dev/null || echo unknown)
if [[ "$commit" != unknown ]] && ! git -C "$root" diff --quiet HEAD -- 2>/dev/null; then commit+="-dirty"; fi
read -r compiler flags < <(/usr/bin/env python3 - "$build_dir/compile_commands.json" <<'EOF'
import json, shlex, sys
try:
    entries = json.load(open(sys.argv[1], encoding="utf-8"))
except OSError:
    print("unknown unknown"); sys.exit()
entry = next((e for e in entries if e["file"].endswith("perf/main.cpp")), None)
if entry is None:
    print("unknown unknown"); sys.exit()
words = shlex.split(entry["command"]) if "command" in entry else entry["arguments"]
keep, skip = [], False
for w in words[1:]:
    if skip:
        skip = False
    elif w in ("-o", "-c", "-MT", "-MF", "-isystem"):
        skip = True
    elif not (w.startswith("-I") or w == "-MD" or w.endswith(".cpp")):
        keep.append(w)
print(words[0], " ".join(keep))
EOF
)
compiler_version=$("$compiler" --version 2>/dev/null | head -1 || echo "$compiler")
cpu="$(lscpu | sed -n 's/^Model name: *//p' | head -1) (family $(lscpu | sed -n 's/^CPU family: *//p' | head -1),\
 model $(lscpu | sed -n 's/^Model: *//p' | head -1)), $(nproc) CPUs$(grep -qw avx512f /proc/cpuinfo && echo ', AVX-512')"

if [[ -z "$out" ]]; then
  mkdir -p perf/results
  out="perf/results/$(date -u +%Y%m%dT%H%M%SZ)-$commit.json"
fi
mkdir -p "$(dirname "$out")"
if ((quick)); then
  repetitions=2
  args=(--molten_sizes=20 --molten_steps=20 --benchmark_min_time=0.01)
else
  args=(--molten_sizes="$sizes")
fi
args+=(--benchmark_repetitions="$repetitions" --benchmark_display_aggregates_only=true
       --benchmark_enable_random_interleaving=true
       --benchmark_out="$out.partial" --benchmark_out_format=json)

load_start=$(cut -d' ' -f1-3 /proc/loadavg)
echo "== record.sh: commit $commit, $compiler_version, $cpu; load average $load_start"
echo "== $bench ${args[*]} ${extra[*]}"
others_start
"$bench" "${args[@]}" "${extra[@]}"
others_stop

mode=full
((quick)) && mode=quick
/usr/bin/env python3 - "$out.partial" "$out" commit="$commit" compiler="$compiler_version" flags="$flags" \
  cpu="$cpu" mode="$mode" load_average_start="$load_start" other_cpu_percent="$others_percent" wall_s="$others_wall" <<'EOF'
import json, sys
data = json.load(open(sys.argv[1], encoding="utf-8"))
data["context"].update({"molten_" + k: v for k, v in (a.split("=", 1) for a in sys.argv[3:])})
with open(sys.argv[2], "w", encoding="utf-8") as f:
    json.dump(data, f, indent=2)
EOF
rm -f "$out.partial"
busy=""
if others_too_busy; then busy=": too busy, rerun before trusting these timings"; fi
echo "== $others_wall s; other processes took $others_percent% of the $(nproc) CPUs meanwhile$busy"
echo "== wrote $out"
