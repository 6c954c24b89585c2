#!/usr/bin/python3
"""Drafting, kissing and tumbling of two settling disks: the trajectories and velocities of isph runs beside
the published ones (Uhlmann 2005; Koblitz et al. 2017), and the times of the two events.

usage: plot_dkt.py RUN_DIR [RUN_DIR ...] --out FIGURE.png [--labels A B ...] [--json EVENTS.json]
                   [--references DIR | --no-references] [--diameter D]
       plot_dkt.py selftest      (the event measures on a synthetic head-on collision; exit 1 on a failure)

Reads RUN_DIR/bodies.csv of each run: two free bodies, body 0 the trailing disk (released at height 20),
body 1 the leading one (at 18), lengths in d, times in sqrt(d/g), velocities in sqrt(g d). Draws x, y, u
and v of both disks against t (one colour per run; solid: body 0, dashed: body 1) over the digitised
reference curves and the published event times of DIR (default cases/validation/dkt_reference:
uhlmann2005.csv, koblitz2017.csv, events.csv), and prints the event times of every run and of the
digitised curves; --json writes them too.

Events, from the centres (x0, y0) and (x1, y1) sampled at the times of bodies.csv:
  kissing time      the time of the first local minimum of the centre distance r = |X0 - X1| at which
                    r < 1.25 d (the sample itself, no interpolation); r there is the kissing distance.
                    None if r never has such a minimum. (A contact force holds the disks a range of about
                    2 dx apart, 0.17 d at d/dx = 12, so "touching" cannot mean r close to d.)
  overtaking time   the first time the trailing disk's centre is lower than the leading one's, y0 < y1
                    (linear between samples); None if it never is.
  closest approach  the smallest r over the whole series and its time (a check of the contact model).
  kiss restitution  how elastic the kiss was, from the vertical velocities (the kiss is head-on): the largest
                    speed at which the disks part, v0 - v1, over the unit of time after the kissing time, over
                    the largest at which they close, v1 - v0, over the unit of time before it (0 when they do
                    not part again); None without velocities.
dkt_events() computes them from arrays; run_events() from a run folder.
"""
import argparse
import csv
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from body_references import crossing_time  # noqa: E402  (tools/, beside this script)
from plot_bodies import read_bodies  # noqa: E402

REFERENCE_DIR = pathlib.Path(__file__).resolve().parent.parent / "cases" / "validation" / "dkt_reference"
REFERENCES = {  # file stem: (label, how its curves are drawn, colour of its event lines)
    "uhlmann2005": ("Uhlmann 2005", "markers", "black"),
    "koblitz2017": ("Koblitz et al. 2017", "lines", "0.45"),
}
KISS_FACTOR = 1.25


def dkt_events(t, x0, y0, x1, y1, diameter=1.0, v0=None, v1=None):
    """The kissing time and distance, the overtaking time, the closest approach and, given the vertical
    velocities v0 and v1, the kiss's restitution (module docstring) of the centres (x0, y0), trailing, and
    (x1, y1), leading, sampled at the times t. Distances in units of diameter."""
    t, x0, y0, x1, y1 = (np.asarray(a, dtype=float) for a in (t, x0, y0, x1, y1))
    r = np.hypot(x0 - x1, y0 - y1) / diameter
    events = {"kissing_time": None, "kissing_distance": None, "overtake_time": None,
              "closest_distance": None, "closest_time": None, "kiss_restitution": None}
    if len(t) == 0:
        return events
    minima = np.nonzero((r[1:-1] <= r[:-2]) & (r[1:-1] <= r[2:]) & (r[1:-1] < KISS_FACTOR))[0] + 1
    if len(minima):
        events["kissing_time"], events["kissing_distance"] = float(t[minima[0]]), float(r[minima[0]])
        if v0 is not None:
            events["kiss_restitution"] = kiss_restitution(t, np.asarray(v0) - np.asarray(v1), events["kissing_time"])
    events["overtake_time"] = float(t[0]) if y0[0] < y1[0] else crossing_time(t, y0 - y1, 0.0)
    k = int(np.argmin(r))
    events["closest_distance"], events["closest_time"] = float(r[k]), float(t[k])
    return events


def kiss_restitution(t, parting, t_kiss, window=1.0):
    """Parting over closing speed about the kiss at t_kiss, from parting = v0 - v1 (module docstring)."""
    before, after = (t >= t_kiss - window) & (t <= t_kiss), (t >= t_kiss) & (t <= t_kiss + window)
    if not before.any() or not after.any() or parting[before].min() >= 0.0:
        return None
    return float(max(parting[after].max(), 0.0) / -parting[before].min())


def bodies_events(b, diameter=1.0):
    """dkt_events of the two bodies {0: trailing, 1: leading} read from a run's bodies.csv."""
    return dkt_events(b[0]["t"], b[0]["x"], b[0]["y"], b[1]["x"], b[1]["y"], diameter, b[0]["v"], b[1]["v"])


def run_events(run_dir, diameter=1.0):
    """dkt_events of the two bodies of an isph run folder."""
    return bodies_events(two_bodies(read_bodies(run_dir), run_dir), diameter)


def two_bodies(bodies, run_dir):
    if sorted(bodies) != [0, 1]:
        raise SystemExit(f"plot_dkt.py: {run_dir}/bodies.csv holds bodies {sorted(bodies)}, not the two of a DKT run")
    return bodies


def read_commented_csv(path):
    """The rows of a CSV whose first lines are '#' comments, as dicts."""
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def read_reference_curves(path):
    """{(quantity, body): (t, value)} of a digitised reference file (figure,quantity,body,t,value), each
    curve in the digitiser's order."""
    curves = {}
    for row in read_commented_csv(path):
        t, v = curves.setdefault((row["quantity"], int(row["body"])), ([], []))
        t.append(float(row["t"]))
        v.append(float(row["value"]))
    return {k: (np.array(t), np.array(v)) for k, (t, v) in curves.items()}


def reference_events(curves, diameter=1.0):
    """dkt_events of digitised curves: x, y and v of both bodies, each sampled at its own times, interpolated
    linearly onto the union of those times where all six are defined."""
    parts = [curves.get((q, b)) for q in ("x", "y", "v") for b in (0, 1)]
    if any(p is None for p in parts):
        return None
    ordered = [(t[np.argsort(t, kind="stable")], v[np.argsort(t, kind="stable")]) for t, v in parts]
    lo, hi = max(t[0] for t, _ in ordered), min(t[-1] for t, _ in ordered)
    grid = np.unique(np.concatenate([t for t, _ in ordered]))
    grid = grid[(grid >= lo) & (grid <= hi)]
    x0, x1, y0, y1, v0, v1 = (np.interp(grid, t, v) for t, v in ordered)
    return dkt_events(grid, x0, y0, x1, y1, diameter, v0, v1)


def load_references(ref_dir):
    """{stem: curves} of the reference files present in ref_dir, and the published events {stem: row}."""
    curves = {s: read_reference_curves(ref_dir / f"{s}.csv") for s in REFERENCES if (ref_dir / f"{s}.csv").exists()}
    events_path = ref_dir / "events.csv"
    events = {r["source"]: r for r in read_commented_csv(events_path)} if events_path.exists() else {}
    return curves, events


def draw(out, runs, labels, curves, published):
    fig, axes = plt.subplots(2, 2, figsize=(9, 6), sharex=True)
    panels = dict(zip(("x", "y", "u", "v"), axes.ravel()))
    for stem, c in curves.items():
        label, how, colour = REFERENCES[stem]
        for (q, b), (t, v) in c.items():
            if q not in panels:
                continue
            if how == "markers":
                panels[q].plot(t, v, "o" if b == 0 else "^", ms=2.5, mfc="none", mew=0.6, color=colour, zorder=3)
            else:
                panels[q].plot(t, v, "-" if b == 0 else "--", lw=0.8, color=colour, zorder=3)
    for stem, row in published.items():
        colour = REFERENCES.get(stem, (stem, "lines", "0.6"))[2]
        for key, style in (("kissing_time", ":"), ("overtake_time", "-.")):
            if row.get(key):
                for ax in panels.values():
                    ax.axvline(float(row[key]), ls=style, lw=0.8, color=colour, zorder=1)
    for i, bodies in enumerate(runs):
        for b, style in ((0, "-"), (1, "--")):
            for q, ax in panels.items():
                ax.plot(bodies[b]["t"], bodies[b][q], style, lw=1.2, color=f"C{i}", zorder=4)
    units = {"x": "x / d", "y": "y / d", "u": "u / sqrt(g d)", "v": "v / sqrt(g d)"}
    for q, ax in panels.items():
        ax.set(ylabel=units[q])
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set(xlabel="t / sqrt(d/g)")
    handles = [Line2D([], [], color=f"C{i}", lw=1.2, label=lab) for i, lab in enumerate(labels)]
    handles += [Line2D([], [], color="k", ls="-", label="body 0 (trailing)"),
                Line2D([], [], color="k", ls="--", label="body 1 (leading)")]
    for stem in curves:
        label, how, colour = REFERENCES[stem]
        handles.append(Line2D([], [], color=colour, marker="o" if how == "markers" else None, mfc="none", ms=3,
                              ls="none" if how == "markers" else "-", lw=0.8, label=label))
    for stem in published:
        label, _, colour = REFERENCES.get(stem, (stem, "lines", "0.6"))
        handles += [Line2D([], [], color=colour, ls=":", lw=0.8, label=f"{label}: kissing"),
                    Line2D([], [], color=colour, ls="-.", lw=0.8, label=f"{label}: overtaking")]
    fig.legend(handles=handles, loc="lower center", ncol=5, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0.09, 1, 1))
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=100)
    plt.close(fig)


def describe(e):
    num = lambda v, f="{:.3f}": "none" if v is None else f.format(v)
    return (f"kissing t = {num(e['kissing_time'])} (r = {num(e['kissing_distance'])} d), "
            f"overtaking t = {num(e['overtake_time'])}, closest r = {num(e['closest_distance'])} d "
            f"at t = {num(e['closest_time'])}, kiss restitution {num(e['kiss_restitution'], '{:.2f}')}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dirs", nargs="+", metavar="RUN_DIR")
    parser.add_argument("--out", required=True)
    parser.add_argument("--labels", nargs="+")
    parser.add_argument("--json")
    parser.add_argument("--references", default=str(REFERENCE_DIR))
    parser.add_argument("--no-references", action="store_true")
    parser.add_argument("--diameter", type=float, default=1.0, help="disk diameter in the run's length unit")
    args = parser.parse_args()
    labels = args.labels or [pathlib.Path(r).name for r in args.run_dirs]
    if len(labels) != len(args.run_dirs):
        raise SystemExit(f"plot_dkt.py: {len(labels)} labels for {len(args.run_dirs)} runs")
    curves, published = ({}, {}) if args.no_references else load_references(pathlib.Path(args.references))

    runs = [two_bodies(read_bodies(r), r) for r in args.run_dirs]
    report = {"definition": f"kissing: first local minimum of the centre distance below {KISS_FACTOR} d; "
                            "overtaking: first time y0 < y1", "runs": [], "references": {}}
    for label, run_dir, b in zip(labels, args.run_dirs, runs):
        e = bodies_events(b, args.diameter)
        report["runs"].append({"label": label, "run_dir": str(run_dir), **e})
        print(f"{label}: {describe(e)}")
    for stem in sorted(set(curves) | set(published)):
        entry = {}
        if stem in published:
            entry["published"] = {k: float(published[stem][k]) for k in ("kissing_time", "overtake_time")}
            print(f"{REFERENCES.get(stem, (stem,))[0]}, published: kissing t = {entry['published']['kissing_time']}, "
                  f"overtaking t = {entry['published']['overtake_time']}")
        if stem in curves and (e := reference_events(curves[stem])):
            entry["digitised"] = e
            print(f"{REFERENCES[stem][0]}, from the digitised curves: {describe(e)}")
        report["references"][stem] = entry

    draw(pathlib.Path(args.out), runs, labels, curves, published)
    print(f"plot_dkt.py: {args.out}")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(report, indent=2) + "\n")
        print(f"plot_dkt.py: {args.json}")


def synthetic_collision(restitution, dt=0.01):
    """Two disks falling in line (trailing at -1.2, leading at -0.9 from heights 20 and 18) that kiss at t = 3,
    1.1 d apart, part with the given restitution (momentum kept, equal masses), and from t = 6 on drift
    sideways while the trailing one falls at -1.5 and the leading one at -0.5. Returns t, x0, y0, x1, y1,
    v0, v1 and the exact overtaking time."""
    t = np.arange(0.0, 12.0 + dt / 2, dt)
    closing, overtaking_rate = 0.3, 1.0  # v1 - v0 before the kiss; v1 - v0 from t = 6 on
    after = (-2.1 + restitution * closing) / 2, (-2.1 - restitution * closing) / 2
    v0 = np.where(t < 3.0, -1.2, np.where(t < 6.0, after[0], -1.5))
    v1 = np.where(t < 3.0, -0.9, np.where(t < 6.0, after[1], -0.5))
    drift = np.maximum(t - 6.0, 0.0) * 0.2
    y0 = 20.0 + np.concatenate(([0.0], np.cumsum(v0[:-1] * dt)))  # exact for a velocity constant over each step
    y1 = 18.0 + np.concatenate(([0.0], np.cumsum(v1[:-1] * dt)))
    gap_at_6 = 1.1 + restitution * closing * 3.0
    return t, 4.0 + drift, y0, 4.0 - drift, y1, v0, v1, 6.0 + gap_at_6 / overtaking_rate


def selftest():
    failures = 0
    for e in (0.0, 0.3, 0.8):
        t, x0, y0, x1, y1, v0, v1, overtake = synthetic_collision(e)
        got = dkt_events(t, x0, y0, x1, y1, 1.0, v0, v1)
        checks = [(abs(got["kissing_time"] - 3.0) < 0.011, f"kissing t = {got['kissing_time']} (3)"),
                  (abs(got["kissing_distance"] - 1.1) < 0.004, f"kissing r = {got['kissing_distance']} (1.1)"),
                  (abs(got["kiss_restitution"] - e) < 1e-9, f"restitution {got['kiss_restitution']} ({e})"),
                  (abs(got["overtake_time"] - overtake) < 1e-6, f"overtaking t = {got['overtake_time']} ({overtake})")]
        for ok, what in checks:
            print(f"{'ok  ' if ok else 'FAIL'} e = {e}: {what}")
            failures += not ok
    no_v = dkt_events(*synthetic_collision(0.5)[:5])
    print(f"{'ok  ' if no_v['kiss_restitution'] is None else 'FAIL'} no velocities: no restitution")
    failures += no_v["kiss_restitution"] is not None
    return 1 if failures else 0


if __name__ == "__main__":
    if sys.argv[1:] == ["selftest"]:
        sys.exit(selftest())
    main()
