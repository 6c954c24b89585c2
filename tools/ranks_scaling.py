#!/usr/bin/python3
"""Time one case on 1 process of 1 thread, on N MPI ranks of 1 thread each, and on 1 process of T threads,
and print the step loop's phases, particle-steps per second and every process's peak resident memory.

usage: ranks_scaling.py CASE OUT_DIR [--ranks 2 4] [--threads 2] [--repeat 2] [--set key=value ...]
       e.g. ranks_scaling.py cases/verification/taylor_green.toml results/scaling/tg1M \\
                --set numerics.resolution=1000 --set numerics.max_steps=30

Runs A (1 x 1), B (each N x 1) and A, B again (--repeat pairs), then C (1 x T), one at a time, each into
OUT_DIR/<label>_<k>. The peak memory of each rank is its VmHWM as /usr/bin/time reports it (%M). Name the
CPU (lscpu) beside the numbers: a paired run on one machine is what compares.
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
ISPH = ROOT / "build" / "isph"
QUIET = ["--set", "output.snapshot_interval=0", "--set", "output.plots=false", "--set", "output.checkpoints=false"]


def run(case, out, ranks, threads, settings):
    out.mkdir(parents=True, exist_ok=True)
    command = [str(ISPH), "run", case, "--out", str(out), "--threads", str(threads)] + QUIET
    for s in settings:
        command += ["--set", s]
    # Each process's peak memory into out/rss.<rank> (Open MPI names the rank in its environment).
    timed = f"/usr/bin/time -f %M -o {out}/rss.${{OMPI_COMM_WORLD_RANK:-0}} " + " ".join(f"'{c}'" for c in command)
    shell = ["sh", "-c", timed]
    if ranks > 1:
        shell = ["mpiexec", "--oversubscribe", "-np", str(ranks)] + shell
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    print("running:", " ".join(shell), file=sys.stderr, flush=True)
    subprocess.run(shell, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    s = json.loads((out / "summary.json").read_text())
    rss = [int((out / f"rss.{r}").read_text().split()[-1]) for r in range(ranks)]  # KiB
    return s, rss


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case")
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("--ranks", type=int, nargs="+", default=[2])
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--set", dest="settings", action="append", default=[])
    a = parser.parse_args(argv)
    plan = []
    for k in range(a.repeat):
        plan.append((f"1 rank x 1 thread", f"a_{k}", 1, 1))
        plan += [(f"{n} ranks x 1 thread", f"b{n}_{k}", n, 1) for n in a.ranks]
    plan.append((f"1 rank x {a.threads} threads", "c_0", 1, a.threads))
    rows = {}
    for label, name, ranks, threads in plan:
        rows.setdefault(label, []).append(run(a.case, a.out / name, ranks, threads, a.settings))

    phases = ["neighbours", "operators", "assembly", "solve"]
    print(f"| run | {' | '.join(phases)} | whole loop | particle-steps/s | peak RSS per rank | halo copies |")
    print("|---|" + "---|" * (len(phases) + 4))
    for label, results in rows.items():
        cells = [" / ".join(f"{s['phase_seconds'][p]:.1f}" for s, _ in results) + " s" for p in phases]
        loop = " / ".join(f"{sum(s['phase_seconds'][p] for p in phases):.1f}" for s, _ in results)
        speed = " / ".join(f"{s['particle_steps_per_second']:.2g}" for s, _ in results)
        rss = " / ".join(f"{max(r) / 1024**2:.2f}" for _, r in results) + " GiB"
        halo = " / ".join("-".join(f"{c:.0f}" for c in s["halo_copies"]) if "halo_copies" in s else "-" for s, _ in results)
        print(f"| {label} | {' | '.join(cells)} | **{loop} s** | {speed} | {rss} | {halo} |")
    first = rows["1 rank x 1 thread"]
    print(f"\nparticles {first[0][0]['particles']}, steps {first[0][0]['steps']}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
