#!/usr/bin/python3
"""Run one case on 1, 2, 3, 4 ... MPI ranks and print how far each run is from the one-process run, beside
what the solvers' tolerance alone moves it (the one-process run with the pressure, and the implicit viscous
step where the case has one, solved to 1e-10 instead of the case's).

usage: ranks_table.py CASE OUT_DIR [--ranks 1 2 3 4] [--threads 1] [--set key=value ...]
       e.g. ranks_table.py cases/paper/C100.toml results/ranks/C100 \\
                --set numerics.resolution=8

Each run writes OUT_DIR/np<N> (OUT_DIR/np1_tol1e-10 for the finer solve); a run whose summary.json is
there already is not run again. Columns: the crossing of output.crossing_height (2D: t and u_y, Table 2's
observables), and of every body the path (the largest distance, in dx, between its centre and the
one-process run's at the same time, bodies.csv interpolated linearly in t) and its final velocity.
"""
import argparse
import json
import math
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
ISPH = ROOT / "build" / "isph"


def run(case, out, ranks, threads, settings):
    if (out / "summary.json").exists():
        return
    command = [str(ISPH), "run", case, "--out", str(out), "--threads", str(threads)]
    for s in settings:
        command += ["--set", s]
    if ranks > 1:
        command = ["mpiexec", "--oversubscribe", "-np", str(ranks)] + command
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    print("running:", " ".join(command), file=sys.stderr, flush=True)
    subprocess.run(command, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def bodies_rows(out):
    """{body: [(t, centre, velocity)]} from bodies.csv, whatever the dimension."""
    rows = {}
    with open(out / "bodies.csv") as f:
        names = f.readline().strip().split(",")
        for line in f:
            v = dict(zip(names, line.strip().split(",")))
            centre = [float(v[k]) for k in ("x", "y", "z") if k in v]
            velocity = [float(v[k]) for k in ("u", "v", "w") if k in v]
            rows.setdefault(int(v["body"]), []).append((float(v["t"]), centre, velocity))
    return rows


def at(path, t):
    """The centre of a body's path at time t, linear between the rows about it (None outside)."""
    for (t0, c0, _), (t1, c1, _) in zip(path, path[1:]):
        if t0 <= t <= t1:
            w = 0.0 if t1 == t0 else (t - t0) / (t1 - t0)
            return [a + w * (b - a) for a, b in zip(c0, c1)]
    return None


def path_departure(path, reference):
    worst = 0.0
    for t, centre, _ in reference:
        mine = at(path, t)
        if mine is not None:
            worst = max(worst, math.dist(mine, centre))
    return worst


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case")
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2, 3, 4])
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--set", dest="settings", action="append", default=[])
    a = parser.parse_args(argv)
    runs = [(f"{n} rank{'s' if n > 1 else ''}", a.out / f"np{n}", n, a.settings) for n in a.ranks]
    runs.append(("1, solves 1e-10", a.out / "np1_tol1e-10", 1,
                 a.settings + ["numerics.ppe_tolerance=1e-10", "numerics.viscous_tolerance=1e-10"]))
    if 1 not in a.ranks:
        runs.insert(0, ("1 rank", a.out / "np1", 1, a.settings))
    for _, out, n, settings in runs:
        run(a.case, out, n, a.threads, settings)

    reference = json.loads((a.out / "np1" / "summary.json").read_text())
    dx = 1.0 / reference["resolution"]  # dx = L / resolution (docs/case-file.md)
    ref_bodies = bodies_rows(a.out / "np1")
    print(f"{'run':14} {'particles/rank':>15} {'steps':>6} {'t(y=6)':>10} {'u_y(y=6)':>10} "
          f"{'path [dx]':>10} {'|dU|/|U|':>9} {'wall s':>7}")
    for name, out, n, _ in runs:
        s = json.loads((out / "summary.json").read_text())
        bodies = bodies_rows(out)
        path = max((path_departure(bodies[b], ref_bodies[b]) for b in ref_bodies), default=0.0) / dx
        du = 0.0
        for b, body in enumerate(s["bodies"]):
            ref = reference["bodies"][b]["final_velocity"]
            du = max(du, math.dist(body["final_velocity"], ref) / math.hypot(*ref))
        fmt = lambda v: "never" if v is None else f"{v:10.6f}"
        lo, hi = s.get("rank_particles", [s["particles"], s["particles"]])
        print(f"{name:14} {f'{lo}-{hi}':>15} {s['steps']:6d} {fmt(s['t_at_crossing'])} "
              f"{fmt(s['uy_at_crossing'])} {path:10.2e} {du:9.2e} {s['wall_seconds']:7.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
