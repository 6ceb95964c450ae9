#!/usr/bin/env python3
"""Checks perf/ab_summary.py on made-up rounds: the sign test against exact
binomial values, the pairing of A B B A runs, and the exit status for a B that
is slower, faster or the same. Run by .ci/run; exits non-zero on a failure."""

import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ab_summary  # noqa: E402

failures = []


def check(what, ok):
    if not ok:
        failures.append(what)
        print(f"FAIL: {what}")


# Exact two-sided binomial tails: 2 * sum_{i <= k} C(n, i) / 2^n.
check("8 of 8 gives 2/256", ab_summary.sign_test(8, 0) == 2 / 256)
check("7 of 8 gives 2 * 9/256", ab_summary.sign_test(7, 1) == 18 / 256)
check("4 of 8 gives 1", ab_summary.sign_test(4, 4) == 1.0)
check("2 of 2 gives 0.5", ab_summary.sign_test(2, 0) == 0.5)
check("no pairs give 1", ab_summary.sign_test(0, 0) == 1.0)


def write_rounds(directory, a_ms, b_ms, pins=(None, None)):
    """One benchmark, 'k/N:1', with A's and B's median times per round (lists of 2 per round);
    pins: A's and B's molten_pin_1thread context (None: none, as from an older molten_bench)."""
    for r, (a, b) in enumerate(zip(a_ms, b_ms), start=1):
        for slot, t in (("A1", a[0]), ("B1", b[0]), ("B2", b[1]), ("A2", a[1])):
            bench = [{"run_name": "k/N:1/real_time", "run_type": "aggregate", "aggregate_name": name,
                      "real_time": t * scale, "time_unit": "ms"} for name, scale in (("mean", 1.1), ("median", 1.0))]
            pin = pins[0 if slot[0] == "A" else 1]
            context = {} if pin is None else {"molten_pin_1thread": pin}
            with open(os.path.join(directory, f"round{r}-{slot}.json"), "w", encoding="utf-8") as f:
                json.dump({"context": context, "benchmarks": bench}, f)


def summary(a_ms, b_ms, *extra, pins=(None, None)):
    with tempfile.TemporaryDirectory() as d:
        write_rounds(d, a_ms, b_ms, pins)
        run = subprocess.run([sys.executable, ab_summary.__file__, d, *extra], capture_output=True, text=True)
        return run.returncode, run.stdout


# B 20 % slower in every pair of 4 rounds, while the machine drifts 1.4x
# between rounds: 8 of 8 pairs slower, p = 0.008, beyond the 5 % threshold.
drift = [1.0, 1.4, 1.0, 1.4]
code, out = summary([[d, d] for d in drift], [[1.2 * d, 1.2 * d] for d in drift])
check("a slower B fails", code == 1)
check("its speed-up is 1/1.2", "| 0.833 |" in out)
check("0 of 8 pairs faster", "| 0 of 8 |" in out)
# The same slowdown under a 25 % threshold passes.
code, _ = summary([[d, d] for d in drift], [[1.2 * d, 1.2 * d] for d in drift], "--threshold", "25")
check("a 20 % slowdown passes a 25 % threshold", code == 0)
# A faster B passes, and the median time is taken over the mean.
code, out = summary([[d, d] for d in drift], [[0.8 * d, 0.8 * d] for d in drift])
check("a faster B passes", code == 0 and "| 1.250 |" in out and "| 8 of 8 |" in out)
# Pairs sit side by side: A1 with B1, B2 with A2. Two equal builds under a
# drift of 10 % per run within each round (A1 1.0, B1 1.1, B2 1.2, A2 1.3)
# look slower in one pair and faster in the other: 4 of 8, p = 1.
code, out = summary([[1.0, 1.3]] * 4, [[1.1, 1.2]] * 4)
check("a linear drift within the rounds cancels", code == 0 and "| 4 of 8 |" in out and "| 1 |" in out)
# One round cannot fail: 2 pairs give p = 0.5.
code, _ = summary([[1.0, 1.0]], [[2.0, 2.0]])
check("one round never fails", code == 0)
# The pinning line: from the runs' context, an older binary's runs unpinned.
_, out = summary([[1.0, 1.0]], [[1.0, 1.0]])
check("runs without the context are not pinned", "One-thread benchmarks: not pinned, both sides." in out)
_, out = summary([[1.0, 1.0]], [[1.0, 1.0]], pins=("CPU 0", "CPU 0"))
check("pinned runs say so", "One-thread benchmarks: pinned to CPU 0, both sides." in out)
_, out = summary([[1.0, 1.0]], [[1.0, 1.0]], pins=(None, "CPU 0"))
check("unlike sides are flagged", "A not pinned, B pinned to CPU 0: the one-thread pairs compare unlike runs" in out)

if failures:
    sys.exit(f"{len(failures)} check(s) failed")
print("ab_summary.py: all checks passed")
