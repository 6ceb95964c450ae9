#!/usr/bin/env python3
"""Summarises a molten_bench JSON file (--benchmark_out_format=json).

Prints, per size, the headline figures and the parallel/reference kernel ratio,
both measured in the same run; and, where the run holds perf/bench_machine.cpp's
machine/ benchmarks, the machine's FMA peaks and triad bandwidth beside the
kernel's flop rate and its share of each peak. Every figure is the median over
the run's repetitions; "spread" is (max - min) / median of the real time over them.
Standard library only.

usage: perf/summarise_results.py RESULTS.json [MORE.json ...]

With several files (e.g. runs of one --benchmark_filter each) the benchmarks
are pooled; a benchmark present in more than one file is taken from the last.
Ratios are only meaningful between benchmarks of the same file: the
parallel/reference table says when its two figures come from different files.
"""

import json
import re
import statistics
import sys

NAME = re.compile(r"^(?P<bench>[a-z_]+(?:/[a-z_]+)?)/N:(?P<n>\d+)/(?P<threads>omp:\d+|serial)")
MACHINE = re.compile(r"^machine/(?P<what>fma/lanes:\d+|triad)/omp:(?P<threads>\d+)")
UNIT = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}  # to milliseconds
# Flops the force + heat kernel executes per listed pair on the standard
# workload (docs/performance.md, "Flops per pair"): 56 counted, of which the
# minimum image's 9 run only on the rows that wrap (the kernel benchmark's
# rows_wrapping counter; "Figures at ec85e7a").
KERNEL_FLOPS_UNWRAPPED = 47
MINIMUM_IMAGE_FLOPS = 9


def kernel_flops_per_pair(kernel):
    return KERNEL_FLOPS_UNWRAPPED + MINIMUM_IMAGE_FLOPS * (kernel.counter("rows_wrapping") or 0.0)


def load(path, source):
    with open(path, encoding="utf-8") as f:
        data = json.load(f)
    runs = {}
    for b in data.get("benchmarks", []):
        b["_source"] = source
        if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
            continue
        name = b.get("run_name", b["name"])
        if (mm := MACHINE.match(name)):
            runs.setdefault(("machine/" + mm["what"], 0, int(mm["threads"])), []).append(b)
            continue
        m = NAME.match(name)
        if not m:
            continue
        threads = 1 if m["threads"] == "serial" else int(m["threads"].split(":")[1])
        key = (m["bench"], int(m["n"]), threads)
        runs.setdefault(key, []).append(b)
    return data.get("context", {}), runs


class Figure:
    """The repetitions of one benchmark instance."""

    def __init__(self, reps):
        self.reps = reps
        self.source = reps[0]["_source"]
        self.ms = [r["real_time"] * UNIT[r.get("time_unit", "ns")] for r in reps]

    @property
    def time_ms(self):
        return statistics.median(self.ms)

    @property
    def spread(self):
        return (max(self.ms) - min(self.ms)) / self.time_ms if self.time_ms > 0 else 0.0

    def counter(self, name):
        values = [r[name] for r in self.reps if name in r]
        return statistics.median(values) if values else None


def fmt(value, spec, missing="-"):
    return missing if value is None else format(value, spec)


def si(value):
    if value is None:
        return "-"
    for scale, suffix in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
        if abs(value) >= scale:
            return f"{value / scale:.3g}{suffix}"
    return f"{value:.3g}"


def table(title, header, rows):
    if not rows:  # e.g. the per-size tables of a run of machine/ benchmarks only
        return
    print(f"\n{title}\n")
    widths = [max(len(str(c)) for c in col) for col in zip(header, *rows)]
    line = lambda cells: "| " + " | ".join(str(c).rjust(w) for c, w in zip(cells, widths)) + " |"
    print(line(header))
    print("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    for r in rows:
        print(line(r))


def machine_table(get, sizes, threads):
    """The machine's ceilings (perf/bench_machine.cpp) and the kernel's share of
    them, where both come from one file (one run); nothing without them."""
    rate = lambda f, name: f and f.counter(name)
    rows = []
    for t in threads:
        fma4, fma8 = get("machine/fma/lanes:4", 0, t), get("machine/fma/lanes:8", 0, t)
        row = [t, si(rate(fma4, "flops_per_s")), si(rate(fma8, "flops_per_s")),
               si(rate(get("machine/triad", 0, t), "bytes_per_s"))]
        for n in sizes:
            k = get("kernel_parallel/force_heat", n, t)
            ns = k and k.counter("ns_per_pair")
            flops = kernel_flops_per_pair(k) / (ns * 1e-9) if ns else None
            share = lambda peak: (100 * flops / peak.counter("flops_per_s")
                                  if flops and peak and peak.source == k.source else None)
            row += [si(flops), fmt(share(fma4), ".0f"), fmt(share(fma8), ".0f")]
        if any(cell != "-" for cell in row[1:4]):
            rows.append(row)
    header = ["threads", "FMA flop/s, 4 lanes", "FMA flop/s, 8 lanes", "triad bytes/s"]
    for n in sizes:
        header += [f"kernel flop/s {si(n)}", "% of 4-lane", "% of 8-lane"]
    table(f"The machine's ceilings and the kernel's share of them (same file; kernel at "
          f"{KERNEL_FLOPS_UNWRAPPED} + {MINIMUM_IMAGE_FLOPS} x rows_wrapping flops per listed pair)",
          header, rows)


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    contexts, runs = [], {}
    for source, path in enumerate(argv[1:]):
        context, file_runs = load(path, source)
        contexts.append(context)
        runs.update(file_runs)
    if not runs:
        print(f"{' '.join(argv[1:])}: no molten_bench results", file=sys.stderr)
        return 1
    fig = {k: Figure(v) for k, v in runs.items()}
    sizes = sorted({k[1] for k in fig if not k[0].startswith("machine/")})
    threads = sorted({k[2] for k in fig if k[0] != "kernel_reference"})
    tmax = max(threads)
    get = lambda bench, n, t: fig.get((bench, n, t))
    reps = sorted({len(f.reps) for f in fig.values()})

    for source, (path, context) in enumerate(zip(argv[1:], contexts)):
        tag = f"[{source}] " if len(contexts) > 1 else ""
        print(f"{tag}molten_bench results: {path}")
        print(f"  date {context.get('date', '?')}, host {context.get('host_name', '?')}, "
              f"{context.get('num_cpus', '?')} CPUs at {context.get('mhz_per_cpu', '?')} MHz, "
              "load average at start " + " ".join(f"{x:.2f}" for x in context.get("load_avg", [])))
    context = contexts[-1]
    print(f"  repetitions per benchmark: {', '.join(map(str, reps))} (figures are medians); "
          f"OpenMP thread counts: {', '.join(map(str, threads))}; "
          f"whole step: {context.get('molten_steps', '?')} steps per run")

    rows = []
    for n in sizes:
        par, ref = get("kernel_parallel/force_heat", n, tmax), get("kernel_reference/force_heat", n, 1)
        par1 = get("kernel_parallel/force_heat", n, 1)
        same = lambda a: a and ref and a.source == ref.source  # a ratio needs one run
        ratio = par.time_ms / ref.time_ms if same(par) else None
        ratio1 = par1.time_ms / ref.time_ms if same(par1) else None
        agree = ref.counter("max_rel_force_diff") if ref else None
        rows.append([si(n), fmt(ref and ref.time_ms, ".2f"), fmt(par and par.time_ms, ".2f"),
                     fmt(ratio, ".3f"), fmt(ratio and 1 / ratio, ".2f"),
                     fmt(par1 and par1.time_ms, ".2f"), fmt(ratio1, ".3f"), fmt(ratio1 and 1 / ratio1, ".2f"),
                     fmt(agree, ".1e")])
    table("Fused kernel, force + heat: parallel / reference (same run, same listed pairs)",
          ["N", "reference ms", f"parallel ms ({tmax} thr)", "par/ref time", "speed-up",
           "parallel ms (1 thr)", "par/ref time (1 thr)", "speed-up (1 thr)", "max rel |dF|"], rows)

    rows = []
    for n in sizes:
        nb, nb1, nbr = (get("neighbour_build", n, tmax), get("neighbour_build", n, 1),
                        get("neighbour_build_reorder", n, tmax))
        kh, kf, kh1 = (get("kernel_parallel/force_heat", n, tmax), get("kernel_parallel/force", n, tmax),
                       get("kernel_parallel/force_heat", n, 1))
        st, st1 = get("step/verlet_heat", n, tmax), get("step/verlet_heat", n, 1)
        heat_cost = (kh.time_ms / kf.time_ms - 1) * 100 if kh and kf else None
        rows.append([
            si(n),
            fmt(nb and nb.time_ms, ".1f"), fmt(nb1 and nb1.time_ms, ".1f"), fmt(nbr and nbr.time_ms, ".1f"),
            fmt(kh and kh.counter("ns_per_pair"), ".2f"), fmt(kh and kh.counter("ns_per_useful_pair"), ".2f"),
            fmt(kh1 and kh1.counter("ns_per_pair"), ".2f"),
            fmt(kf and kf.counter("ns_per_pair"), ".2f"), fmt(heat_cost, "+.0f"),
            si(st and st.counter("particle_steps_per_s")), si(st1 and st1.counter("particle_steps_per_s")),
            fmt(nb and nb.counter("bytes_per_particle"), ".0f"),
        ])
    table(f"Headline figures ({tmax} threads unless marked 1 thr)",
          ["N", "nb build ms", "nb build ms (1 thr)", "nb build+sort ms", "ns/pair", "ns/useful pair",
           "ns/pair (1 thr)", "force-only ns/pair", "heat cost %", "particle-steps/s",
           "particle-steps/s (1 thr)", "bytes/particle"], rows)

    rows = []
    for n in sizes:
        nb, kh, st = get("neighbour_build", n, tmax), get("kernel_parallel/force_heat", n, tmax), \
            get("step/verlet_heat", n, tmax)
        rows.append([si(n), fmt(nb and nb.counter("entries_per_particle"), ".2f"),
                     fmt(kh and kh.counter("useful_per_particle"), ".2f"),
                     fmt(st and st.counter("steps"), ".0f"), fmt(st and st.counter("rebuilds"), ".0f"),
                     fmt(st and st.counter("entries_per_particle_end"), ".2f"),
                     fmt(st and st.time_ms, ".2f")])
    table("Workload and whole step details",
          ["N", "listed/particle", "useful/particle", "steps", "rebuilds in them", "listed/particle at end",
           f"ms/step ({tmax} thr)"], rows)

    machine_table(get, sizes, threads)

    rows = [[b, si(n) if n else "-", t, len(f.reps), f"{f.time_ms:.3f}", f"{min(f.ms):.3f}", f"{max(f.ms):.3f}",
             f"{100 * f.spread:.1f}"] + ([f.source] if len(contexts) > 1 else [])
            for (b, n, t), f in sorted(fig.items(), key=lambda kv: (kv[0][1], kv[0][0], kv[0][2]))]
    table("Every benchmark: real time per iteration over the repetitions",
          ["benchmark", "N", "threads", "reps", "median ms", "min ms", "max ms", "spread %"]
          + (["file"] if len(contexts) > 1 else []), rows)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
