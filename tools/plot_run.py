#!/usr/bin/python3
"""Plots of one isph run: Figure 2 (y(t), u_y(t)) and Figure 4 left (u_y against y) of the paper.

usage: plot_run.py RUN_DIR [--paper T,UY]

Reads RUN_DIR/history.csv and RUN_DIR/summary.json (optional) and writes
RUN_DIR/plots/position_velocity.png and RUN_DIR/plots/velocity_vs_height.png.
--paper T,UY marks the paper's Table-2 point (t and u_y at y = 6) for comparison.
"""
import argparse
import csv
import json
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

Y_MARK = 6.0  # Table 2 reports t and u_y where the disk centre first crosses y = 6
FIGSIZE = (8, 3.5)
DPI = 100


def read_history(path):
    """Columns of history.csv as lists of floats, keyed by name; empty lists when there are no rows."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, [])
        columns = {name: [] for name in header}
        for row in reader:
            if len(row) != len(header):
                continue  # a row cut short by a killed run
            for name, cell in zip(header, row):
                try:
                    columns[name].append(float(cell))
                except ValueError:
                    columns[name].append(math.nan)  # text columns such as dt_limit
    return columns


def body_count(columns):
    k = 0
    while f"y{k}" in columns:
        k += 1
    return k


def read_summary(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def parse_paper(text):
    try:
        t, uy = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected T,UY (two numbers), got '{text}'")
    return t, uy


def title(summary):
    name = summary.get("case") or "run"
    status = summary.get("status")
    return f"{name} ({status})" if status and status != "completed" else name


def mark_time_panels(ax_y, ax_u, summary, paper):
    """The y = 6 crossing (dashed) and the paper's point on the y(t) and u_y(t) panels."""
    t6, uy6 = summary.get("t_at_y6"), summary.get("uy_at_y6")
    ax_y.axhline(Y_MARK, color="0.6", lw=0.8, ls=":")
    if t6 is not None:
        label = f"y = 6 at t = {t6:.4g}" + (f", u_y = {uy6:.4g}" if uy6 is not None else "")
        ax_y.axvline(t6, color="0.4", lw=0.8, ls="--", label=label)
        ax_u.axvline(t6, color="0.4", lw=0.8, ls="--", label=label)
    if paper is not None:
        ax_y.plot([paper[0]], [Y_MARK], "kx", ms=7, label=f"paper: t = {paper[0]:g}")
        ax_u.plot([paper[0]], [paper[1]], "kx", ms=7, label=f"paper: u_y = {paper[1]:g}")


def plot_position_velocity(columns, bodies, summary, paper, path):
    fig, (ax_y, ax_u) = plt.subplots(1, 2, figsize=FIGSIZE, dpi=DPI)
    t = columns.get("t", [])
    for k in range(bodies):
        ax_y.plot(t, columns[f"y{k}"], lw=1.2, label=f"body {k}" if bodies > 1 else None)
        ax_u.plot(t, columns[f"v{k}"], lw=1.2, label=f"body {k}" if bodies > 1 else None)
    mark_time_panels(ax_y, ax_u, summary, paper)
    ax_y.set(xlabel="t", ylabel="y", title="centre height")
    ax_u.set(xlabel="t", ylabel="$u_y$", title="vertical velocity")
    finish(fig, (ax_y, ax_u), title(summary), path)


def plot_velocity_vs_height(columns, bodies, summary, paper, path):
    fig, ax_h = plt.subplots(figsize=FIGSIZE, dpi=DPI)
    for k in range(bodies):
        ax_h.plot(columns[f"y{k}"], columns[f"v{k}"], lw=1.2, label=f"body {k}" if bodies > 1 else None)
    if summary.get("uy_at_y6") is not None:
        ax_h.plot([Y_MARK], [summary["uy_at_y6"]], "o", color="C3", ms=4,
                  label=f"u_y = {summary['uy_at_y6']:.4g} at y = 6")
    ax_h.axvline(Y_MARK, color="0.4", lw=0.8, ls="--")
    if paper is not None:
        ax_h.plot([Y_MARK], [paper[1]], "kx", ms=7, label=f"paper: u_y = {paper[1]:g}")
    ax_h.set_xlim(16, 0)  # the disk falls from y = 16 towards the bottom: read left to right
    ax_h.set(xlabel="y", ylabel="$u_y$", title="vertical velocity against height")
    finish(fig, (ax_h,), title(summary), path)


def finish(fig, axes, suptitle, path):
    for ax in axes:
        ax.grid(True, lw=0.4, alpha=0.5)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="best")
    fig.suptitle(suptitle, fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", type=pathlib.Path, help="a run's output folder (history.csv, summary.json)")
    parser.add_argument("--paper", type=parse_paper, metavar="T,UY",
                        help="the paper's t and u_y at y = 6, e.g. 35.92,-0.3283")
    args = parser.parse_args(argv)

    history = args.run_dir / "history.csv"
    if not history.is_file():
        print(f"plot_run.py: no history file '{history}'", file=sys.stderr)
        return 1
    columns = read_history(history)
    bodies = body_count(columns)
    summary = read_summary(args.run_dir / "summary.json")
    plots = args.run_dir / "plots"
    plots.mkdir(parents=True, exist_ok=True)
    plot_position_velocity(columns, bodies, summary, args.paper, plots / "position_velocity.png")
    plot_velocity_vs_height(columns, bodies, summary, args.paper, plots / "velocity_vs_height.png")
    print(f"wrote {plots / 'position_velocity.png'} and {plots / 'velocity_vs_height.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
