#!/usr/bin/python3
"""Verification of isph on flows with known answers: start-up Couette and Poiseuille flow (exact series),
decaying Taylor-Green vortices (exact decay rate), the lid-driven cavity at Re = 100 (Ghia et al. 1982), and
bodies: a turning disk, Jeffery orbits, a periodic array of cylinders, an in-line oscillating cylinder; and in
3D: Couette start-up in a slab, start-up in a square duct (exact double series), the Beltrami (ABC) flow
(exact decay rate), the lid-driven cubic cavity at Re = 100 (published extrema).

usage:
  verify.py run [--cases couette,poiseuille,taylor_green,lid_cavity] [--isph build/isph] [--jobs N] [--reuse]
      each case at the resolution of its case file -> results/verification/summary.csv (case, quantity, isph,
      reference, error, tolerance, pass), diagnostics.csv, run.json, <case>.png; copies the plots to
      docs/verification/ and rewrites docs/verification.md. Exit status 1 if a check or a run failed.
  verify.py convergence [--cases ...] [--isph ...] [--jobs N] [--force]
      each case at 3-4 resolutions -> results/verification/convergence.csv (case, quantity, resolution,
      error, order), convergence.png, and the convergence section of docs/verification.md
  verify.py check CASE RUN_DIR
      the checks of CASE on any run of it (for instance one made with --set numerics.laplacian_eta2=0), printed;
      nothing is written
  verify.py docs        rewrite docs/verification.md from the CSV files present
  verify.py selftest    check this script on synthetic output (VTU/PVD/CSV written here); needs no solver

Runs go to results/verification/<case>/r<resolution>/ (log beside it, r<resolution>.log), side by side
(--jobs, default 2) with the cores shared among them. `run` always runs afresh unless --reuse;
`convergence` keeps a completed run newer than the binary and the case file unless --force.
Cases: cases/verification/*.toml; the references: cases/verification/ghia1982_re100.csv and
cubic_cavity_re100.csv.
"""
import argparse
import base64
import concurrent.futures
import csv
import dataclasses
import datetime
import json
import math
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
import xml.etree.ElementTree as ET

import body_references as bodies  # noqa: E402  (tools/, beside this script)
import morison  # noqa: E402  (tools/, beside this script)
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
CASE_DIR = ROOT / "cases" / "verification"
GHIA_CSV = CASE_DIR / "ghia1982_re100.csv"
FLUID_PHASE = -1  # the phase of a fluid particle (src/isph/particles/particle_set.hpp)

CHANNEL_TIMES = (0.05, 0.2, 1.0)  # Couette and Poiseuille: check times, in the case's time unit
CHANNEL_TOLERANCE = 0.01          # largest |u - u_exact| over the particles, relative to the velocity scale
TG_FIT_END = 2.0                  # Taylor-Green: ln KE is fitted over t = 0..TG_FIT_END
TG_TOLERANCE = 0.02               # relative error of the fitted decay rate (Taylor-Green and Beltrami)
DUCT_TIMES = (0.02, 0.1, 0.5)     # duct_poiseuille: check times (steady to 5e-5 at 0.5)
BELTRAMI_FIT_END = 1.0            # Beltrami: ln KE is fitted over t = 0..BELTRAMI_FIT_END
CUBE_CSV = CASE_DIR / "cubic_cavity_re100.csv"
CUBE_TOLERANCE = 0.03             # the cubic cavity's extrema against the reference, in units of the lid speed
GHIA_TOLERANCE = 0.02             # largest |deviation| from Ghia's table, in units of the lid speed
STEADY_SPAN = 5.0                 # the steadiness check compares the last snapshot with this much earlier
STEADY_TOLERANCE = 0.01           # largest change of the centre-line profiles over STEADY_SPAN: half of 0.02
SHEPARD_SUPPORT = 2.0             # support radius of the interpolation weight, in dx
DEFAULT_SHIFTING = 0.06           # numerics.shifting when a case leaves it out (docs/case-file.md)


# ---- exact solutions (time in the case's unit, nu = 1/Re)

def series_terms(t, Re, H):
    """Terms of a diffusion series sum_n exp(-n^2 pi^2 t/(Re H^2)) above 1e-17; many at t = 0."""
    if t <= 0.0:
        return 20000
    return max(50, int(math.sqrt(40.0 * Re * H * H / (math.pi ** 2 * t))) + 1)


def couette_u(y, t, U, H, Re):
    """Start-up of plane Couette flow: wall y = 0 still, wall y = H sliding at U from t = 0, fluid at rest:
        u(y, t) = U y/H + sum_{n>=1} 2U/(n pi) (-1)^n sin(n pi y/H) exp(-n^2 pi^2 t/(Re H^2))
    """
    y = np.asarray(y, dtype=float)
    n = np.arange(1, series_terms(t, Re, H) + 1)
    modes = (2.0 * U / (n * math.pi) * (-1.0) ** n * np.exp(-(n * math.pi) ** 2 * t / (Re * H * H))
             * np.sin(np.multiply.outer(y, n) * math.pi / H))
    return U * y / H + modes.sum(axis=-1)


def poiseuille_u(y, t, F, H, Re):
    """Start-up of plane Poiseuille flow: still walls y = 0, H, uniform force F per unit volume (rho = 1)
    from t = 0, fluid at rest (Morris, Fox & Zhu 1997):
        u(y, t) = (F Re/2) y (H - y)
                  - sum_{n>=0} 4 F Re H^2/(pi^3 (2n+1)^3) sin((2n+1) pi y/H) exp(-(2n+1)^2 pi^2 t/(Re H^2))
    """
    y = np.asarray(y, dtype=float)
    k = 2 * np.arange(series_terms(t, Re, H)) + 1
    modes = (4.0 * F * Re * H * H / (math.pi ** 3 * k ** 3) * np.exp(-(k * math.pi) ** 2 * t / (Re * H * H))
             * np.sin(np.multiply.outer(y, k) * math.pi / H))
    return 0.5 * F * Re * y * (H - y) - modes.sum(axis=-1)


def poiseuille_centreline(F, H, Re):
    """Steady centreline speed of plane Poiseuille flow: u_c = F Re H^2/8."""
    return F * Re * H * H / 8.0


def duct_modes(Re, t, terms=59):
    """The odd mode numbers n, m of the square duct's series and the exponents pi^2 (n^2 + m^2) t / Re."""
    k = 2 * np.arange(terms) + 1
    n, m = np.meshgrid(k, k, indexing="ij")
    return n.ravel(), m.ravel(), math.pi ** 2 * (n.ravel() ** 2 + m.ravel() ** 2) * t / Re


def duct_u(p, t, F, H, Re):
    """Start-up of the flow in a square duct of side H (walls y = 0, H and z = 0, H) driven by the force F
    per unit volume (rho = 1) from rest: the double Fourier series, odd n and m,
        u(y, z, t) = sum 16 F Re H^2 / (pi^4 n m (n^2 + m^2)) sin(n pi y/H) sin(m pi z/H)
                     (1 - exp(-pi^2 (n^2 + m^2) t / (Re H^2)))
    of the positions p (n, 3)."""
    n, m, decay = duct_modes(Re * H * H, t)
    amplitude = 16.0 * F * Re * H * H / (math.pi ** 4 * n * m * (n ** 2 + m ** 2)) * (1.0 - np.exp(-decay))
    y, z = np.asarray(p)[:, 1] / H, np.asarray(p)[:, 2] / H
    return (np.sin(np.multiply.outer(y, n) * math.pi) * np.sin(np.multiply.outer(z, m) * math.pi)) @ amplitude


def duct_centreline(F, H, Re):
    """The steady speed on the duct's axis, 0.0736714 F Re H^2 for the square."""
    return float(duct_u(np.array([[0.0, H / 2, H / 2]]), math.inf, F, H, Re)[0])


def beltrami_velocity(p, t, Re):
    """The Arnold-Beltrami-Childress flow A = B = C = 1, k = 2 pi in the periodic unit cube:
        u = (sin kz + cos ky, sin kx + cos kz, sin ky + cos kx) exp(-k^2 t/Re)"""
    k, decay = 2.0 * math.pi, math.exp(-4.0 * math.pi ** 2 * t / Re)
    x, y, z = np.asarray(p)[:, 0], np.asarray(p)[:, 1], np.asarray(p)[:, 2]
    return np.column_stack([np.sin(k * z) + np.cos(k * y), np.sin(k * x) + np.cos(k * z),
                            np.sin(k * y) + np.cos(k * x)]) * decay


def beltrami_ke_rate(Re):
    """d ln(KE)/dt of the Beltrami flow: KE ~ exp(-2 k^2 t/Re), k = 2 pi."""
    return -8.0 * math.pi ** 2 / Re


def decaying_ke(t, rate, initial):
    """A kinetic energy 0.5 * integral of |u|^2 that decays as exp(rate t) from `initial`."""
    return initial * np.exp(rate * np.asarray(t, dtype=float))


def beltrami_ke(t, Re, volume):
    return decaying_ke(t, beltrami_ke_rate(Re), 1.5 * volume)  # the mean of |u|^2 is 3 at t = 0


def read_cube_reference(path=CUBE_CSV):
    """The cubic cavity's published extrema at Re = 100: [(source, u_min, y at u_min, v_min, x at v_min)]."""
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return [(r["reference"], *(float(r[c]) for c in ("u_min", "y_at_u_min", "v_min", "x_at_v_min"))) for r in rows]


def taylor_green_velocity(x, y, t, Re):
    """Taylor-Green vortices in the periodic unit box, peak speed 1 at t = 0:
        u = -cos(2 pi x) sin(2 pi y) exp(-8 pi^2 t/Re),  v = sin(2 pi x) cos(2 pi y) exp(-8 pi^2 t/Re)
    """
    decay = math.exp(-8.0 * math.pi ** 2 * t / Re)
    return (-np.cos(2 * np.pi * x) * np.sin(2 * np.pi * y) * decay,
            np.sin(2 * np.pi * x) * np.cos(2 * np.pi * y) * decay)


def taylor_green_ke_rate(Re):
    """d ln(KE)/dt of the Taylor-Green vortices: KE ~ exp(-16 pi^2 t/Re)."""
    return -16.0 * math.pi ** 2 / Re


def taylor_green_ke(t, Re, area):
    return decaying_ke(t, taylor_green_ke_rate(Re), 0.25 * area)  # the mean of |u|^2 is 1/2 at t = 0


def read_ghia(path=GHIA_CSV):
    """Ghia et al. (1982), Re = 100: {"u": (y, u) on x = 0.5, "v": (x, v) on y = 0.5}, coordinates ascending."""
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    table = {}
    for profile in ("u", "v"):
        pts = sorted((float(r["coordinate"]), float(r["velocity"])) for r in rows if r["profile"] == profile)
        table[profile] = tuple(np.array(c) for c in zip(*pts))
    return table


# ---- reading and writing the solver's output

def vtu_block(values):
    """VTK's inline binary block: base64 of (UInt32 byte count, then the raw little-endian bytes)."""
    raw = np.ascontiguousarray(values).astype(values.dtype.newbyteorder("<"), copy=False).tobytes()
    return base64.b64encode(np.uint32(len(raw)).tobytes() + raw).decode("ascii")


def read_vtu(path):
    """Every binary DataArray of a .vtu by name ("position" is the Points array), as numpy arrays."""
    dtypes = {"Float64": "<f8", "Float32": "<f4", "Int32": "<i4", "Int64": "<i8", "UInt8": "u1"}
    fields = {}
    for da in ET.parse(path).getroot().iter("DataArray"):
        if da.get("format") != "binary":
            continue
        raw = base64.b64decode(da.text.strip())
        count = int(np.frombuffer(raw[:4], dtype="<u4")[0])
        data = np.frombuffer(raw[4:4 + count], dtype=dtypes[da.get("type")])
        comps = int(da.get("NumberOfComponents", "1"))
        fields[da.get("Name")] = data.reshape(-1, comps) if comps > 1 else data
    return fields


def write_vtu(path, t, fields):
    """A .vtu in the solver's layout (src/isph/output/vtk_snapshots.cpp), for the self-test: fields holds
    "position" (n, 2 or 3) and point arrays (n,) or (n, 2 or 3); Float64, or Int32 for integer arrays."""
    def array(name, values):
        values = np.asarray(values)
        if values.ndim == 2 and values.shape[1] == 2:  # 2D vectors are written as x, y, 0
            values = np.column_stack([values, np.zeros(len(values))])
        kind = "Int32" if values.dtype.kind in "iu" else "Float64"
        values = values.astype("<i4" if kind == "Int32" else "<f8")
        comps = 1 if values.ndim == 1 else values.shape[1]
        return (f'        <DataArray type="{kind}" Name="{name}" NumberOfComponents="{comps}" format="binary">'
                f'{vtu_block(values.ravel())}</DataArray>\n')
    n = len(fields["position"])
    point_data = "".join(array(k, v) for k, v in fields.items() if k != "position")
    cells = (array("connectivity", np.arange(n, dtype=np.int32)) + array("offsets", np.arange(1, n + 1, dtype=np.int32))
             + f'        <DataArray type="UInt8" Name="types" NumberOfComponents="1" format="binary">'
             f'{vtu_block(np.ones(n, dtype=np.uint8))}</DataArray>\n')
    pathlib.Path(path).write_text(
        '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" '
        'header_type="UInt32">\n  <UnstructuredGrid>\n    <FieldData>\n      <DataArray type="Float64" '
        f'Name="TimeValue" NumberOfTuples="1" format="ascii">{t:.10g}</DataArray>\n    </FieldData>\n'
        f'    <Piece NumberOfPoints="{n}" NumberOfCells="{n}">\n      <PointData>\n{point_data}      </PointData>\n'
        f'      <Points>\n{array("position", fields["position"])}      </Points>\n      <Cells>\n{cells}'
        '      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n')


def write_pvd(run_dir, entries):
    """particles.pvd listing (t, file relative to run_dir), as the solver writes it."""
    lines = [f'    <DataSet timestep="{t:.10g}" part="0" file="{f}"/>\n' for t, f in entries]
    (pathlib.Path(run_dir) / "particles.pvd").write_text(
        '<?xml version="1.0"?>\n<VTKFile type="Collection" version="1.0" byte_order="LittleEndian">\n'
        '  <Collection>\n' + "".join(lines) + '  </Collection>\n</VTKFile>\n')


def snapshots(run_dir):
    """[(t, path)] of particles.pvd, by time."""
    root = ET.parse(pathlib.Path(run_dir) / "particles.pvd").getroot()
    return sorted((float(d.get("timestep")), pathlib.Path(run_dir) / d.get("file")) for d in root.iter("DataSet"))


def snapshot_at(run_dir, target):
    """The snapshot nearest the nominal time `target` (the solver writes it at the first step reaching it)
    and its actual time; an error when none is within 10 % of target."""
    t, path = min(snapshots(run_dir), key=lambda s: abs(s[0] - target))
    if abs(t - target) > 0.1 * target + 1e-12:
        raise ValueError(f"no snapshot near t = {target:g} in {run_dir} (nearest t = {t:g})")
    return read_vtu(path), t


def fluid(fields, dimension=2):
    """Positions and velocities (n, dimension) of the fluid particles of a snapshot."""
    keep = fields["phase"] == FLUID_PHASE if "phase" in fields else slice(None)
    return fields["position"][keep, :dimension], fields["velocity"][keep, :dimension]


def read_history(run_dir, *columns):
    with open(pathlib.Path(run_dir) / "history.csv") as f:
        rows = list(csv.DictReader(f))
    return {c: np.array([float(r[c]) for r in rows]) for c in columns}


def read_summary(run_dir):
    path = pathlib.Path(run_dir) / "summary.json"
    return json.loads(path.read_text()) if path.exists() else {}


# ---- the case files

def read_case(name):
    with open(CASE_DIR / f"{name}.toml", "rb") as f:
        return tomllib.load(f)


def key(case, dotted, default=None):
    """A key of a parsed case by its dotted path; a missing key is an error unless a default is given."""
    value = case
    for part in dotted.split("."):
        if not isinstance(value, dict) or part not in value:
            if default is None:
                raise KeyError(f"the case has no {dotted}")
            return default
        value = value[part]
    return value


def wall_velocity(case, side):
    """The velocity of a wall side ([boundaries] side = "wall" or {type = "wall", velocity = [u, v]})."""
    spec = key(case, f"boundaries.{side}", "wall")
    return np.array(spec.get("velocity", [0.0, 0.0]) if isinstance(spec, dict) else [0.0, 0.0], dtype=float)


def dimension(case):
    return key(case, "domain.dimension", 2)


def extent(case):
    """The box's lengths along x, y (and z)."""
    return tuple(key(case, f"domain.{e}") for e in ("width", "height", "depth")[:dimension(case)])


def period(case):
    """The period along each axis, 0 along a walled axis."""
    kind = lambda side: (lambda s: s.get("type") if isinstance(s, dict) else s)(key(case, f"boundaries.{side}", "wall"))
    return tuple(length if kind(side) == "periodic" else 0.0
                 for length, side in zip(extent(case), ("left", "bottom", "front")))


# ---- particle analysis

def shepard(points, positions, values, radius):
    """Kernel-weighted (Shepard) average at each point: sum_j W_j f_j / sum_j W_j over the particles j within
    `radius`, with the Wendland C2 weight W = (1 - q)^4 (1 + 4q), q = r/radius; NaN where none is in reach."""
    r = np.linalg.norm(points[:, None, :] - positions[None, :, :], axis=2)
    q = np.minimum(r / radius, 1.0)
    w = (1.0 - q) ** 4 * (1.0 + 4.0 * q)
    total = w.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0, (w @ values) / total, np.nan)


def nearest_neighbour_distances(positions, periods):
    """Distance of each particle to its nearest other particle, with the minimum image along periodic axes.
    Exact: candidates come from the 3^D block of cells around each particle (cells about the mean spacing
    wide), and a particle whose nearest candidate is farther than a cell is measured against all."""
    positions = np.asarray(positions, dtype=float)
    n, dims = positions.shape
    lo = positions.min(axis=0)
    span = np.maximum(positions.max(axis=0) - lo, 1e-12)
    spacing = (np.prod(span) / max(n, 1)) ** (1.0 / dims)
    counts = np.maximum((span / spacing).astype(int), 1)
    for axis, length in enumerate(periods):  # a periodic axis: whole cells over the period, wrapped
        if length > 0:
            counts[axis] = max(int(length / spacing), 1)
    width = np.array([periods[k] / counts[k] if periods[k] > 0 else span[k] / counts[k] for k in range(dims)])
    cell = np.minimum(((positions - lo) / width).astype(int), counts - 1)
    cell = np.where(np.array(periods) > 0, np.floor((positions % np.where(np.array(periods) > 0, periods, 1.0))
                                                    / width).astype(int) % counts, cell)
    flat = np.ravel_multi_index(cell.T, counts)
    order = np.argsort(flat, kind="stable")
    start = np.searchsorted(flat[order], np.arange(np.prod(counts) + 1))
    occupancy = int(np.diff(start).max())
    members = np.full((np.prod(counts), occupancy), -1)
    for k in range(occupancy):  # the k-th particle of each cell
        has = np.diff(start) > k
        members[has, k] = order[start[:-1][has] + k]
    best = np.full(n, np.inf)
    for offset in np.array(np.meshgrid(*[[-1, 0, 1]] * dims, indexing="ij")).reshape(dims, -1).T:
        other = cell + offset
        valid = np.ones(n, dtype=bool)
        for axis in range(dims):
            if periods[axis] > 0:
                other[:, axis] %= counts[axis]
            else:
                valid &= (other[:, axis] >= 0) & (other[:, axis] < counts[axis])
        candidates = members[np.ravel_multi_index(np.clip(other, 0, counts - 1).T, counts)]  # (n, occupancy)
        d = positions[:, None, :] - positions[np.maximum(candidates, 0)]
        for axis, length in enumerate(periods):
            if length > 0:
                d[..., axis] -= length * np.round(d[..., axis] / length)
        r2 = (d ** 2).sum(axis=2)
        r2[(candidates < 0) | (candidates == np.arange(n)[:, None]) | ~valid[:, None]] = np.inf
        best = np.minimum(best, r2.min(axis=1))
    out = np.sqrt(best)
    for i in np.flatnonzero(out > width.min()):  # the nearest may lie beyond the block: against all
        d = positions[i] - positions
        for axis, length in enumerate(periods):
            if length > 0:
                d[:, axis] -= length * np.round(d[:, axis] / length)
        r2 = (d ** 2).sum(axis=1)
        r2[i] = np.inf
        out[i] = np.sqrt(r2.min())
    return out


# ---- the checks: one function per case, each (run_dir, case, resolution, plot_path) -> (rows, diagnostics)

@dataclasses.dataclass
class Row:
    case: str
    quantity: str
    isph: float = None
    reference: float = None
    error: float = None
    tolerance: float = None
    converges: bool = True  # a discretisation error, part of the convergence study

    @property
    def passed(self):
        return self.error is not None and self.tolerance is not None and self.error <= self.tolerance


def check_channel(name, run_dir, exact, H, scale, scale_name, plot_path, dx, dims=2, times=CHANNEL_TIMES):
    """Couette and Poiseuille flows, plane or in 3D: u_x of every fluid particle against exact(p, t) of its
    position p at each of `times`; in 3D the largest |v|, |w| (0 exactly) as a diagnostic. The plot shows the
    particles within dx of the plane z = H/2 in 3D (all in 2D) against the exact profile on it."""
    rows, diagnostics, profiles = [], [], []
    for target in times:
        fields, t = snapshot_at(run_dir, target)
        p, u = fluid(fields, dims)
        ux = u[:, 0]
        reference = exact(p, t)
        worst = int(np.argmax(np.abs(ux - reference)))
        rows.append(Row(name, f"u/{scale_name} at the particle of largest deviation, t = {target:g}",
                        ux[worst] / scale, reference[worst] / scale, abs(ux[worst] - reference[worst]) / scale,
                        CHANNEL_TOLERANCE))
        where = ", ".join(f"{axis} = {p[worst, k]:.4g}" for k, axis in list(enumerate("xyz"))[1:dims])
        diagnostics.append((name, f"snapshot for t = {target:g}: time, where the deviation is largest",
                            f"t = {t:.6g}, {where}"))
        if dims == 3:
            diagnostics.append((name, f"largest |v|, |w| / {scale_name} at t = {target:g} (exact: 0)",
                                f"{np.abs(u[:, 1:]).max() / scale:.3g}"))
        in_plane = np.abs(p[:, 2] - H / 2) < dx if dims == 3 else slice(None)
        profiles.append((t, p[in_plane, 1], ux[in_plane]))
    if plot_path:
        fig, ax = plt.subplots(figsize=(5, 4))
        ys = np.linspace(0.0, H, 201)
        line = np.column_stack([np.zeros_like(ys), ys] + ([np.full_like(ys, H / 2)] if dims == 3 else []))
        for (t, y, ux), colour in zip(profiles, ("C0", "C1", "C2")):
            ax.plot(ux / scale, y, ".", ms=3, color=colour, label=f"isph, t = {t:.3g}")
            ax.plot(exact(line, t) / scale, ys, "-", lw=1, color="k")
        ax.plot([], [], "-", color="k", lw=1, label="exact series")
        section = f"\n(the particles within dx of z = {H / 2:g})" if dims == 3 else ""
        ax.set(xlabel=f"$u_x$ / {scale_name}", ylabel="y", title=f"{name}: particles against the exact solution{section}")
        ax.title.set_fontsize(8)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        save(fig, plot_path)
    return rows, diagnostics


def check_couette(run_dir, case, resolution, plot_path=None, name="couette"):
    H, Re = key(case, "domain.height"), key(case, "fluid.reynolds")
    U = wall_velocity(case, "top")[0]
    return check_channel(name, run_dir, lambda p, t: couette_u(p[:, 1], t, U, H, Re), H, U, "U", plot_path,
                         1.0 / resolution, dimension(case))


def check_couette_3d(run_dir, case, resolution, plot_path=None):
    return check_couette(run_dir, case, resolution, plot_path, "couette_3d")


def check_poiseuille(run_dir, case, resolution, plot_path=None):
    H, Re = key(case, "domain.height"), key(case, "fluid.reynolds")
    F = key(case, "forcing.body_force")[0]
    return check_channel("poiseuille", run_dir, lambda p, t: poiseuille_u(p[:, 1], t, F, H, Re), H,
                         poiseuille_centreline(F, H, Re), "u_c", plot_path, 1.0 / resolution)


def check_duct_poiseuille(run_dir, case, resolution, plot_path=None):
    H, Re = key(case, "domain.height"), key(case, "fluid.reynolds")
    F = key(case, "forcing.body_force")[0]
    return check_channel("duct_poiseuille", run_dir, lambda p, t: duct_u(p, t, F, H, Re), H,
                         duct_centreline(F, H, Re), "u_c", plot_path, 1.0 / resolution, 3, DUCT_TIMES)


def check_decay(name, run_dir, case, resolution, plot_path, rate, ke_exact, velocity_exact, fit_end):
    """A decaying periodic flow: the decay rate of ln KE (least squares over t = 0..fit_end of history.csv)
    against the exact `rate`; the particle disorder and the velocity error of the last snapshot, against
    velocity_exact(p, t), as diagnostics. ke_exact(t) is the exact kinetic energy."""
    Re, dims = key(case, "fluid.reynolds"), dimension(case)
    h = read_history(run_dir, "t", "kinetic_energy")
    fit = h["t"] <= fit_end + 1e-9
    slope, intercept = np.polyfit(h["t"][fit], np.log(h["kinetic_energy"][fit]), 1)
    rows = [Row(name, f"kinetic-energy decay rate d ln(KE)/dt, fit over t = 0..{fit_end:g}",
                slope, rate, abs(slope / rate - 1.0), TG_TOLERANCE)]
    t_last, path = snapshots(run_dir)[-1]
    fields = read_vtu(path)
    p, u = fluid(fields, dims)
    exact = velocity_exact(p, t_last)
    dx = 1.0 / resolution
    nn = nearest_neighbour_distances(p, period(case)) / dx
    density = fields["number_density"]
    velocity_error = np.abs(u - exact).max() / np.linalg.norm(exact, axis=1).max()
    ke_start = h["kinetic_energy"][0] / ke_exact(h["t"][0])
    diagnostics = [(name, quantity, value) for quantity, value in (
        ("shifting coefficient (numerics.shifting)", f"{key(case, 'numerics.shifting', DEFAULT_SHIFTING):g}"),
        (f"nearest-neighbour distance / dx at t = {t_last:.4g}: mean, rms deviation from 1, std, min "
         "(lattice: 1, 0, 0, 1)",
         f"{nn.mean():.4f}, {np.sqrt(np.mean((nn - 1) ** 2)):.4f}, {nn.std():.4f}, {nn.min():.4f}"),
        (f"std / mean of number_density at t = {t_last:.4g}", f"{density.std() / density.mean():.3e}"),
        (f"max |u - u_exact| / max |u_exact| at t = {t_last:.4g}", f"{velocity_error:.4f}"),
        ("kinetic energy at the first step / exact", f"{ke_start:.5f}"))]
    if plot_path:
        fig, ax = plt.subplots(figsize=(5, 4))
        ts = np.linspace(0.0, h["t"].max(), 200)
        ax.semilogy(h["t"], h["kinetic_energy"], ".", ms=2, label="isph (history.csv)")
        ax.semilogy(ts, ke_exact(ts), "k-", lw=1, label=f"exact, rate {rate:.4f}")
        ax.semilogy(ts, np.exp(intercept + slope * ts), "--", color="C3", lw=1, label=f"fit, rate {slope:.4f}")
        ax.set(xlabel="t", ylabel="kinetic energy", title=f"{name}: Re = {Re:g}, L/dx = {resolution}")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3, which="both")
        save(fig, plot_path)
    return rows, diagnostics


def check_taylor_green(run_dir, case, resolution, plot_path=None):
    Re = key(case, "fluid.reynolds")
    return check_decay("taylor_green", run_dir, case, resolution, plot_path, taylor_green_ke_rate(Re),
                       lambda t: taylor_green_ke(t, Re, math.prod(extent(case))),
                       lambda p, t: np.column_stack(taylor_green_velocity(p[:, 0], p[:, 1], t, Re)), TG_FIT_END)


def check_beltrami(run_dir, case, resolution, plot_path=None):
    Re = key(case, "fluid.reynolds")
    return check_decay("beltrami", run_dir, case, resolution, plot_path, beltrami_ke_rate(Re),
                       lambda t: beltrami_ke(t, Re, math.prod(extent(case))),
                       lambda p, t: beltrami_velocity(p, t, Re), BELTRAMI_FIT_END)


COMPONENT = {"u": 0, "v": 1}  # the velocity component of each of Ghia's profiles


def centre_line(profile, s, case):
    """The points at fractions s along the vertical centre line x = W/2 (profile "u", Ghia's Table I) or
    the horizontal one y = H/2 (profile "v", Table II)."""
    W, H = key(case, "domain.width"), key(case, "domain.height")
    return np.column_stack([np.full_like(s, W / 2), s * H] if profile == "u" else [s * W, np.full_like(s, H / 2)])


def centre_lines(fields, case, ghia, radius):
    """Shepard-interpolated u and v at Ghia's points, the wall points (where the value is the boundary
    condition) left out: {profile: (fractions along the line, isph, Ghia)}."""
    xy, u = fluid(fields)
    out = {}
    for profile, (s, values) in ghia.items():
        inner = (s > 0) & (s < 1)
        out[profile] = (s[inner], shepard(centre_line(profile, s[inner], case), xy, u[:, COMPONENT[profile]], radius),
                        values[inner])
    return out


def check_lid_cavity(run_dir, case, resolution, plot_path=None):
    """u on x = 0.5 and v on y = 0.5 of the last snapshot against Ghia et al. (1982), interpolated to Ghia's
    points; steadiness: the largest change of the same values over the last STEADY_SPAN time units, which must
    stay below STEADY_TOLERANCE (half the comparison's tolerance: what is left of the start-up cannot move the
    comparison). Between snapshots one unit apart the interpolated values of the disordered particles change
    by about 0.003 however long the run, so a rate over one unit would measure that noise, not the flow."""
    ghia = read_ghia()
    dx = 1.0 / resolution
    radius = SHEPARD_SUPPORT * dx
    t_last, last_path = snapshots(run_dir)[-1]
    prev, t_prev = snapshot_at(run_dir, t_last - STEADY_SPAN)
    last = read_vtu(last_path)
    lines = centre_lines(last, case, ghia, radius)
    lines_prev = centre_lines(prev, case, ghia, radius)
    rows, diagnostics = [], []
    for profile, along in (("u", "x = 0.5, against y"), ("v", "y = 0.5, against x")):
        s, isph, reference = lines[profile]
        deviation = np.abs(isph - reference)
        worst = int(np.nanargmax(deviation)) if np.isfinite(deviation).any() else 0
        error = float(np.max(deviation)) if np.isfinite(deviation).all() else None  # NaN: a point out of reach
        rows.append(Row("lid_cavity", f"{profile} on {along}: Ghia point of largest deviation",
                        isph[worst], reference[worst], error, GHIA_TOLERANCE))
        diagnostics.append(("lid_cavity", f"{profile}: Ghia point of largest deviation, rms deviation over the "
                            f"{len(s)} inner points", f"{'y' if profile == 'u' else 'x'} = {s[worst]:.4f}, "
                            f"rms {np.sqrt(np.nanmean(deviation ** 2)):.4f}"))
    change = max(np.max(np.abs(lines[p][1] - lines_prev[p][1])) for p in ("u", "v"))
    rows.append(Row("lid_cavity", f"steadiness: largest change of those u and v, "
                    f"t = {t_prev:.3g} to {t_last:.3g}", change, 0.0, change, STEADY_TOLERANCE, converges=False))
    diagnostics.append(("lid_cavity", "snapshot compared with Ghia: time; interpolation radius / dx",
                        f"t = {t_last:.6g}; {SHEPARD_SUPPORT:g}"))
    if plot_path:
        xy, u = fluid(last)
        fig, axes = plt.subplots(1, 2, figsize=(8, 4))
        line = np.linspace(0.0, 1.0, 201)[1:-1]
        for ax, (profile, (s, values)) in zip(axes, ghia.items()):
            along, across = (1, 0) if profile == "u" else (0, 1)  # the coordinate along the line, across it
            side = (key(case, "domain.width"), key(case, "domain.height"))
            strip = np.abs(xy[:, across] - side[across] / 2) < dx
            component = u[:, COMPONENT[profile]]
            ax.plot(xy[strip, along] / side[along], component[strip], ".", ms=2, color="0.6",
                    label="particles within dx of the line")
            ax.plot(line, shepard(centre_line(profile, line, case), xy, component, radius), "-", lw=1,
                    label="isph, Shepard")
            ax.plot(s, values, "o", mfc="none", color="k", ms=4, label="Ghia et al. 1982")
            ax.set(xlabel="y/L" if profile == "u" else "x/L", ylabel=profile,
                   title=f"{profile} on {'x' if profile == 'u' else 'y'} = L/2, t = {t_last:.3g}")
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=7)
        fig.suptitle(f"lid_cavity: Re = {key(case, 'fluid.reynolds'):g}, L/dx = {resolution}", fontsize=9)
        save(fig, plot_path)
    return rows, diagnostics


def cube_lines(fields, radius, s):
    """u on the vertical centre line (x = z = 0.5) and v on the horizontal one (y = z = 0.5) of the unit
    cube's mid-plane, Shepard-interpolated at the fractions s: {"u": values, "v": values}."""
    p, u = fluid(fields, 3)
    half = np.full_like(s, 0.5)
    return {"u": shepard(np.column_stack([half, s, half]), p, u[:, 0], radius),
            "v": shepard(np.column_stack([s, half, half]), p, u[:, 1], radius)}


def check_cubic_cavity(run_dir, case, resolution, plot_path=None):
    """The minimum of u on the vertical centre line and of v on the horizontal centre line of the mid-plane
    z = 0.5 of the last snapshot (Shepard-interpolated at 399 points along each line, as the 2D cavity)
    against the first reference of cubic_cavity_re100.csv; where they lie, and the other reference, as
    diagnostics; steadiness as the 2D cavity: the largest change of the two lines over the last STEADY_SPAN."""
    references = read_cube_reference()
    dx = 1.0 / resolution
    radius = SHEPARD_SUPPORT * dx
    s = np.linspace(0.0, 1.0, 401)[1:-1]
    t_last, last_path = snapshots(run_dir)[-1]
    prev, t_prev = snapshot_at(run_dir, t_last - STEADY_SPAN)
    last = read_vtu(last_path)
    lines, lines_prev = cube_lines(last, radius, s), cube_lines(prev, radius, s)
    source, *reference = references[0]
    rows, diagnostics = [], []
    for profile, along, (value, at) in (("u", "x = z = 0.5, against y", reference[0:2]),
                                        ("v", "y = z = 0.5, against x", reference[2:4])):
        line = lines[profile]
        k = int(np.nanargmin(line))
        rows.append(Row("cubic_cavity", f"minimum of {profile} on {along} ({source})", line[k], value,
                        abs(line[k] - value), CUBE_TOLERANCE))
        others = "; ".join(f"{r[0]}: {r[1 if profile == 'u' else 3]:g} at {r[2 if profile == 'u' else 4]:g}"
                           for r in references)
        diagnostics.append(("cubic_cavity", f"minimum of {profile}: where isph has it; the references",
                            f"{'y' if profile == 'u' else 'x'} = {s[k]:.3f} (reference {at:g}); {others}"))
    change = max(abs(np.nanmin(lines[q]) - np.nanmin(lines_prev[q])) for q in ("u", "v"))
    rows.append(Row("cubic_cavity", f"steadiness: larger change of the two minima, t = {t_prev:.3g} to {t_last:.3g}",
                    change, 0.0, change, STEADY_TOLERANCE, converges=False))
    diagnostics.append(("cubic_cavity", "snapshot compared: time; interpolation radius / dx",
                        f"t = {t_last:.6g}; {SHEPARD_SUPPORT:g}"))
    if plot_path:
        p, u = fluid(last, 3)
        fig, axes = plt.subplots(1, 2, figsize=(9, 4))
        plane = np.abs(p[:, 2] - 0.5) < 0.5 * dx + 1e-9
        speed = np.hypot(u[plane, 0], u[plane, 1])
        shown = axes[0].scatter(p[plane, 0], p[plane, 1], c=speed, s=6, cmap="viridis")
        axes[0].quiver(p[plane, 0], p[plane, 1], u[plane, 0], u[plane, 1], scale=12, width=0.003)
        fig.colorbar(shown, ax=axes[0], label="|(u, v)| / U")
        axes[0].set(xlabel="x", ylabel="y", aspect="equal",
                    title=f"the particles within dx/2 of the mid-plane z = 0.5, t = {t_last:.3g}")
        axes[0].title.set_fontsize(8)
        axes[1].plot(lines["u"], s, "-", color="C0", label="u on x = z = 0.5 (against y, vertical axis)")
        axes[1].plot(s, lines["v"], "-", color="C1", label="v on y = z = 0.5 (against x, horizontal axis)")
        for (name, u_min, y_u, v_min, x_v), marker in zip(references, "os"):
            axes[1].plot([u_min], [y_u], marker, mfc="none", color="C0", label=f"u min, {name}")
            axes[1].plot([x_v], [v_min], marker, mfc="none", color="C1", label=f"v min, {name}")
        axes[1].set(xlabel="u, or x", ylabel="y, or v", title="centre lines of the mid-plane (Shepard, 2 dx)")
        axes[1].title.set_fontsize(8)
        axes[1].legend(fontsize=6)
        axes[1].grid(alpha=0.3)
        fig.suptitle(f"cubic_cavity: Re = {key(case, 'fluid.reynolds'):g}, L/dx = {resolution}", fontsize=9)
        save(fig, plot_path)
    return rows, diagnostics


BODY_TOLERANCE = 0.03   # relative error of the torque, the half period and the drag of the body cases
BALANCE_TOLERANCE = 0.03  # the force on the fixed disk against the body force on the fluid of the cell
STEADY_WINDOW = 0.2     # body cases: "steady" values are means over the last fifth of the run


def late_mean(t, values, fraction=STEADY_WINDOW):
    """The time-weighted mean of a history column over the last `fraction` of the run, and the relative
    change between the first and second halves of that window."""
    t, values = np.asarray(t), np.asarray(values)
    dt = np.diff(t, prepend=0.0)
    late = t >= (1.0 - fraction) * t[-1]
    middle = t[late][0] + 0.5 * (t[-1] - t[late][0])
    mean = lambda w: float(np.sum(values[w] * dt[w]) / np.sum(dt[w]))
    first, second = mean(late & (t < middle)), mean(late & (t >= middle))
    return mean(late), abs(second - first) / max(abs(mean(late)), 1e-300)


def body_plot(plot_path, title, series, xlabel, ylabel):
    """A line plot of [(x, y, style, label)], for the body cases."""
    fig, ax = plt.subplots(figsize=(5, 4))
    for x, y, style, label in series:
        ax.plot(x, y, style, lw=1, ms=2, label=label)
    ax.set(xlabel=xlabel, ylabel=ylabel, title=title)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    save(fig, plot_path)


def check_rotating_disk(run_dir, case, resolution, plot_path=None):
    """The steady torque on the prescribed rotating disk against -4 pi mu R^2 omega with the box's effect
    estimated from the concentric cylinders inscribed in and circumscribed about the box."""
    mu, radius = 1.0 / key(case, "fluid.reynolds"), 0.5 * key(case, "bodies")[0]["diameter"]
    omega = float(key(case, "bodies")[0]["angular_velocity"])
    half_width = 0.5 * min(key(case, "domain.width"), key(case, "domain.height"))
    reference, bracket = bodies.square_box_torque(mu, radius, omega, half_width)
    unbounded = bodies.rotating_cylinder_torque(mu, radius, omega)
    h = read_history(run_dir, "t", "torque0")
    return steady_torque_check("rotating_disk", "disk", h["t"], h["torque0"], reference, bracket, unbounded,
                               "-4 pi mu R^2 omega", resolution, plot_path, "torque")


def steady_torque_check(name, what, t, torque_history, reference, bracket, unbounded, formula, resolution,
                        plot_path, ylabel, extra_rows=()):
    """The rows of a prescribed body turning at a steady rate: the mean torque over the last fifth against
    the box-corrected reference, its steadiness, and the diagnostics of the unbounded torque."""
    torque, drift = late_mean(t, torque_history)
    rows = [Row(name, f"steady torque on the {what} (mean over the last fifth), box effect included",
                torque, reference, abs(torque / reference - 1.0), BODY_TOLERANCE),
            Row(name, "steadiness: relative change of the torque across the last fifth", drift, 0.0,
                drift, 0.01, converges=False)] + [row(torque) for row in extra_rows]
    diagnostics = [(name, f"unbounded torque {formula}; box estimate; half its bracket",
                    f"{unbounded:.5g}; {reference:.5g}; {bracket:.2g}"),
                   (name, "isph torque / unbounded", f"{torque / unbounded:.4f}")]
    if plot_path:
        body_plot(plot_path, f"{name}: d/dx = {resolution}",
                  [(t, torque_history, "-", "isph"), (t[[0, -1]], [reference] * 2, "k--", "exact, box"),
                   (t[[0, -1]], [unbounded] * 2, "k:", "exact, unbounded")], "t", ylabel)
    return rows, diagnostics


def check_rotating_sphere(run_dir, case, resolution, plot_path=None):
    """The steady torque on the prescribed rotating sphere about its axis, tz, against -8 pi mu R^3 omega with
    the box's effect estimated from the concentric spheres inscribed in and circumscribed about the cube."""
    body = key(case, "bodies")[0]
    mu, radius = 1.0 / key(case, "fluid.reynolds"), 0.5 * body["diameter"]
    omega = float(body["angular_velocity"][2])
    half_width = 0.5 * min(key(case, "domain.width"), key(case, "domain.height"), key(case, "domain.depth"))
    reference, bracket = bodies.cubic_box_torque(mu, radius, omega, half_width)
    unbounded = bodies.rotating_sphere_torque(mu, radius, omega)
    h = read_history(run_dir, "t", "tx0", "ty0", "tz0")

    def off_axis(torque):
        ratio = max(abs(late_mean(h["t"], h[c])[0]) for c in ("tx0", "ty0")) / abs(torque)
        return Row("rotating_sphere", "torque off the axis, |(tx, ty)| / |tz| (0 by symmetry)", ratio, 0.0, ratio,
                   0.01, converges=False)
    return steady_torque_check("rotating_sphere", "sphere about its axis", h["t"], h["tz0"], reference, bracket,
                               unbounded, "-8 pi mu R^3 omega", resolution, plot_path, "torque about z",
                               extra_rows=(off_axis,))


def wall_shear_rate(case):
    """The shear rate of the flow between the bottom and top walls: their speed difference along x over the
    height."""
    return (wall_velocity(case, "top")[0] - wall_velocity(case, "bottom")[0]) / key(case, "domain.height")


def tumble_rows(name, t, angle, omega, aspect_ratio, shear, reference, resolution, plot_path):
    """The half period of a body tumbling in shear from the unwrapped angle of its axis in the flow-gradient
    plane (angle_0 normal to the flow): the time between its first two flow-aligned passes (angle_0 - pi/2,
    angle_0 - 3 pi/2), against `reference`; Jeffery's half period and the passes as diagnostics."""
    theta0 = angle[0]
    aligned = [bodies.crossing_time(t, angle, theta0 - k * math.pi / 2) for k in (1, 3)]
    normal = [bodies.crossing_time(t, angle, theta0 - k * math.pi) for k in (1, 2)]
    half = None if None in aligned else aligned[1] - aligned[0]
    rows = [Row(name, "half period of rotation, between two flow-aligned passes", half, reference,
                None if half is None else abs(half / reference - 1.0), BODY_TOLERANCE)]
    jeffery = 0.5 * bodies.jeffery_period(aspect_ratio, shear)
    diagnostics = [(name, "Jeffery's Stokes-flow half period; isph / Jeffery",
                    f"{jeffery:.4g}; {'' if half is None else f'{half / jeffery:.4f}'}"),
                   (name, "times of the flow-aligned and normal passes",
                    ", ".join("" if x is None else f"{x:.4g}" for x in aligned + normal))]
    if plot_path:
        phase = np.mod(angle, math.pi)
        order = np.argsort(phase)
        grid = np.linspace(0, math.pi, 200)
        body_plot(plot_path, f"{name}: Re_p = 1, W/dx = {resolution}",
                  [(phase[order], omega[order], ".", "isph"),
                   (grid, bodies.jeffery_omega(grid, aspect_ratio, shear), "k-", "Jeffery (Stokes)")],
                  "angle of the major axis (mod pi)", "angular velocity")
    return rows, diagnostics


def check_jeffery(run_dir, case, resolution, plot_path=None):
    """The half period of the free ellipse in shear: the time between its first two passes through the
    flow-aligned orientation (theta = theta_0 - pi/2 and theta_0 - 3 pi/2), against Aidun et al.'s 8.0."""
    a, b = key(case, "bodies")[0]["semi_axes"]
    shear = wall_shear_rate(case)
    h = read_history(run_dir, "t", "theta0", "omega0")
    return tumble_rows("jeffery", h["t"], h["theta0"], h["omega0"], a / b, shear, bodies.AIDUN_HALF_PERIOD,
                       resolution, plot_path)


def check_jeffery_spheroid(run_dir, case, resolution, plot_path=None):
    """The half period of the free prolate spheroid in shear, its axis (the body's x, R(q) e_x) tumbling in
    the flow-gradient plane, against Jeffery's pi (r + 1/r) / shear; the axis's largest excursion out of
    that plane (0 by symmetry) as a check."""
    a, b, _ = key(case, "bodies")[0]["semi_axes"]
    shear = wall_shear_rate(case)
    h = read_history(run_dir, "t", "qw0", "qx0", "qy0", "qz0", "omega_z0")
    w, x, y, z = h["qw0"], h["qx0"], h["qy0"], h["qz0"]
    axis = np.array([1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + w * z), 2.0 * (x * z - w * y)])
    angle = np.unwrap(np.arctan2(axis[1], axis[0]))
    rows, diagnostics = tumble_rows("jeffery_spheroid", h["t"], angle, h["omega_z0"], a / b, shear,
                                    0.5 * bodies.jeffery_period(a / b, shear), resolution, plot_path)
    excursion = float(np.max(np.abs(axis[2])))
    rows.append(Row("jeffery_spheroid", "axis out of the flow-gradient plane, largest |n_z| (0 by symmetry)",
                    excursion, 0.0, excursion, 0.01, converges=False))
    return rows, diagnostics


def periodic_array_flow(run_dir, case, solid_volume):
    """What a fixed body in a periodic cell driven by a body force gives: the force the fluid exerts along x
    (mean over the last fifth) and its drift, the mean velocity over the cell U = sum u_j V_j / V_cell of the
    last snapshot, the solid fraction c, and the fluid volume sum V_j over the cell's fluid volume."""
    cell = math.prod(key(case, f"domain.{k}") for k in ("width", "height", "depth")[:dimension(case)])
    h = read_history(run_dir, "t", "fx0")
    force, drift = late_mean(h["t"], h["fx0"])
    fields = read_vtu(snapshots(run_dir)[-1][1])
    keep = fields["phase"] == FLUID_PHASE
    U = float(np.sum(fields["velocity"][keep, 0] / fields["number_density"][keep])) / cell
    fluid_volume = np.sum(1.0 / fields["number_density"][keep]) / (cell - solid_volume)
    return h, force, drift, U, solid_volume / cell, cell, fluid_volume


def check_cylinder_array(run_dir, case, resolution, plot_path=None):
    """The drag on the fixed disk of the periodic cell, F = F_fluid / (1 - c), with U the mean velocity
    over the cell, against Sangani & Acrivos; the force the fluid exerts against f (A_cell - pi r^2)."""
    mu, f = 1.0 / key(case, "fluid.reynolds"), key(case, "forcing.body_force")[0]
    radius = 0.5 * key(case, "bodies")[0]["diameter"]
    h, force, drift, U, c, cell, fluid_volume = periodic_array_flow(run_dir, case, math.pi * radius ** 2)
    drag = force / (1.0 - c) / (mu * U)
    reference = bodies.sangani_acrivos_drag(c)
    balance = f * (cell - math.pi * radius ** 2)
    rows = [Row("cylinder_array", f"drag F/(mu U), c = {c:.4f}", drag, reference, abs(drag / reference - 1.0),
                BODY_TOLERANCE),
            Row("cylinder_array", "force on the disk against the body force on the cell's fluid", force, balance,
                abs(force / balance - 1.0), BALANCE_TOLERANCE),
            Row("cylinder_array", "steadiness: relative change of the force across the last fifth", drift, 0.0,
                drift, 0.01, converges=False)]
    diagnostics = [("cylinder_array", "mean velocity over the cell U; fluid volume sum V_j / (A_cell - pi r^2)",
                    f"{U:.5g}; {fluid_volume:.4f}")]
    if plot_path:
        body_plot(plot_path, f"cylinder_array: c = {c:.3f}, d/dx = {resolution * 2 * radius:g}",
                  [(h["t"], h["fx0"] / (1.0 - c) / (mu * U), "-", "isph F/(mu U), U of the last snapshot"),
                   (h["t"][[0, -1]], [reference] * 2, "k--", "Sangani & Acrivos (1982)")], "t", "F / (mu U)")
    return rows, diagnostics


def case_name(c):
    """The sphere array's case at solid fraction c: sphere_array (0.125) or sphere_array_dilute (0.064)."""
    return "sphere_array" if c > 0.1 else "sphere_array_dilute"


def check_sphere_array(run_dir, case, resolution, plot_path=None):
    """The drag on the fixed sphere of the periodic cube, K = F / (6 pi mu a U) with F = F_fluid / (1 - c)
    and U the mean velocity over the cell, against Zick & Homsy; the force the fluid exerts against
    f (V_cell - 4/3 pi a^3)."""
    mu, f = 1.0 / key(case, "fluid.reynolds"), key(case, "forcing.body_force")[0]
    radius = 0.5 * key(case, "bodies")[0]["diameter"]
    sphere = 4.0 / 3.0 * math.pi * radius ** 3
    h, force, drift, U, c, cell, fluid_volume = periodic_array_flow(run_dir, case, sphere)
    stokes = 6.0 * math.pi * mu * radius * U
    K = force / (1.0 - c) / stokes
    reference = bodies.zick_homsy_drag(c)
    balance = f * (cell - sphere)
    name = case_name(c)
    rows = [Row(name, f"drag K = F/(6 pi mu a U), c = {c:.4f}", K, reference, abs(K / reference - 1.0),
                BODY_TOLERANCE),
            Row(name, "force on the sphere against the body force on the cell's fluid", force, balance,
                abs(force / balance - 1.0), BALANCE_TOLERANCE),
            Row(name, "steadiness: relative change of the force across the last fifth", drift, 0.0,
                drift, 0.01, converges=False)]
    diagnostics = [(name, "mean velocity over the cell U; fluid volume sum V_j / (V_cell - 4/3 pi a^3)",
                    f"{U:.5g}; {fluid_volume:.4f}")]
    if plot_path:
        body_plot(plot_path, f"{name}: c = {c:.3f}, d/dx = {resolution * 2 * radius:g}",
                  [(h["t"], h["fx0"] / (1.0 - c) / stokes, "-", "isph K, U of the last snapshot"),
                   (h["t"][[0, -1]], [reference] * 2, "k--", "Zick & Homsy (1982)")], "t", "K")
    return rows, diagnostics


OSCILLATION_VELOCITY = "-sin(2*_pi*0.2*t)"  # the case's u(t) = -U sin(2 pi f t): U = 1, f = 0.2
OSCILLATION_FREQUENCY = 0.2
MORISON_CYCLES = (4, 6)      # C_d and C_i are fitted over these cycles, first to last
MORISON_TOLERANCE = 0.05     # relative error of C_d and C_i against Dütsch et al. (1998)
PERIODIC_TOLERANCE = 0.02    # the peak force of the last cycle against the one before


def check_oscillating_cylinder(run_dir, case, resolution, plot_path=None):
    """Morison's C_d and C_i of the in-line force over cycles 4-6 against Dütsch et al.'s 2.09 and 1.45, and
    the peak force of the last cycle against the one before (a periodic state)."""
    body = key(case, "bodies")[0]
    if body.get("velocity", [None])[0] != OSCILLATION_VELOCITY:
        raise ValueError(f"oscillating_cylinder: the check expects velocity[0] = {OSCILLATION_VELOCITY!r}")
    diameter = body["diameter"]
    t, dt, fx = morison.read_force(run_dir)
    first, last = MORISON_CYCLES
    period = 1.0 / OSCILLATION_FREQUENCY
    if morison.whole_cycles(t, dt, OSCILLATION_FREQUENCY) < last:
        raise ValueError(f"oscillating_cylinder: the run ends before cycle {last}")
    window = morison.in_cycles(t, OSCILLATION_FREQUENCY, first, last)
    c_d, c_i = morison.fit(t[window], dt[window], fx[window], OSCILLATION_FREQUENCY, 1.0, diameter)
    cycles = morison.fit_cycles(t, dt, fx, OSCILLATION_FREQUENCY, 1.0, diameter)
    peak = {k: p for k, _, _, p in cycles}
    growth = abs(peak[last] / peak[last - 1] - 1.0)
    rows = [Row("oscillating_cylinder", f"drag coefficient C_d, Morison fit over cycles {first}-{last}", c_d,
                morison.DUTSCH_DRAG, abs(c_d / morison.DUTSCH_DRAG - 1.0), MORISON_TOLERANCE),
            Row("oscillating_cylinder", f"inertia coefficient C_i, Morison fit over cycles {first}-{last}", c_i,
                morison.DUTSCH_INERTIA, abs(c_i / morison.DUTSCH_INERTIA - 1.0), MORISON_TOLERANCE),
            Row("oscillating_cylinder", f"periodic state: peak |F| of cycle {last} against cycle {last - 1}",
                peak[last], peak[last - 1], growth, PERIODIC_TOLERANCE, converges=False)]
    diagnostics = [("oscillating_cylinder", "C_d, C_i and peak |F| of each cycle",
                    "; ".join(f"{k}: {cd:.3f}, {ci:.3f}, {p:.3f}" for k, cd, ci, p in cycles))]
    if plot_path:
        phase = (t - (last - 1) * period) / period
        late = phase >= 0.0
        reference = morison.morison_force(t[late], morison.DUTSCH_DRAG, morison.DUTSCH_INERTIA,
                                          OSCILLATION_FREQUENCY, 1.0, diameter)
        fitted = morison.morison_force(t[late], c_d, c_i, OSCILLATION_FREQUENCY, 1.0, diameter)
        body_plot(plot_path, f"oscillating_cylinder: cycle {last}, D/dx = {resolution}",
                  [(phase[late], fx[late], "-", "isph fx0"),
                   (phase[late], fitted, "C1--", f"Morison, isph's fit: C_d {c_d:.2f}, C_i {c_i:.2f}"),
                   (phase[late], reference, "k-", "Morison, Dütsch et al. (1998): C_d 2.09, C_i 1.45")],
                  "t / T in the cycle", "in-line force F / (rho U^2 D)")
    return rows, diagnostics


@dataclasses.dataclass
class Case:
    check: object
    convergence: tuple  # resolutions of the convergence study


CASES = {
    "couette": Case(check_couette, (10, 20, 40, 80)),
    "poiseuille": Case(check_poiseuille, (10, 20, 40, 80)),
    "taylor_green": Case(check_taylor_green, (25, 50, 100)),
    "lid_cavity": Case(check_lid_cavity, (25, 50, 100)),
    "rotating_disk": Case(check_rotating_disk, (8, 16, 32)),
    "jeffery": Case(check_jeffery, (20, 40, 60)),
    "cylinder_array": Case(check_cylinder_array, (400, 600, 800)),
    "oscillating_cylinder": Case(check_oscillating_cylinder, (12, 16, 24)),
    "couette_3d": Case(check_couette_3d, (12, 16, 24)),
    "duct_poiseuille": Case(check_duct_poiseuille, (12, 16, 24)),
    "beltrami": Case(check_beltrami, (16, 24, 32)),
    "cubic_cavity": Case(check_cubic_cavity, (16, 20, 24)),
    "rotating_sphere": Case(check_rotating_sphere, (6, 8, 10)),
    "sphere_array": Case(check_sphere_array, (24, 32, 40)),
    "sphere_array_dilute": Case(check_sphere_array, (16, 24, 32)),
    "jeffery_spheroid": Case(check_jeffery_spheroid, (24, 32, 40)),
}


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ---- running isph

@dataclasses.dataclass
class Run:
    case: str
    resolution: int
    run_dir: pathlib.Path
    rc: int = None
    wall_s: float = None
    reused: bool = False


def estimated_cost(case, resolution):
    """Particle-steps: the box's particles times steps of dt = min(0.25 h/1, 0.125 h^2 Re) (h = dx, u_max ~ 1);
    a 3D particle-step costs about five of 2D (docs/performance.md), so it counts five."""
    dx = 1.0 / resolution
    particles = math.prod(extent(case)) / dx ** dimension(case) * (5.0 if dimension(case) == 3 else 1.0)
    dt = min(0.25 * dx, 0.125 * dx * dx * key(case, "fluid.reynolds"))
    return particles * key(case, "numerics.end_time") / dt


def fresh(run, isph):
    """A completed run newer than the binary and the case file."""
    summary = pathlib.Path(run.run_dir) / "summary.json"
    return (read_summary(run.run_dir).get("status") == "completed"
            and summary.stat().st_mtime > max(isph.stat().st_mtime, (CASE_DIR / f"{run.case}.toml").stat().st_mtime))


def execute(run, isph, threads):
    if run.run_dir.exists():
        shutil.rmtree(run.run_dir)
    cmd = [str(isph), "run", str(CASE_DIR / f"{run.case}.toml"), "--out", str(run.run_dir),
           "--set", f"numerics.resolution={run.resolution}", "--threads", str(threads)]
    run.run_dir.parent.mkdir(parents=True, exist_ok=True)
    start = time.time()
    with open(run.run_dir.parent / f"r{run.resolution}.log", "w") as log:
        log.write(" ".join(cmd) + "\n")
        log.flush()
        run.rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT).returncode
    run.wall_s = time.time() - start
    return run


def run_all(runs, isph, jobs, reuse):
    """Runs side by side, the costliest first, the cores shared among `jobs` of them; -> (jobs, threads)."""
    todo = []
    for run in runs:
        if reuse and fresh(run, isph):
            run.rc, run.reused, run.wall_s = 0, True, read_summary(run.run_dir).get("wall_seconds")
            print(f"  {run.case} r{run.resolution}: kept (completed, newer than isph and the case file)", flush=True)
        else:
            todo.append(run)
    todo.sort(key=lambda r: -estimated_cost(read_case(r.case), r.resolution))
    cost = sum(estimated_cost(read_case(r.case), r.resolution) for r in todo)
    print(f"  {len(todo)} to run, about {cost:.2g} particle-steps (at 1.5 us each on all cores: "
          f"{cost * 1.5e-6 / 60:.0f} min)", flush=True)
    jobs = max(1, min(jobs, len(todo) or 1))
    threads = max(1, (os.cpu_count() or 1) // jobs)
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        for run in pool.map(lambda r: execute(r, isph, threads), todo):
            print(f"  {run.case} r{run.resolution}: exit {run.rc} after {run.wall_s:.0f} s", flush=True)
    return jobs, threads


EXIT_MEANING = {2: "bad input", 3: "numerical failure"}


def evaluate(run, plot_path=None):
    """The rows and diagnostics of one run; a failed run or check gives one failing row saying why."""
    if run.rc != 0:
        reason = f"run failed: exit {run.rc}" + (f" ({EXIT_MEANING[run.rc]})" if run.rc in EXIT_MEANING else "")
        failure = read_summary(run.run_dir).get("failure")
        log = os.path.relpath(run.run_dir.parent / f"r{run.resolution}.log", ROOT)
        return [Row(run.case, reason + (f": {failure}" if failure else "") + f"; log {log}")], []
    try:
        return CASES[run.case].check(run.run_dir, read_case(run.case), run.resolution, plot_path)
    except Exception as e:  # a missing snapshot or column: the check fails, the others go on
        return [Row(run.case, f"check failed: {type(e).__name__}: {e}")], []


# ---- output files

@dataclasses.dataclass
class Paths:
    results: pathlib.Path = ROOT / "results" / "verification"
    docs: pathlib.Path = ROOT / "docs"

    @property
    def summary(self):
        return self.results / "summary.csv"

    @property
    def diagnostics(self):
        return self.results / "diagnostics.csv"

    @property
    def run_info(self):
        return self.results / "run.json"

    @property
    def convergence(self):
        return self.results / "convergence.csv"

    @property
    def convergence_info(self):
        return self.results / "convergence.json"

    @property
    def page(self):
        return self.docs / "verification.md"

    @property
    def figures(self):
        return self.docs / "verification"


def number(v):
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.6g}"


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)


def read_csv(path):
    if not path.exists():
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def merge(path, header, new_rows, cases):
    """new_rows and the rows of `path` for the cases not in `cases` (a partial run keeps the others), in the
    order of CASES."""
    kept = [[r[h] for h in header] for r in read_csv(path) if r["case"] not in cases]
    order = list(CASES)
    write_csv(path, header, sorted(kept + new_rows, key=lambda r: order.index(r[0]) if r[0] in order else len(order)))


def summary_rows(rows):
    return [[r.case, r.quantity, number(r.isph), number(r.reference), number(r.error), number(r.tolerance),
             "true" if r.passed else "false"] for r in rows]


SUMMARY_HEADER = ["case", "quantity", "isph", "reference", "error", "tolerance", "pass"]
DIAGNOSTICS_HEADER = ["case", "quantity", "value"]
CONVERGENCE_HEADER = ["case", "quantity", "resolution", "error", "order"]


def machine():
    try:
        with open("/proc/cpuinfo") as f:
            model = next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), "unknown CPU")
    except OSError:
        model = "unknown CPU"
    return f"{os.cpu_count()} cores, {model}"


def commit():
    """The commit of the working tree, and whether the solver's sources differ from it."""
    git = lambda *a: subprocess.run(["git", *a], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    try:
        rev, dirty = git("rev-parse", "--short", "HEAD"), git("status", "--porcelain", "--", "src", "CMakeLists.txt")
    except OSError:
        return "unknown"
    return (rev + (" with uncommitted changes to src/" if dirty else "")) if rev else "unknown"


def record_runs(path, runs, wanted, start, jobs, threads):
    """run.json / convergence.json: the latest record of each run by "case/r<resolution>", those of the
    (case, resolution) pairs in `wanted` only, and what the last invocation ran and how long it took."""
    info = json.loads(path.read_text()) if path.exists() else {}
    records = {k: r for k, r in info.get("runs", {}).items() if (r["case"], r["resolution"]) in wanted}
    for run in runs:
        s = read_summary(run.run_dir)
        records[f"{run.case}/r{run.resolution}"] = {
            "case": run.case, "resolution": run.resolution, "exit": run.rc, "reused": run.reused,
            "wall_s": run.wall_s, "particles": s.get("particles"), "steps": s.get("steps"),
            "end_time": s.get("end_time"), "status": s.get("status")}
    order = list(CASES)
    info["runs"] = dict(sorted(records.items(), key=lambda kv: (order.index(kv[1]["case"]), kv[1]["resolution"])))
    info["last"] = {"cases": list(dict.fromkeys(r.case for r in runs)), "runs": len(runs),
                    "reused": sum(r.reused for r in runs), "wall_s": time.time() - start,
                    "date": datetime.date.today().isoformat(), "commit": commit(), "machine": machine(),
                    "jobs": jobs, "threads": threads}
    path.write_text(json.dumps(info, indent=1) + "\n")


# ---- the documentation page, regenerated from the CSV files

HOW = """\
## How each case is checked

The first four cases are pure fluid (no `[[bodies]]`) with `gravity = [0, 0]`, so isph solves
du/dt = −∇p + (1/Re) ∇²u + f. They start on the square lattice; lengths, velocities and times are in each
case's own scales (its header says which), and ν = 1/Re. The last four have one body each, on the
body-fitted layout, with the paper's nested viscous form and M = 100 (docs/decisions.md, "Any rigid body",
says why not the pairwise form); the force and torque are those of `history.csv` (`fx0`, `fy0`, `torque0`),
the sum of the SPH forces on the body's particles.

- **couette** (`cases/verification/couette.toml`): periodic in x, still wall at y = 0, the wall y = H = 1
  sliding at U = 1 from t = 0, Re = 1. Exact: u(y, t) = U y/H + Σₙ 2U/(nπ) (−1)ⁿ sin(nπy/H)
  exp(−n²π²t/(Re H²)). At the snapshots nearest t = 0.05, 0.2 and 1.0 (the exact series is evaluated at the
  snapshot's own time, which is the first step at or past the nominal one), the largest |u_x − u(y_i, t)|
  over all fluid particles, divided by U, must be ≤ 0.01. The row shows u_x of the worst particle and the
  exact value there.
- **poiseuille** (`poiseuille.toml`): periodic in x, still walls at y = 0 and 1, driven from t = 0 by the
  body force F = 8 (so that the steady centreline speed u_c = F Re H²/8 = 1), Re = 1 (Morris, Fox & Zhu
  1997). Exact: u(y, t) = (F Re/2) y (H − y) − Σₙ≥₀ 4 F Re H²/(π³ (2n+1)³) sin((2n+1)πy/H)
  exp(−(2n+1)²π²t/(Re H²)); u = 0 at t = 0 and the parabola as t → ∞. The same check as Couette, relative
  to u_c, tolerance 0.01.
- **taylor_green** (`taylor_green.toml`): fully periodic unit box, Re = 100, initial u = −cos 2πx sin 2πy,
  v = sin 2πx cos 2πy (`[initial] velocity`). The exact kinetic energy decays as exp(−16π²t/Re). The slope
  of a least-squares line through ln(kinetic_energy) against t over every step of `history.csv` with
  t ≤ 2 must be within 2 % of −16π²/Re. Beside it (diagnostics): the shifting coefficient of the case, the
  particle disorder of the last snapshot — the distance of each particle to its nearest neighbour (minimum
  image across the periodic sides) over dx (1 with no spread on the initial lattice), and the spread of
  `number_density` — and the largest velocity error against the exact field at that time.
- **lid_cavity** (`lid_cavity.toml`): unit box, still walls, the lid y = 1 sliding at U = 1, Re = 100, run
  from rest to t = 15. The velocities of the last snapshot are interpolated to Ghia's points by a
  kernel-weighted (Shepard) average, u(x) = Σⱼ Wⱼ uⱼ / Σⱼ Wⱼ over the fluid particles within 2 dx, with the
  Wendland C2 weight W = (1 − q)⁴ (1 + 4q), q = r/(2 dx); applied to a finite-difference solution of this
  flow sampled at the lattice, it reproduces the solution at Ghia's points to 0.0007 at L/dx = 100, 0.0014
  at 50 and 0.027 at 25 (the last next to the lid). u on x = 0.5 is compared at Ghia's 15 inner points
  of Table I and v on y = 0.5 at the 15 inner points of Table II (the points on the walls, where the value
  is the boundary condition, are left out); the largest |deviation| of each profile must be ≤ 0.02 (one row
  each). Steadiness: the largest change of those 30 interpolated values over the last 5 time units
  (t = 10 to 15) must be ≤ 0.01, half the comparison's tolerance. (Between snapshots one unit apart the
  interpolated values change by about 0.003 from t = 10 on, the same as over five units: the particles'
  noise, not a transient; a rate per unit time measured that noise and was dropped.) A finite-difference solution of the same start-up
  (vorticity–stream function, 129 × 129 nodes) relaxes with a time constant of about 1.9 and changes by
  6·10⁻⁵ per unit time at t = 15. The reference, `cases/verification/ghia1982_re100.csv`, is the Re = 100
  column of Ghia, Ghia & Shin (1982), J. Comput. Phys. 48, 387–411, Tables I and II; every value was
  compared with published copies, and the finite-difference solution above agrees with each to within
  0.004 (u) and 0.009 (v).
- **rotating_disk** (`rotating_disk.toml`): a disk of diameter 1 turning at the prescribed ω = 2 (rim speed
  1) at the centre of a closed 8 × 8 box, Re = ωR·d/ν = 1, run from rest to t = 10 with the implicit
  viscous step. The steady torque on an unbounded cylinder is −4πμR²ω (u_θ = ωR²/r is exact at any Re);
  between concentric cylinders R and R₂ it is −4πμωR²R₂²/(R₂² − R²). The box lies between its inscribed
  (R₂ = 4) and circumscribed (R₂ = 4√2) circles, whose torques differ by 0.8 %; their geometric mean is the
  reference. The time-weighted mean of `torque0` over the last fifth of the run must be within 3 % of it,
  and its two halves within 1 % of each other (steadiness).
- **rotating_sphere** (`rotating_sphere.toml`, 3D): a sphere of diameter 1 turning at the prescribed
  ω = 2 about z (rim speed 1) at the centre of a closed cube of side 4, Re = ωR·d/ν = 1 (ωR²/ν = 0.5), the
  sphere carved from the cubic lattice, run from rest to t = 3 with the implicit viscous step. The Stokes
  torque on an unbounded sphere is −8πμR³ω; between concentric spheres R and R₂ it is
  −8πμωR³/(1 − (R/R₂)³) (Lamb 1932, Art. 334). The cube lies between its inscribed (R₂ = 2) and
  circumscribed (R₂ = 2√3) spheres, whose torques differ by 1.2 %; their geometric mean is the reference.
  The time-weighted mean of `tz0` over the last fifth of the run must be within 3 % of it, its two halves
  within 1 % of each other, and the torque off the axis (`tx0`, `ty0`) below 1 % of it.
- **sphere_array** (`sphere_array.toml`, 3D): a fixed sphere of radius a = 0.3102 in a triply periodic unit
  cube (solid fraction c = 0.125, a simple cubic array), the fluid driven along x by the body force f = 1 at
  Re = 1 (Re_p = 0.02), at 1/dx = 40 on the sphere's shells (`layout = "body_fitted"`), run to t = 0.6
  (about 6 a²/ν) with the implicit viscous step and the incremental projection at dt ≤ 0.01 (so that the held
  sphere's steady drag does not depend on the step: docs/decisions.md, "Time step", "Held bodies and the
  implicit step"). As for cylinder_array, the drag is F = F_fluid/(1 − c) (the force the fluid exerts, with the body force on the
  sphere's volume), U the mean velocity over the cell, Σ u_j V_j / V_cell, from the last snapshot; K =
  F/(6πμaU) must be within 3 % of Zick & Homsy's (1982, Table 2) 4.292, and the force within 3 % of the body
  force on the cell's fluid, f (1 − c). **sphere_array_dilute** (`sphere_array_dilute.toml`) is the same at
  c = 0.064 (a = 0.2481, d/dx = 15.9, the sphere carved from the lattice), against K = 2.810.
- **jeffery_spheroid** (`jeffery_spheroid.toml`, 3D): a free, neutrally buoyant prolate spheroid
  a = 0.125, b = c = 0.0625 (r = 2) between walls moving at ∓0.5 along x (shear rate 1) 1 apart, periodic
  along x (length 1) and z (0.5), Re_p = γ̇(2a)²/ν = 1, carved from the lattice at W/dx = 32 (b/dx = 2),
  released with its axis along y in the undisturbed shear flow. Its axis, R(q) eₓ from `qw0 … qz0`, tumbles
  in the x–y plane; the half period is the time between its first two flow-aligned passes, as for jeffery,
  against Jeffery's (1922) Stokes-flow π(r + 1/r)/γ̇ = 7.854 (unbounded; the walls at 2a/W = 0.25 and
  Re_p = 1 lengthen it a little, as Aidun et al.'s 8.0 against 7.854 in 2D), within 3 %; the axis must
  stay within 0.01 of the plane (|n_z|, 0 by symmetry).
- **jeffery** (`jeffery.toml`): a free, neutrally buoyant ellipse a = 0.10, b = 0.05 between walls moving at
  ∓0.5 (shear rate 1) 1 apart, periodic along the flow (length 2), Re_p = γ̇(2a)²/ν = 1, released with its
  major axis normal to the walls in the undisturbed shear flow `[initial] velocity = ["y - 0.5", "0"]` (the
  ellipse starts with the rigid mean of it). The half period is the time between its first two passes
  through the flow-aligned orientation (θ = θ₀ − π/2 and θ₀ − 3π/2, interpolated in `theta0`); Aidun, Lu &
  Ding (1998) give about 8.0 at Re_p = 1 (Jeffery's Stokes value is 7.85): within 3 %. The plot shows ω
  against the angle over the run beside Jeffery's ω(θ) = −γ̇(r² sin²θ + cos²θ)/(r² + 1). Aidun et al.'s own
  ω curve is not digitised here (no copy of the figure was at hand).
- **cylinder_array** (`cylinder_array.toml`): a fixed disk of radius 0.02 in a periodic 0.1 × 0.1 cell, the
  fluid driven by the body force f = 30 along x, ν = 0.1 (Morris, Fox & Zhu 1997), run to steady state. The
  drag per cylinder including the mean pressure gradient is F = F_fluid/(1 − c), c = πr²/A_cell = 0.1257
  (F_fluid = the mean of `fx0` over the last fifth), and U is the mean velocity over the cell,
  Σ_fluid u_j V_j / A_cell with V_j = 1/ψ_j, from the last snapshot. Sangani & Acrivos (1982) give
  F/(μU) = 4π / (−½ ln c − 0.738 + c − 0.887c² + 2.038c³) = 30.30; the formula reproduces their Table 1
  (as quoted with the Basilisk test `src/test/cylinders.c`: 15.56, 24.83 at c = 0.05, 0.1) to 0.1 % and falls
  1.5 % below it at c = 0.2. Within 3 %. The momentum balance of the cell: F_fluid must equal
  f (A_cell − πr²) within 3 %.
- **oscillating_cylinder** (`oscillating_cylinder.toml`): a disk of diameter D = 1 moving in line with the
  prescribed u(t) = −U sin 2πft (U = 1, f = 0.2) through fluid at rest in a closed 16 × 16 box, Re = UD/ν =
  100, Keulegan–Carpenter number KC = U/(fD) = 5 (Dütsch, Durst, Becker & Lienhart 1998, J. Fluid Mech. 360,
  249), six periods T = 5 from rest, at D/dx = 24, with `density_relaxation = 0.5` (docs/decisions.md, "Forces
  on a body that moves through its own wake"), the body's `surface = "no_slip"` and the incremental
  projection (docs/decisions.md, "A no-slip surface for held bodies"). Morison's form F = −½ρC_d D|u|u − ρC_i (πD²/4) du/dt is fitted by least
  squares to `fx0` over cycles 4–6 (each row weighted by its dt and taken at the middle of its step, the
  last step left out where it was cut short to end at t = 30, since a short step's force is a spike by
  construction: docs/decisions.md, "A short step's force"; `tools/morison.py`); C_d and C_i must be within 5 % of Dütsch et al.'s 2.09 and 1.45, and the peak |F| of
  cycle 6 within 2 % of cycle 5's (a periodic state). The plot shows the last cycle's force beside Morison's
  form with isph's and with Dütsch et al.'s coefficients; Dütsch et al.'s own force history (their Fig. 10)
  is not digitised here (no copy of the figure was at hand), so the reference curve is their coefficients.

The last four cases are 3D (`[domain] dimension = 3`, docs/case-file.md, "Three dimensions"), a fluid alone on
the cubic lattice, with the pairwise viscous form, as the 2D flows.

- **couette_3d** (`couette_3d.toml`): the Couette start-up of the 2D case in a slab 0.5 × 1 × 0.5, periodic
  along x and z, Re = 1: the same series, the same check times and tolerance (0.01 of U over every fluid
  particle); the largest |v| and |w| (0 exactly) as diagnostics.
- **duct_poiseuille** (`duct_poiseuille.toml`): a square duct of side H = 1, walls y = 0, 1 and z = 0, 1,
  periodic along its axis x (length 0.5), driven from rest by the body force F = 13.5738, for which the
  steady speed on the axis is u_c = 0.0736714 F Re H² = 1, Re = 1. Exact: the double series over odd n, m,
  u(y, z, t) = Σ 16 F Re H²/(π⁴ n m (n² + m²)) sin(nπy/H) sin(mπz/H) (1 − exp(−π²(n² + m²) t/(Re H²)))
  (59 × 59 terms). At the snapshots nearest t = 0.02, 0.1 and 0.5 (steady to 5·10⁻⁵), the largest
  |u_x − u(y_i, z_i, t)| over all fluid particles, divided by u_c, must be ≤ 0.01. The plot shows the
  particles within dx of the plane z = 0.5 against the series on it.
- **beltrami** (`beltrami.toml`): the Arnold–Beltrami–Childress flow A = B = C = 1, k = 2π, in the triply
  periodic unit cube at Re = 100, u = (sin kz + cos ky, sin kx + cos kz, sin ky + cos kx) (`[initial]
  velocity`): an eigenfunction of the curl, so the nonlinear term is the gradient of |u|²/2, which the
  pressure balances, and u(t) = u(0) exp(−k²t/Re) is exact. The kinetic energy decays as exp(−2k²t/Re); the
  slope of ln(kinetic_energy) over t ≤ 1 must be within 2 % of −2k²/Re, with the same diagnostics as
  Taylor–Green (the shifting coefficient, the disorder, the velocity error). The case takes `cfl` = 0.0625:
  the decay's error is first order in the time step, and at the default 0.25 it outweighs the spatial
  error (the time-step study below).
- **cubic_cavity** (`cubic_cavity.toml`): the unit cube, five still walls, the lid y = 1 sliding along +x at
  U = 1, Re = 100, run from rest to t = 10. No table of whole centre-line profiles at Re = 100 could be found
  (Ku, Hirsh & Taylor 1987 and the other likely sources were out of reach; the tables that could be read are at
  Re = 1000, Albensoeder & Kuhlmann 2005); the reference, `cases/verification/cubic_cavity_re100.csv`, is
  the minimum of u on the vertical centre line (x = z = 0.5) of the mid-plane z = 0.5 with its height, and
  the minimum of v on the horizontal centre line (y = z = 0.5) with its abscissa, from Oueslati, Ben Beya &
  Lili (2011), C. R. Mécanique 339, 655, Table 1 (48³ finite volumes) and Ding, Shu, Yeo & Xu (2006),
  Comput. Methods Appl. Mech. Engrg. 195, 516 (its header says where the numbers were read; the two differ
  by up to 0.009). isph's centre lines are Shepard-interpolated (as the 2D cavity, radius 2 dx) at 399
  points each; each minimum must be within 0.03 of the lid speed of Oueslati et al.'s; where it lies, and
  Ding et al.'s values, are diagnostics. Steadiness: the larger change of the two minima over the last 5
  time units ≤ 0.01 (the lines as a whole change by some 0.04 between any two snapshots at L/dx = 24, the
  particles' noise near the walls, far from the minima, so a change of the whole lines would measure that). The plot shows the particles of the mid-plane and the two lines beside the references.
"""


def plural(n, word):
    return f"{n} {word}{'' if n == 1 else 's'}"


def table(header, rows):
    cell = lambda c: str(c).replace("|", "\\|")
    return "\n".join(["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
                     + ["| " + " | ".join(cell(c) for c in r) + " |" for r in rows])


def docs_runs(path, command):
    """The paragraph on the last invocation of `command` and the table of the runs recorded in `path`."""
    if not path.exists():
        return []
    info = json.loads(path.read_text())
    last = info["last"]
    reused = f", {last['reused']} of them kept from before" if last["reused"] else ""
    lines = [f"The last `verify.py {command}` ({', '.join(last['cases'])}; {plural(last['runs'], 'run')}{reused}) took "
             f"**{last['wall_s']:.0f} s** of wall time ({last['wall_s'] / 60:.1f} min, the build not included) on "
             f"{last['date']}, commit {last['commit']}, on {last['machine']}; {plural(last['jobs'], 'run')} side by "
             f"side with {plural(last['threads'], 'thread')} each.", ""]
    lines += ["Runs:", "", table(["case", "resolution", "particles", "steps", "wall s", "status"],
                                 [[r["case"], r["resolution"], r.get("particles") or "", r.get("steps") or "",
                                   "" if r.get("wall_s") is None else f"{r['wall_s']:.0f}",
                                   (r.get("status") or f"exit {r['exit']}") + (" (kept)" if r.get("reused") else "")]
                                  for r in info["runs"].values()]), ""]
    return lines


def docs_results(paths):
    rows = read_csv(paths.summary)
    if not rows:
        return "## Results\n\nNot run yet: `make verify`.\n"
    passed = sum(r["pass"] == "true" for r in rows)
    lines = ["## Results (`make verify`)", "", f"**{passed} of {len(rows)} checks pass.**", "",
             table(SUMMARY_HEADER, [[r["case"], r["quantity"], r["isph"], r["reference"], r["error"], r["tolerance"],
                                     "yes" if r["pass"] == "true" else "**no**"] for r in rows]), ""]
    lines += docs_runs(paths.run_info, "run")
    diagnostics = read_csv(paths.diagnostics)
    if diagnostics:
        lines += ["Diagnostics (not checked):", "",
                  table(DIAGNOSTICS_HEADER, [[d[h] for h in DIAGNOSTICS_HEADER] for d in diagnostics]), ""]
    for case in dict.fromkeys(r["case"] for r in rows):
        if (paths.figures / f"{case}.png").exists():
            lines.append(f"![{case}](verification/{case}.png)")
    return "\n".join(lines) + "\n"


def docs_convergence(paths):
    rows = read_csv(paths.convergence)
    if not rows:
        return "## Convergence\n\nNot run yet: `make verify-convergence`.\n"
    lines = ["## Convergence (`make verify-convergence`)", "",
             "Each case at " + ", ".join(f"{c} {'/'.join(map(str, spec.convergence))}" for c, spec in CASES.items())
             + " (1/dx). The error is that of the check of the same name above; the order is "
             "log(e_coarse/e_fine)/log(r_fine/r_coarse) between successive resolutions. The cavity's error is "
             "measured against Ghia's tabulated values, themselves a 129 × 129 finite-difference solution, so it "
             "levels off rather than vanishing.", "",
             "The channel flows level off too, at every resolution, and for a reason of the scheme: the Eq. (20) "
             "Laplacian divides by r² + η² with η² = 0.01 h² (`numerics.laplacian_eta2`, notes §4), which lowers "
             "it by about 1 % whatever h is. Diffusion is then 1 % slow, and the steady Poiseuille profile 1 % "
             "high (Couette's linear profile has no Laplacian and is not affected once steady). With η = 0 the "
             "floor goes: see docs/decisions.md, \"The Laplacian's η\", for those runs and the commands "
             "(`verify.py check` evaluates any run of a case). Taylor–Green sits between two biases of "
             "opposite sign, the η term (slower decay) and the disorder of the particles (faster), so its "
             "error does not fall steadily either.", "",
             table(CONVERGENCE_HEADER, [[r[h] for h in CONVERGENCE_HEADER] for r in rows]), ""]
    lines += docs_runs(paths.convergence_info, "convergence")
    if (paths.figures / "convergence.png").exists():
        lines.append("![convergence](verification/convergence.png)")
    return "\n".join(lines) + "\n"


INTRO = """\
# Verification

<!-- Generated by tools/verify.py from results/verification/*.csv and *.json: edit the script, not this page. -->

Flows with known answers, each a case file in `cases/verification/`, run by isph and checked by
`tools/verify.py` against an exact solution or a published benchmark: four of a fluid alone, four with a body,
four of a fluid in 3D and four with a body in 3D.

    make verify                # every case at the resolution of its file (verify.py run)
    make verify-convergence    # every case at three or four resolutions (verify.py convergence)
    /usr/bin/python3 tools/verify.py run --cases couette,poiseuille     # some cases only
    /usr/bin/python3 tools/verify.py docs                               # rewrite this page from the CSVs
    /usr/bin/python3 tools/verify.py selftest                           # the script on synthetic output
    build/isph run cases/verification/lid_cavity.toml --out results/verification/lid_cavity/r100 \\
        --set numerics.resolution=100                                   # one run, as verify.py runs it

`results/verification/` holds `summary.csv` (case, quantity, isph, reference, error, tolerance, pass),
`diagnostics.csv`, `convergence.csv` (case, quantity, resolution, error, order), the plots, and each run under
`<case>/r<resolution>/` with its log beside it. `verify.py run` exits with status 1 when a check or a run fails.

"""


# The page's last part, from this line on, is written by hand (the studies behind the tables: commands,
# runs of other settings) and kept as it is when the page is rewritten.
STUDIES_MARKER = "<!-- Written by hand from here on: tools/verify.py keeps this part as it is. -->"


def write_docs(paths):
    paths.docs.mkdir(parents=True, exist_ok=True)
    old = paths.page.read_text() if paths.page.exists() else ""
    studies = old[old.index(STUDIES_MARKER):] if STUDIES_MARKER in old else ""
    generated = INTRO + docs_results(paths) + "\n" + HOW + "\n" + docs_convergence(paths)
    paths.page.write_text(generated + ("\n" + studies if studies else ""))


# ---- commands

def selected(cases):
    names = cases.split(",") if cases else list(CASES)
    unknown = [c for c in names if c not in CASES]
    if unknown:
        sys.exit(f"verify.py: unknown case(s) {', '.join(unknown)} (expected some of {', '.join(CASES)})")
    return names


def binary(path):
    isph = pathlib.Path(path).resolve()
    if not isph.exists():
        sys.exit(f"verify.py: no solver at {isph}: build it first (make build)")
    return isph


def command_run(args, paths=Paths()):
    start = time.time()
    names, isph = selected(args.cases), binary(args.isph)
    resolutions = {c: key(read_case(c), "numerics.resolution") for c in names}
    runs = [Run(c, r, paths.results / c / f"r{r}") for c, r in resolutions.items()]
    print(f"verify: {len(runs)} runs into {paths.results}", flush=True)
    jobs, threads = run_all(runs, isph, args.jobs, args.reuse)
    rows, diagnostics = [], []
    paths.figures.mkdir(parents=True, exist_ok=True)
    for run in runs:
        plot, copy = paths.results / f"{run.case}.png", paths.figures / f"{run.case}.png"
        for old in (plot, copy):  # a failed run or check leaves no plot, not an old one
            old.unlink(missing_ok=True)
        r, d = evaluate(run, plot)
        rows += r
        diagnostics += d
        if plot.exists():
            shutil.copy(plot, copy)
    merge(paths.summary, SUMMARY_HEADER, summary_rows(rows), names)
    merge(paths.diagnostics, DIAGNOSTICS_HEADER, [list(d) for d in diagnostics], names)
    wanted = {(c, key(read_case(c), "numerics.resolution")) for c in CASES}
    record_runs(paths.run_info, runs, wanted, start, jobs, threads)
    write_docs(paths)
    print(table(SUMMARY_HEADER, summary_rows(rows)))
    print(f"verify: {sum(r.passed for r in rows)} of {len(rows)} checks pass; {time.time() - start:.0f} s; "
          f"{paths.page}")
    return 0 if all(r.passed for r in rows) else 1


def observed_orders(points):
    """[(resolution, error, order)]: order = log(e_prev/e)/log(r/r_prev) from the next coarser resolution."""
    out, prev = [], None
    for r, e in sorted(points):
        order = None
        if prev and e is not None and prev[1] is not None and e > 0 and prev[1] > 0:
            order = math.log(prev[1] / e) / math.log(r / prev[0])
        out.append((r, e, order))
        prev = (r, e)
    return out


def command_check(args):
    """The checks of one case on one run directory, at the resolution its summary.json records."""
    if len(args.case_and_run) != 2 or args.case_and_run[0] not in CASES:
        raise SystemExit(f"verify.py check CASE RUN_DIR, CASE one of {', '.join(CASES)}")
    name, run_dir = args.case_and_run[0], pathlib.Path(args.case_and_run[1])
    resolution = read_summary(run_dir).get("resolution")
    rows, _ = CASES[name].check(run_dir, read_case(name), resolution, None)
    print(table(SUMMARY_HEADER, summary_rows(rows)))
    return 0 if all(r.passed for r in rows) else 1


def command_convergence(args, paths=Paths()):
    start = time.time()
    names, isph = selected(args.cases), binary(args.isph)
    runs = [Run(c, r, paths.results / c / f"r{r}") for c in names for r in CASES[c].convergence]
    print(f"verify: {len(runs)} runs of the convergence study into {paths.results}", flush=True)
    jobs, threads = run_all(runs, isph, args.jobs, reuse=not args.force)
    errors = {}  # (case, quantity) -> [(resolution, error)]
    for run in runs:
        rows, _ = evaluate(run)
        for row in rows:
            if row.converges:
                errors.setdefault((run.case, row.quantity), []).append((run.resolution, row.error))
    new = [[case, quantity, r, number(e), "" if p is None else f"{p:.2f}"]
           for (case, quantity), points in errors.items() for r, e, p in observed_orders(points)]
    merge(paths.convergence, CONVERGENCE_HEADER, new, names)
    convergence_plot(paths)
    wanted = {(c, r) for c, spec in CASES.items() for r in spec.convergence}
    record_runs(paths.convergence_info, runs, wanted, start, jobs, threads)
    write_docs(paths)
    print(table(CONVERGENCE_HEADER, new))
    print(f"verify: convergence study in {time.time() - start:.0f} s; {paths.page}")
    return 0 if all(r.rc == 0 for r in runs) else 1


def convergence_plot(paths):
    rows = [r for r in read_csv(paths.convergence) if r["error"]]
    if not rows:
        return
    fig, ax = plt.subplots(figsize=(6, 4.5))
    series = list(dict.fromkeys((r["case"], r["quantity"]) for r in rows))
    for case, quantity in series:
        pts = sorted((int(r["resolution"]), float(r["error"])) for r in rows
                     if (r["case"], r["quantity"]) == (case, quantity))
        short = re.split(r":| at the|,", quantity)[0] + "".join(re.findall(r", t = [\d.]+$", quantity))
        nth = [q for c, q in series if c == case].index(quantity)  # colour by case, marker by quantity
        ax.loglog(*zip(*pts), "-", marker="os^v"[nth % 4], ms=4, lw=1, color=f"C{list(CASES).index(case)}",
                  label=f"{case}: {short}")
    r = np.array([min(int(r["resolution"]) for r in rows), max(int(r["resolution"]) for r in rows)], dtype=float)
    e = max(float(x["error"]) for x in rows)
    ax.loglog(r, e * (r / r[0]) ** -1, "k:", lw=0.8, label="order 1")
    ax.loglog(r, e * (r / r[0]) ** -2, "k--", lw=0.8, label="order 2")
    ax.set(xlabel="resolution (1/dx)", ylabel="error", title="convergence of the verification checks")
    ax.legend(fontsize=5.5)
    ax.grid(alpha=0.3, which="both")
    paths.figures.mkdir(parents=True, exist_ok=True)
    save(fig, paths.results / "convergence.png")
    shutil.copy(paths.results / "convergence.png", paths.figures / "convergence.png")


# ---- self-test on synthetic output

class Expect:
    """Collects the self-test's outcomes; prints each."""

    def __init__(self):
        self.failures = []

    def __call__(self, condition, what):
        print(f"  {'ok  ' if condition else 'FAIL'} {what}")
        if not condition:
            self.failures.append(what)


def lattice(case, resolution):
    """The solver's initial lattice: (i + 0.5) dx over the box, in 2D or 3D."""
    dx = 1.0 / resolution
    axes = [(np.arange(round(length / dx)) + 0.5) * dx for length in extent(case)]
    return np.column_stack([g.ravel() for g in np.meshgrid(*axes)])


def fake_run(run_dir, xy, times, velocity, density=None):
    """A run directory as the solver writes it: snapshots of velocity(xy, t) at `times`, summary.json; in 2D
    or 3D, as xy has two columns or three."""
    (run_dir / "snapshots").mkdir(parents=True, exist_ok=True)
    n, entries = len(xy), []
    for k, t in enumerate(times):
        name = f"snapshots/particles_{k:05d}.vtu"
        write_vtu(run_dir / name, t, {"position": xy, "velocity": velocity(xy, t), "pressure": np.zeros(n),
                                      "number_density": np.ones(n) if density is None else density,
                                      "phase": np.full(n, FLUID_PHASE, dtype=np.int32),
                                      "id": np.arange(n, dtype=np.int32)})
        entries.append((t, name))
    write_pvd(run_dir, entries)
    (run_dir / "summary.json").write_text(json.dumps({"status": "completed", "particles": n, "steps": 1}))


def fake_history(run_dir, t, kinetic_energy):
    header = ("step,t,dt,dt_limit,u_max,ppe_iterations,ppe_residual,divergence_max,psi_min,wall_reflections,"
              "viscous_iterations,kinetic_energy")
    write_csv(run_dir / "history.csv", header.split(","),
              [[i + 1, f"{ti:.10g}", 0.005, "cfl", 1, 3, 1e-9, 0, 1, 0, 0, f"{ke:.10g}"]
               for i, (ti, ke) in enumerate(zip(t, kinetic_energy))])


def fake_case_run(name, resolution, run_dir, perturb, rng):
    """Synthetic output of a verification case: the exact solution (Ghia's profiles, linear between the
    points, for the cavity; smooth wells of the reference's extrema for the cube), with an error of size
    `perturb` where perturb != 0."""
    case = read_case(name)
    xy = lattice(case, resolution)
    H, Re = key(case, "domain.height"), key(case, "fluid.reynolds")
    if name in ("couette", "poiseuille"):
        U, F = wall_velocity(case, "top")[0], key(case, "forcing.body_force")[0]
        exact = {"couette": lambda y, t: couette_u(y, t, U, H, Re),
                 "poiseuille": lambda y, t: poiseuille_u(y, t, F, H, Re)}[name]

        def velocity(p, t):
            u = np.column_stack([exact(p[:, 1], t), np.zeros(len(p))])
            u[len(p) // 3, 0] += perturb  # one particle off
            return u
        fake_run(run_dir, xy, np.arange(21) * 0.05 + 3e-5, velocity)  # the first steps past each multiple
    elif name == "taylor_green":
        jittered = (xy + rng.normal(scale=0.05 / resolution, size=xy.shape)) % 1.0
        fake_run(run_dir, jittered, [0.0, 1.0, 2.0],
                 lambda p, t: np.column_stack(taylor_green_velocity(p[:, 0], p[:, 1], t, Re)),
                 density=1.0 + 0.01 * rng.normal(size=len(xy)))
        t = np.arange(1, 401) * 0.005
        fake_history(run_dir, t, taylor_green_ke(t, Re, 1.0) * np.exp(perturb * t))  # rate off by perturb
    elif name in ("couette_3d", "duct_poiseuille"):
        U, F = wall_velocity(case, "top")[0], key(case, "forcing.body_force")[0]
        exact = {"couette_3d": lambda p, t: couette_u(p[:, 1], t, U, H, Re),
                 "duct_poiseuille": lambda p, t: duct_u(p, t, F, H, Re)}[name]

        def velocity(p, t):
            u = np.column_stack([exact(p, t), np.zeros(len(p)), np.zeros(len(p))])
            u[len(p) // 3, 0] += perturb  # one particle off
            return u
        fake_run(run_dir, xy, sorted(set(CHANNEL_TIMES + DUCT_TIMES)), velocity)
    elif name == "beltrami":
        jittered = (xy + rng.normal(scale=0.05 / resolution, size=xy.shape)) % 1.0
        fake_run(run_dir, jittered, [0.0, 0.5, 1.0], lambda p, t: beltrami_velocity(p, t, Re),
                 density=1.0 + 0.01 * rng.normal(size=len(xy)))
        t = np.arange(1, 201) * 0.005
        fake_history(run_dir, t, beltrami_ke(t, Re, 1.0) * np.exp(perturb * t))
    elif name == "cubic_cavity":
        (_, u_min, y_u, v_min, x_v), *_ = read_cube_reference()

        def velocity(p, t):  # smooth wells with the reference's minima, deeper by perturb before the last
            x, y = p[:, 0], p[:, 1]
            well = lambda s, at, width: np.exp(-((s - at) / width) ** 2)
            scale = 1 + perturb * (t < 9.5)
            return np.column_stack([u_min * well(y, y_u, 0.2), v_min * well(x, x_v, 0.15), np.zeros(len(p))]) * scale
        fake_run(run_dir, xy, [5.0, 9.0, 10.0], velocity)
    else:
        ghia = read_ghia()
        fake_run(run_dir, xy, [10.0, 14.0, 15.0],  # off by a factor 1 + perturb before the last snapshot
                 lambda p, t: (np.column_stack([np.interp(p[:, 1], *ghia["u"]), np.interp(p[:, 0], *ghia["v"])])
                               * (1 + perturb * (t < 14.5))))
    return case


def selftest_formats(expect, tmp):
    rng = np.random.default_rng(1)
    fields = {"position": rng.random((37, 2)), "velocity": rng.normal(size=(37, 2)),
              "pressure": rng.normal(size=37), "phase": rng.integers(-1, 2, 37).astype(np.int32),
              "id": np.arange(37, dtype=np.int32)}
    write_vtu(tmp / "a.vtu", 0.25, fields)
    back = read_vtu(tmp / "a.vtu")
    same = all(np.array_equal(back[k][:, :2] if back[k].ndim == 2 else back[k], v) for k, v in fields.items())
    expect(same and np.all(back["position"][:, 2] == 0) and back["phase"].dtype == np.int32
           and len(back["types"]) == 37, "VTU written in the solver's layout reads back bit for bit")
    raw = base64.b64decode(vtu_block(np.arange(5, dtype="<f8")))
    expect(int(np.frombuffer(raw[:4], "<u4")[0]) == 40 and len(raw) == 44,
           "binary block: UInt32 byte count, then the bytes")
    write_pvd(tmp, [(0.1500002, "b.vtu"), (0.0, "a.vtu"), (0.05004, "c.vtu")])
    expect([t for t, _ in snapshots(tmp)] == [0.0, 0.05004, 0.1500002] and snapshot_at(tmp, 0.0)[1] == 0.0,
           "particles.pvd: entries by time, the nearest to a nominal time")


def selftest_exact(expect):
    y = np.linspace(0.0, 1.0, 41)
    inner = y[(y > 0.05) & (y < 0.95)]
    couette = lambda y, t, Re=1.0, U=1.0: couette_u(y, t, U, 1.0, Re)
    expect(np.abs(couette(inner, 0.0)).max() < 2e-3, "couette: u = 0 inside at t = 0")
    expect(np.abs(couette(y, 50.0) - y).max() < 1e-12, "couette: u = U y/H at large t")
    expect(abs(couette(np.array([1.0]), 0.1)[0] - 1.0) < 1e-12 and abs(couette(np.array([0.0]), 0.1)[0]) < 1e-12,
           "couette: wall values 0 and U")
    expect(np.abs(couette(inner, 0.3, Re=5.0, U=2.0) - 2 * couette(inner, 0.06)).max() < 1e-12,
           "couette: linear in U, a function of t/Re")
    h, dt, t = 1e-3, 1e-6, 0.1

    def residual(u, y, force, Re):  # u_t - (force + u_yy/Re), central differences
        ut = (u(y, t + dt) - u(y, t - dt)) / (2 * dt)
        uyy = (u(y + h, t) - 2 * u(y, t) + u(y - h, t)) / h ** 2
        return np.abs(ut - force - uyy / Re).max() / np.abs(ut).max()
    for Re in (1.0, 10.0):
        expect(residual(lambda y, t: couette(y, t, Re), inner, 0.0, Re) < 1e-4,
               f"couette: u_t = u_yy/Re (Re = {Re:g})")
    expect(np.abs(poiseuille_u(y, 0.0, 8.0, 1.0, 1.0)).max() < 1e-6, "poiseuille: u = 0 at t = 0")
    expect(np.abs(poiseuille_u(y, 50.0, 8.0, 1.0, 1.0) - 4 * y * (1 - y)).max() < 1e-12,
           "poiseuille: the parabola at large t")
    expect(poiseuille_centreline(8.0, 1.0, 1.0) == 1.0
           and abs(poiseuille_u(np.array([0.5]), 50.0, 8.0, 1.0, 1.0)[0] - 1.0) < 1e-12,
           "poiseuille: centreline speed F Re H^2/8 = 1")
    for Re, H in ((1.0, 1.0), (20.0, 2.0)):
        F = 8.0 / (Re * H * H)
        expect(residual(lambda y, t: poiseuille_u(y, t, F, H, Re), inner * H, F, Re) < 1e-4,
               f"poiseuille: u_t = F + u_yy/Re (Re = {Re:g}, H = {H:g})")
    g = (np.arange(200) + 0.5) / 200
    X, Y = np.meshgrid(g, g)
    ke = [0.5 * np.mean(np.square(taylor_green_velocity(X, Y, t, 100.0)).sum(axis=0)) for t in (0.0, 1.0)]
    expect(abs(ke[0] - taylor_green_ke(0.0, 100.0, 1.0)) < 1e-12
           and abs(math.log(ke[1] / ke[0]) - taylor_green_ke_rate(100.0)) < 1e-12,
           "taylor_green: KE = 1/4 at t = 0, decays at -16 pi^2/Re")
    e, tg = 1e-6, lambda x, y: taylor_green_velocity(x, y, 0.3, 100.0)
    div = ((tg(X + e, Y)[0] - tg(X - e, Y)[0]) + (tg(X, Y + e)[1] - tg(X, Y - e)[1])) / (2 * e)
    expect(np.abs(div).max() < 1e-8, "taylor_green: divergence-free")
    q = np.random.default_rng(4).uniform(0.1, 0.9, (40, 3))
    duct = lambda p, t: duct_u(p, t, 8.0, 1.0, 2.0)
    expect(np.abs(duct(q, 0.0)).max() == 0.0 and abs(duct_centreline(1.0, 1.0, 1.0) - 0.0736714) < 1e-6,
           "duct: u = 0 at t = 0, steady centreline speed 0.0736714 F Re H^2")
    walls = np.array([[0.3, 0.0, 0.4], [0.3, 1.0, 0.7], [0.3, 0.2, 0.0], [0.3, 0.6, 1.0]])
    expect(np.abs(duct(walls, 0.3)).max() < 1e-12, "duct: u = 0 on the four walls")
    e3, dt3 = 1e-3, 1e-6
    shift = lambda k, d: q + d * np.eye(3)[k]

    def forcing(t):  # u_t - (u_yy + u_zz)/Re: the series of the force F, the same at every time
        ut = (duct(q, t + dt3) - duct(q, t - dt3)) / (2 * dt3)
        return ut - sum((duct(shift(k, e3), t) - 2 * duct(q, t) + duct(shift(k, -e3), t)) / e3 ** 2 for k in (1, 2)) / 2.0
    expect(np.abs(forcing(0.02) - forcing(0.2)).max() < 1e-3 and np.abs(forcing(0.05) / 8.0 - 1.0).max() < 0.05,
           "duct: u_t - (u_yy + u_zz)/Re is the same at every time, the force F (to the series' truncation)")
    b = lambda p: beltrami_velocity(p, 0.2, 100.0)
    grad = [(b(shift(k, e3)) - b(shift(k, -e3))) / (2 * e3) for k in range(3)]  # grad[k][:, i] = d u_i / d x_k
    curl = np.column_stack([grad[1][:, 2] - grad[2][:, 1], grad[2][:, 0] - grad[0][:, 2], grad[0][:, 1] - grad[1][:, 0]])
    expect(np.abs(sum(grad[k][:, k] for k in range(3))).max() < 1e-6 and np.abs(curl - 2 * math.pi * b(q)).max() < 1e-4,
           "beltrami: divergence-free, curl u = k u")
    g3 = (np.arange(40) + 0.5) / 40
    cube = np.column_stack([c.ravel() for c in np.meshgrid(g3, g3, g3)])
    ke3 = [0.5 * np.mean(np.square(beltrami_velocity(cube, t, 100.0)).sum(axis=1)) for t in (0.0, 1.0)]
    expect(abs(ke3[0] - beltrami_ke(0.0, 100.0, 1.0)) < 1e-12
           and abs(math.log(ke3[1] / ke3[0]) - beltrami_ke_rate(100.0)) < 1e-12,
           "beltrami: KE = 3/2 at t = 0, decays at -2 k^2/Re")
    cube_ref = read_cube_reference()
    expect(len(cube_ref) == 2 and cube_ref[0][1:] == (-0.21361, 0.47702, -0.24971, 0.81026),
           "cubic cavity reference: two sources, Oueslati et al.'s extrema first")
    ghia = read_ghia()
    expect(len(ghia["u"][0]) == 17 and len(ghia["v"][0]) == 17 and ghia["u"][1][-1] == 1.0
           and ghia["v"][1][0] == 0.0 and ghia["u"][1].min() == -0.21090 and ghia["v"][1].min() == -0.24533,
           "ghia: 17 + 17 points, wall values, extrema -0.21090 (u) and -0.24533 (v)")


def selftest_analysis(expect):
    case = read_case("taylor_green")
    xy = lattice(case, 20)
    expect(np.allclose(nearest_neighbour_distances(xy, period(case)) * 20, 1.0),
           "nearest neighbour on a periodic lattice: dx everywhere")
    expect(np.allclose(nearest_neighbour_distances(np.array([[0.01, 0.5], [0.99, 0.5], [0.5, 0.5]]), (1.0, 0.0)),
                       [0.02, 0.02, 0.49]), "nearest neighbour: minimum image across a periodic side only")
    points = np.array([[0.5, 0.5], [0.325, 0.6]])  # a cell corner, an edge midpoint: symmetric neighbourhoods
    linear = lambda p: 0.3 + 2.0 * p[:, 0] - 0.7 * p[:, 1]
    expect(np.allclose(shepard(points, xy, linear(xy), 2.0 / 20), linear(points), atol=1e-12),
           "Shepard average: exact for a linear field on a symmetric neighbourhood")


def selftest_case(expect, tmp, name, resolution, bad, rng):
    """One check on synthetic output: the exact solution passes (and is plotted), one perturbed by `bad`
    fails; -> the exact output's rows and diagnostics."""
    results = []
    for perturb in (0.0, bad):
        run_dir, plot = tmp / name / f"r{resolution}_{perturb:g}", tmp / f"{name}_{perturb:g}.png"
        case = fake_case_run(name, resolution, run_dir, perturb, rng)
        results.append(CASES[name].check(run_dir, case, resolution, plot))
    (good, good_diagnostics), (perturbed, _) = results
    expect(all(r.passed for r in good) and (tmp / f"{name}_0.png").exists(),
           f"{name}: exact synthetic output passes (errors {', '.join(f'{r.error:.2g}' for r in good)}), plotted")
    expect(not all(r.passed for r in perturbed), f"{name}: perturbed synthetic output fails")
    return good, good_diagnostics


def selftest_checks(expect, tmp, paths):
    """Each check on synthetic output: the exact solution passes, a perturbed one fails."""
    rng = np.random.default_rng(2)
    rows, diagnostics = [], []
    for name, resolution, bad in (("couette", 40, 0.02), ("poiseuille", 40, 0.02), ("taylor_green", 50, -0.05),
                                  ("lid_cavity", 100, 0.1)):
        good, good_diagnostics = selftest_case(expect, tmp, name, resolution, bad, rng)
        rows += good
        diagnostics += good_diagnostics
        shutil.copy(tmp / f"{name}_0.png", paths.figures / f"{name}.png")
    expect(any("shifting" in d[1] and d[2] == "0.06" for d in diagnostics),
           "taylor_green: shifting coefficient 0.06 reported")
    expect([r.quantity.endswith(f"t = {t:g}") for r, t in zip(rows, CHANNEL_TIMES)] == [True] * 3,
           "couette: one row per check time")
    return rows, diagnostics


def selftest_checks_3d(expect, tmp, paths):
    """The 3D checks on synthetic output, as selftest_checks (their rows are not merged into the summary)."""
    rng = np.random.default_rng(3)
    for name, resolution, bad in (("couette_3d", 12, 0.02), ("duct_poiseuille", 12, 0.02), ("beltrami", 16, -0.05),
                                  ("cubic_cavity", 16, 0.2)):
        selftest_case(expect, tmp, name, resolution, bad, rng)


def selftest_outputs(expect, paths, rows, diagnostics):
    merge(paths.summary, SUMMARY_HEADER, summary_rows(rows), list(CASES))
    merge(paths.summary, SUMMARY_HEADER, summary_rows([Row("couette", "run failed: exit 3 (numerical failure)")]),
          ["couette"])
    merge(paths.diagnostics, DIAGNOSTICS_HEADER, [list(d) for d in diagnostics], list(CASES))
    written = read_csv(paths.summary)
    expect(list(written[0]) == SUMMARY_HEADER and written[0]["pass"] == "false"
           and [r["case"] for r in written] == ["couette"] + ["poiseuille"] * 3 + ["taylor_green"] + ["lid_cavity"] * 3
           and {r["pass"] for r in written[1:]} == {"true"},
           "summary.csv: the columns, true/false, a partial run replaces only its own cases, order kept")
    orders = observed_orders([(40, 0.0025), (10, 0.04), (20, 0.01)])
    expect([r for r, _, _ in orders] == [10, 20, 40] and orders[0][2] is None
           and all(abs(p - 2.0) < 1e-12 for _, _, p in orders[1:]), "observed order 2 from errors 0.04, 0.01, 0.0025")
    quantity = rows[0].quantity
    write_csv(paths.convergence, CONVERGENCE_HEADER,
              [["couette", quantity, r, e, "" if p is None else f"{p:.2f}"] for r, e, p in orders])
    convergence_plot(paths)
    write_docs(paths)
    page = paths.page.read_text()
    expect("| couette | run failed" in page and "## Convergence" in page and "| 40 | 0.0025 | 2.00 |" in page
           and "![lid_cavity](verification/lid_cavity.png)" in page and "## How each case is checked" in page
           and (paths.figures / "convergence.png").exists(),
           "docs/verification.md: the table, plots, how each case is checked, the convergence section")
    studies = STUDIES_MARKER + "\n\nA study written by hand.\n"
    paths.page.write_text(page + "\n" + studies)
    write_docs(paths)
    expect(paths.page.read_text() == page + "\n" + studies,
           "docs/verification.md: a rewrite keeps the part written by hand, once")


def selftest_morison(expect, tmp):
    """The oscillating cylinder's check on a force history that is Morison's form: Dütsch et al.'s
    coefficients pass, a drag 10 % higher fails, a force growing 5 % a cycle is not periodic (None: either)."""
    case = {"bodies": [{"diameter": 1.0, "velocity": [OSCILLATION_VELOCITY, "0"]}]}
    t = np.arange(1, 3001) * 0.01  # six periods of T = 5
    for label, c_d, growth, passes in (("exact", morison.DUTSCH_DRAG, 0.0, (True, True, True)),
                                       ("drag", 1.1 * morison.DUTSCH_DRAG, 0.0, (False, True, True)),
                                       ("growing", morison.DUTSCH_DRAG, 0.05, (None, None, False))):
        run_dir = tmp / f"morison_{label}"
        run_dir.mkdir()
        mid = t - 0.005
        force = morison.morison_force(mid, c_d, morison.DUTSCH_INERTIA, OSCILLATION_FREQUENCY)
        force *= (1.0 + growth) ** (mid * OSCILLATION_FREQUENCY)
        write_csv(run_dir / "history.csv", ["step", "t", "dt", "fx0"],
                  [[i + 1, f"{ti:.10g}", 0.01, f"{f:.12g}"] for i, (ti, f) in enumerate(zip(t, force))])
        rows, _ = check_oscillating_cylinder(run_dir, case, 12)
        expect(all(want is None or r.passed == want for r, want in zip(rows, passes)),
               f"oscillating_cylinder, {label}: C_d, C_i, periodicity pass as {passes} "
               f"(errors {', '.join(f'{r.error:.2g}' for r in rows)})")


def command_selftest(args):
    expect = Expect()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        paths = Paths(results=tmp / "results", docs=tmp / "docs")
        paths.results.mkdir(parents=True)
        paths.figures.mkdir(parents=True)
        selftest_formats(expect, tmp)
        selftest_exact(expect)
        selftest_analysis(expect)
        rows, diagnostics = selftest_checks(expect, tmp, paths)
        selftest_checks_3d(expect, tmp, paths)
        selftest_morison(expect, tmp)
        selftest_outputs(expect, paths, rows, diagnostics)
    print(f"selftest: {'all passed' if not expect.failures else f'{len(expect.failures)} failed'}")
    return 1 if expect.failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("what", choices=["run", "convergence", "check", "docs", "selftest"])
    parser.add_argument("case_and_run", nargs="*", help="check: the case's name and the run's directory")
    parser.add_argument("--cases", default="", help=f"comma-separated, of {','.join(CASES)} (default: all)")
    parser.add_argument("--isph", default=str(ROOT / "build" / "isph"))
    parser.add_argument("--jobs", type=int, default=2, help="runs side by side (default 2)")
    parser.add_argument("--reuse", action="store_true", help="run: keep completed runs newer than isph and the case")
    parser.add_argument("--force", action="store_true", help="convergence: rerun completed runs too")
    args = parser.parse_args()
    if args.what == "docs":
        write_docs(Paths())
        return 0
    commands = {"run": command_run, "convergence": command_convergence, "check": command_check,
                "selftest": command_selftest}
    return commands[args.what](args)


if __name__ == "__main__":
    sys.exit(main())
