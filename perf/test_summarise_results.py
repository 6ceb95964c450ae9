#!/usr/bin/env python3
"""Checks perf/summarise_results.py's table of the machine's ceilings on a
made-up run: the FMA peaks and the triad per thread count, the kernel's flop
rate from its ns_per_pair, and its share of each peak. Run by .ci/run; exits
non-zero on a failure."""

import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
failures = []


def check(what, ok):
    if not ok:
        failures.append(what)
        print(f"FAIL: {what}")


def iteration(name, ms, **counters):
    return {"name": name, "run_name": name, "run_type": "iteration", "real_time": ms, "time_unit": "ms", **counters}


# One thread: peaks of 50 and 100 GFLOP/s; the kernel at 2.5 ns per pair, which
# at 50 flops per pair is 20 GFLOP/s: 40 % and 20 % of them. Two threads: peaks
# twice as high, the kernel at 1.25 ns: the same shares.
benchmarks = []
for t, scale in ((1, 1.0), (2, 2.0)):
    benchmarks += [
        iteration(f"machine/fma/lanes:4/omp:{t}", 2.0, flops_per_s=50e9 * scale),
        iteration(f"machine/fma/lanes:8/omp:{t}", 2.0, flops_per_s=100e9 * scale),
        iteration(f"machine/triad/omp:{t}", 5.0, bytes_per_s=30e9 * scale),
        iteration(f"kernel_parallel/force_heat/N:32000/omp:{t}", 3.4 / scale, ns_per_pair=2.5 / scale),
    ]

with tempfile.TemporaryDirectory() as d:
    path = os.path.join(d, "run.json")
    with open(path, "w", encoding="utf-8") as f:
        json.dump({"context": {}, "benchmarks": benchmarks}, f)
    run = subprocess.run([sys.executable, os.path.join(HERE, "summarise_results.py"), path],
                         capture_output=True, text=True)

check("it runs", run.returncode == 0)
lines = run.stdout.splitlines()
try:
    start = next(i for i, line in enumerate(lines) if line.startswith("The machine's ceilings"))
    rows = [[c.strip() for c in line.strip("|").split("|")] for line in lines[start + 4:start + 6]]
except StopIteration:
    rows = []
check("the ceilings table is printed", len(rows) == 2)
if len(rows) == 2:
    check("1 thread: peaks, triad and the kernel's rate",
          rows[0][:5] == ["1", "50G", "100G", "30G", "20G"])
    check("1 thread: 40 % and 20 % of the peaks", rows[0][5:7] == ["40", "20"])
    check("2 threads: the same shares of twice the peaks",
          rows[1][:7] == ["2", "100G", "200G", "60G", "40G", "40", "20"])
every = [[c.strip() for c in line.strip("|").split("|")] for line in lines if line.startswith("|")]
machine_rows = [r for r in every if r[0].startswith("machine/")]
check("the machine benchmarks are listed, with no size",
      len(machine_rows) == 6 and all(r[1] == "-" for r in machine_rows))
if run.returncode != 0:
    print(run.stderr)

if failures:
    print(f"summarise_results.py: {len(failures)} check(s) failed")
    sys.exit(1)
print("summarise_results.py: all checks passed")
