#!/usr/bin/env python3
"""Post-process one run folder: binning, shear band, continuum fits of C, figures, summary.

The run's settings (geometry, slit, timestep, shear per step, fix ID, dump and log
names) come from the run.json the deck wrote into the folder; options override.
Steps:
  1. bin_liquid   -> bins.csv, bins.png: the first snapshot alone (the state at the
                     start of the shear, t = 0: the continuum's initial condition),
                     the others in N-1 windows of equal snapshot count; |gamma_dot|
                     of one erf band fitted to the velocity of bins of --rate-bin-mm
                     width in x (--rate-from erf, the default; or the bins'
                     differences, --rate-from bins); per-snapshot
                     band ratios (trend.csv) and, circular, the radial liquid profile
                     (profile.csv) from the same single read of the dumps; with
                     --rate-average pooled every window's |gamma_dot| (and step 2's band)
                     comes from the velocities of all sheared snapshots pooled instead of
                     the window's own: the time-averaged field, for slow runs whose
                     grains' rattling hides each snapshot's band
  2. shear_band   -> band.csv, band.png (last window; --rate-average pooled: the pooled velocities)
  3. continuum    -> liquid-continuum (C++) fits C to every window after the first at
                     once (each at its own time, the rate averaged over the sheared
                     time up to it), on the cells that hold grains in every window,
                     comparing with the simulation at z >= --fit-z-min-mm. Fitted to
                     the bridge liquid per volume (conserved) and to Q_b (the paper's
                     definition), each with its cost profile (cost_<q>.csv, cost.png);
                     C(z) row by row (c_of_z.csv, c_of_z.png)
  4. figures      -> fig4.png (linear; the continuum's own Q_b: the fitted q over the
                     initial window's bridge number density) and fig4_Qb.png (the paper's
                     Fig. 4: Q_b and the continuum solved for Q_b at the C fitted to it),
                     or fig3.png (circular),
                     fig2b.png, trend.png
  5. summary      -> printed and summary.json (depletion, both C, conservation and
                     the bridge count at the start and the end from the fix's output)
"""

import argparse
import glob
import json
import math
import os
import sys

import numpy as np

import bin_liquid
import continuum
import dumpio
import shear_band
from postutil import (HelpFormatter, PostError, add_progress_options, progress_iter, read_csv, rows_of_window,
                      run_main, write_csv)
from runinfo import find_dumps, find_liquid_source, liquid_conservation, read_run_settings, timestep_from_log

#: bins.csv columns the continuum equation can be fitted to (see --fit-quantity).
FIT_QUANTITIES = ("bridge_liquid_content", "bridge_volume_mean", "liquid_content")
#: where |gamma_dot| comes from (--rate-average): each window's velocities, or all snapshots pooled
RATE_AVERAGES = ("window", "pooled")
QUANTITY_WORDS = {"bridge_liquid_content": "bridge liquid per volume",
                  "bridge_volume_mean": "Q_b (mean bridge volume)",
                  "liquid_content": "liquid per volume (by grain centre)"}

# ------------------------------------------------------------- depletion ---

def depletion(rows, zs, fits, geometry, z_min, edge_factor=2.0, column="bridge_volume_mean"):
    """Depletion in the band centre relative to the band edges.

    For each height with a good erf fit and z >= z_min whose edges
    a_c +- edge_factor W lie inside the grid: ratio = Q(a_c) / mean(Q(a_c - eW), Q(a_c + eW)),
    Q linearly interpolated along a. Returns (1 - mean ratio, list of (z, ratio)).
    """
    a_name = "x" if geometry == "linear" else "r"
    per_z = []
    for z, f in zip(zs, fits):
        if not f.ok or z < z_min:
            continue
        m = rows["z"] == z
        a, q = rows[a_name][m], rows[column][m]
        ok = np.isfinite(q)
        a, q = a[ok], q[ok]
        if len(a) < 3:
            continue
        order = np.argsort(a)
        a, q = a[order], q[order]
        lo, hi = f.a_c - edge_factor * f.width, f.a_c + edge_factor * f.width
        if lo < a[0] or hi > a[-1]:
            continue
        centre = np.interp(f.a_c, a, q)
        edges = 0.5 * (np.interp(lo, a, q) + np.interp(hi, a, q))
        if edges > 0:
            per_z.append((float(z), float(centre / edges)))
    if not per_z:
        return math.nan, per_z
    return 1.0 - float(np.mean([r for _, r in per_z])), per_z


# ------------------------------------------------- depletion by window ---

HELD_RATE_FACTORS = (2.0, 4.0)  # continuum runs on, held at the last window's rate, to these x its time


def depletion_by_window(table, solution, zs, fits, geometry, z_min, edge_factor, column="bridge_volume_mean"):
    """The depletion of every window as simulated (TABLE's COLUMN) and as the continuum predicts it
    (SOLUTION: the solver's CSV of the fit to COLUMN, q_end per target window), both measured with
    the last window's band (ZS, FITS). The initial window is the continuum's initial state: both are
    the simulation's there. Returns a list of (window, simulation, continuum)."""
    rows = []
    for k in sorted(set(int(w) for w in table["window"])):
        sim, _ = depletion(rows_of_window(table, k), zs, fits, geometry, z_min, edge_factor, column)
        sol = rows_of_window(solution, k)
        pred = _solution_depletion(sol, zs, fits, geometry, z_min, edge_factor, column) if len(sol["window"]) else sim
        rows.append((k, sim, pred))
    return rows


def _solution_depletion(sol, zs, fits, geometry, z_min, edge_factor, column, values=None):
    """depletion() of a solver CSV's q_end (or of VALUES on its cells)."""
    a = "x" if geometry == "linear" else "r"
    q = sol["q_end"] if values is None else values
    return depletion({a: sol[a], "z": sol["z"], column: q}, zs, fits, geometry, z_min, edge_factor, column)[0]


def steady_state_depletion(solution, zs, fits, geometry, z_min, edge_factor, column="bridge_volume_mean"):
    """Where the equation goes at a fixed rate: |gamma_dot| Q uniform (doc/physics.md, "The continuum
    equation"), so Q ~ 1/|gamma_dot| over the cells with a rate; SOLUTION's rate column."""
    rate = np.asarray(solution["rate"], float)
    q = np.where(rate > 0, 1.0 / np.where(rate > 0, rate, 1.0), np.nan)
    return _solution_depletion(solution, zs, fits, geometry, z_min, edge_factor, column, values=q)


def depletion_trend(args, st, solver, bins_csv, dt, table, rep, zs, fits, windows, out):
    """Depletion against shear, simulated and predicted by the fit to Q_b (REP), and the continuum run
    on at the last window's rate (HELD_RATE_FACTORS x the fitted time) and to its steady state.
    Writes depletion.csv; returns its rows as a dict of lists."""
    q = "bridge_volume_mean"
    z_min, ef = args.depletion_z_min_mm * 1e-3, args.edge_factor
    sol = read_csv(rep["output"])
    d = {"window": [], "shear_from": [], "shear_to": [], "simulation": [], "continuum": []}

    def add(window, lo, hi, sim, pred):
        for key, v in zip(d, (window, lo, hi, sim, pred)):
            d[key].append(v)
    shear = {int(w["index"]): w.get("shear", [math.nan, math.nan]) for w in windows}
    for k, sim, pred in depletion_by_window(table, sol, zs, fits, st.geometry, z_min, ef, q):
        lo, hi = shear[k]
        add(k, lo, hi, sim, pred)
    last = int(max(table["window"]))
    # the shear of a solve's end: its time from the initial window's mean step
    shear0 = 0.5 * sum(shear[int(min(table["window"]))])
    per_time = st.shear_per_step / dt if st.shear_per_step else None
    stem, held = os.path.join(out, "_held"), None
    for f in HELD_RATE_FACTORS:
        continuum.run_solver(solver, [
            "--input", bins_csv, "--q-column", q, "--duration", repr(f * rep["duration"]),
            "--rate-window", str(last), "--target-window", str(last), "--z-min-mm", args.z_min_mm,
            "--steps", args.steps, "--rest-snapshot", "yes" if args.rest_snapshot else "no",
            "--C-mm2", repr(rep["C_mm2"]), "--output", stem + ".csv"] + (
            ["--z-max-mm", args.z_max_mm] if args.z_max_mm is not None else []), stem + ".json")
        held = read_csv(stem + ".csv")
        s_end = shear0 + f * rep["duration"] * per_time if per_time else math.nan
        add(-1, s_end, s_end, math.nan, _solution_depletion(held, zs, fits, st.geometry, z_min, ef, q))
    add(-2, math.nan, math.nan, math.nan, steady_state_depletion(held, zs, fits, st.geometry, z_min, ef, q))
    for path in (stem + ".csv", stem + ".json"):
        os.remove(path)
    write_csv(os.path.join(out, "depletion.csv"), {k: np.array(v, float) for k, v in d.items()})
    return d


# ------------------------------------------------------------- settings ---

def initial_snapshot_windows(steps, n):
    """Windows as a --windows string: the first snapshot alone (the initial state, t = 0),
    then the other snapshots in n - 1 windows of equal count."""
    steps = sorted(set(steps))
    if n < 2:
        raise PostError("--initial-snapshot needs --n-windows of at least 2")
    rest = bin_liquid.equal_count_windows(steps[1:], n - 1) if len(steps) > 1 else []
    if len(rest) < n - 1:
        raise PostError("%d snapshot(s) cannot make %d windows" % (len(steps), n))
    return ",".join("%d:%d" % w for w in [(steps[0], steps[0])] + rest)


def _find_log(run_dir, explicit, settings_name=None):
    if explicit:
        return explicit
    names = ([settings_name] if settings_name else []) + ["log.liggghts", "log.lammps", "log.txt"]
    for name in names:
        p = os.path.join(run_dir, name)
        if os.path.exists(p):
            return p
    logs = sorted(glob.glob(os.path.join(run_dir, "log*")))
    return logs[0] if logs else None


class RunSettings:
    """The run's settings: options first, then run.json, then the cell defaults."""

    def __init__(self, args):
        self.rs = read_run_settings(args.run_dir, args.run_json)
        rs = self.rs
        self.geometry = args.geometry or rs.get("geometry")
        if self.geometry not in bin_liquid.GEOMETRIES:
            raise PostError("%s: no geometry (no run.json with 'geometry'): give --geometry linear|circular"
                            % args.run_dir)
        default_slit = bin_liquid.LINEAR_SLIT if self.geometry == "linear" else bin_liquid.CIRCULAR_R_SLIT
        self.slit = args.slit_mm * 1e-3 if args.slit_mm is not None else rs.get("slit", default_slit)
        self.fix_id = args.liquid_fix or rs.get("fix_id")
        self.shear_per_step = args.shear_per_step if args.shear_per_step else rs.get("shear_per_step")
        self.shear_unit = args.shear_unit or rs.get("shear_unit", "m" if self.geometry == "linear" else "turns")
        self.label = args.label or rs.get("label") or os.path.basename(os.path.abspath(args.run_dir))
        self.a_range = args.a_range_mm
        if self.a_range is None and self.geometry == "circular" and "r_inner" in rs and "r_outer" in rs:
            self.a_range = "%g:%g" % (rs["r_inner"] * 1e3, rs["r_outer"] * 1e3)
        self.z_range = args.z_range_mm
        if self.z_range is None and "height" in rs:
            self.z_range = "0:%g" % (rs["height"] * 1e3)
        self.sector = args.sector_angle
        if self.sector == "auto" and self.geometry == "circular" and rs.get("sector_angle"):
            self.sector = repr(float(rs["sector_angle"]))

    def shear(self, steps, step0):
        """Shear since step0 in the run's unit (or None without shear_per_step)."""
        if not self.shear_per_step:
            return None
        return (np.asarray(steps, float) - step0) * self.shear_per_step

    def shear_text(self, lo, hi):
        if lo is None:
            return None
        unit = self.shear_unit
        if unit == "m" and hi < 0.1:
            return "%.3g-%.3g mm of shear" % (lo * 1e3, hi * 1e3)
        return "%.3g-%.3g %s of shear" % (lo, hi, unit)


def build_parser():
    p = argparse.ArgumentParser(
        prog="pipeline.py",
        formatter_class=HelpFormatter,
        description="Post-process a run folder: bin, fit the shear band, fit C of the continuum "
                    "model (liquid-continuum) to the bridge liquid per volume and to Q_b, draw the "
                    "figures and print a summary (depletion in the band, C, liquid conservation). "
                    "Defaults come from the run's run.json; the options override them.",
        epilog="Example: pipeline.py runs/linear_m2")
    p.add_argument("run_dir", help="run folder (atoms*.dump[.gz], bridges*.dump[.gz], run.json, logs)")
    p.add_argument("--run-json", help="settings file of the run (default: RUN_DIR/run.json if present)")
    p.add_argument("--geometry", choices=bin_liquid.GEOMETRIES, help="cell (default: run.json)")
    p.add_argument("--label", help="name of the run in legends (default: run.json's label or the folder)")
    p.add_argument("--atoms", nargs="+", help="atoms dumps (default: run.json, else RUN_DIR/atoms*.dump[.gz])")
    p.add_argument("--bridges", nargs="+", help="bridge dumps (default: run.json, else RUN_DIR/bridges*.dump[.gz])")
    p.add_argument("--bridge-columns", help="bridge column mapping (see bin_liquid.py)")
    p.add_argument("--log", help="LIGGGHTS log (default: run.json's log, else RUN_DIR/log.liggghts)")
    p.add_argument("--liquid-file", help="fix liquid/bridge bookkeeping: its 'file' output, a liquid.log "
                                         "(fix print of older decks) or a log (default: run.json's "
                                         "liquid_file, liquid.txt, liquid.log, the log)")
    p.add_argument("--liquid-fix", help="ID of fix liquid/bridge in thermo columns (default: run.json, liquid)")
    p.add_argument("--slit-mm", type=float, help="slit position x or R_s [mm] (default: run.json, 25 / 150)")
    p.add_argument("--shear-per-step", type=float,
                   help="shear per timestep for the axes (default: run.json: dt*V [m] or dt/period [turns])")
    p.add_argument("--shear-unit", help="unit of --shear-per-step (default: run.json, m or turns)")
    p.add_argument("--out", help="output folder (default: RUN_DIR/post)")
    p.add_argument("--bin-width-mm", type=float, default=2.5, help="bin size in x or r [mm]")
    p.add_argument("--bin-height-mm", type=float, default=1.0, help="bin size in z [mm]")
    p.add_argument("--rate-bin-mm", type=float, default=1.25,
                   help="|gamma_dot| from velocity bins of about this width in x or r [mm] (the bins split "
                        "into round(bin width / this) parts; the bin width itself: the bins' own rate)")
    p.add_argument("--rate-from", choices=bin_liquid.RATE_SOURCES, default="erf",
                   help="|gamma_dot| from one erf band fitted to those velocity bins (smooth, without "
                        "the noise floor of the bins' differences; bin_liquid.py), or from the bins' "
                        "differences themselves")
    p.add_argument("--rate-average", choices=RATE_AVERAGES, default="window",
                   help="the velocity field |gamma_dot| comes from: each window's own snapshots, or "
                        "'pooled': every snapshot from the first window to the last (also those between "
                        "the windows; not the state at rest) pooled into one time-averaged field, for "
                        "runs whose grains' rattling is large against the drive (a slow drive: the "
                        "rattling keeps its size); its band is also the one the depletion is measured in")
    p.add_argument("--a-range-mm", help="binned x or r range LO:HI [mm] (default: the box / run.json radii)")
    p.add_argument("--z-range-mm", help="binned z range LO:HI [mm] (default: 0 to run.json's height, else the box)")
    p.add_argument("--sector-angle", default="auto", help="circular: sector angle [rad] or auto")
    p.add_argument("--n-windows", type=int, default=5, help="windows (with the t = 0 snapshot as the first)")
    p.add_argument("--windows", help="explicit windows A:B,C:D (first = initial, last = final)")
    p.add_argument("--no-initial-snapshot", dest="initial_snapshot", action="store_false",
                   help="split all snapshots into N windows of equal count (the first window is then "
                        "a mean over sheared states, not the state at t = 0)")
    p.add_argument("--initial-snapshot", dest="initial_snapshot", action="store_true", default=True,
                   help="the first window is the t = 0 snapshot alone (the default; kept for old scripts)")
    p.add_argument("--fit-all-windows", dest="fit_windows", action="store_const", const="all", default="all",
                   help="same as --fit-windows all (the default; kept for old scripts)")
    p.add_argument("--dt", type=float, help="timestep size [s] (default: run.json, else the log)")
    p.add_argument("--z-min-mm", type=float, default=0.625, help="continuum domain z > this [mm]")
    p.add_argument("--z-max-mm", type=float, help="continuum domain z < this [mm] (default: all bins with data)")
    p.add_argument("--fit-z-min-mm", type=float, default=3.0,
                   help="compare with the simulation at z >= this [mm] (the solve keeps the whole domain)")
    p.add_argument("--depletion-z-min-mm", type=float, default=3.0,
                   help="average the depletion over heights above this [mm]")
    p.add_argument("--edge-factor", type=float, default=2.0, help="band edges at x_c +- factor * W")
    p.add_argument("--C-range-mm2", default="1e-4:10", help="search range of C [mm^2]")
    p.add_argument("--fit-windows", choices=("all", "last"), default="all", dest="fit_windows",
                   help="fit C to every window after the first at once, or to the last only")
    p.add_argument("--compare-c-mm2", type=float, default=0.0675,
                   help="also solve at this C and draw fig4_C<C>.png (paper: 0.0675; negative: skip)")
    p.add_argument("--fit-quantity", choices=FIT_QUANTITIES, default="bridge_liquid_content",
                   help="bins.csv column of the main fit: bridge liquid per volume (conserved), Q_b "
                        "(the paper's definition) or liquid per volume by grain centre; C for Q_b is "
                        "reported next to it in any case")
    p.add_argument("--no-c-of-z", dest="c_of_z", action="store_false", help="skip C(z), the fit row by row")
    p.add_argument("--steps", type=int, default=400, help="time steps of each continuum solve")
    p.add_argument("--solver", help="liquid-continuum binary (default: $LIQUID_CONTINUUM, build*/, PATH)")
    p.add_argument("--band-mm", help="band range(s) of the trend [mm] (default: slit +- 5 mm, linear; "
                                     "R_c of the last window +- 2 mm, circular)")
    p.add_argument("--outside-mm", help="range(s) outside the band for the trend [mm] (default: the 10 mm "
                                        "(linear) or 20 %% of the gap (circular) next to each wall)")
    p.add_argument("--trend-z-min-mm", type=float, default=3.4, help="trend and profile: bins above this z [mm]")
    p.add_argument("--no-figures", action="store_true", help="write the tables only")
    add_progress_options(p)
    return p


def pooled_summary(pooled, st, step0, notes):
    """The summary's entry of the pooled velocity field (--rate-average pooled): its snapshots,
    their shear and its band's fit; a note where the band could not be fitted."""
    s = {"snapshots": len(pooled.atom_steps), "steps": [min(pooled.atom_steps), max(pooled.atom_steps)]}
    sh = st.shear(s["steps"], step0)
    if sh is not None:
        s["shear"] = [float(sh[0]), float(sh[1])]
    bf = pooled.fields.get("band_field")
    if bf is not None and bf.ok:
        s["band_field"] = {"params": [float(x) for x in bf.params], "z_scale": bf.z_scale, "rms": bf.rms}
    elif bf is not None:
        s["band_field"] = {"failed": bf.message}
        notes.append("no erf band could be fitted to the pooled velocities (%s): every window's "
                     "|gamma_dot| is the binned rate of the pooled field" % bf.message)
    return s


def _solver_common(args, bins_csv, dt, quantity):
    return ["--input", bins_csv, "--q-column", quantity, "--time-per-step", repr(dt),
            "--targets", "all" if args.fit_windows == "all" else "one",
            "--z-min-mm", args.z_min_mm, "--steps", args.steps,
            "--residual-z-mm", "%g:" % args.fit_z_min_mm,
            "--rest-snapshot", "yes" if getattr(args, "rest_snapshot", True) else "no"] + (
        ["--z-max-mm", args.z_max_mm] if args.z_max_mm is not None else [])


def fit_quantity(args, solver, bins_csv, dt, quantity, out):
    """C fitted to one bins.csv column: report dict (with the cost profile's path)."""
    stem = os.path.join(out, "continuum" + ("" if quantity == args.fit_quantity else "_" + quantity))
    prof = os.path.join(out, "cost_%s.csv" % quantity)
    rep = continuum.run_solver(solver, _solver_common(args, bins_csv, dt, quantity) + [
        "--fit", "--C-range-mm2", args.C_range_mm2, "--profile", prof, "--output", stem + ".csv"],
        stem + ".json")
    rep["quantity"] = quantity
    rep["profile"] = prof
    rep["output"] = stem + ".csv"
    rep["fit"] = "all windows" if args.fit_windows == "all" else "last window"
    return rep


def c_of_z(args, solver, bins_csv, dt, quantity, zs, dz, out):
    """C fitted row by row: the residual of one row of bins at a time (whole-domain solve)."""
    rows = []
    tmp = os.path.join(out, "_cz.csv")
    for z in progress_iter([z for z in zs if z >= args.fit_z_min_mm * 1e-3], "C(z) fits", args.progress):
        lo, hi = (z - 0.5 * dz) * 1e3, (z + 0.5 * dz) * 1e3
        common = _solver_common(args, bins_csv, dt, quantity)
        k = common.index("--residual-z-mm")
        common[k + 1] = "%.6g:%.6g" % (lo, hi)
        try:
            rep = continuum.run_solver(solver, common + ["--fit", "--C-range-mm2", args.C_range_mm2,
                                                         "--output", tmp], tmp + ".json")
        except PostError:
            continue
        rows.append((z, rep["C_mm2"], rep["residual_over_no_transport"] or math.nan,
                     1.0 if rep.get("fit_at_range_edge") else 0.0, rep["target_cells"]))
    for f in (tmp, tmp + ".json"):
        if os.path.exists(f):
            os.remove(f)
    table = {"z": np.array([r[0] for r in rows]), "C_mm2": np.array([r[1] for r in rows]),
             "residual_over_no_transport": np.array([r[2] for r in rows]),
             "at_range_edge": np.array([r[3] for r in rows]), "target_cells": np.array([r[4] for r in rows])}
    write_csv(os.path.join(out, "c_of_z_%s.csv" % quantity), table)
    return table


def run_pipeline(args):
    """Run all steps; return the summary dict."""
    run_dir = args.run_dir
    if not os.path.isdir(run_dir):
        raise PostError("%s: not a folder" % run_dir)
    st = RunSettings(args)
    rs = st.rs
    out = args.out or os.path.join(run_dir, "post")
    os.makedirs(out, exist_ok=True)
    atoms = find_dumps(run_dir, args.atoms, "atoms", rs.get("atoms_dump"))
    bridges = find_dumps(run_dir, args.bridges, "bridges", rs.get("bridges_dump"))
    if atoms is None:
        raise PostError("%s: no atoms*.dump[.gz] (give --atoms)" % run_dir)
    if bridges is None:
        raise PostError("%s: no bridges*.dump[.gz] (give --bridges)" % run_dir)
    log = _find_log(run_dir, args.log, rs.get("log"))
    summary = {"run_dir": run_dir, "geometry": st.geometry, "label": st.label, "slit": st.slit,
               "fit_z_min_mm": args.fit_z_min_mm,
               "run_settings": rs.get("_path"), "outputs": {}}
    notes = []
    if not rs:
        notes.append("no run.json in the run folder: cell defaults and options only")
    solver = continuum.find_solver(args.solver)
    # the first snapshot is the state at rest unless the deck pre-sheared (run.json)
    args.rest_snapshot = bool(rs.get("first_snapshot_at_rest", True))
    summary["first_snapshot_at_rest"] = args.rest_snapshot

    dt = args.dt or rs.get("dt") or (timestep_from_log(log) if log else None)
    summary["dt"] = dt

    # 1. binning (one read of the dumps: windows, per-snapshot bridge sums)
    all_steps = dumpio.list_timesteps(atoms)
    off = bin_liquid.off_grid_steps(all_steps, rs.get("first_shear_step"), rs.get("dump_every"))
    if off:
        notes.append("%d snapshot(s) off the run's dump grid left out (steps %s): a continued run's "
                     "first step, not evenly spaced with the others" % (len(off), ", ".join(map(str, off))))
    summary["skipped_snapshots"] = off
    windows = args.windows
    if args.initial_snapshot and not windows:
        windows = initial_snapshot_windows([s for s in all_steps if s not in off], args.n_windows)
    ns = argparse.Namespace(
        geometry=st.geometry, bin_width_mm=args.bin_width_mm, bin_height_mm=args.bin_height_mm,
        a_range_mm=st.a_range, z_range_mm=st.z_range, depth_mm=None,
        sector_angle=st.sector, axis_mm="0,0", from_step=None, to_step=None,
        windows=windows, n_windows=None if windows else args.n_windows,
        liquid_column=None, bridge_columns=args.bridge_columns, progress=args.progress,
        rate_refine=max(1, int(round(args.bin_width_mm / args.rate_bin_mm))), rate_from=args.rate_from)
    settings = bin_liquid.settings_from_args(ns)
    settings.skip_steps = frozenset(off)
    settings.rate_pooled = args.rate_average == "pooled"
    if settings.rate_pooled and args.rest_snapshot:  # the state at rest has no flow to average
        settings.rate_pool_skip = frozenset([min(s for s in all_steps if s not in off)])
    bridge_recs, pooled = {}, []
    grid, results = bin_liquid.bin_run(settings, atoms, bridges, bridge_records_out=bridge_recs,
                                       pooled_out=pooled)
    if len(results) < 2:
        raise PostError("need at least 2 windows (initial and final); have %d" % len(results))
    table = bin_liquid.results_table(grid, results, dt, None)
    bins_csv = os.path.join(out, "bins.csv")
    write_csv(bins_csv, table)
    summary["outputs"]["bins"] = bins_csv
    step0 = min(results[0].steps)
    summary["windows"] = []
    for r in results:
        w = {"index": r.index, "steps": [min(r.steps), max(r.steps)], "snapshots": len(r.steps)}
        bf = r.fields.get("band_field")
        if bf is not None and bf.ok:
            w["rate_band_field"] = {"params": [float(x) for x in bf.params], "z_scale": bf.z_scale,
                                    "rms": bf.rms}
        elif bf is not None:
            w["rate_band_field"] = {"failed": bf.message}
            if not (r.index == 0 and args.rest_snapshot) and not pooled:
                notes.append("window %d: no erf band could be fitted to its velocity (%s); its "
                             "|gamma_dot| is the binned one" % (r.index, bf.message))
        sh = st.shear([min(r.steps), max(r.steps)], step0)
        if sh is not None:
            w["shear"] = [float(sh[0]), float(sh[1])]
            w["shear_text"] = st.shear_text(sh[0], sh[1])
        summary["windows"].append(w)
    summary["shear_unit"] = st.shear_unit
    summary["rate_from"] = args.rate_from
    summary["rate_average"] = args.rate_average
    if pooled:
        summary["rate_pooled"] = pooled_summary(pooled[0], st, step0, notes)
    last_text = summary["windows"][-1].get("shear_text") or "window %d" % results[-1].index
    if not args.no_figures:
        bin_liquid.plot_window(grid, results[-1], os.path.join(out, "bins.png"),
                               "%s (%s cell), %s:" % (st.label, st.geometry, last_text))
        summary["outputs"]["bins_png"] = os.path.join(out, "bins.png")

    # 2. shear band (last window; or, pooled, of the time-averaged velocities)
    last = int(results[-1].index)
    rows = rows_of_window(table, last)
    velocity_rows = bin_liquid.results_table(grid, pooled, dt, None) if pooled else rows
    zs, fits = shear_band.fit_table(velocity_rows, st.geometry)
    band_csv = os.path.join(out, "band.csv")
    write_csv(band_csv, shear_band.fits_table(last, zs, fits), shear_band.CSV_COLUMNS)
    summary["outputs"]["band"] = band_csv
    bsum = shear_band.band_summary(zs, fits, st.geometry, shear_band.filling_height(rows), st.slit)
    bsum["slit"] = st.slit
    summary["band"] = bsum
    if not args.no_figures:
        shear_band.plot_band(velocity_rows, zs, fits, st.geometry, os.path.join(out, "band.png"), bsum,
                             "%s (%s cell), %s" % (st.label, st.geometry, last_text), slit=st.slit)
        summary["outputs"]["band_png"] = os.path.join(out, "band.png")

    # 3. depletion
    dep, per_z = depletion(rows, zs, fits, st.geometry, args.depletion_z_min_mm * 1e-3, args.edge_factor)
    first_rows = rows_of_window(table, int(results[0].index))
    dep0, _ = depletion(first_rows, zs, fits, st.geometry, args.depletion_z_min_mm * 1e-3, args.edge_factor)
    summary["depletion"] = {"value": dep, "initial_window_value": dep0, "per_height": per_z,
                            "z_min": args.depletion_z_min_mm * 1e-3, "edge_factor": args.edge_factor}

    # 3b. band ratios of every snapshot, radial profile (from the binning's per-snapshot sums)
    band_r, outside_r = trend_ranges(args, st, grid, bsum)
    trend_tab = bin_liquid.band_ratio_table(grid, bridge_recs, band_r, outside_r, args.trend_z_min_mm * 1e-3)
    sh = st.shear(trend_tab["step"], step0)
    trend_tab["shear"] = sh if sh is not None else trend_tab["step"] - step0
    trend_csv = os.path.join(out, "trend.csv")
    write_csv(trend_csv, trend_tab)
    summary["outputs"]["trend"] = trend_csv
    summary["trend"] = {"band": band_r, "outside": outside_r, "z_min": args.trend_z_min_mm * 1e-3,
                        "liquid_ratio_last": float(trend_tab["liquid_ratio"][-1]),
                        "bridge_ratio_last": float(trend_tab["bridge_ratio"][-1])}
    if st.geometry == "circular":
        prof = bin_liquid.radial_profile_table(grid, bridge_recs, args.trend_z_min_mm * 1e-3,
                                               last=max(1, len(results[-1].bridge_steps)))
        prof_csv = os.path.join(out, "profile.csv")
        write_csv(prof_csv, prof)
        summary["outputs"]["profile"] = prof_csv

    # 4. continuum fits of C
    summary["continuum"] = None
    if dt is None:
        notes.append("no timestep size (no run.json, no 'timestep' line in the log, no --dt): "
                     "continuum fits skipped")
    else:
        quantities = [args.fit_quantity] + [q for q in ("bridge_volume_mean", "bridge_liquid_content")
                                            if q != args.fit_quantity]
        fits_ = {}
        for q in progress_iter(quantities, "continuum fits", args.progress):
            fits_[q] = fit_quantity(args, solver, bins_csv, dt, q, out)
        rep = fits_[args.fit_quantity]
        summary["continuum"] = rep
        # 4a. depletion against shear: simulated, predicted at the C fitted to Q_b, and run on
        dtab = depletion_trend(args, st, solver, bins_csv, dt, table, fits_["bridge_volume_mean"], zs, fits,
                               summary["windows"], out)
        summary["depletion_by_window"] = dtab
        summary["outputs"]["depletion"] = os.path.join(out, "depletion.csv")
        summary["continuum_by_quantity"] = {q: {k: r.get(k) for k in (
            "C_mm2", "rms_residual", "relative_rms_residual", "residual_over_no_transport",
            "fit_at_range_edge", "profile", "output")} for q, r in fits_.items()}
        summary["outputs"]["continuum"] = rep["output"]
        if rep.get("dropped_cells"):
            notes.append("continuum: %d of %d cells in the z range left out (no grains or no rate in some "
                         "window), %d whole rows" % (rep["dropped_cells"], rep["cells_in_range"],
                                                     rep["dropped_rows"]))
        if args.compare_c_mm2 is not None and args.compare_c_mm2 >= 0:
            stem = os.path.join(out, "continuum_C%g" % args.compare_c_mm2)
            cmp_ = continuum.run_solver(solver, _solver_common(args, bins_csv, dt, args.fit_quantity) + [
                "--C-mm2", repr(args.compare_c_mm2), "--output", stem + ".csv"], stem + ".json")
            cmp_["C_mm2"] = args.compare_c_mm2
            cmp_["output"] = stem + ".csv"
            summary["continuum_compare"] = cmp_
            summary["outputs"]["continuum_compare"] = cmp_["output"]
            if st.geometry == "circular":  # Fig. 3's profiles of the solutions at that C
                uni = continuum.run_solver(solver, _solver_common(args, bins_csv, dt, args.fit_quantity) + [
                    "--C-mm2", repr(args.compare_c_mm2), "--initial-state", "uniform",
                    "--output", stem + "_uniform.csv"], stem + "_uniform.json")
                summary["continuum_compare_uniform"] = {k: uni.get(k) for k in (
                    "relative_rms_residual", "residual_over_no_transport", "integral_relative_change")}
                for key, sol in (("profile_compare", stem + ".csv"), ("profile_compare_uniform", stem + "_uniform.csv")):
                    pred = bin_liquid.solution_radial_profile(read_csv(sol), grid.a_name, grid.a_edges[-1],
                                                              args.trend_z_min_mm * 1e-3, a_centres=grid.a_centres)
                    pred_csv = sol.replace("continuum_", "profile_")
                    write_csv(pred_csv, pred)
                    summary["outputs"][key] = pred_csv
        if args.c_of_z:
            cz = c_of_z(args, solver, bins_csv, dt, args.fit_quantity, grid.z_centres,
                        float(np.diff(grid.z_edges)[0]), out)
            summary["c_of_z"] = {"z": cz["z"].tolist(), "C_mm2": cz["C_mm2"].tolist(),
                                 "residual_over_no_transport": cz["residual_over_no_transport"].tolist()}
            summary["outputs"]["c_of_z"] = os.path.join(out, "c_of_z_%s.csv" % args.fit_quantity)

    # 5. conservation and the bridge count from the fix's output
    summary["conservation"] = None
    src = args.liquid_file or find_liquid_source(run_dir, rs) or log
    if src is None:
        notes.append("no liquid file and no log: liquid conservation not checked")
    else:
        summary["conservation"] = liquid_conservation(src, st.fix_id, rs.get("first_shear_step"))

    # 6. figures (drawing only, from the tables above)
    if not args.no_figures:
        draw_figures(args, st, summary, out, bins_csv, atoms, bridges)
    summary["notes"] = notes
    with open(os.path.join(out, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=2, default=float)
    return summary


def trend_ranges(args, st, grid, bsum):
    """Band and outside ranges [m] of the trend: options, else around the slit (linear) or the
    measured band centre (circular) and next to the walls."""
    from figures import parse_ranges
    lo, hi = float(grid.a_edges[0]), float(grid.a_edges[-1])
    if args.band_mm:
        band = parse_ranges(args.band_mm, "--band-mm")
    elif st.geometry == "linear":
        band = [(st.slit - 5e-3, st.slit + 5e-3)]
    else:
        c = bsum.get("surface_centre", st.slit)
        band = [(c - 2e-3, c + 2e-3)]
    if args.outside_mm:
        outside = parse_ranges(args.outside_mm, "--outside-mm")
    elif st.geometry == "linear":
        outside = [(lo, lo + 10e-3), (hi - 10e-3, hi)]
    else:
        e = 0.2 * (hi - lo)
        outside = [(lo, lo + e), (hi - e, hi)]
    return band, outside


def draw_figures(args, st, s, out, bins_csv, atoms, bridges):
    import figures
    c = s["continuum"]
    last_w = s["windows"][-1]
    when = last_w.get("shear_text") or "window %d" % last_w["index"]
    label = "%s, %s" % (st.label, when)
    if c:
        figures.run(["cost", "--out", os.path.join(out, "cost.png"), "--title",
                     "%s: cost of the fit of C, windows up to %s" % (st.label, when)] +
                    sum([["--profile", "%s=%s" % (QUANTITY_WORDS[q], r["profile"])]
                         for q, r in s["continuum_by_quantity"].items()], []))
        s["outputs"]["cost_png"] = os.path.join(out, "cost.png")
        if s.get("c_of_z"):
            figures.run(["c-of-z", "--csv", s["outputs"]["c_of_z"], "--title",
                         "%s: C fitted row by row (%s)" % (st.label, QUANTITY_WORDS[args.fit_quantity]),
                         "--out", os.path.join(out, "c_of_z.png")])
            s["outputs"]["c_of_z_png"] = os.path.join(out, "c_of_z.png")
    if st.geometry == "linear":
        def fig4(cont_csv, C, png, quantity=args.fit_quantity):
            fa = ["fig4", "--bins", bins_csv, "--initial", "--label", label, "--out", png]
            if cont_csv:
                fa += ["--continuum", cont_csv, "--continuum-quantity", quantity, "--c-mm2", "%.4g" % C]
            figures.run(fa)
        fig4(c["output"] if c else None, c["C_mm2"] if c else None, os.path.join(out, "fig4.png"))
        s["outputs"]["fig4"] = os.path.join(out, "fig4.png")
        # the paper's Fig. 4: Q_b and its own continuum at the C fitted to Q_b
        qb = (s.get("continuum_by_quantity") or {}).get("bridge_volume_mean")
        if qb and args.fit_quantity != "bridge_volume_mean" and qb.get("output"):
            png = os.path.join(out, "fig4_Qb.png")
            fig4(qb["output"], qb["C_mm2"], png, "bridge_volume_mean")
            s["outputs"]["fig4_qb"] = png
        cmp_ = s.get("continuum_compare")
        if cmp_:
            png = os.path.join(out, "fig4_C%g.png" % cmp_["C_mm2"])
            fig4(cmp_["output"], cmp_["C_mm2"], png)
            s["outputs"]["fig4_compare"] = png
    else:
        pred_opts = []
        for key, start in (("profile_compare_uniform", "from a uniform start"),
                           ("profile_compare", "from the first window")):
            if s["outputs"].get(key):
                pred_opts += ["--prediction", s["outputs"][key], "--label-prediction",
                              "continuum, C = %g mm$^2$, %s" % (s["continuum_compare"]["C_mm2"], start)]
        figures.run(["fig3", "--m2", s["outputs"]["profile"], "--label-m2", label] + pred_opts + [
                     "--r-outer-mm", "%g" % (st.rs.get("r_outer", 0.180) * 1e3),
                     "--r-inner-mm", "%g" % (st.rs.get("r_inner", 0.100) * 1e3),
                     "--r-slit-mm", "%g" % (st.slit * 1e3), "--out", os.path.join(out, "fig3.png")])
        s["outputs"]["fig3"] = os.path.join(out, "fig3.png")
    figures.run(["trend", "--run", "%s=%s" % (st.label, s["outputs"]["trend"]),
                 "--shear-label", "shear [%s]" % st.shear_unit if st.shear_per_step else "timesteps",
                 "--out", os.path.join(out, "trend.png")])
    s["outputs"]["trend_png"] = os.path.join(out, "trend.png")
    if s["outputs"].get("depletion"):
        figures.run(["depletion", "--run", "%s=%s" % (st.label, s["outputs"]["depletion"]),
                     "--shear-label", "shear [%s]" % st.shear_unit if st.shear_per_step else "timesteps",
                     "--title", "%s: band depletion, simulation and continuum" % st.label,
                     "--out", os.path.join(out, "depletion.png")])
        s["outputs"]["depletion_png"] = os.path.join(out, "depletion.png")
    fb = ["fig2b", "--geometry", st.geometry, "--bridges"] + list(bridges) + ["--atoms"] + list(atoms) + \
        ["--slit-mm", "%g" % (st.slit * 1e3), "--label", "%s, last snapshot of %s" % (st.label, when),
         "--out", os.path.join(out, "fig2b.png")]
    if args.bridge_columns:
        fb += ["--bridge-columns", args.bridge_columns]
    figures.run(fb)
    s["outputs"]["fig2b"] = os.path.join(out, "fig2b.png")


def _percent(v):
    return "%.1f" % (100 * v) if np.isfinite(v) else "nan"


def format_summary(s):
    """The short text summary of a pipeline run (units on every number)."""
    lines = []
    w = s["windows"]
    span = w[-1].get("shear_text")
    lines.append("run %s (%s cell, %s): %d windows, steps %d..%d%s"
                 % (s["run_dir"], s["geometry"], s.get("label", ""), len(w), w[0]["steps"][0], w[-1]["steps"][1],
                    ", last window " + span if span else ""))
    b = s["band"]
    a = "x" if s["geometry"] == "linear" else "R"
    if b.get("heights_fitted"):
        lines.append("shear band (%s): %s_c = %.2f mm at the surface (slit at %.2f mm), "
                     "W = %.2f..%.2f mm (%d/%d heights fitted)"
                     % ("pooled velocities" if s.get("rate_pooled") else "last window", a,
                        b["surface_centre"] * 1e3, s["slit"] * 1e3, b["width_min"] * 1e3,
                        b["width_max"] * 1e3, b["heights_fitted"], b["heights"]))
    else:
        lines.append("shear band: no height could be fitted")
    d = s["depletion"]
    if np.isfinite(d["value"]):
        lines.append("depletion (1 - Q_b(centre)/Q_b(edges at +-%g W), z >= %.1f mm, %d heights): %.1f %% "
                     "(initial window: %.1f %%)" % (d["edge_factor"], d["z_min"] * 1e3, len(d["per_height"]),
                                                   100 * d["value"], 100 * d["initial_window_value"]))
    else:
        lines.append("depletion: not defined (no fitted height with both edges inside the grid)")
    c = s["continuum"]
    if c:
        for q, r in s["continuum_by_quantity"].items():
            ratio = r.get("residual_over_no_transport")
            lines.append("C fitted to %s: %.4g mm^2 (paper: 0.0675 mm^2), rms residual %.3g of the "
                         "no-transport residual%s%s" % (QUANTITY_WORDS[q], r["C_mm2"], ratio if ratio else math.nan,
                                                       " [at the edge of the search range]" if r.get("fit_at_range_edge") else "",
                                                       " (main fit)" if q == c["quantity"] else ""))
        lines.append("continuum: %d active cells, %d of %d left out (no grains or rate in some window; %d whole "
                     "rows), compared at z >= %.3g mm over %d window(s); |gamma_dot| from the %s"
                     % (c["active_cells"], c["dropped_cells"], c["cells_in_range"], c["dropped_rows"],
                        s.get("fit_z_min_mm", float("nan")), len(c.get("per_window", [])),
                        "fitted erf band" if s.get("rate_from") == "erf" else "binned velocity"))
        rp = s.get("rate_pooled")
        if rp:
            lines.append("|gamma_dot| of every window from the velocities of %d snapshots pooled (steps %d..%d%s): "
                         "the time-averaged field (--rate-average pooled); the band above is fitted to it"
                         % (rp["snapshots"], rp["steps"][0], rp["steps"][1],
                            ", %.3g-%.3g %s" % (rp["shear"][0], rp["shear"][1], s.get("shear_unit", ""))
                            if rp.get("shear") else ""))
    dw = s.get("depletion_by_window")
    if dw:
        win = [k for k, w in enumerate(dw["window"]) if w >= 0]
        held = [k for k, w in enumerate(dw["window"]) if w == -1]
        steady = [dw["continuum"][k] for k, w in enumerate(dw["window"]) if w == -2]
        sim = "/".join(_percent(dw["simulation"][k]) for k in win)
        pred = "/".join(_percent(dw["continuum"][k]) for k in win)
        lines.append("depletion by window [%%] (Q_b): simulation %s; continuum at the C fitted to Q_b %s" % (sim, pred))
        unit = s.get("shear_unit", "")
        run_on = ", ".join("%s %% at %.3g %s" % (_percent(dw["continuum"][k]), dw["shear_to"][k], unit) for k in held)
        lines.append("continuum run on at the last window's rate: %s; its steady state (|gamma_dot| Q uniform) %s %%"
                     % (run_on, _percent(steady[0]) if steady else "nan"))
    cc = s.get("continuum_compare")
    if c and cc and cc.get("rms_residual") is not None and c.get("rms_residual"):
        lines.append("continuum at C = %g mm^2: rms residual %.3g of the no-transport residual (%.2f x the "
                     "fitted C's)" % (cc["C_mm2"], cc.get("residual_over_no_transport") or math.nan,
                                      cc["rms_residual"] / c["rms_residual"]))
    if s.get("c_of_z"):
        cz = s["c_of_z"]
        lines.append("C(z) [mm^2]: " + ", ".join("%.1f mm: %.3g" % (z * 1e3, C) for z, C in zip(cz["z"], cz["C_mm2"])))
    cons = s["conservation"]
    if cons:
        lines.append("liquid conservation (%s, %s): max |balance| = %.3g, final balance = %.3g, "
                     "(total_end - total_0)/total_0 = %.3g over %d rows"
                     % (os.path.basename(cons["source"]), cons["form"] + (", f_%s" % cons["fix_id"] if cons["fix_id"] else ""),
                        cons["max_abs_relative_change"], cons["final_relative_change"],
                        cons["relative_change_total"], cons["rows"]))
        if "bridges_first" in cons:
            lines.append("bridges: %d at the start, %d at the end (max %d)"
                         % (cons["bridges_first"], cons["bridges_last"], cons["bridges_max"]))
    for n in s.get("notes", []):
        lines.append("note: " + n)
    lines.append("outputs: " + ", ".join(os.path.basename(v) for v in s["outputs"].values())
                 + " in " + os.path.dirname(s["outputs"]["bins"]))
    return "\n".join(lines)


def main(argv=None):
    args = build_parser().parse_args(argv)
    summary = run_pipeline(args)
    print(format_summary(summary))


if __name__ == "__main__":
    sys.exit(run_main(main, prog="pipeline.py"))
