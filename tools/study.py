#!/usr/bin/python3
"""The paper's study: Table 2, Figures 2-4, a convergence study and a sensitivity table.

usage:
  study.py paper [--cases C1,C100,...] [--variants "C300 explicit,..."] [--force] [--jobs N]   -> results/paper/
  study.py convergence [--case C100] [--resolutions 9,12,18,24] [--force]   -> results/convergence/<case>/
  study.py sensitivity [--force]                              -> results/sensitivity/

Runs are resumable: a run whose summary.json says "completed" or "failed" (a finished run) is not run again
unless --force; an interrupted one ("running", or no summary) is. Runs go side
by side, one thread each (the hypre solve is serial, so two runs keep both cores busy).
"""
import argparse
import base64
import concurrent.futures
import csv
import json
import math
import os
import pathlib
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
# The binary the runs use: build/isph, or $ISPH (a copy, so that build/ can be rebuilt while a study runs).
ISPH = pathlib.Path(os.environ.get("ISPH", ROOT / "build" / "isph"))
CASES = ["C1", "C3", "C10", "C30", "C100", "C300", "C1000", "C100A"]
# Rows below Table 2: a case with one setting changed, beside the paper's value of that case.
TABLE2_VARIANTS = {  # row: (case, overrides)
    "C300 explicit": ("C300", ["numerics.viscous_step=explicit"]),
    "C1000 explicit": ("C1000", ["numerics.viscous_step=explicit"]),
    "C100 implicit": ("C100", ["numerics.viscous_step=implicit"]),
    "C100 tensor_det_min 0.05": ("C100", ["numerics.tensor_det_min=0.05"]),
}
SENSITIVITY = {  # name: (meaning, overrides) for C100 at d/dx = 18
    "reference": ("C100 as shipped", []),
    "pairwise_viscous": ("viscous_operator = pairwise", ["numerics.viscous_operator=pairwise"]),
    "density_arithmetic": ("density_blending = arithmetic", ["numerics.density_blending=arithmetic"]),
    "ring_offset_0": ("rings at k dx (paper's 10 circles)", ["numerics.ring_offset=0.0"]),
    "h_over_dx_1.3": ("h/dx = 1.3", ["numerics.h_over_dx=1.3"]),
    "h_over_dx_1.3_same_dt": ("h/dx = 1.3 at the steps of h/dx = 1 (cfl 0.25 / 1.3)",
                              ["numerics.h_over_dx=1.3", "numerics.cfl=0.1923"]),
    "shifting_0.03": ("shifting 0.03", ["numerics.shifting=0.03"]),
}


# ---- running

def status(run_dir):
    path = pathlib.Path(run_dir) / "summary.json"
    return json.loads(path.read_text()).get("status") if path.exists() else None


def completed(run_dir):
    return status(run_dir) == "completed"


def run_one(case, run_dir, overrides, force, threads):
    if status(run_dir) in ("completed", "failed") and not force:  # a finished run, its outcome is kept
        return run_dir, f"kept ({status(run_dir)})"
    cmd = [str(ISPH), "run", str(ROOT / "cases" / "paper" / f"{case}.toml"), "--out", str(run_dir),
           "--threads", str(threads), "--set", "output.snapshot_interval=0", "--set", "output.crossing_height=6",
           "--set", "output.plots=false"]
    for o in overrides:
        cmd += ["--set", o]
    start = time.time()
    with open(pathlib.Path(run_dir).parent / f"{pathlib.Path(run_dir).name}.log", "w") as log:
        rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
    return run_dir, f"exit {rc} after {time.time() - start:.0f} s"


def run_all(jobs, force, threads_per_run):
    """jobs: list of (case, run_dir, overrides). Returns the wall time of the batch."""
    start = time.time()
    for job in jobs:
        pathlib.Path(job[1]).parent.mkdir(parents=True, exist_ok=True)
    workers = max(1, args.jobs)
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(run_one, c, d, o, force, threads_per_run) for c, d, o in jobs]
        for f in concurrent.futures.as_completed(futures):
            run_dir, status = f.result()
            print(f"  {run_dir}: {status}", flush=True)
    return time.time() - start


# ---- reading results

def summary(run_dir):
    return json.loads((pathlib.Path(run_dir) / "summary.json").read_text())


def history(run_dir):
    with open(pathlib.Path(run_dir) / "history.csv") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in ("t", "x0", "y0", "v0", "theta0")}


def paper_table():
    with open(ROOT / "cases" / "paper" / "table2.csv") as f:
        return {r["case"]: (float(r["paper_t_at_y6"]), float(r["paper_uy_at_y6"])) for r in csv.DictReader(f)}


def read_vtu(path):
    fields = {}
    for da in ET.parse(path).getroot().iter("DataArray"):
        if da.get("format") != "binary":
            continue
        raw = base64.b64decode(da.text.strip())
        count = int(np.frombuffer(raw[:4], dtype=np.uint32)[0])
        dtype = {"Float64": np.float64, "Int32": np.int32, "UInt8": np.uint8}[da.get("type")]
        data = np.frombuffer(raw[4:4 + count], dtype=dtype)
        comps = int(da.get("NumberOfComponents", "1"))
        fields[da.get("Name")] = data.reshape(-1, comps) if comps > 1 else data
    return fields


def snapshot_near(run_dir, t):
    pvd = ET.parse(pathlib.Path(run_dir) / "particles.pvd").getroot()
    best = min(pvd.iter("DataSet"), key=lambda d: abs(float(d.get("timestep")) - t))
    return read_vtu(pathlib.Path(run_dir) / best.get("file")), float(best.get("timestep"))


# ---- the paper's table and figures

def variant_dir(out, row):
    return out / row.replace(" ", "_")


def write_table2(out, runs, variants=()):
    """runs: case -> run folder; variants: the TABLE2_VARIANTS rows to add below, where run."""
    paper = paper_table()
    rows = []
    named = [(case, case, run_dir) for case, run_dir in runs.items()]
    named += [(row, TABLE2_VARIANTS[row][0], variant_dir(out, row)) for row in variants
              if completed(variant_dir(out, row))]
    for row, case, run_dir in named:
        s = summary(run_dir) if completed(run_dir) else None
        t, uy = (s["t_at_y6"], s["uy_at_y6"]) if s else (None, None)
        rows.append((row, t, uy) + paper[case])
    with open(out / "table2.csv", "w") as f:
        f.write("case,t_at_y6,uy_at_y6,paper_t_at_y6,paper_uy_at_y6\n")
        for case, t, uy, pt, puy in rows:
            f.write(f"{case},{'' if t is None else f'{t:.4f}'},{'' if uy is None else f'{uy:.4f}'},{pt},{puy}\n")
    rel = lambda a, b: "—" if a is None else f"{100 * (a - b) / abs(b):+.2f} %"
    num = lambda v: "not run" if v is None else f"{v:.4f}"
    lines = ["| case | t at y = 6 | paper | difference | u_y at y = 6 | paper | difference |", "|---|---|---|---|---|---|---|"]
    for case, t, uy, pt, puy in rows:
        lines.append(f"| {case} | {num(t)} | {pt:.4f} | {rel(t, pt)} | {num(uy)} | {puy:.4f} | {rel(uy, puy)} |")
    (out / "table2.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


def figure2(out, runs):
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for case, run_dir in runs.items():
        if not completed(run_dir):
            continue
        h = history(run_dir)
        a.plot(h["t"], h["y0"], label=case, lw=1)
        b.plot(h["t"], h["v0"], label=case, lw=1)
    a.set(xlabel="t", ylabel="y", title="centre height")
    b.set(xlabel="t", ylabel="$u_y$", title="vertical velocity")
    for ax in (a, b):
        ax.grid(alpha=0.3)
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "figure2.png", dpi=100)
    plt.close(fig)


def centre_at(h, t):
    return np.interp(t, h["t"], h["x0"]), np.interp(t, h["t"], h["y0"])


def convex_hull(points):
    """Monotone chain; points (n, 2) -> the hull's vertices in order, closed."""
    pts = sorted(map(tuple, points))
    cross = lambda o, a, b: (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    def half(seq):
        chain = []
        for p in seq:
            while len(chain) >= 2 and cross(chain[-2], chain[-1], p) <= 0:
                chain.pop()
            chain.append(p)
        return chain
    lower, upper = half(pts), half(reversed(pts))
    hull = lower[:-1] + upper[:-1]
    return np.array(hull + hull[:1])


def figure3(out, runs):
    """Each case's disk outline when C100 passes y = 6: the hull of its solid particles, taken from the
    case's own snapshot at its y = 6 crossing and moved rigidly to its centre at C100's crossing time."""
    if not completed(runs.get("C100", "")):
        return
    t_star = summary(runs["C100"])["t_at_y6"]
    fig, ax = plt.subplots(figsize=(4, 4))
    heights = []
    for case, run_dir in runs.items():
        if not completed(run_dir) or summary(run_dir).get("t_at_y6") is None:
            continue
        h = history(run_dir)
        fields, t_snap = snapshot_near(run_dir, summary(run_dir)["t_at_y6"])
        solid = fields["position"][fields["phase"] == 0, :2]  # phase: body index, -1 for fluid
        (x0, y0), (x1, y1) = centre_at(h, t_snap), centre_at(h, t_star)
        hull = convex_hull(solid) + np.array([x1 - x0, y1 - y0])
        heights.append(y1)
        ax.plot(hull[:, 0], hull[:, 1], lw=1, label=case)
    lo, hi = min(heights) - 0.6, max(heights) + 0.6
    ax.set(aspect="equal", xlim=(4.0 - 0.5 * (hi - lo), 4.0 + 0.5 * (hi - lo)), ylim=(lo, hi), xlabel="x", ylabel="y",
           title=f"disks when C100 is at y = 6 (t = {t_star:.2f})")
    ax.legend(fontsize=6, loc="upper right")
    fig.tight_layout()
    fig.savefig(out / "figure3.png", dpi=100)
    plt.close(fig)


def figure4(out, runs):
    run_dir = runs.get("C100", "")
    if not completed(run_dir):
        return
    import matplotlib.tri as mtri
    s = summary(run_dir)
    h = history(run_dir)
    fields, t_snap = snapshot_near(run_dir, s["t_at_y6"])
    xy, u, p = fields["position"][:, :2], fields["velocity"][:, :2], fields["pressure"]
    cx, cy = centre_at(h, t_snap)
    near = (np.abs(xy[:, 0] - cx) < 1.6) & (np.abs(xy[:, 1] - cy) < 2.0)
    xs, ys, us, ps = xy[near, 0], xy[near, 1], u[near], p[near]
    tri = mtri.Triangulation(xs, ys)
    speed = np.hypot(us[:, 0], us[:, 1])
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.5), gridspec_kw={"width_ratios": [1.4, 1, 1]})
    axes[0].plot(h["y0"], h["v0"], lw=1)
    axes[0].set(xlabel="y", ylabel="$u_y$", title="C100: $u_y$ against y", xlim=(16, 0))
    axes[0].grid(alpha=0.3)
    c1 = axes[1].tricontourf(tri, speed, levels=20, cmap="viridis")
    step = max(1, len(xs) // 700)
    axes[1].quiver(xs[::step], ys[::step], us[::step, 0], us[::step, 1], color="w", scale=6, width=0.003)
    fig.colorbar(c1, ax=axes[1], shrink=0.8, label="|u|")
    gx, gy = np.meshgrid(np.linspace(cx - 1.5, cx + 1.5, 80), np.linspace(cy - 1.9, cy + 1.9, 100))
    interp = lambda f: mtri.LinearTriInterpolator(tri, f)(gx, gy)
    c2 = axes[2].tricontourf(tri, ps - ps.mean(), levels=20, cmap="coolwarm")
    axes[2].streamplot(gx, gy, np.ma.filled(interp(us[:, 0]), 0), np.ma.filled(interp(us[:, 1]), 0),
                       color="k", linewidth=0.5, density=1.2)
    fig.colorbar(c2, ax=axes[2], shrink=0.8, label="p (mean removed)")
    for ax, title in ((axes[1], "velocity"), (axes[2], "pressure, streamlines")):
        ax.add_patch(plt.Circle((cx, cy), 0.5, fill=False, color="k", lw=1))
        ax.set(aspect="equal", xlim=(cx - 1.5, cx + 1.5), ylim=(cy - 1.9, cy + 1.9),
               title=f"{title} at t = {t_snap:.2f}, y = {cy:.3f}")
    fig.tight_layout()
    fig.savefig(out / "figure4.png", dpi=100)
    plt.close(fig)


# ---- convergence

def richardson(res, values):
    """Observed order and extrapolated value from the three finest of (resolution, value) pairs."""
    (r1, f1), (r2, f2), (r3, f3) = sorted(zip(res, values))[-3:][::-1]  # r1 finest
    e21, e32 = f1 - f2, f2 - f3
    if e21 == 0 or e32 == 0 or e21 * e32 < 0:
        return None, f1, abs(f1 - f2)
    ratio21, ratio32 = r1 / r2, r2 / r3
    p = abs(math.log(abs(e32 / e21))) / math.log(ratio21)
    for _ in range(50):  # fixed point for unequal refinement ratios (Celik et al. 2008)
        q = math.log((ratio21 ** p - 1) / (ratio32 ** p - 1))
        p = abs(math.log(abs(e32 / e21)) + q) / math.log(ratio21)
    extrapolated = f1 + e21 / (ratio21 ** p - 1)
    return p, extrapolated, 1.25 * abs(extrapolated - f1)  # error bar: GCI with safety factor 1.25


def convergence(case, resolutions, force):
    out = ROOT / "results" / "convergence" / case
    jobs = [(case, out / f"r{r}", [f"numerics.resolution={r}"]) for r in resolutions]
    wall = run_all(jobs, force, 1)
    done = [(r, summary(d)) for r, (_, d, _) in zip(resolutions, jobs) if completed(d)]
    lines = ["| d/dx | particles | steps | t at y = 6 | u_y at y = 6 | wall s |", "|---|---|---|---|---|---|"]
    for r, s in done:
        lines.append(f"| {r} | {s['particles']} | {s['steps']} | {s['t_at_y6']:.4f} | {s['uy_at_y6']:.4f} | {s['wall_seconds']:.0f} |")
    if len(done) >= 3:
        for key, label in (("t_at_y6", "t"), ("uy_at_y6", "u_y")):
            p, f, err = richardson([r for r, _ in done], [s[key] for _, s in done])
            order = "not monotone" if p is None else f"{p:.2f}"
            lines.append(f"\n{label} at y = 6: observed order {order}, extrapolated {f:.4f} ± {err:.4f}")
    lines.append(f"\nwall time of this batch: {wall:.0f} s")
    (out / "convergence.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.5))
    rs = [r for r, _ in done]
    a.plot(rs, [s["t_at_y6"] for _, s in done], "o-")
    b.plot(rs, [s["uy_at_y6"] for _, s in done], "o-")
    pt, puy = paper_table()[case]
    a.axhline(pt, ls="--", c="k", lw=0.8, label="paper")
    b.axhline(puy, ls="--", c="k", lw=0.8, label="paper")
    a.set(xlabel="d/dx", ylabel="t at y = 6")
    b.set(xlabel="d/dx", ylabel="$u_y$ at y = 6")
    a.legend()
    fig.suptitle(case)
    fig.tight_layout()
    fig.savefig(out / "convergence.png", dpi=100)
    plt.close(fig)


def sensitivity(force):
    out = ROOT / "results" / "sensitivity"
    jobs = [("C100", out / name, o) for name, (_, o) in SENSITIVITY.items()]
    wall = run_all(jobs, force, 1)
    ref = summary(out / "reference") if completed(out / "reference") else None
    lines = ["| variant | t at y = 6 | Δt | u_y at y = 6 | Δu_y |", "|---|---|---|---|---|"]
    for name, (meaning, _) in SENSITIVITY.items():
        d = out / name
        if not completed(d):
            failure = summary(d).get("failure", "") if status(d) == "failed" else "not run"
            lines.append(f"| {meaning} | {failure} | | | |")
            continue
        s = summary(d)
        dt = "" if ref is None else f"{s['t_at_y6'] - ref['t_at_y6']:+.4f}"
        du = "" if ref is None else f"{s['uy_at_y6'] - ref['uy_at_y6']:+.4f}"
        lines.append(f"| {meaning} | {s['t_at_y6']:.4f} | {dt} | {s['uy_at_y6']:.4f} | {du} |")
    lines.append(f"\nwall time of this batch: {wall:.0f} s")
    (out / "sensitivity.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


def paper(cases, variants, force):
    out = ROOT / "results" / "paper"
    runs = {c: out / c for c in cases}
    jobs = [(c, d, []) for c, d in runs.items()]
    jobs += [(TABLE2_VARIANTS[v][0], variant_dir(out, v), TABLE2_VARIANTS[v][1]) for v in variants]
    wall = run_all(jobs, force, 1)
    all_runs = {c: out / c for c in CASES}
    write_table2(out, all_runs, list(TABLE2_VARIANTS))
    figure2(out, all_runs)
    figure3(out, all_runs)
    figure4(out, all_runs)
    print(f"wall time of this batch: {wall:.0f} s; results in {out}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("what", choices=["paper", "convergence", "sensitivity"])
    parser.add_argument("--cases", default=",".join(CASES))
    parser.add_argument("--variants", default=",".join(TABLE2_VARIANTS),
                        help="paper: the rows below Table 2 to run ('' for none)")
    parser.add_argument("--case", default="C100", choices=CASES, help="convergence: the case to refine")
    parser.add_argument("--resolutions", default="9,12,18,24")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--force", action="store_true")
    args = parser.parse_args()
    if args.what == "paper":
        paper([c for c in args.cases.split(",") if c], [v for v in args.variants.split(",") if v], args.force)
    elif args.what == "convergence":
        convergence(args.case, [int(r) for r in args.resolutions.split(",")], args.force)
    else:
        sensitivity(args.force)
    sys.exit(0)
