#!/usr/bin/env python3
"""Checks perf/summarise_results.py's table of the machine's ceilings on
made-up runs: the FMA peaks and the triad per thread count, the kernel's flop
rate from its ns_per_pair and rows_wrapping, its share of each peak, and that
no share is computed across files. Run by .ci/run; exits non-zero on a failure."""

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
    # The names as molten_bench writes them, with MinTime's suffix.
    full = f"{name}/min_time:0.200/real_time"
    return {"name": full, "run_name": full, "run_type": "iteration", "real_time": ms, "time_unit": "ms",
            **counters}


def machine(t, scale, lanes8=True):
    rows = [iteration(f"machine/fma/lanes:4/omp:{t}", 2.0, flops_per_s=50e9 * scale),
            iteration(f"machine/triad/omp:{t}", 5.0, bytes_per_s=30e9 * scale)]
    if lanes8:
        rows.append(iteration(f"machine/fma/lanes:8/omp:{t}", 2.0, flops_per_s=100e9 * scale))
    return rows


def kernel(t, scale):
    # 2.5 ns per pair at 47 + 9 / 3 = 50 flops per pair is 20 GFLOP/s.
    return [iteration(f"kernel_parallel/force_heat/N:32000/omp:{t}", 3.4 / scale, ns_per_pair=2.5 / scale,
                      rows_wrapping=1.0 / 3.0)]


def summarise(*runs):
    with tempfile.TemporaryDirectory() as d:
        paths = []
        for i, benchmarks in enumerate(runs):
            paths.append(os.path.join(d, f"run{i}.json"))
            with open(paths[-1], "w", encoding="utf-8") as f:
                json.dump({"context": {}, "benchmarks": benchmarks}, f)
        run = subprocess.run([sys.executable, os.path.join(HERE, "summarise_results.py"), *paths],
                             capture_output=True, text=True)
    if run.returncode != 0:
        print(run.stderr)
    return run.returncode, run.stdout.splitlines()


def ceilings(lines):
    """The rows of the ceilings table, found by its header, as lists of cells."""
    for i, line in enumerate(lines):
        if line.startswith("| threads | FMA flop/s"):
            rows = []
            for row in lines[i + 2:]:
                if not row.startswith("|"):
                    break
                rows.append([c.strip() for c in row.strip("|").split("|")])
            return rows
    return []


# One run: 1 thread with peaks of 50 and 100 GFLOP/s and the kernel at 20
# GFLOP/s (40 % and 20 %); 2 threads with everything twice as fast.
code, lines = summarise(machine(1, 1.0) + kernel(1, 1.0) + machine(2, 2.0) + kernel(2, 2.0))
check("one run: it runs", code == 0)
rows = ceilings(lines)
check("one run: two rows", len(rows) == 2)
if len(rows) == 2:
    check("1 thread: peaks, triad and the kernel's rate", rows[0][:5] == ["1", "50G", "100G", "30G", "20G"])
    check("1 thread: 40 % and 20 % of the peaks", rows[0][5:7] == ["40", "20"])
    check("2 threads: the same shares of twice the peaks",
          rows[1][:7] == ["2", "100G", "200G", "60G", "40G", "40", "20"])
every = [[c.strip() for c in line.strip("|").split("|")] for line in lines if line.startswith("|")]
listed = [r for r in every if r[0].startswith("machine/")]
check("the machine benchmarks are listed, with no size", len(listed) == 6 and all(r[1] == "-" for r in listed))

# A build without AVX-512: no 8-lane peak, so no share of it.
code, lines = summarise(machine(1, 1.0, lanes8=False) + kernel(1, 1.0))
rows = ceilings(lines)
check("no 8-lane benchmark: a dash for it and its share",
      code == 0 and len(rows) == 1 and rows[0][2] == "-" and rows[0][5:7] == ["40", "-"])

# The kernel from one file, the machine from another: no share across runs.
code, lines = summarise(kernel(1, 1.0), machine(1, 1.0))
rows = ceilings(lines)
check("two files: the kernel's rate, but no share", code == 0 and len(rows) == 1 and rows[0][4:7] == ["20G", "-", "-"])

# A run without the machine benchmarks (an older record): no ceilings table.
code, lines = summarise(kernel(1, 1.0))
check("no machine benchmarks: no ceilings table", code == 0 and not ceilings(lines))

if failures:
    print(f"summarise_results.py: {len(failures)} check(s) failed")
    sys.exit(1)
print("summarise_results.py: all checks passed")
