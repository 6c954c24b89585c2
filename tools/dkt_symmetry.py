#!/usr/bin/python3
"""How far a two-disk run (the DKT case, docs/validation.md) is from mirror symmetry.

usage: dkt_symmetry.py offsets RUN_DIR [--times 2 4 6 8 10 11 12 13 14]
           the pair's sideways offset x0 - x1, y0 - y1, each disk's x - 4 and spin omega at those times,
           and each disk's largest |omega| before t = 10 (before the kiss)
       dkt_symmetry.py layout RUN_DIR
           over each body's solid particles in the first snapshot, and over all particles within 1 d of
           its centre (its particles' centroid): how far the mirror image of a particle about the body's
           vertical axis lies from the nearest particle (mean and largest, in d and in dx)
"""
import argparse
import csv
import json
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import vtk_read  # noqa: E402


def bodies(run_dir):
    """{body: {column: array}} from a run's bodies.csv."""
    rows = list(csv.DictReader(open(pathlib.Path(run_dir) / "bodies.csv")))
    out = {}
    for b in sorted({r["body"] for r in rows}):
        mine = [r for r in rows if r["body"] == b]
        out[int(b)] = {k: np.array([float(r[k]) for r in mine]) for k in ("t", "x", "y", "omega")}
    return out


def offsets(run_dir, times):
    b = bodies(run_dir)
    n = min(len(b[0]["t"]), len(b[1]["t"]))
    t = b[0]["t"][:n]
    print("t      x0 - x1   y0 - y1   x0 - 4     x1 - 4     omega0    omega1")
    for when in times:
        k = int(np.argmin(abs(t - when)))
        if abs(t[k] - when) > 0.2:
            continue
        x0, x1, y0, y1 = b[0]["x"][k], b[1]["x"][k], b[0]["y"][k], b[1]["y"][k]
        print(f"{when:5.1f}  {x0 - x1:+.4f}  {y0 - y1:+.4f}  {x0 - 4:+.2e}  {x1 - 4:+.2e}  "
              f"{b[0]['omega'][k]:+.4f}  {b[1]['omega'][k]:+.4f}")
    before = t < 10.0
    print("largest |omega| before t = 10: " +
          ", ".join(f"body {i} {abs(b[i]['omega'][:n][before]).max():.4f}" for i in (0, 1)))


def mismatch(points, cloud, axis):
    """For each point, the distance from its mirror image about x = axis to the nearest point of cloud."""
    image = points.copy()
    image[:, 0] = 2.0 * axis - image[:, 0]
    return np.sqrt(((image[:, None, :] - cloud[None, :, :]) ** 2).sum(axis=2)).min(axis=1)


def layout(run_dir):
    run_dir = pathlib.Path(run_dir)
    first = vtk_read.series(run_dir / "particles.pvd")[0][1]
    f = vtk_read.read_vtu(first, names={"position", "phase"})
    x, phase = f["position"][:, :2], f["phase"]
    resolution = json.loads((run_dir / "summary.json").read_text()).get("resolution")
    for b in sorted(int(v) for v in set(phase.tolist()) if v >= 0):
        centre = x[phase == b].mean(axis=0)  # the body's centre as isph sets it: its particles' centroid
        near = x[np.hypot(*(x - centre).T) < 1.5]
        for name, sel in (("solid", x[phase == b]), ("within 1 d", x[np.hypot(*(x - centre).T) < 1.0])):
            d = mismatch(sel, near, centre[0])
            in_dx = f" ({d.mean() * resolution:.3f} / {d.max() * resolution:.3f} dx)" if resolution else ""
            print(f"body {b}, {name}: {len(sel)} particles, mirror mismatch mean {d.mean():.2e} d, "
                  f"largest {d.max():.2e} d{in_dx}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    o = sub.add_parser("offsets")
    o.add_argument("run_dir")
    o.add_argument("--times", type=float, nargs="+", default=[2, 4, 6, 8, 10, 11, 12, 13, 14])
    lay = sub.add_parser("layout")
    lay.add_argument("run_dir")
    args = ap.parse_args()
    if args.what == "offsets":
        offsets(args.run_dir, args.times)
    else:
        layout(args.run_dir)


if __name__ == "__main__":
    main()
