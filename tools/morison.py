#!/usr/bin/python3
"""Morison's form fitted to the in-line force on a body that oscillates in fluid at rest, cycle by cycle.

A body of diameter D moving with u(t) = -U sin(2 pi f t) (the oscillating cylinder of Dütsch et al. 1998)
feels the in-line force
    F(t) = -1/2 rho C_d D |u| u - rho C_i (pi D^2 / 4) du/dt
(C_i the added-mass, or inertia, coefficient of a body moving in still fluid). Over each cycle k (t in
[(k - 1) T, k T], T = 1/f) C_d and C_i are the least-squares fit of history.csv's fx<body>, each row weighted
by its step dt and taken at the middle of its step (the force of a row is the fluid's over the step that ends
at t), and the peak |F| is the largest |fx| of the cycle; the last step, cut short to end at end_time, is
left out. rho = 1 (the fluid's density in case units).

usage: morison.py RUN_DIR... [--body 0] [--frequency 0.2] [--amplitude 1] [--diameter 1] [--csv FILE]
"""
import argparse
import csv
import math
import pathlib
import sys

import numpy as np

# Dütsch, Durst, Becker & Lienhart (1998), J. Fluid Mech. 360, 249: their computed coefficients at Re = 100,
# KC = 5 (the in-line oscillating cylinder).
DUTSCH_DRAG, DUTSCH_INERTIA = 2.09, 1.45


def kinematics(t, frequency, amplitude=1.0):
    """u and du/dt of u(t) = -U sin(2 pi f t)."""
    omega = 2.0 * math.pi * frequency
    return -amplitude * np.sin(omega * t), -amplitude * omega * np.cos(omega * t)


def morison_basis(t, frequency, amplitude=1.0, diameter=1.0):
    """The force per unit C_d and per unit C_i: -1/2 D |u| u and -(pi D^2/4) du/dt (rho = 1)."""
    u, dudt = kinematics(t, frequency, amplitude)
    return -0.5 * diameter * np.abs(u) * u, -0.25 * math.pi * diameter ** 2 * dudt


def morison_force(t, c_d, c_i, frequency, amplitude=1.0, diameter=1.0):
    drag, inertia = morison_basis(np.asarray(t, dtype=float), frequency, amplitude, diameter)
    return c_d * drag + c_i * inertia


def read_force(run_dir, body=0):
    """(t at the middle of each step, dt, fx) of a run's history.csv: rows of complete steps, less the last
    step where it was cut short to end at end_time (dt_limit "end_time"): a step much shorter than the
    others shows a spike in its force (docs/decisions.md, "A short step's force")."""
    with open(pathlib.Path(run_dir) / "history.csv") as f:
        rows = [r for r in csv.DictReader(f)
                if r.get(f"fx{body}") not in (None, "") and r.get("dt_limit") != "end_time"]
    t = np.array([float(r["t"]) for r in rows])
    dt = np.array([float(r["dt"]) for r in rows])
    return t - 0.5 * dt, dt, np.array([float(r[f"fx{body}"]) for r in rows])


def fit(t, dt, force, frequency, amplitude=1.0, diameter=1.0):
    """(C_d, C_i): the least-squares fit of Morison's form to these rows, each weighted by its step dt."""
    drag_basis, inertia_basis = morison_basis(t, frequency, amplitude, diameter)
    w = np.sqrt(dt)
    basis = np.column_stack([drag_basis, inertia_basis]) * w[:, None]
    (c_d, c_i), *_ = np.linalg.lstsq(basis, force * w, rcond=None)
    return float(c_d), float(c_i)


def in_cycles(t, frequency, first, last):
    """The rows of cycles first..last (numbered from 1: cycle k is t in [(k - 1) T, k T])."""
    period = 1.0 / frequency
    return (t >= (first - 1) * period) & (t < last * period)


def whole_cycles(t, dt, frequency):
    """How many cycles the history covers to within one step of their end (the step left out at the end)."""
    return int(math.floor((t[-1] + 1.5 * dt[-1]) * frequency + 1e-9))


def fit_cycles(t, dt, force, frequency, amplitude=1.0, diameter=1.0):
    """[(cycle, C_d, C_i, peak |F|)] for every whole cycle the history covers, numbered from 1."""
    cycles = []
    for k in range(1, whole_cycles(t, dt, frequency) + 1):
        inside = in_cycles(t, frequency, k, k)
        if inside.sum() < 8:
            continue
        c_d, c_i = fit(t[inside], dt[inside], force[inside], frequency, amplitude, diameter)
        cycles.append((k, c_d, c_i, float(np.abs(force[inside]).max())))
    return cycles


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--body", type=int, default=0)
    parser.add_argument("--frequency", type=float, default=0.2)
    parser.add_argument("--amplitude", type=float, default=1.0)
    parser.add_argument("--diameter", type=float, default=1.0)
    parser.add_argument("--csv", help="write run, cycle, C_d, C_i, peak_force here")
    args = parser.parse_args(argv)
    table = []
    for run in args.runs:
        t, dt, fx = read_force(run, args.body)
        for cycle in fit_cycles(t, dt, fx, args.frequency, args.amplitude, args.diameter):
            table.append((run,) + cycle)
    print(f"{'run':40s} {'cycle':>5s} {'C_d':>7s} {'C_i':>7s} {'peak |F|':>9s}")
    for run, k, c_d, c_i, peak in table:
        print(f"{run:40s} {k:5d} {c_d:7.3f} {c_i:7.3f} {peak:9.3f}")
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(["run", "cycle", "C_d", "C_i", "peak_force"])
            writer.writerows(table)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
