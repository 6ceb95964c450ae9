#!/usr/bin/env python3
"""Summarises perf/ab.sh's rounds: for each benchmark, the A and B runs that sat
side by side (A1 with B1, B2 with A2 in each round of A B B A) form a pair, and
their ratio of median real times, A over B, is B's speed-up on that pair.

Printed per benchmark: A's and B's median time over all their runs, the median
and range of the pairs' speed-ups, in how many pairs B was faster, and the
two-sided exact sign test's p-value for "neither is faster". A line above the
table says where each side's one-thread benchmarks ran (the runs' context
molten_pin_1thread; a molten_bench from before that option does not pin). Exits 1 when some
benchmark has B slower than A by more than --threshold percent (median speed-up)
with p < --alpha, 2 on unreadable input, else 0.
"""

import argparse
import glob
import json
import math
import os
import re
import statistics
import sys


def load(path):
    """One molten_bench run's JSON."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"ab_summary.py: {path}: {e}")


def pinning(data):
    """Where a run's one-thread benchmarks ran, from its context."""
    return data.get("context", {}).get("molten_pin_1thread", "off")


def medians(data):
    """Benchmark name -> median real time of one molten_bench run."""
    out = {}
    for b in data.get("benchmarks", []):
        # One repetition reports no aggregates; otherwise the median aggregate.
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        out[b["run_name"]] = (b["real_time"], b.get("time_unit", "ns"))
    return out


def sign_test(faster, slower):
    """Two-sided exact binomial p-value of `faster` against `slower` (ties dropped)."""
    n = faster + slower
    if n == 0:
        return 1.0
    k = min(faster, slower)
    return min(1.0, 2.0 * sum(math.comb(n, i) for i in range(k + 1)) / 2.0**n)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("directory", help="perf/ab.sh's output directory")
    p.add_argument("--threshold", type=float, default=5.0, help="slowdown in percent that fails (default 5)")
    p.add_argument("--alpha", type=float, default=0.05, help="significance level (default 0.05)")
    p.add_argument("--a", default="A", help="A's name in the table's title")
    p.add_argument("--b", default="B", help="B's name in the table's title")
    args = p.parse_args()

    runs = {}
    pins = {"A": set(), "B": set()}
    for path in glob.glob(os.path.join(args.directory, "round*-[AB][12].json")):
        m = re.fullmatch(r"round(\d+)-([AB][12])\.json", os.path.basename(path))
        if m:
            data = load(path)
            runs[(int(m.group(1)), m.group(2))] = medians(data)
            pins[m.group(2)[0]].add(pinning(data))
    rounds = sorted({r for r, _ in runs})
    if not rounds:
        sys.exit(f"ab_summary.py: no round*-A1.json ... files in {args.directory}")

    names = []
    for r in rounds:
        for slot in ("A1", "B1", "B2", "A2"):
            for name in runs.get((r, slot), {}):
                if name not in names:
                    names.append(name)

    print(f"A = {args.a}, B = {args.b}: {len(rounds)} rounds of A B B A, {2 * len(rounds)} pairs\n")
    where = {}
    for side, p in pins.items():
        if not p:
            where[side] = "no runs"
        elif len(p) > 1:
            where[side] = "mixed (" + ", ".join(sorted(p)) + ")"
        elif p == {"off"}:
            where[side] = "not pinned"
        else:
            where[side] = "pinned to " + next(iter(p))
    if where["A"] == where["B"]:
        print(f"One-thread benchmarks: {where['A']}, both sides.\n")
    else:
        print(f"One-thread benchmarks: A {where['A']}, B {where['B']}: the one-thread pairs compare unlike runs.\n")
    print("| benchmark | A | B | B's speed-up, median | range | B faster in | p |")
    print("|---|---|---|---|---|---|---|")
    failed = []
    for name in names:
        a_times, b_times, ratios = [], [], []
        unit = ""
        for r in rounds:
            for a_slot, b_slot in (("A1", "B1"), ("A2", "B2")):
                a = runs.get((r, a_slot), {}).get(name)
                b = runs.get((r, b_slot), {}).get(name)
                if a is None or b is None:
                    continue
                unit = a[1]
                a_times.append(a[0])
                b_times.append(b[0])
                ratios.append(a[0] / b[0])
        if not ratios:
            continue
        faster = sum(x > 1.0 for x in ratios)
        slower = sum(x < 1.0 for x in ratios)
        pval = sign_test(faster, slower)
        speedup = statistics.median(ratios)
        label = re.sub(r"/(min_time|iterations|repeats):[^/]+", "", name).removesuffix("/real_time")
        print(f"| {label} | {statistics.median(a_times):.4g} {unit} | {statistics.median(b_times):.4g} {unit} "
              f"| {speedup:.3f} | {min(ratios):.3f}-{max(ratios):.3f} | {faster} of {len(ratios)} | {pval:.3g} |")
        if pval < args.alpha and speedup < 1.0 / (1.0 + args.threshold / 100.0):
            failed.append(label)
    if failed:
        print(f"\nB is slower by more than {args.threshold:g} % with p < {args.alpha:g}: {', '.join(failed)}")
        return 1
    print(f"\nNo benchmark has B slower by more than {args.threshold:g} % with p < {args.alpha:g}.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
