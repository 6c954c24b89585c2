#!/usr/bin/python3
"""A model (not a measurement) of a distributed run's time per step in weak scaling, from measured runs.

usage: weak_scaling_model.py ONE_RANK_RUN RANKS_RUN --cut-length C [--per-rank N] [--latency 2e-6]
                             [--bandwidth 1e10]
       ONE_RANK_RUN, RANKS_RUN: output folders of the same case on 1 rank of 1 thread and on R ranks of 1
       thread (tools/ranks_scaling.py writes both); C: the length (2D, in dx) or area (3D, in dx^2) of the
       cuts between the parts in RANKS_RUN, each rank's (e.g. 2000 for 1000^2 on 2 periodic slabs).

Measured, from the summaries: the compute per particle and step on one rank (the step loop's phases over
particles x steps); the halo's depth, a rank's copies over its cuts' length or area; the exchanges' time per
copy and step on this machine (migration, halo and refresh seconds over copies x steps). Assumed, for a
cluster: a message's latency alpha and the network's bandwidth beta. For P ranks of N particles each, a
part a square (2D) or cube (3D) of side s = N^(1/D) dx inside the box, with 2D (4) or 2D + 2 (6) faces:
  copies   = depth x faces x s^(D-1)
  exchange = copies x (measured time a copy + bytes a copy / beta) + messages x alpha
  reduce   = reductions a step x alpha x log2 P  (BiCGSTAB's inner products and the step's maxima)
  step     = N x compute a particle + exchange + reduce
bytes a copy: every field when the halo is built, and the fields refreshed in a step (docs/performance.md);
messages: 3^D - 1 neighbours for the build and each refresh; reductions: 4 an iteration and 8 more.
"""
import argparse
import json
import math
import pathlib
import sys

PHASES = ("neighbours", "operators", "assembly", "solve")
# A particle's fields as the halo sends them (ParticleSet: 4 vectors, 5 scalars, id and phase), and the
# fields a step refreshes (psi; colour, density, viscosity; u*; p; the nested form's grad u and tau).
BUILD_BYTES = {2: 4 * 16 + 5 * 8 + 8, 3: 4 * 24 + 5 * 8 + 8}
REFRESH_BYTES = {2: 8 + 24 + 16 + 8 + 2 * 32, 3: 8 + 24 + 24 + 8 + 2 * 72}
REFRESHES = 6  # exchanges of copies' fields a step besides the build


def summary(run):
    return json.loads((pathlib.Path(run) / "summary.json").read_text())


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("one")
    p.add_argument("ranks")
    p.add_argument("--cut-length", type=float, required=True)
    p.add_argument("--per-rank", type=float, default=None, help="particles a rank (default: RANKS_RUN's)")
    p.add_argument("--latency", type=float, default=2e-6, help="alpha [s], assumed")
    p.add_argument("--bandwidth", type=float, default=1e10, help="beta [bytes/s], assumed")
    a = p.parse_args(argv)
    one, many = summary(a.one), summary(a.ranks)
    D = int(one["dimension"])
    steps = one["steps"]
    compute = sum(one["phase_seconds"][k] for k in PHASES) / (one["particles"] * steps)
    copies_measured = many["halo_copies"][1]
    depth = copies_measured / a.cut_length
    exchange = many["exchange_seconds"]
    per_copy = (exchange["migration"] + exchange["halo"] + exchange["refresh"]) / (copies_measured * many["steps"])
    iterations = many["ppe_iterations_mean"]
    n = a.per_rank or many["particles"] / many["ranks"]
    side = n ** (1.0 / D)
    faces = 2 * D
    copies = depth * faces * side ** (D - 1)
    bytes_copy = BUILD_BYTES[D] + REFRESH_BYTES[D]
    messages = (1 + REFRESHES) * (3 ** D - 1)
    exchange_step = copies * (per_copy + bytes_copy / a.bandwidth) + messages * a.latency
    reductions = 4 * iterations + 8
    print(f"measured: compute {compute * 1e6:.2f} us a particle-step (1 rank, {one['particles']} particles), "
          f"halo depth {depth:.2f} dx ({copies_measured:.0f} copies over cuts of {a.cut_length:g}), "
          f"exchanges {per_copy * 1e9:.0f} ns a copy-step on this machine, {iterations:.1f} PPE iterations")
    print(f"assumed: latency {a.latency * 1e6:g} us, bandwidth {a.bandwidth / 1e9:g} GB/s; "
          f"{bytes_copy} B a copy-step, {messages} messages and {reductions:.0f} reductions a step")
    print(f"model for {n:.0f} particles a rank ({copies:.0f} copies, {copies / n * 100:.1f} % of the part):")
    print("| ranks | particles | compute [s] | exchange [s] | reductions [s] | step [s] | efficiency |")
    print("|---|---|---|---|---|---|---|")
    base = n * compute
    for P in (1, 8, 64, 512, 1000):
        ex = 0.0 if P == 1 else exchange_step
        red = 0.0 if P == 1 else reductions * a.latency * math.log2(P)
        step = base + ex + red
        print(f"| {P} | {n * P:.3g} | {base:.3f} | {ex:.4f} | {red:.5f} | {step:.3f} | {base / step * 100:.0f} % |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
