#!/usr/bin/python3
"""Regenerates the figures of docs/model.md from molten's own output.

    /usr/bin/python3 docs/figures/make_figures.py [BUILD_DIR [FIGURE...]]

BUILD_DIR defaults to build/release; FIGURE is potentials, heat_decay or
beam_melt (default: all three). It needs molten_figure_data and molten
there (cmake --build BUILD_DIR), and Debian's python3-matplotlib (hence /usr/bin/python3). The beam_melt figure
runs the built-in scene once (about 45 s on 2 cores).
"""
import csv
import io
import pathlib
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout


def rows(text):
    return list(csv.DictReader(io.StringIO(text)))


def potentials(data_tool):
    table = rows(run([data_tool, "potentials"]))
    r = [float(t["r"]) for t in table]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for e in range(1, 15):
        ax.plot(r, [float(t[f"e{e}"]) for t in table], color=plt.cm.viridis((e - 1) / 13), lw=1.2)
    ax.axvline(1.0, color="0.6", lw=0.8, ls=":")
    ax.axvline(3 ** 0.5, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("r / r_o")
    ax.set_ylabel("U(r) = w(r) e phi(r)")
    ax.set_ylim(-15, 6)
    ax.set_title("Weighted m = 2, n = 4 potentials, e = 1..14 (seed Fig. 6.2)")
    sm = plt.cm.ScalarMappable(cmap="viridis", norm=plt.Normalize(1, 14))
    fig.colorbar(sm, ax=ax, label="depth e")
    fig.tight_layout()
    fig.savefig(HERE / "potentials.png", dpi=120)


def heat_decay(data_tool):
    table = rows(run([data_tool, "heat_decay"]))
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    labels = {"fcc_seed": "FCC, seed scaling", "fcc_dimension": "FCC, dimension scaling",
              "sheet_seed": "hexagonal sheet, seed scaling"}
    for i, (case, label) in enumerate(labels.items()):
        sel = [t for t in table if t["case"] == case]
        t = [float(s["time"]) for s in sel]
        ax.semilogy(t, [float(s["particles"]) for s in sel], "o", ms=3.5, color=f"C{i}", label=f"particles: {label}")
        ax.semilogy(t, [float(s["continuum"]) for s in sel], "-", color=f"C{i}", lw=1.0)
    ax.set_xlabel("time")
    ax.set_ylabel("amplitude of the cos(q x) mode of theta")
    ax.set_title("Heat-mode decay: particles (dots) and spectral continuum (lines)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(HERE / "heat_decay.png", dpi=120)


def beam_melt(molten):
    with tempfile.TemporaryDirectory() as out:
        run([molten, "run", "--out", out, "--frames-every", "0"])
        with open(next(pathlib.Path(out).rglob("thermo.csv"))) as f:
            table = list(csv.DictReader(f))
    t = [float(s["time"]) for s in table]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(t, [float(s["crystallinity"]) for s in table], label="crystallinity (Bragg peaks of S(q))")
    ax.plot(t, [float(s["bonds_mean"]) for s in table], label="mean fraction of initial bonds")
    ax.set_xlabel("time")
    ax.set_ylabel("order")
    ax2 = ax.twinx()
    ax2.plot(t, [float(s["T_mean"]) for s in table], color="C3", lw=0.8, ls="--", label="mean temperature")
    ax2.set_ylabel("mean temperature", color="C3")
    ax.legend(loc="center left", fontsize=8)
    ax.set_title("beam_melt: order parameters as the ground heats the beam")
    fig.tight_layout()
    fig.savefig(HERE / "beam_melt-order.png", dpi=120)


def main():
    build = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "build" / "release"
    data_tool = build / "core" / "analysis" / "molten_figure_data"
    molten = build / "core" / "molten"
    for tool in (data_tool, molten):
        if not tool.exists():
            sys.exit(f"make_figures: {tool} is missing; build it with cmake --build {build}")
    only = sys.argv[2:] or ["potentials", "heat_decay", "beam_melt"]
    if "potentials" in only:
        potentials(str(data_tool))
    if "heat_decay" in only:
        heat_decay(str(data_tool))
    if "beam_melt" in only:
        beam_melt(str(molten))
    print(f"wrote {', '.join(only)} into {HERE}")


if __name__ == "__main__":
    main()
