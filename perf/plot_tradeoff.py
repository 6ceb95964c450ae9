#!/usr/bin/python3
"""The Pareto plot and table of docs/tradeoff.md from molten_tradeoff's CSV.

    /usr/bin/python3 perf/plot_tradeoff.py RESULTS.csv [PNG]

Prints the markdown table to stdout and writes the figure (default
docs/figures/tradeoff.png). Each panel is one case: its cost against its error
against the converged run; the points on the error-cost front are ringed.
Cost is the work, particles times steps: the wall time is in the table, but on
a shared machine it swings with the load, and the per-step speed of mixed and
double precision is compared by the benchmarks instead (docs/tradeoff.md). Needs
Debian's python3-matplotlib (hence /usr/bin/python3).
"""
import csv
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent

# The error each panel plots, and its label.
ERRORS = {
    "beam_melt": ("crystallinity_dev", "largest crystallinity deviation over 300 tau"),
    "heat_bar": ("temp_err_b", "RMS temperature error at t = 40"),
    "nve_block": ("energy_drift", "energy drift per particle per tau"),
}


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def label(row):
    parts = [f"{float(row['dt_fraction']):g}", row["precision"]]
    if row["integrator"] != "verlet":
        parts.append(row["integrator"])
    if row["heat_substeps"] != "auto":
        parts.append(f"S={row['heat_substeps']}")
    if row["skin"] != "0.3":
        parts.append(f"skin {row['skin']}")
    if row["weight"] != "cubic":
        parts.append("sharp cutoff")
    return " ".join(parts)


def front(points):
    """Indices of the points no other point beats on both cost and error."""
    keep = []
    for i, (c, e) in enumerate(points):
        if not any((c2 <= c and e2 <= e) and (c2 < c or e2 < e) for j, (c2, e2) in enumerate(points) if j != i):
            keep.append(i)
    return keep


def main():
    rows = list(csv.DictReader(open(sys.argv[1])))
    png = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else ROOT / "docs" / "figures" / "tradeoff.png"
    cases = [c for c in ERRORS if any(r["case"] == c for r in rows)]
    fig, axes = plt.subplots(1, len(cases), figsize=(5.2 * len(cases), 4.4))
    for ax, case in zip(axes, cases):
        key, title = ERRORS[case]
        mine = [r for r in rows if r["case"] == case and float(r["dt_fraction"]) != min(
            float(x["dt_fraction"]) for x in rows if x["case"] == case)]
        # particle-steps per second times seconds: particles times steps.
        pts = [(number(r["particle_steps_per_s"]) * number(r["wall_s"]), number(r[key])) for r in mine]
        ok = [i for i, (c, e) in enumerate(pts) if math.isfinite(c) and math.isfinite(e) and e > 0]
        best = {ok[k] for k in front([pts[i] for i in ok])}
        for i in ok:
            r = mine[i]
            marker = "o" if r["precision"] == "double" else "s"
            colour = "tab:blue" if r["integrator"] == "verlet" else "tab:orange"
            if r["weight"] != "cubic" or r["skin"] != "0.3" or r["heat_substeps"] != "auto":
                colour = "tab:green"
            ax.scatter(*pts[i], marker=marker, color=colour, s=36, zorder=3)
            if i in best:
                ax.scatter(*pts[i], marker="o", facecolors="none", edgecolors="black", s=150, zorder=4)
            ax.annotate(label(r), pts[i], fontsize=7, xytext=(4, 3), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("cost: particle-steps")
        ax.set_ylabel(title)
        ax.set_title(case)
        ax.grid(True, which="both", alpha=0.3)
    handles = [
        plt.Line2D([], [], marker="o", ls="", color="tab:blue", label="double, velocity Verlet"),
        plt.Line2D([], [], marker="s", ls="", color="tab:blue", label="mixed, velocity Verlet"),
        plt.Line2D([], [], marker="o", ls="", color="tab:orange", label="double, symplectic Euler"),
        plt.Line2D([], [], marker="o", ls="", color="tab:green", label="other knob (substeps, skin, weight)"),
        plt.Line2D([], [], marker="o", ls="", mfc="none", mec="black", ms=11, label="on the error-cost front"),
    ]
    fig.legend(handles=handles, loc="lower center", ncol=5, fontsize=8)
    fig.suptitle("molten: error against cost (labels: dt as a fraction of the stability estimate, precision, ...)",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 0.95))
    fig.savefig(png, dpi=110)

    print("| case | knobs | dt | steps | wall s | particle-steps/s | error a | error b | error c | "
          "crystallinity dev | shape-loss shift | energy drift | status |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        errs = []
        for k in "abc":
            p, t = number(r[f"pos_err_{k}"]), number(r[f"temp_err_{k}"])
            errs.append(f"x {p:.2g}, T {t:.2g}" if math.isfinite(p) else "-")
        print(f"| {r['case']} | {label(r)} | {number(r['dt']):.4g} | {r['steps']} | {number(r['wall_s']):.3g} | "
              f"{number(r['particle_steps_per_s']):.3g} | {errs[0]} | {errs[1]} | {errs[2]} | "
              f"{number(r['crystallinity_dev']):.2g} | {number(r['shape_loss_shift']):.3g} | "
              f"{number(r['energy_drift']):.2g} | {r['status']} |")


if __name__ == "__main__":
    main()
