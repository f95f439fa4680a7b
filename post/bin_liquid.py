#!/usr/bin/env python3
"""Bin liquid, bridges and velocities of split-bottom runs on an (x, z) or (r, z) grid.

Linear cell (``--geometry linear``): bins in x (across the slit) and z; the
grid extends over the whole box length L_y (periodic) in y. Circular cell
(``--geometry circular``): bins in r (distance from the axis) and z over the
simulated sector (angle ``--sector-angle``).

Per bin and per time window (all snapshots with from <= step <= to; sums are
pooled over the window's snapshots):
  liquid_content      sum of c_liquid of the grains whose centre is in the bin,
                      divided by the bin volume [m^3 liquid / m^3]
  liquid_per_solid    the same sum divided by the grains' solid volume
  bridge_volume_mean  Q_b: mean volume of the bridges whose contact point is in the bin [m^3]
  n_bridges           bridges per snapshot in the bin
  velocity            mean v_y (linear) or v_phi (circular) of the grains [m/s]
  gamma_dot           |gamma_dot| of the binned velocity field [1/s]:
                      |gamma_dot| = sqrt(0.5 g_ij g_ij), g_ij = dv_i/dx_j + dv_j/dx_i
                      (= sqrt(2 D:D), Jop et al. 2006). For v = v_y(x, z) e_y this is
                      sqrt((dv_y/dx)^2 + (dv_y/dz)^2); for v = v_phi(r, z) e_phi it is
                      sqrt((r d(v_phi/r)/dr)^2 + (dv_phi/dz)^2). Simple shear v_y = G x gives G.
Derivatives: central differences between neighbouring bin centres, one-sided
next to empty bins and at the grid edges. With ``--rate-refine N`` (N > 1) the
velocity is binned on N times finer bins in x (or r), |gamma_dot| taken there
and averaged over the fine bins of each bin weighted by their grain counts (the
same grains whose liquid the bin holds), so that a band a few bins wide keeps
its peak rate; ``gamma_dot_coarse`` is the rate of the bins themselves.
With ``--rate-from erf`` one erf band, its centre and width quadratic in z
and one pair of plateaus (shear_band.fit_band_field), is fitted to the (fine)
bins' velocity (v_y, or omega in the circular cell) of each window, weighted by
their grains, and |gamma_dot| is its analytic rate averaged over each bin's
volume: a smooth field without the noise floor that bin-averaged velocities of
a few grains give outside the band (differences of neighbouring bins amplify
the velocity noise by 1 / bin size, r d(omega)/dr by r / bin width, about 100
in the paper's sector), which the continuum equation would turn into liquid
drawn to the quieter bins (its steady state has |gamma_dot| q uniform).
With ``rate_pooled`` (BinSettings; the pipeline's --rate-average pooled) every window takes
|gamma_dot| from the velocities of all snapshots of the run's span pooled: the time-averaged
field, for runs whose rattling is large against the drive (slow runs).

Writes one CSV row per bin per window (SI units) and a quick-look PNG.
"""

import argparse
import math
import sys
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

import numpy as np

import dumpio
import shear_band
from postutil import (HelpFormatter, PostError, add_progress_options, parse_range, parse_windows,
                      require_columns, run_main, write_csv)

GEOMETRIES = ("linear", "circular")

#: Default dimensions of the cells [m] (doc/physics.md section 4).
LINEAR_SLIT = 0.025
CIRCULAR_R_INNER = 0.100
CIRCULAR_R_SLIT = 0.150
CIRCULAR_R_OUTER = 0.180


@dataclass(frozen=True)
class Grid:
    """A rectangular grid of bins in (a, z); a = x (linear) or r (circular).

    ``depth`` is the cell's extent in the third direction: the length L_y (m)
    for the linear cell, the sector angle (rad) for the circular cell.
    Bins are half-open: a_lo <= a < a_hi, z_lo <= z < z_hi.
    """
    geometry: str
    a_edges: np.ndarray
    z_edges: np.ndarray
    depth: float

    @property
    def a_name(self):
        """'x' (linear) or 'r' (circular)."""
        return "x" if self.geometry == "linear" else "r"

    @property
    def shape(self):
        return (len(self.a_edges) - 1, len(self.z_edges) - 1)

    @property
    def a_centres(self):
        return 0.5 * (self.a_edges[1:] + self.a_edges[:-1])

    @property
    def z_centres(self):
        return 0.5 * (self.z_edges[1:] + self.z_edges[:-1])

    def volumes(self):
        """Bin volumes [m^3], shape (na, nz)."""
        dz = np.diff(self.z_edges)
        if self.geometry == "linear":
            return np.outer(np.diff(self.a_edges), dz) * self.depth
        ring = 0.5 * self.depth * (self.a_edges[1:] ** 2 - self.a_edges[:-1] ** 2)
        return np.outer(ring, dz)

    def locate(self, a, z):
        """Flat bin index of each point and a mask of the points inside the grid."""
        ia = np.searchsorted(self.a_edges, a, side="right") - 1
        iz = np.searchsorted(self.z_edges, z, side="right") - 1
        na, nz = self.shape
        inside = (ia >= 0) & (ia < na) & (iz >= 0) & (iz < nz)
        return np.where(inside, ia * nz + iz, 0), inside


def uniform_edges(lo, hi, width, name="bins"):
    """Edges lo, lo+w, ... covering [lo, hi] (hi rounded up to a whole bin)."""
    if width <= 0:
        raise PostError("%s: bin size must be positive" % name)
    if not (np.isfinite(lo) and np.isfinite(hi)) or hi <= lo:
        raise PostError("%s: bad range %g..%g m" % (name, lo, hi))
    n = (hi - lo) / width
    n = int(round(n)) if abs(n - round(n)) < 1e-6 * max(n, 1) else int(math.ceil(n))
    return lo + width * np.arange(n + 1)


def grain_coordinates(cols, geometry, axis=(0.0, 0.0)):
    """Return (a, z, velocity, omega) of grains or points.

    Linear: a = x, velocity = v_y, omega = NaN. Circular: a = r from the axis
    (axis = (x0, y0)), velocity = v_phi = (dx v_y - dy v_x) / r, omega = v_phi / r.
    Velocities are NaN when the columns are absent.
    """
    n = len(cols["x"])
    if geometry == "linear":
        v = cols["vy"] if "vy" in cols else np.full(n, np.nan)
        return cols["x"], cols["z"], v, np.full(n, np.nan)
    dx = cols["x"] - axis[0]
    dy = cols["y"] - axis[1]
    r = np.hypot(dx, dy)
    if "vx" in cols and "vy" in cols:
        with np.errstate(invalid="ignore", divide="ignore"):
            vphi = (dx * cols["vy"] - dy * cols["vx"]) / r
            omega = vphi / r
    else:
        vphi = np.full(n, np.nan)
        omega = np.full(n, np.nan)
    return r, cols["z"], vphi, omega


def sector_span(x, y, axis=(0.0, 0.0)):
    """Angular span (rad) of points around the axis: 2 pi minus the largest gap."""
    phi = np.sort(np.arctan2(y - axis[1], x - axis[0]))
    if len(phi) < 2:
        return 2 * math.pi
    gaps = np.diff(np.concatenate([phi, [phi[0] + 2 * math.pi]]))
    return 2 * math.pi - gaps.max()


ATOM_SUMS = ("n", "liquid", "solid", "v", "omega", "nv", "nomega")
BRIDGE_SUMS = ("n", "volume")


def atom_sums(grid, cols, geometry, axis=(0.0, 0.0)):
    """Per-bin sums of one atoms snapshot (dict of arrays of shape grid.shape)."""
    a, z, v, omega = grain_coordinates(cols, geometry, axis)
    idx, inside = grid.locate(a, z)
    idx = idx[inside]
    nb = grid.shape[0] * grid.shape[1]

    def bsum(w):
        return np.bincount(idx, weights=w, minlength=nb).reshape(grid.shape)

    n = len(a)
    liquid = cols["liquid"] if "liquid" in cols else np.zeros(n)
    solid = (4.0 / 3.0) * math.pi * cols["radius"] ** 3 if "radius" in cols else np.zeros(n)
    v_ok = np.isfinite(v)
    om_ok = np.isfinite(omega)
    return {
        "n": bsum(np.ones(inside.sum())),
        "liquid": bsum(liquid[inside]),
        "solid": bsum(solid[inside]),
        "v": bsum(np.where(v_ok, v, 0.0)[inside]),
        "nv": bsum(v_ok[inside].astype(float)),
        "omega": bsum(np.where(om_ok, omega, 0.0)[inside]),
        "nomega": bsum(om_ok[inside].astype(float)),
    }


def bridge_sums(grid, cols, geometry, axis=(0.0, 0.0)):
    """Per-bin sums of one bridges snapshot: count and volume."""
    a, z, _, _ = grain_coordinates({"x": cols["x"], "y": cols["y"], "z": cols["z"]}, geometry, axis)
    idx, inside = grid.locate(a, z)
    idx = idx[inside]
    nb = grid.shape[0] * grid.shape[1]
    return {
        "n": np.bincount(idx, minlength=nb).reshape(grid.shape).astype(float),
        "volume": np.bincount(idx, weights=cols["volume"][inside], minlength=nb).reshape(grid.shape),
    }


def masked_derivative(f, centres, axis):
    """Derivative of f along ``axis`` from bin-centre differences.

    Central where both neighbours are finite, one-sided where only one is,
    NaN where f or both neighbours are NaN.
    """
    f = np.moveaxis(np.asarray(f, dtype=float), axis, 0)
    c = np.asarray(centres, dtype=float)
    out = np.full(f.shape, np.nan)
    n = f.shape[0]
    if n < 2:
        return np.moveaxis(out, 0, axis)
    shape = (n,) + (1,) * (f.ndim - 1)
    cc = c.reshape(shape)
    fwd = np.full(f.shape, np.nan)
    bwd = np.full(f.shape, np.nan)
    fwd[:-1] = (f[1:] - f[:-1]) / (cc[1:] - cc[:-1])
    bwd[1:] = fwd[:-1]
    cen = np.full(f.shape, np.nan)
    cen[1:-1] = (f[2:] - f[:-2]) / (cc[2:] - cc[:-2])
    ok = np.isfinite(f)
    out = np.where(np.isfinite(cen), cen, np.where(np.isfinite(fwd), fwd, bwd))
    out[~ok] = np.nan
    return np.moveaxis(out, 0, axis)


def strain_rate(grid, velocity, omega=None):
    """|gamma_dot| and its two components on the grid.

    Returns (gamma_dot, g_a, g_z) with, linear: g_a = dv_y/dx, g_z = dv_y/dz;
    circular: g_a = r d(omega)/dr (omega = v_phi/r, binned), g_z = dv_phi/dz;
    gamma_dot = sqrt(g_a^2 + g_z^2) = sqrt(0.5 g_ij g_ij), see the module doc.
    """
    if grid.geometry == "linear":
        g_a = masked_derivative(velocity, grid.a_centres, 0)
    else:
        if omega is None:
            omega = velocity / grid.a_centres[:, None]
        g_a = grid.a_centres[:, None] * masked_derivative(omega, grid.a_centres, 0)
    g_z = masked_derivative(velocity, grid.z_centres, 1)
    return np.hypot(g_a, g_z), g_a, g_z


@dataclass
class WindowResult:
    """Binned fields of one time window; arrays have the grid's shape."""
    index: int
    bounds: Tuple[Optional[int], Optional[int]]
    atom_steps: List[int]
    bridge_steps: List[int]
    fields: dict = field(default_factory=dict)

    @property
    def steps(self):
        return self.atom_steps if self.atom_steps else self.bridge_steps


RATE_SOURCES = ("bins", "erf")


def band_field_rate(grid, field, n_sub=(12, 4)):
    """|gamma_dot| of a fitted band field (shear_band.BandField) averaged over each bin's
    volume (n_sub points per bin in a and z, weighted by r in the circular cell)."""
    na, nz = grid.shape
    sa, sz = n_sub
    fa = (np.arange(sa) + 0.5) / sa
    fz = (np.arange(sz) + 0.5) / sz
    ea, ez = grid.a_edges, grid.z_edges
    a = (ea[:-1, None] + np.diff(ea)[:, None] * fa[None, :])            # (na, sa)
    z = (ez[:-1, None] + np.diff(ez)[:, None] * fz[None, :])            # (nz, sz)
    A = np.broadcast_to(a[:, :, None, None], (na, sa, nz, sz))
    Z = np.broadcast_to(z[None, None, :, :], (na, sa, nz, sz))
    du_da, du_dz = field.gradients(A, Z)
    if grid.geometry == "linear":
        g = np.hypot(du_da, du_dz)
        w = np.ones_like(g)
    else:       # u = omega: r d(omega)/dr and d(omega r)/dz
        g = A * np.hypot(du_da, du_dz)
        w = A
    return (g * w).sum(axis=(1, 3)) / w.sum(axis=(1, 3))


def window_rate(grid, velocity, omega, n_grains, source, fit_grid=None, fit_fields=None):
    """|gamma_dot| of one window on ``grid``: 'bins' differentiates the binned velocity
    (returns (rate, None)); 'erf' fits one smooth band (shear_band.fit_band_field) to the
    velocity of ``fit_grid`` (default ``grid``; ``fit_fields`` = (velocity, omega, grains)
    there) and averages its analytic rate over each bin (returns (rate, BandField)); NaN
    where the window holds no grain. Where the fit fails (e.g. the state at rest, without a
    band) the binned rate is returned with the failed BandField (``ok`` False, a message)."""
    om = omega if grid.geometry == "circular" else None
    g, _, _ = strain_rate(grid, velocity, om)
    if source == "bins":
        return g, None
    if source not in RATE_SOURCES:
        raise PostError("unknown rate source %r (expected one of %s)" % (source, ", ".join(RATE_SOURCES)))
    fg = fit_grid or grid
    v, o, n = fit_fields if fit_fields is not None else (velocity, om, n_grains)
    u = v if grid.geometry == "linear" else o
    A, Z = np.meshgrid(fg.a_centres, fg.z_centres, indexing="ij")
    field = shear_band.fit_band_field(A, Z, u, weight=n)
    if not field.ok:
        return g, field
    return np.where(n_grains > 0, band_field_rate(grid, field), np.nan), field


def combine_window(grid, index, bounds, atom_records, bridge_records, fine_records=None, refine=1,
                   rate_source="bins"):
    """Turn per-snapshot sums (dicts step -> sums) of one window into fields.

    ``fine_records`` (per-snapshot sums on the grid refined ``refine`` times in a) give
    |gamma_dot| from the finer velocity bins (see the module doc); ``rate_source`` 'erf'
    takes it from one erf band fitted to the window's velocity (window_rate)."""
    vol = grid.volumes()
    nan = np.full(grid.shape, np.nan)
    na_ = len(atom_records)
    nb_ = len(bridge_records)
    f = {}
    with np.errstate(invalid="ignore", divide="ignore"):
        if na_:
            s = {k: sum(r[k] for r in atom_records.values()) for k in ATOM_SUMS}
            f["n_grains"] = s["n"] / na_
            f["solid_fraction"] = s["solid"] / na_ / vol
            f["liquid_content"] = s["liquid"] / na_ / vol
            f["liquid_per_solid"] = np.where(s["solid"] > 0, s["liquid"] / s["solid"], np.nan)
            f["velocity"] = np.where(s["nv"] > 0, s["v"] / s["nv"], np.nan)
            f["omega"] = np.where(s["nomega"] > 0, s["omega"] / s["nomega"], np.nan)
            f["liquid_total"] = float(s["liquid"].sum() / na_)
        else:
            for k in ("n_grains", "solid_fraction", "liquid_content", "liquid_per_solid",
                      "velocity", "omega"):
                f[k] = nan.copy()
            f["liquid_total"] = float("nan")
        if nb_:
            s = {k: sum(r[k] for r in bridge_records.values()) for k in BRIDGE_SUMS}
            f["n_bridges"] = s["n"] / nb_
            f["bridge_volume_mean"] = np.where(s["n"] > 0, s["volume"] / s["n"], np.nan)
            f["bridge_liquid_content"] = s["volume"] / nb_ / vol
        else:
            for k in ("n_bridges", "bridge_volume_mean", "bridge_liquid_content"):
                f[k] = nan.copy()
    g, ga, gz = strain_rate(grid, f["velocity"], f["omega"] if grid.geometry == "circular" else None)
    f["gamma_dot"], f["gamma_dot_a"], f["gamma_dot_z"] = g, ga, gz
    f["gamma_dot_coarse"] = g
    fs = None
    if fine_records and refine > 1:
        fs = {k: sum(r[k] for r in fine_records.values()) for k in ATOM_SUMS}
    fitted = False
    if rate_source != "bins" and na_:
        fit_grid, fit_fields = (refined(grid, refine), fine_velocity(fs)) if fs else (None, None)
        rate, f["band_field"] = window_rate(grid, f["velocity"], f["omega"], f["n_grains"],
                                            rate_source, fit_grid, fit_fields)
        fitted = f["band_field"].ok
        if fitted:
            f["gamma_dot"] = rate
    if not fitted and fs:  # binned rate (also where the band fit failed: the state at rest)
        f["gamma_dot"] = refined_rate(grid, refine, fs)
    return WindowResult(index, bounds, sorted(atom_records), sorted(bridge_records), f)


def pooled_velocity_window(grid, atom_records, fine_records, refine, rate_source, skip=frozenset()):
    """The time-averaged velocity field: one window of all atoms snapshots but ``skip`` (the
    state at rest), their bin sums added, with its |gamma_dot| (combine_window). The grains'
    rattling, uncorrelated between snapshots, averages out as 1/sqrt(snapshots) there, while
    each window's own field keeps the rattling of its few snapshots."""
    steps = sorted(s for s in atom_records if s not in skip)
    if not steps:
        raise PostError("no sheared atoms snapshot whose velocities could be pooled")
    return combine_window(grid, -1, (steps[0], steps[-1]), {s: atom_records[s] for s in steps}, {},
                          {s: fine_records[s] for s in steps if s in fine_records}, refine, rate_source)


def use_pooled_rate(result, pooled):
    """Give a window the pooled field's |gamma_dot| where the window holds grains (the cells
    the continuum solves on stay the window's); its own rate is kept as gamma_dot_window."""
    f = result.fields
    f["gamma_dot_window"] = f["gamma_dot"]
    has_grains = np.nan_to_num(f["n_grains"]) > 0
    f["gamma_dot"] = np.where(has_grains, pooled.fields["gamma_dot"], np.nan)


def windows_span(windows):
    """(first start, last end) of windows (None: open)."""
    lo = [w[0] for w in windows]
    hi = [w[1] for w in windows]
    return (None if None in lo else min(lo)), (None if None in hi else max(hi))


def in_window(step, bounds):
    lo, hi = bounds
    return (lo is None or step >= lo) and (hi is None or step <= hi)


def equal_count_windows(steps, n):
    """Split sorted snapshot steps into n windows of (nearly) equal count."""
    steps = sorted(set(steps))
    if n < 1:
        raise PostError("--n-windows must be at least 1")
    if len(steps) < n:
        raise PostError("%d snapshot(s) cannot make %d windows" % (len(steps), n))
    parts = np.array_split(np.array(steps), n)
    return [(int(p[0]), int(p[-1])) for p in parts]


@dataclass
class BinSettings:
    """Options of a binning run (lengths in m)."""
    geometry: str = "linear"
    bin_a: float = 2.5e-3
    bin_z: float = 1.0e-3
    a_range: Tuple[Optional[float], Optional[float]] = (None, None)
    z_range: Tuple[Optional[float], Optional[float]] = (None, None)
    depth: Optional[float] = None          # linear: L_y [m]
    sector_angle: Optional[float] = None   # circular [rad]; None = from the grains
    axis: Tuple[float, float] = (0.0, 0.0)
    windows: Optional[List[Tuple[Optional[int], Optional[int]]]] = None
    n_windows: Optional[int] = None
    liquid_column: Optional[str] = None
    bridge_mapping: Optional[dict] = None
    progress: Optional[bool] = None
    r_inner: float = CIRCULAR_R_INNER
    r_outer: float = CIRCULAR_R_OUTER
    rate_refine: int = 1
    rate_source: str = "bins"              # 'bins' or 'erf' (see the module doc)
    skip_steps: frozenset = frozenset()    # snapshots left out (e.g. off the dump grid)
    rate_pooled: bool = False              # every window's |gamma_dot| from all snapshots pooled
    rate_pool_skip: frozenset = frozenset()  # snapshots left out of that pool (the state at rest)


def refined(grid, n):
    """The grid with each x (or r) bin split into n."""
    if n <= 1:
        return grid
    e = grid.a_edges
    fine = np.append((e[:-1, None] + np.diff(e)[:, None] * (np.arange(n)[None, :] / n)).ravel(), e[-1])
    return Grid(grid.geometry, fine, grid.z_edges, grid.depth)


def fine_velocity(fine_sums):
    """(velocity, omega, grains) of summed fine-bin records."""
    with np.errstate(invalid="ignore", divide="ignore"):
        v = np.where(fine_sums["nv"] > 0, fine_sums["v"] / fine_sums["nv"], np.nan)
        om = np.where(fine_sums["nomega"] > 0, fine_sums["omega"] / fine_sums["nomega"], np.nan)
    return v, om, fine_sums["n"]


def refined_rate(grid, n, fine_sums):
    """|gamma_dot| on the bins from the velocity of n times finer bins (see the module doc):
    grain-count weighted mean over each bin's fine bins of the fine-bin rate."""
    fine = refined(grid, n)
    v, om, _ = fine_velocity(fine_sums)
    g, _, _ = strain_rate(fine, v, om if grid.geometry == "circular" else None)
    w = np.where(np.isfinite(g), fine_sums["n"], 0.0)
    na, nz = grid.shape
    num = np.where(np.isfinite(g), g * w, 0.0).reshape(na, n, nz).sum(axis=1)
    den = w.reshape(na, n, nz).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(den > 0, num / den, np.nan)


def make_grid(settings, box, first_cols=None):
    """Build the grid from the settings and the first snapshot's box/columns."""
    geo = settings.geometry
    a_lo, a_hi = settings.a_range
    z_lo, z_hi = settings.z_range
    if geo == "linear":
        a_lo = box.lo[0] if a_lo is None else a_lo
        a_hi = box.hi[0] if a_hi is None else a_hi
        depth = settings.depth if settings.depth is not None else box.hi[1] - box.lo[1]
        if not np.isfinite(depth) or depth <= 0:
            raise PostError("no box bounds in the dump: give --depth-mm")
    else:
        a_lo = settings.r_inner if a_lo is None else a_lo
        a_hi = settings.r_outer if a_hi is None else a_hi
        if settings.sector_angle is not None:
            depth = settings.sector_angle
        elif first_cols is not None and len(first_cols["x"]) > 1:
            depth = sector_span(first_cols["x"], first_cols["y"], settings.axis)
            if depth > 1.9 * math.pi:
                depth = 2 * math.pi
        else:
            depth = 2 * math.pi
    z_lo = box.lo[2] if z_lo is None else z_lo
    z_hi = box.hi[2] if z_hi is None else z_hi
    return Grid(geo, uniform_edges(a_lo, a_hi, settings.bin_a, "--bin-width"),
                uniform_edges(z_lo, z_hi, settings.bin_z, "--bin-height"), float(depth))


def off_grid_steps(steps, first_step=None, every=None):
    """Snapshots off a run's dump grid: the decks dump at multiples of `every` (run.json's
    dump_every) and once at the shear's first step; a snapshot elsewhere (e.g. written at the
    first step of a run continued from a restart file by an older deck) would stand for an
    uneven share of the time in an equal-count window. Without `every`, the grid is the most
    common spacing of the snapshots after the first, if at least three spacings agree."""
    steps = sorted(set(int(s) for s in steps))
    first = steps[0] if first_step is None else int(first_step)
    if every:
        return [s for s in steps if s != first and s % int(every) != 0]
    d = np.diff(steps[1:])
    if len(d) < 3:
        return []
    # the most common spacing, to 1 % (spacings rounded from an even split differ by a step)
    tol = lambda e: max(1.0, 0.01 * e)  # noqa: E731
    counts = [int(np.sum(np.abs(d - e) <= tol(e))) for e in d]
    if max(counts) < 3:
        return []
    every = float(np.median(d[np.abs(d - d[int(np.argmax(counts))]) <= tol(d[int(np.argmax(counts))])]))
    start = steps[1 + next(k for k, e in enumerate(d) if abs(e - every) <= tol(every))]
    off = []
    for s in steps:
        r = (s - start) / every
        if s != first and abs(r - round(r)) * every > tol(every):
            off.append(s)
    return off


def bin_run(settings, atoms=None, bridges=None, bridge_records_out=None, pooled_out=None):
    """Bin atoms and/or bridges dumps; return (grid, list of WindowResult).

    ``atoms``/``bridges`` are dump patterns (or None). Per-snapshot sums are
    kept (they are small), then combined into the requested windows. A dict
    ``bridge_records_out`` receives the per-snapshot bridge sums {step: {"n", "volume"}}
    (for profiles and band ratios of every snapshot from the same single read).
    With ``settings.rate_pooled`` every window's |gamma_dot| is the one of the velocities of
    all atoms snapshots from the first window's start to the last window's end pooled (also
    those between the windows; not ``settings.rate_pool_skip``: pooled_velocity_window); a
    list ``pooled_out`` receives that pooled window.
    """
    if settings.geometry not in GEOMETRIES:
        raise PostError("unknown geometry %r" % settings.geometry)
    if atoms is None and bridges is None:
        raise PostError("give an atoms and/or a bridges dump")
    required_atoms = ("x", "y", "z", "radius", "liquid")
    grid = None
    fine_grid = None
    atom_recs, bridge_recs, fine_recs = {}, {}, {}
    refine = max(1, int(settings.rate_refine or 1))

    def want(step):
        if step in settings.skip_steps:
            return False
        if settings.windows is None:
            return True
        return any(in_window(step, w) for w in settings.windows)

    def want_atoms(step):  # the pool: every snapshot from the first window's start to the last's end
        if settings.rate_pooled and settings.windows is not None and step not in settings.skip_steps:
            return in_window(step, windows_span(settings.windows))
        return want(step)

    if atoms is not None:
        for snap in dumpio.read_atoms(atoms, settings.liquid_column, required=required_atoms,
                                      want=want_atoms, progress=settings.progress,
                                      label="binning atoms"):
            if grid is None:
                grid = make_grid(settings, snap.box, snap.columns)
            if snap.timestep in atom_recs:
                raise PostError("%s: step %d appears twice in the atoms dumps" % (snap.path, snap.timestep))
            atom_recs[snap.timestep] = atom_sums(grid, snap.columns, settings.geometry, settings.axis)
            if refine > 1:
                fine_grid = fine_grid or refined(grid, refine)
                fine_recs[snap.timestep] = atom_sums(fine_grid, snap.columns, settings.geometry, settings.axis)
    if bridges is not None:
        for snap in dumpio.read_bridges(bridges, settings.bridge_mapping, want=want,
                                        progress=settings.progress, label="binning bridges"):
            if grid is None:
                grid = make_grid(settings, snap.box, snap.columns)
            if snap.timestep in bridge_recs:
                raise PostError("%s: step %d appears twice in the bridge dumps" % (snap.path, snap.timestep))
            bridge_recs[snap.timestep] = bridge_sums(grid, snap.columns, settings.geometry, settings.axis)
    if grid is None:
        raise PostError("no snapshot in the selected steps")
    if settings.windows is not None:
        windows = settings.windows
    elif settings.n_windows:
        windows = equal_count_windows(list(atom_recs) or list(bridge_recs), settings.n_windows)
    else:
        windows = [(None, None)]
    results = []
    for k, w in enumerate(windows):
        ar = {s: r for s, r in atom_recs.items() if in_window(s, w)}
        br = {s: r for s, r in bridge_recs.items() if in_window(s, w)}
        if not ar and not br:
            raise PostError("window %s:%s holds no snapshot" % ("" if w[0] is None else w[0],
                                                                "" if w[1] is None else w[1]))
        fr = {s: r for s, r in fine_recs.items() if in_window(s, w)}
        results.append(combine_window(grid, k, w, ar, br, fr, refine, settings.rate_source))
    if settings.rate_pooled:
        pooled = pooled_velocity_window(grid, atom_recs, fine_recs, refine, settings.rate_source,
                                        settings.rate_pool_skip)
        for res in results:
            use_pooled_rate(res, pooled)
        if pooled_out is not None:
            pooled_out.append(pooled)
    if bridge_records_out is not None:
        bridge_records_out.update(bridge_recs)
    return grid, results


# ------------------------------------------- per-snapshot tables (one read) ---

def _a_measure(grid):
    """Measure of each x (or r) bin per unit depth: width (linear) or ring area per radian."""
    e = grid.a_edges
    return np.diff(e) if grid.geometry == "linear" else 0.5 * (e[1:] ** 2 - e[:-1] ** 2)


def _bins_in(grid, ranges):
    c = grid.a_centres
    m = np.zeros(len(c), dtype=bool)
    for lo, hi in ranges:
        m |= (c >= lo) & (c < hi)
    return m


def band_ratio_table(grid, bridge_records, band, outside, z_min):
    """Per bridge snapshot: bridge liquid per volume in the x (or r) bins of ``band`` over that
    in the bins of ``outside`` (liquid_ratio), the same for the bridge number (bridge_ratio),
    over the rows with centre z > z_min; ranges [(lo, hi)] in m, a bin counts when its centre
    is inside. Both ratios are 1 for a uniform cell. Returns a dict of columns."""
    mb, mo = _bins_in(grid, band), _bins_in(grid, outside)
    if not mb.any() or not mo.any():
        raise PostError("band or outside range holds no bin centre (bins %.4g..%.4g mm)"
                        % (grid.a_edges[0] * 1e3, grid.a_edges[-1] * 1e3))
    rows = grid.z_centres > z_min
    meas = _a_measure(grid)
    out = {k: [] for k in ("step", "liquid_band", "liquid_outside", "liquid_ratio", "bridge_ratio")}
    for step in sorted(bridge_records):
        r = bridge_records[step]
        vol = r["volume"][:, rows].sum(axis=1)
        num = r["n"][:, rows].sum(axis=1)
        lb, lo_ = vol[mb].sum() / meas[mb].sum(), vol[mo].sum() / meas[mo].sum()
        nb, no = num[mb].sum() / meas[mb].sum(), num[mo].sum() / meas[mo].sum()
        out["step"].append(step)
        out["liquid_band"].append(lb)
        out["liquid_outside"].append(lo_)
        out["liquid_ratio"].append(lb / lo_ if lo_ > 0 else math.nan)
        out["bridge_ratio"].append(nb / no if no > 0 else math.nan)
    return {k: np.array(v, dtype=float) for k, v in out.items()}


def radial_profile_table(grid, bridge_records, z_min, last=1):
    """Fig. 3's profile: bridge liquid per sample volume vs x (or r), over the rows with centre
    z > z_min up to the highest row holding a bridge, for each of the last ``last`` bridge
    snapshots; returns their mean and standard deviation (columns a, a_lo, a_hi,
    distance_from_outer_wall, content, content_sd, n_snapshots)."""
    steps = sorted(bridge_records)[-max(1, last):]
    if not steps:
        raise PostError("no bridge snapshot")
    rows = grid.z_centres > z_min
    filled = np.zeros(len(rows), dtype=bool)
    for st in steps:
        filled |= bridge_records[st]["n"].sum(axis=0) > 0
    top = np.nonzero(filled)[0].max() if filled.any() else -1
    rows &= np.arange(len(rows)) <= top
    if not rows.any():
        raise PostError("no bridge above z = %.3g mm" % (z_min * 1e3))
    vol = grid.volumes()[:, rows].sum(axis=1)
    prof = np.array([bridge_records[st]["volume"][:, rows].sum(axis=1) / vol for st in steps])
    a = grid.a_name
    return {a: grid.a_centres, a + "_lo": grid.a_edges[:-1], a + "_hi": grid.a_edges[1:],
            "distance_from_outer_wall": grid.a_edges[-1] - grid.a_centres,
            "content": prof.mean(axis=0), "content_sd": prof.std(axis=0),
            "n_snapshots": np.full(len(grid.a_centres), len(steps))}


def solution_radial_profile(solution, a_name, a_outer, z_min, window=None, a_centres=None):
    """Fig. 3's profile of a continuum solution (liquid-continuum's --output CSV: window,
    {a}, z, q0, rate, q_end, ...): for one window (default: the last), the mean of q_end
    (and of q0, the start) over the rows with centre z > z_min up to the highest row the
    solution holds, a cell without a solution (no grains) counting as 0 as an empty bin
    does in radial_profile_table; on the columns a_centres (default: those the solution
    holds), NaN where the solution holds no cell (left out of the fit: no grains or no rate
    in some window); returns {a}, distance_from_outer_wall, content, content_initial."""
    require_columns(solution, ["window", a_name, "z", "q0", "q_end"], "continuum solution")
    w = solution["window"]
    sel = w == (np.nanmax(w) if window is None else window)
    if not sel.any():
        raise PostError("continuum solution: no window %s" % window)
    a_all, z_all = solution[a_name][sel], solution["z"][sel]
    q_end, q0 = solution["q_end"][sel], solution["q0"][sel]
    held = np.isfinite(q_end)
    if not held.any():
        raise PostError("continuum solution: no solved cell in the window")
    z_top = z_all[held].max()
    a_c = np.unique(a_all) if a_centres is None else np.asarray(a_centres, dtype=float)
    zs = np.unique(z_all[(z_all > z_min) & (z_all <= z_top * (1 + 1e-12))])
    if len(zs) == 0:
        raise PostError("continuum solution: no row above z = %.3g mm" % (z_min * 1e3))
    content, start = np.full(len(a_c), np.nan), np.full(len(a_c), np.nan)
    for k, a in enumerate(a_c):
        col = np.isclose(a_all, a, rtol=1e-9, atol=1e-12) & np.isin(z_all, zs)
        if not np.isfinite(q_end[col]).any():
            continue
        content[k] = np.where(np.isfinite(q_end[col]), q_end[col], 0.0).sum() / len(zs)
        start[k] = np.where(np.isfinite(q0[col]), q0[col], 0.0).sum() / len(zs)
    return {a_name: a_c, "distance_from_outer_wall": a_outer - a_c, "content": content,
            "content_initial": start}


#: Order of the CSV columns; {a} is x (linear) or r (circular).
CSV_COLUMNS = ("window", "step_from", "step_to", "step_mean", "time_mean", "n_snapshots",
               "n_bridge_snapshots", "{a}_lo", "{a}_hi", "{a}", "z_lo", "z_hi", "z", "bin_volume",
               "n_grains", "solid_fraction", "liquid_content", "liquid_per_solid", "n_bridges",
               "bridge_volume_mean", "bridge_liquid_content", "velocity", "omega", "gamma_dot",
               "gamma_dot_{a}", "gamma_dot_z", "gamma_dot_coarse", "gamma_dot_per_disp")


def results_table(grid, results, dt=None, wall_speed=None):
    """One row per bin per window as a dict of 1-d arrays (CSV_COLUMNS order)."""
    a = grid.a_name
    na, nz = grid.shape
    ia, iz = np.meshgrid(np.arange(na), np.arange(nz), indexing="ij")
    ia, iz = ia.ravel(), iz.ravel()
    vol = grid.volumes().ravel()
    cols = {c.format(a=a): [] for c in CSV_COLUMNS}
    for res in results:
        steps = res.steps
        nrow = na * nz

        def const(v):
            return np.full(nrow, v)
        step_mean = float(np.mean(steps))
        cols["window"].append(const(res.index).astype(int))
        cols["step_from"].append(const(min(steps)).astype(int))
        cols["step_to"].append(const(max(steps)).astype(int))
        cols["step_mean"].append(const(step_mean))
        cols["time_mean"].append(const(step_mean * dt if dt else np.nan))
        cols["n_snapshots"].append(const(len(res.atom_steps)).astype(int))
        cols["n_bridge_snapshots"].append(const(len(res.bridge_steps)).astype(int))
        cols[a + "_lo"].append(grid.a_edges[ia])
        cols[a + "_hi"].append(grid.a_edges[ia + 1])
        cols[a].append(grid.a_centres[ia])
        cols["z_lo"].append(grid.z_edges[iz])
        cols["z_hi"].append(grid.z_edges[iz + 1])
        cols["z"].append(grid.z_centres[iz])
        cols["bin_volume"].append(vol)
        f = res.fields
        for name in ("n_grains", "solid_fraction", "liquid_content", "liquid_per_solid", "n_bridges",
                     "bridge_volume_mean", "bridge_liquid_content", "velocity", "omega", "gamma_dot"):
            cols[name].append(f[name].ravel())
        cols["gamma_dot_" + a].append(f["gamma_dot_a"].ravel())
        cols["gamma_dot_z"].append(f["gamma_dot_z"].ravel())
        cols["gamma_dot_coarse"].append(f["gamma_dot_coarse"].ravel())
        cols["gamma_dot_per_disp"].append(
            f["gamma_dot"].ravel() / wall_speed if wall_speed else np.full(nrow, np.nan))
    return {k: np.concatenate(v) for k, v in cols.items()}


def plot_window(grid, res, path, title=""):
    """Quick-look PNG: four maps (liquid content, Q_b, velocity, |gamma_dot|)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a_mm = grid.a_edges * 1e3
    z_mm = grid.z_edges * 1e3
    f = res.fields
    panels = [
        (f["liquid_content"] * 100, "liquid content [%]", "viridis"),
        (f["bridge_volume_mean"] * 1e9, r"$Q_b$ [mm$^3$]", "viridis"),
        (f["velocity"] * 1e3, (r"$v_y$" if grid.geometry == "linear" else r"$v_\phi$") + " [mm/s]",
         "coolwarm"),
        (f["gamma_dot"], r"$|\dot\gamma|$ [1/s]", "magma"),
    ]
    aspect = (z_mm[-1] - z_mm[0]) / max(a_mm[-1] - a_mm[0], 1e-9)
    fig, axes = plt.subplots(2, 2, figsize=(11, 2.2 + 6.5 * min(max(aspect, 0.25), 1.2)),
                             constrained_layout=True)
    for ax, (data, label, cmap) in zip(axes.ravel(), panels):
        masked = np.ma.masked_invalid(data.T)
        mesh = ax.pcolormesh(a_mm, z_mm, masked, cmap=cmap, shading="flat")
        fig.colorbar(mesh, ax=ax, label=label)
        ax.set_xlabel(("x" if grid.geometry == "linear" else "r") + " [mm]")
        ax.set_ylabel("z [mm]")
    steps = res.steps
    fig.suptitle("%s window %d (steps %d-%d, %d snapshots)" % (title, res.index, min(steps), max(steps),
                                                               len(steps)))
    fig.savefig(path, dpi=130)
    plt.close(fig)


def build_parser():
    p = argparse.ArgumentParser(
        formatter_class=HelpFormatter,
        prog="bin_liquid.py",
        description="Bin liquid content, bridge volumes, velocities and |gamma_dot| of a "
                    "split-bottom run on an (x, z) (linear) or (r, z) (circular) grid; average "
                    "over the snapshots of time windows. Writes a CSV (one row per bin per "
                    "window, SI units) and a quick-look PNG.",
        epilog="Example: bin_liquid.py --geometry linear --atoms 'run/atoms.*.dump.gz' "
               "--bridges 'run/bridges.*.dump.gz' --windows 0:100000,900000: --csv bins.csv "
               "--png bins.png")
    p.add_argument("--geometry", choices=GEOMETRIES, required=True, help="cell: linear (x, z bins) or circular (r, z)")
    p.add_argument("--atoms", nargs="+", metavar="DUMP",
                   help="atoms dump file(s) or quoted glob(s) (dump custom: id type x y z vx vy vz "
                        "radius c_liquid, any order)")
    p.add_argument("--bridges", nargs="+", metavar="DUMP",
                   help="bridge dump file(s) or glob(s) (dump local of compute liquid/bridge/local)")
    p.add_argument("--bridge-columns", metavar="MAP",
                   help="bridge column mapping, e.g. 'id_i,id_j,x,y,z,volume' or "
                        "'x=3,y=4,z=5,volume=c_br[6]' (default: %s)" % ",".join(dumpio.BRIDGE_COLUMNS))
    p.add_argument("--liquid-column", help="atoms column with the liquid per grain (default c_liquid)")
    p.add_argument("--bin-width-mm", type=float, default=2.5, help="bin size in x or r [mm]")
    p.add_argument("--bin-height-mm", type=float, default=1.0, help="bin size in z [mm]")
    p.add_argument("--a-range-mm", metavar="LO:HI",
                   help="binned range in x or r [mm] (default: box in x; 100:180 for circular)")
    p.add_argument("--z-range-mm", metavar="LO:HI", help="binned range in z [mm] (default: box)")
    p.add_argument("--depth-mm", type=float, help="linear: cell length L_y [mm] (default: box)")
    p.add_argument("--sector-angle", default="auto",
                   help="circular: simulated sector angle [rad], or 'auto' = angular span of the "
                        "grains of the first snapshot (default), or 'full' = 2 pi")
    p.add_argument("--axis-mm", default="0,0", metavar="X,Y", help="circular: axis position [mm]")
    p.add_argument("--from-step", type=int, help="one window: first step")
    p.add_argument("--to-step", type=int, help="one window: last step")
    p.add_argument("--windows", metavar="A:B,C:D", help="several windows (inclusive step ranges)")
    p.add_argument("--n-windows", type=int, help="split the snapshots into N windows of equal count")
    p.add_argument("--rate-refine", type=int, default=1,
                   help="take |gamma_dot| from velocity bins N times finer in x or r, averaged "
                        "back onto the bins (see above)")
    p.add_argument("--rate-from", choices=RATE_SOURCES, default="bins",
                   help="|gamma_dot| from the binned velocity itself, or from the erf fit of each "
                        "row of it (see above)")
    p.add_argument("--dt", type=float, help="timestep size [s] (adds time_mean)")
    p.add_argument("--wall-speed", type=float,
                   help="relative speed V of the two bottom halves [m/s] (linear) or of the rim at "
                        "the slit (circular); adds gamma_dot_per_disp = |gamma_dot|/V [1/m]")
    p.add_argument("--csv", default="bins.csv", help="output CSV")
    p.add_argument("--png", default="bins.png", help="quick-look PNG ('' for none)")
    p.add_argument("--plot-window", default="last", help="window shown in the PNG: first, last, N")
    add_progress_options(p)
    return p


def settings_from_args(args):
    """BinSettings from parsed command-line options."""
    windows = None
    given = sum(x is not None for x in (args.windows, args.n_windows)) + \
        (args.from_step is not None or args.to_step is not None)
    if given > 1:
        raise PostError("use only one of --from-step/--to-step, --windows, --n-windows")
    if args.windows:
        windows = parse_windows(args.windows)
    elif args.from_step is not None or args.to_step is not None:
        windows = [(args.from_step, args.to_step)]
    if args.sector_angle in ("auto", None):
        sector = None
    elif args.sector_angle == "full":
        sector = 2 * math.pi
    else:
        try:
            sector = float(args.sector_angle)
        except ValueError:
            raise PostError("--sector-angle %r: expected a number, auto or full" % args.sector_angle) from None
    try:
        axis = tuple(float(v) * 1e-3 for v in args.axis_mm.split(","))
        assert len(axis) == 2
    except (ValueError, AssertionError):
        raise PostError("--axis-mm %r: expected X,Y" % args.axis_mm) from None
    return BinSettings(
        geometry=args.geometry, bin_a=args.bin_width_mm * 1e-3, bin_z=args.bin_height_mm * 1e-3,
        a_range=parse_range(args.a_range_mm, 1e-3, "--a-range-mm"),
        z_range=parse_range(args.z_range_mm, 1e-3, "--z-range-mm"),
        depth=args.depth_mm * 1e-3 if args.depth_mm else None, sector_angle=sector, axis=axis,
        windows=windows, n_windows=args.n_windows, liquid_column=args.liquid_column,
        bridge_mapping=dumpio.parse_bridge_columns(args.bridge_columns), progress=args.progress,
        rate_refine=getattr(args, "rate_refine", 1) or 1,
        rate_source=getattr(args, "rate_from", None) or "bins")


def main(argv=None):
    args = build_parser().parse_args(argv)
    settings = settings_from_args(args)
    grid, results = bin_run(settings, args.atoms, args.bridges)
    table = results_table(grid, results, args.dt, args.wall_speed)
    write_csv(args.csv, table)
    na, nz = grid.shape
    print("binned %d window(s) on %d x %d bins (%s %.4g..%.4g mm, z %.4g..%.4g mm, %s %.4g %s) -> %s"
          % (len(results), na, nz, grid.a_name, grid.a_edges[0] * 1e3, grid.a_edges[-1] * 1e3,
             grid.z_edges[0] * 1e3, grid.z_edges[-1] * 1e3,
             "depth" if grid.geometry == "linear" else "sector", grid.depth * (1e3 if grid.geometry == "linear" else 1),
             "mm" if grid.geometry == "linear" else "rad", args.csv))
    if args.png:
        which = args.plot_window
        k = len(results) - 1 if which == "last" else 0 if which == "first" else int(which)
        if not -len(results) <= k < len(results):
            raise PostError("--plot-window %s: only %d window(s)" % (which, len(results)))
        plot_window(grid, results[k], args.png, title=args.geometry + " cell,")
        print("plot -> %s" % args.png)


if __name__ == "__main__":
    sys.exit(run_main(main, prog="bin_liquid.py"))
