#!/usr/bin/python3
"""isph run under mpiexec, as a user starts it (CTest label mpi): the Taylor-Green vortex (2D periodic) at
L/dx = 24 to t = 0.3 on 2 ranks against the same run on one process; the same run stopped and resumed on
other numbers of ranks; a numerical failure on the ranks; and a rank killed in the middle of a run.

Checks: the distributed run exits 0, its summary.json says 2 ranks holding every particle, its history's last
row is the one-process run's to the effect of the pressure tolerance (u_max and the kinetic energy within
1e-6), and its last snapshot's parts, read with VTK's reader, hold every particle once; the run stopped at
step 8 on 2 ranks, resumed from its checkpoint on 3 ranks to step 16 and then on one process to the end, has
every step once in its history, a last row within 1e-6 of the one-process run's and snapshots listed in the
parts they were written in (2, then 3, then 1), the last holding every particle once; two spheres stopped
at step 10 on 2 ranks and resumed on 3 end with the one-process run's velocities (within 1e-6); a runaway
velocity stops every rank with status 3 and the same message, the history written so far intact; a no-slip body
is refused with status 2 (not built on ranks); a rank killed with
SIGKILL ends the whole run within 60 s with a non-zero status, the history written so far intact.
"""
import argparse
import csv
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ElementTree

CASE = "cases/verification/taylor_green.toml"


def last_row(history):
    """The last row of a history.csv whose header and rows are whole (None for a header alone)."""
    with open(history, newline="") as f:
        rows = list(csv.DictReader(f))
    for row in rows:  # every row whole: as many values as the header has names
        assert None not in row.values() and None not in row, f"{history}: a half-written row"
    return rows[-1] if rows else None


def snapshot_ids(run_dir):
    """The ids of the particles in the last snapshot's parts, from the .pvd."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    datasets = ElementTree.parse(os.path.join(run_dir, "particles.pvd")).getroot().iter("DataSet")
    by_time = {}
    for d in datasets:
        by_time.setdefault(float(d.get("timestep")), []).append(d.get("file"))
    ids = []
    for name in by_time[max(by_time)]:
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(os.path.join(run_dir, name))
        reader.Update()
        ids.extend(vtk_to_numpy(reader.GetOutput().GetPointData().GetArray("id")).tolist())
    return len(by_time[max(by_time)]), ids


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--isph", required=True)
    parser.add_argument("--mpiexec", required=True)
    parser.add_argument("--source", required=True)
    args = parser.parse_args()
    env = dict(os.environ, OMP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    case = os.path.join(args.source, CASE)
    common = ["--set", "numerics.resolution=24", "--set", "output.snapshot_interval=0.1", "--threads", "1"]
    mpiexec = [args.mpiexec, "--oversubscribe", "-np", "2"]
    failures = []

    def check(condition, what):
        print(("ok   " if condition else "FAIL ") + what)
        if not condition:
            failures.append(what)

    with tempfile.TemporaryDirectory() as tmp:
        one, ranks = os.path.join(tmp, "one"), os.path.join(tmp, "ranks")
        short = common + ["--set", "numerics.end_time=0.3"]
        subprocess.run([args.isph, "run", case, "--out", one] + short, env=env, check=True, capture_output=True)
        done = subprocess.run(mpiexec + [args.isph, "run", case, "--out", ranks] + short, env=env,
                              capture_output=True, text=True)
        check(done.returncode == 0, f"2 ranks: exit status {done.returncode} (0)")
        summary = json.load(open(os.path.join(ranks, "summary.json")))
        reference = json.load(open(os.path.join(one, "summary.json")))
        check(summary["ranks"] == 2 and summary["particles"] == reference["particles"],
              f"summary: {summary['ranks']} ranks, {summary['particles']} particles ({reference['particles']})")
        least, most = summary["rank_particles"]
        check(0 < least <= summary["particles"] / 2 <= most < summary["particles"],
              f"summary: the fewest and most particles of a rank {least}, {most}")
        a, b = last_row(os.path.join(one, "history.csv")), last_row(os.path.join(ranks, "history.csv"))
        check(a["t"] == b["t"] or abs(float(a["t"]) / float(b["t"]) - 1) < 1e-8, f"t {b['t']} ({a['t']})")
        for key in ("u_max", "kinetic_energy"):
            departure = abs(float(b[key]) / float(a[key]) - 1)
            check(departure < 1e-6, f"{key} {b[key]} against one process's {a[key]}: {departure:.1e} (< 1e-6)")
        parts, ids = snapshot_ids(ranks)
        check(parts == 2 and sorted(ids) == list(range(reference["particles"])),
              f"last snapshot: {parts} parts holding {len(ids)} particles, every id once")

        # Stopped and resumed on other numbers of ranks: 2, then 3, then one process.
        legs = os.path.join(tmp, "legs")
        subprocess.run(mpiexec + [args.isph, "run", case, "--out", legs] + short + ["--set", "numerics.max_steps=8"],
                       env=env, check=True, capture_output=True, timeout=120)
        three = [args.mpiexec, "--oversubscribe", "-np", "3"]
        subprocess.run(three + [args.isph, "resume", legs, "--set", "numerics.max_steps=16", "--threads", "1"],
                       env=env, check=True, capture_output=True, timeout=120)
        resumed = subprocess.run([args.isph, "resume", legs, "--set", "numerics.max_steps=0", "--threads", "1"],
                                 env=env, capture_output=True, text=True, timeout=120)
        check(resumed.returncode == 0, f"resumed on 3 ranks, then on one process: exit status {resumed.returncode}")
        with open(os.path.join(legs, "history.csv"), newline="") as f:
            steps = [int(row["step"]) for row in csv.DictReader(f)]
        check(steps == list(range(1, len(steps) + 1)), f"resumed: every step once in the history ({len(steps)})")
        c = last_row(os.path.join(legs, "history.csv"))
        for key in ("t", "u_max", "kinetic_energy"):
            departure = abs(float(c[key]) / float(a[key]) - 1)
            check(departure < 1e-6, f"resumed: {key} {c[key]} against one process's {a[key]}: {departure:.1e}")
        datasets = list(ElementTree.parse(os.path.join(legs, "particles.pvd")).getroot().iter("DataSet"))
        parts_by_time = {}
        for d in datasets:
            parts_by_time[float(d.get("timestep"))] = parts_by_time.get(float(d.get("timestep")), 0) + 1
        counts = [parts_by_time[t] for t in sorted(parts_by_time)]
        check(counts[0] == 2 and 3 in counts and counts[-1] == 1 and
              all(os.path.exists(os.path.join(legs, d.get("file"))) for d in datasets),
              f"resumed: the snapshots' parts by time {counts}, every file listed there")
        parts, ids = snapshot_ids(legs)
        check(sorted(ids) == list(range(reference["particles"])), "resumed: the last snapshot holds every id once")

        # Bodies resumed at a step between regroupings (their members found again on the new parts): two
        # spheres stopped at step 10 on 2 ranks and resumed on 3, against one process, their final velocities.
        spheres = os.path.join(args.source, "cases/examples/two_spheres_drafting.toml")
        small = ["--set", "numerics.resolution=4", "--set", "domain.width=3.5", "--set", "domain.height=5",
                 "--set", "domain.depth=3", "--set", "bodies.0.center=[1.0, 2.5, 1.5]", "--set",
                 "bodies.1.center=[2.2, 3.3, 1.5]", "--set", "numerics.end_time=2", "--set",
                 "output.snapshot_interval=0", "--threads", "1"]
        alone, stopped = os.path.join(tmp, "spheres_one"), os.path.join(tmp, "spheres_legs")
        subprocess.run([args.isph, "run", spheres, "--out", alone] + small, env=env, check=True,
                       capture_output=True, timeout=120)
        subprocess.run(mpiexec + [args.isph, "run", spheres, "--out", stopped] + small +
                       ["--set", "numerics.max_steps=10"], env=env, check=True, capture_output=True, timeout=120)
        subprocess.run(three + [args.isph, "resume", stopped, "--set", "numerics.max_steps=0", "--threads", "1"],
                       env=env, check=True, capture_output=True, timeout=120)
        for b, (mine, theirs) in enumerate(zip(json.load(open(os.path.join(stopped, "summary.json")))["bodies"],
                                               json.load(open(os.path.join(alone, "summary.json")))["bodies"])):
            u, v = mine["final_velocity"], theirs["final_velocity"]
            departure = max(abs(x - y) for x, y in zip(u, v)) / max(abs(y) for y in v)
            check(departure < 1e-6, f"spheres resumed on 3 ranks: body {b}'s velocity {u} against {v}: "
                  f"{departure:.1e}")

        # A runaway velocity: every rank stops with the same message and status 3.
        failing = os.path.join(tmp, "failing")
        failed = subprocess.run(mpiexec + [args.isph, "run", case, "--out", failing] + short +
                                ["--set", "numerics.max_velocity=0.9"], env=env, capture_output=True, text=True)
        messages = [line for line in failed.stderr.splitlines() if "run failed" in line]
        check(failed.returncode == 3, f"runaway velocity: exit status {failed.returncode} (3)")
        check(len(messages) == 2 and len(set(messages)) == 1 and "runaway velocity" in messages[0],
              f"runaway velocity: every rank's message alike: {messages}")
        check(json.load(open(os.path.join(failing, "summary.json")))["status"] == "failed", "its summary: failed")
        last_row(os.path.join(failing, "history.csv"))  # its header whole

        # A no-slip body, not built on ranks: refused with status 2 and a message naming the key.
        refused = subprocess.run(mpiexec + [args.isph, "run",
                                            os.path.join(args.source, "cases/verification/oscillating_cylinder.toml"),
                                            "--out", os.path.join(tmp, "no_slip"), "--set", "bodies.0.surface=no_slip",
                                            "--set", "numerics.end_time=0.01", "--threads", "1"],
                                 env=env, capture_output=True, text=True)
        check(refused.returncode == 2 and "surface" in refused.stderr and "distributed" in refused.stderr,
              f"a no-slip body on 2 ranks: exit status {refused.returncode} (2), {refused.stderr.strip()[-160:]!r}")

        # A rank killed: the run ends within bounded time, the history intact.
        killed = os.path.join(tmp, "killed")
        start = time.monotonic()
        run = subprocess.Popen(mpiexec + [args.isph, "run", case, "--out", killed] + common +
                               ["--set", "numerics.end_time=100"], env=env, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL, start_new_session=True)
        history = os.path.join(killed, "history.csv")
        while time.monotonic() - start < 60 and not (os.path.exists(history) and os.path.getsize(history) > 2000):
            time.sleep(0.2)
        ranks_running = subprocess.run(["pgrep", "-f", "--", f"--out {killed}"], capture_output=True, text=True)
        pids = [int(p) for p in ranks_running.stdout.split() if int(p) != run.pid]
        os.kill(max(pids), signal.SIGKILL)  # the last started: a rank, not mpiexec
        try:
            status = run.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(run.pid, signal.SIGKILL)
            status = None
        check(status not in (None, 0), f"a rank killed: the run ended with status {status} (non-zero, within 60 s)")
        last_row(history)
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
