#!/usr/bin/env bash
# Compares two molten_bench results (perf/record.sh) with Google Benchmark's own
# compare.py (Debian's libbenchmark-tools), prints its table, and fails when a
# benchmark got slower by more than the threshold with statistical significance:
# its median real time rose by more than --threshold and compare.py's
# Mann-Whitney U test on the repetitions gives p < --alpha.
#
# usage: perf/compare.sh [--threshold PCT] [--alpha P] [--full] [BASELINE.json] CONTENDER.json
#   BASELINE.json    defaults to the newest file in perf/baselines/
#   --threshold PCT  slowdown that counts as a regression (default 10)
#   --alpha P        significance level of the U test (default 0.05)
#   --full           the whole table (mean, standard deviation and CV rows too; default:
#                    median and U-test rows)
# Exit status: 0 no significant regression, 1 regression, 2 usage or input error.
# The machine/ benchmarks are printed as the machine's state and never fail.
# A benchmark with too few repetitions for the U test (under 2 in either file;
# 9 or more are needed for the test to mean much) is reported and never fails.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
threshold=10
alpha=0.05
full=0
files=()
while (($#)); do
  case "$1" in
    --threshold) threshold=${2:?--threshold needs a percentage}; shift ;;
    --alpha) alpha=${2:?--alpha needs a p-value}; shift ;;
    --full) full=1 ;;
    -h|--help) sed -n '2,17p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "compare.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
    *) files+=("$1") ;;
  esac
  shift
done
case ${#files[@]} in
  1)
    baseline=$(ls -1 "$root"/perf/baselines/*.json 2>/dev/null | sort | tail -1 || true)
    [[ -n "$baseline" ]] || { echo "compare.sh: no baseline in perf/baselines/; name one" >&2; exit 2; }
    files=("$baseline" "${files[0]}") ;;
  2) ;;
  *) echo "compare.sh: give one or two result files (try --help)" >&2; exit 2 ;;
esac
for f in "${files[@]}"; do
  [[ -r "$f" ]] || { echo "compare.sh: cannot read $f" >&2; exit 2; }
done

# compare.py ships in libbenchmark-tools and needs SciPy for the U test; both
# from Debian, run by Debian's python3 (another python3 on PATH may lack SciPy).
compare_py=/usr/share/benchmark/compare.py
python=/usr/bin/python3
missing=()
[[ -f "$compare_py" ]] || missing+=(libbenchmark-tools)
"$python" -c 'import scipy' 2>/dev/null || missing+=(python3-scipy)
if ((${#missing[@]})); then
  echo "== compare.sh: installing ${missing[*]}"
  ((EUID == 0)) || { echo "compare.sh: run as root to install ${missing[*]}, or install them" >&2; exit 2; }
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
fi

report=$(mktemp)
trap 'rm -f "$report"' EXIT
"$python" "$compare_py" --no-color -a --alpha "$alpha" -d "$report" benchmarks "${files[0]}" "${files[1]}" |
  if ((full)); then cat; else grep -Ev '_(mean|stddev|cv) '; fi
"$python" - "$report" "$threshold" "$alpha" "${files[@]}" <<'EOF'
import json, statistics, sys

report_path, threshold, alpha, base_path, new_path = sys.argv[1:]
threshold, alpha = float(threshold) / 100.0, float(alpha)

def context(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f).get("context", {})

base, new = context(base_path), context(new_path)
print()
for label, path, c in (("baseline ", base_path, base), ("contender", new_path, new)):
    print(f"{label} {path}: commit {c.get('molten_commit', '?')}, {c.get('date', '?')}, "
          f"{c.get('molten_mode', '?')} mode, others took {c.get('molten_other_cpu_percent', '?')}% of the CPUs")
for key in ("host_name", "molten_cpu", "molten_compiler", "molten_flags", "num_cpus"):
    if base.get(key) != new.get(key):
        print(f"warning: {key} differs: {base.get(key)!r} vs {new.get(key)!r}: timings may not be comparable")
# Pinned one-thread runs time one chosen CPU (molten_bench --molten_pin_1thread);
# files from before the option ran unpinned.
pins = [c.get("molten_pin_1thread", "off") for c in (base, new)]
if pins[0] != pins[1]:
    print(f"warning: one-thread benchmarks pinned {pins[0]!r} in the baseline, {pins[1]!r} in the contender: "
          "their timings are not comparable")
for label, c in (("baseline", base), ("contender", new)):
    try:
        busy = float(c.get("molten_other_cpu_percent", 0) or 0) > 5
    except ValueError:  # "?": record.sh could not read /proc/stat
        busy = False
        print(f"warning: the {label} run does not say how busy the machine was")
    if busy:
        print(f"warning: other processes were busy during the {label} run: its timings are suspect")

with open(report_path, encoding="utf-8") as f:
    report = json.load(f)
pvalue = {r["name"]: r["utest"].get("time_pvalue") for r in report if r["run_type"] != "aggregate" and r["utest"]}
# Change of the median real time over the repetitions, (contender - baseline) / baseline,
# from the repetitions compare.py paired (the aggregates are absent with one repetition).
change = {}
for r in report:
    if r["run_type"] != "aggregate":
        old = statistics.median(m["real_time"] for m in r["measurements"])
        new = statistics.median(m["real_time_other"] for m in r["measurements"])
        change[r["name"]] = new / old - 1.0
# The machine/ benchmarks (perf/bench_machine.cpp) time the machine, not molten:
# their change says how the two runs' machine states differ and never fails.
machine = {name: c for name, c in change.items() if name.startswith("machine/")}
for name, c in sorted(machine.items()):
    print(f"the machine: {name} {100 * c:+.1f}% (time; not a verdict on the code)")
regressions, untested = [], []
for name, c in change.items():
    if c <= threshold or name in machine:
        continue
    p = pvalue.get(name)
    if p is None:
        untested.append((name, c))
    elif p < alpha:
        regressions.append((name, c, p))

for name, c in untested:
    print(f"slower, not testable (too few repetitions): {name} {100 * c:+.1f}%")
for name, c, p in regressions:
    print(f"REGRESSION: {name} {100 * c:+.1f}% (median real time, U test p = {p:.4f})")
if regressions:
    print(f"{len(regressions)} benchmark(s) slower by more than {100 * threshold:g}% at p < {alpha:g}")
    sys.exit(1)
print(f"no benchmark slower by more than {100 * threshold:g}% at p < {alpha:g}")
EOF
