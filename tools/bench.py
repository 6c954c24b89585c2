#!/usr/bin/python3
"""Benchmarks of isph, written to results/bench/.

  phases.json   Google Benchmark output of build/isph_bench (each phase at d/dx = 9, 18, 36, 72)
  scaling.csv   time per step and peak memory per particle of short runs at those resolutions, on one
                process (two threads) and on two MPI ranks (one thread each)
  ranks.csv     hypre's own solve of the PPE on one and on two MPI ranks (build/isph_two_rank_solve)
  run.json      the whole-run benchmark: C100 at d/dx = 18 from t = 0 to 40 (its summary.json)
  bodies.json   Google Benchmark output of build/isph_bench_bodies: the body phases at 1-1,000 bodies in a
                250k-particle box, and at 1-100 spheres in a 262k-particle cube, beside the whole step
  checkpoint.txt  build/isph_bench_checkpoint: a checkpoint's size, write and read time at d/dx = 18 and 72
  scaling_3d.csv  build/isph_bench_3d: the whole step in 3D (the ABC flow in a periodic cube) at 40^3, 80^3
                and 100^3 particles (64k, 512k, 1M), one process each: time per step and peak memory
  table.md      all of it as tables

usage: bench.py [--quick | --smoke] [--no-run] [--scaling-only] [--bodies-only] [--3d-only]
  --quick: skip the whole run and the 1M-particle sizes; --no-run: skip the whole run;
  --3d-only: the 3D step alone (scaling_3d.csv and its table, 3d.md);
  --smoke: every benchmark binary once at its smallest size for the least time, into results/bench/smoke/
           (CI runs it, so that a benchmark that no longer runs fails there; its times mean nothing)
"""
import json
import math
import pathlib
import os
import shutil
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "results" / "bench"
ISPH = ROOT / "build" / "isph"
RESOLUTIONS = [9, 18, 36, 72]


class Sizes:
    """What each part of the benchmark runs: everything (make bench), without 1M particles (--quick), or the
    smallest size of each for the least time (--smoke)."""

    def __init__(self, argv):
        self.smoke = "--smoke" in argv
        quick = "--quick" in argv or self.smoke
        self.out = OUT / "smoke" if self.smoke else OUT
        self.phases_filter = "d_over_dx:9/" if self.smoke else "d_over_dx:(9|18|36)/" if quick else "."
        self.bodies_filter = "bodies:10/" if self.smoke else "."
        self.min_time = 0.001 if self.smoke else 0.2  # seconds; Google Benchmark runs one iteration at least
        self.solve_resolutions = RESOLUTIONS[:1] if self.smoke else RESOLUTIONS[:3]
        self.checkpoint_resolutions = RESOLUTIONS[:1] if self.smoke else [18, 72]
        self.scaling_resolutions = RESOLUTIONS[:1] if self.smoke else RESOLUTIONS[:3] if quick else RESOLUTIONS
        self.scaling_steps = 3 if self.smoke else 20
        self.cube_sizes = [16] if self.smoke else [40, 80] if quick else [40, 80, 100]  # n of n^3 particles
        self.whole_run = not quick and "--no-run" not in argv


def google_benchmark(binary, out, flt, sizes):
    subprocess.run([str(ROOT / "build" / binary), f"--benchmark_filter={flt}", f"--benchmark_out={out}",
                    "--benchmark_out_format=json", f"--benchmark_min_time={sizes.min_time}"], check=True)
    text = out.read_text() if out.exists() else ""
    results = json.loads(text)["benchmarks"] if text.strip() else []
    failed = [b["name"] for b in results if b.get("error_occurred")]
    if failed or not results:
        raise RuntimeError(f"{binary}: {'no benchmark ran' if not results else 'failed: ' + ', '.join(failed)}")
    return results


def run_phases(sizes):
    return google_benchmark("isph_bench", sizes.out / "phases.json", sizes.phases_filter, sizes)


def run_bodies(sizes):
    return google_benchmark("isph_bench_bodies", sizes.out / "bodies.json", sizes.bodies_filter, sizes)


def checkpoint_cost(sizes):
    """build/isph_bench_checkpoint's table (size, write, read, step, copy of A) at the given resolutions."""
    out = subprocess.run([str(ROOT / "build" / "isph_bench_checkpoint")] +
                         [str(r) for r in sizes.checkpoint_resolutions],
                         check=True, capture_output=True, text=True).stdout
    (sizes.out / "checkpoint.txt").write_text(out)
    return out.splitlines()


def bodies_table(results):
    """Rows of ms per call of each body phase and of the whole step, by body count, and the phases' share: one
    table for the disks (2D) and one for the spheres (3D, the benchmarks named with "3d")."""
    ms = {2: {}, 3: {}}
    for b in results:
        name, _, arg = b["name"].partition("/bodies:")
        dimension = 3 if name.endswith("3d") else 2
        phase = name.replace("BM_", "").removesuffix("3d")
        ms[dimension].setdefault(int(arg.split("/")[0]), {})[phase] = b["real_time"]
    phases = ["RigidProjection", "Contact", "OverlapCheck", "BodyUpdate"]
    scenes = {2: "250k particles, disks 1.5 dx apart", 3: "3D: 262k particles, spheres 1.5 dx apart"}
    lines = []
    for dimension in (2, 3):
        if not ms[dimension]:
            continue
        lines += [f"## Body phases (ms per call, real time; {scenes[dimension]})", "",
                  "| bodies | " + " | ".join(phases) + " | whole step | body phases / step |",
                  "|---|" + "---|" * (len(phases) + 2)]
        for n in sorted(ms[dimension]):
            row = ms[dimension][n]
            # Per step the projection runs twice (after the predictor and after the correction).
            per_step = 2 * row["RigidProjection"] + row["Contact"] + row["OverlapCheck"] + row["BodyUpdate"]
            lines.append(f"| {n} | " + " | ".join(f"{row[p]:.3f}" for p in phases) +
                         f" | {row['WholeStep']:.0f} | {100 * per_step / row['WholeStep']:.1f} % |")
        lines.append("")
    return lines[:-1]


def short_run(resolution, steps, ranks, out):
    """Time per step (phase times, set-up excluded) and peak memory of a short C100 run: on one process with
    both threads (ranks = 1), or on that many MPI ranks of one thread each. The peak is a process's (wait4
    reports the largest peak resident memory of the run and of the ranks it waited for), per particle of that
    process's share."""
    directory = out / f"scaling_r{resolution}_ranks{ranks}"
    cmd = [str(ISPH), "run", str(ROOT / "cases/paper/C100.toml"), "--out", str(directory),
           "--set", f"numerics.resolution={resolution}", "--set", f"numerics.max_steps={steps}",
           "--set", "output.snapshot_interval=0", "--set", "output.plots=false"]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    if ranks > 1:
        cmd = ["mpiexec", "--oversubscribe", "-np", str(ranks)] + cmd + ["--threads", "1"]
    child = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    _, status, usage = os.wait4(child.pid, 0)
    child.returncode = os.waitstatus_to_exitcode(status)
    if child.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited with {child.returncode}")
    summary = json.loads((directory / "summary.json").read_text())
    phases = summary["phase_seconds"]
    step_seconds = sum(phases[k] for k in ("neighbours", "operators", "assembly", "solve")) / summary["steps"]
    share = summary["particles"] / ranks
    return {"resolution": resolution, "ranks": ranks, "particles": summary["particles"], "steps": summary["steps"],
            "seconds_per_step": step_seconds, "peak_bytes_per_particle": 1024.0 * usage.ru_maxrss / share}


def two_rank_solve(resolutions, directory):
    """hypre's set-up and solve on 1 and 2 MPI ranks (one thread each); None where MPI is not there."""
    binary = ROOT / "build" / "isph_two_rank_solve"
    if not binary.exists() or not shutil.which("mpirun"):
        return None
    env = dict(os.environ, OMP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    rows = []
    for ranks in (1, 2):
        out = subprocess.run(["mpirun", "-np", str(ranks), str(binary)] + [str(r) for r in resolutions],
                             env=env, check=True, capture_output=True, text=True).stdout
        rows += [line for line in out.splitlines()[1:] if line.strip()]
    (directory / "ranks.csv").write_text("ranks,d_over_dx,amg_setup_ms,bicgstab_ms,iterations,residual,rows_to_rank1_ms\n"
                                   + "\n".join(rows) + "\n")
    return [line.split(",") for line in rows]


STEPS_3D = 20  # timed steps a size: one AMG set-up in the mean, as in a run (numerics.ppe_amg_reuse = 20)


def scaling_3d(sizes):
    """build/isph_bench_3d at each n of n^3 particles, one process each (so that its peak memory is that
    size's): the rows of scaling_3d.csv and the phases per step."""
    rows = []
    for n in sizes.cube_sizes:
        out = subprocess.run([str(ROOT / "build" / "isph_bench_3d"), str(n), "1" if sizes.smoke else str(STEPS_3D)],
                             check=True, capture_output=True, text=True).stdout.strip().split(",")
        keys = ("particles", "pairs_per_particle", "seconds_per_step", "particle_steps_per_second", "neighbours",
                "operators", "assembly", "solve", "bytes_per_particle")
        rows.append(dict(zip(keys, [int(out[0])] + [float(v) for v in out[1:]])))
    with open(sizes.out / "scaling_3d.csv", "w") as f:
        f.write("particles,seconds_per_step,particle_steps_per_second,bytes_per_particle\n")
        for r in rows:
            f.write(f"{r['particles']},{r['seconds_per_step']:.5f},{r['particle_steps_per_second']:.4g},"
                    f"{r['bytes_per_particle']:.0f}\n")
    return rows


def cube_table(cube):
    lines = ["## 3D: the whole step (ABC flow in a periodic cube, n^3 particles; build/isph_bench_3d, one process"
             " a size; ns per pair-step = phase seconds per step / (particles x pairs per particle))", "",
             "| particles | pairs/particle | s per step | particle-steps/s | peak bytes/particle | ns per pair-step:"
             " neighbours, operators, assembly, solve |", "|---|---|---|---|---|---|"]
    for r in cube:
        pairs = r["particles"] * r["pairs_per_particle"]
        per_pair = ", ".join(f"{1e9 * r[k] / pairs:.1f}" for k in ("neighbours", "operators", "assembly", "solve"))
        lines.append(f"| {r['particles']} | {r['pairs_per_particle']:.0f} | {r['seconds_per_step']:.4f} | "
                     f"{r['particle_steps_per_second']:.3g} | {r['bytes_per_particle']:.0f} | {per_pair} |")
    if len(cube) > 1:
        lines += ["", f"Fitted exponent of time per step against N in 3D: {fit_exponent(cube):.3f}"]
    return lines


def fit_exponent(rows):
    xs = [math.log(r["particles"]) for r in rows]
    ys = [math.log(r["seconds_per_step"]) for r in rows]
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def main(argv):
    sizes = Sizes(argv)
    out = sizes.out
    out.mkdir(parents=True, exist_ok=True)
    lines = ["# isph benchmarks", ""]
    if "--3d-only" in argv:
        table = cube_table(scaling_3d(sizes))
        (out / "3d.md").write_text("\n".join(table) + "\n")
        print("\n".join(table))
        return 0
    if "--bodies-only" in argv:
        table = bodies_table(run_bodies(sizes))
        (out / "bodies.md").write_text("\n".join(table) + "\n")
        print("\n".join(table))
        return 0
    phases = [] if "--scaling-only" in argv else run_phases(sizes)
    lines += ["## Phases (ms per call, real time)", "", "| benchmark | d/dx | particles | ms | extra |", "|---|---|---|---|---|"]
    for b in phases:
        name, _, arg = b["name"].partition("/d_over_dx:")
        extra = ", ".join(f"{k}={b[k]:.3g}" for k in ("iterations", "residual", "pairs_per_particle") if k in b)
        lines.append(f"| {name} | {arg.split('/')[0]} | {b.get('particles', 0):.0f} | {b['real_time']:.2f} | {extra} |")

    if "--scaling-only" not in argv:
        lines += [""] + bodies_table(run_bodies(sizes))
        lines += ["", "## Checkpoint cost (build/isph_bench_checkpoint; C100 after one step)", "", "```"]
        lines += checkpoint_cost(sizes) + ["```"]

    ranks = None if "--scaling-only" in argv else two_rank_solve(sizes.solve_resolutions, out)
    if ranks:
        lines += ["", "## hypre's own solve on MPI ranks (one thread each; cold: AMG set-up, then BiCGSTAB from zero)", "",
                  "| ranks | d/dx | AMG set-up ms | BiCGSTAB ms | iterations | residual | rows to rank 1 ms |",
                  "|---|---|---|---|---|---|---|"]
        lines += ["| " + " | ".join(r) + " |" for r in ranks]

    by_ranks = {ranks: [short_run(r, sizes.scaling_steps, ranks, out) for r in sizes.scaling_resolutions]
                for ranks in (1, 2)}
    with open(out / "scaling.csv", "w") as f:
        f.write("ranks,resolution,particles,seconds_per_step,peak_bytes_per_particle\n")
        for rows in by_ranks.values():
            for r in rows:
                f.write(f"{r['ranks']},{r['resolution']},{r['particles']},{r['seconds_per_step']:.5f},"
                        f"{r['peak_bytes_per_particle']:.0f}\n")
    lines += ["", f"## Scaling (C100 box, {sizes.scaling_steps} steps from rest; time per step excludes set-up and output; peak memory"
              " of a process, per particle of its share)", "",
              "| MPI ranks | d/dx | particles | s per step | particle-steps/s | peak bytes/particle |",
              "|---|---|---|---|---|---|"]
    for rows in by_ranks.values():
        for r in rows:
            lines.append(f"| {r['ranks']} | {r['resolution']} | {r['particles']} | {r['seconds_per_step']:.4f} | "
                         f"{r['particles'] / r['seconds_per_step']:.3g} | {r['peak_bytes_per_particle']:.0f} |")
    if len(sizes.scaling_resolutions) > 1:
        lines += [""] + [f"Fitted exponent of time per step against N, {k} rank(s): {fit_exponent(rows):.3f}"
                         for k, rows in by_ranks.items()]

    lines += [""] + cube_table(scaling_3d(sizes))

    if sizes.whole_run:
        directory = out / "run_C100_r18"
        subprocess.run([str(ISPH), "run", str(ROOT / "cases/paper/C100.toml"), "--out", str(directory),
                        "--set", "output.snapshot_interval=0", "--set", "output.plots=false"], check=True)
        summary = json.loads((directory / "summary.json").read_text())
        (out / "run.json").write_text(json.dumps(summary, indent=1))
        lines += ["", "## Whole run: C100 at d/dx = 18, t = 0 to 40", "",
                  f"{summary['particles']} particles, {summary['steps']} steps, wall {summary['wall_seconds']:.1f} s, "
                  f"{summary['particle_steps_per_second']:.3g} particle-steps/s, t at y = 6 {summary['t_at_y6']:.4f}, "
                  f"u_y at y = 6 {summary['uy_at_y6']:.4f}",
                  "", "phase seconds: " + ", ".join(f"{k} {v:.1f}" for k, v in summary["phase_seconds"].items())]
    (out / "table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
