#!/usr/bin/python3
"""The drafting-kissing-tumbling validation (docs/validation.md): cases/validation/dkt.toml at three
resolutions, then the figure of both disks' paths and velocities over the digitised references and a table
of the event times beside Uhlmann (2005) and Koblitz et al. (2017).

usage: dkt.py [--resolutions 8 12 16] [--out results/dkt] [--figure docs/figures/dkt.png] [--no-run]
       (--no-run: only the figure and the table, from runs already in --out)
"""
import argparse
import json
import pathlib
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
from plot_dkt import REFERENCE_DIR, read_commented_csv, run_events  # noqa: E402

CASE = ROOT / "cases" / "validation" / "dkt.toml"


def run(resolution, out):
    start = time.time()
    subprocess.run([str(ROOT / "build" / "isph"), "run", str(CASE), "--out", str(out),
                    "--set", f"numerics.resolution={resolution}"], check=True)
    return time.time() - start


def fmt(v, digits=2):
    return "–" if v is None else f"{v:.{digits}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--resolutions", type=int, nargs="+", default=[8, 12, 16])
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "results" / "dkt")
    ap.add_argument("--figure", type=pathlib.Path, default=ROOT / "docs" / "figures" / "dkt.png")
    ap.add_argument("--no-run", action="store_true")
    args = ap.parse_args()
    dirs = [args.out / f"r{r}" for r in args.resolutions]
    if not args.no_run:
        for r, d in zip(args.resolutions, dirs):
            print(f"dkt: d/dx = {r} ...", flush=True)
            print(f"dkt: d/dx = {r}: {run(r, d):.0f} s wall", flush=True)
    subprocess.run(["/usr/bin/python3", str(ROOT / "tools" / "plot_dkt.py"), *map(str, dirs), "--out",
                    str(args.figure), "--labels", *[f"isph d/dx = {r}" for r in args.resolutions]], check=True)
    rows = ["| run | kissing time | kissing distance (d) | kiss restitution | overtaking time | closest approach (d) "
            "| wall time |", "|---|---|---|---|---|---|---|"]
    for r, d in zip(args.resolutions, dirs):
        e = run_events(d)
        summary = json.loads((d / "summary.json").read_text())
        rows.append(f"| isph d/dx = {r} | {fmt(e['kissing_time'])} | {fmt(e['kissing_distance'], 3)} | "
                    f"{fmt(e['kiss_restitution'])} | {fmt(e['overtake_time'])} | {fmt(e['closest_distance'], 3)} | "
                    f"{summary['wall_seconds']:.0f} s |")
    for row in read_commented_csv(REFERENCE_DIR / "events.csv"):
        rows.append(f"| {row['source']} | {row['kissing_time']} | | | {row['overtake_time']} | | |")
    table = "\n".join(rows)
    (args.out / "events.md").write_text(table + "\n")
    print(table)


if __name__ == "__main__":
    main()
