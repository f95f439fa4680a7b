#!/usr/bin/env python3
"""Post-process one run folder: binning, shear band, continuum fit of C, figures, summary.

Given a run folder with the atoms and bridges dumps and the LIGGGHTS log:
  1. bin_liquid   -> bins.csv, bins.png (N windows of equal snapshot count)
  2. shear_band   -> band.csv, band.png (last window)
  3. continuum    -> continuum.csv, continuum.json: C fitted so that the solution
                     from the first window's field q, with |gamma_dot| averaged over
                     the windows, matches the last window's q after the time between
                     the two windows' mean steps. q = --fit-quantity: by default the
                     bridge liquid per unit volume (bridge_liquid_content), the
                     quantity the paper's discrete balance conserves (its Q^i; the
                     drive B^i Q_b^i with B ~ |gamma_dot| n_b is |gamma_dot| q); Q_b
                     itself falls everywhere while new contacts add bridges, which a
                     conservative equation cannot follow
  4. figures      -> fig4.png (linear) or fig3.png (circular), fig2b.png
  5. summary      -> printed and summary.json:
       depletion   1 - <Q_b(x_c) / (Q_b(x_c - e W) + Q_b(x_c + e W))/2>_z over the
                   heights z >= --depletion-z-min-mm of the last window (e = --edge-factor,
                   x_c and W from the erf fit at that height, Q_b linearly interpolated in x)
       C           the fitted transport coefficient [mm^2] (paper: 0.0675 mm^2)
       conservation  from the log's thermo columns f_<ID>[1] (total liquid) and f_<ID>[7]
                   (relative change since the start): max |f[7]|, final f[7], and
                   (f[1]_last - f[1]_first)/f[1]_first
"""

import argparse
import glob
import json
import math
import os
import re
import sys

import numpy as np

import bin_liquid
import continuum
import dumpio
import shear_band
from postutil import PostError, add_progress_options, rows_of_window, run_main, write_csv


# ------------------------------------------------------------------- log ---

def read_thermo_blocks(path):
    """Thermo blocks of a LIGGGHTS/LAMMPS log: list of (column names, 2-d array).

    A block starts at a header line whose first word is ``Step`` and ends at
    ``Loop time`` (or a line that is not a row of numbers of the right length,
    e.g. a WARNING, which is skipped).
    """
    blocks = []
    names, rows = None, []
    with open(path, errors="replace") as fh:
        for line in fh:
            tokens = line.split()
            if not tokens:
                continue
            if tokens[0] == "Step" and len(tokens) > 1:
                if names and rows:
                    blocks.append((names, np.array(rows)))
                names, rows = tokens, []
                continue
            if names is None:
                continue
            if line.startswith("Loop time"):
                if rows:
                    blocks.append((names, np.array(rows)))
                names, rows = None, []
                continue
            if len(tokens) == len(names):
                try:
                    rows.append([float(t) for t in tokens])
                except ValueError:
                    pass
    if names and rows:
        blocks.append((names, np.array(rows)))
    return blocks


def untruncated_names(names):
    """LIGGGHTS 3.8 heads a thermo column f_ID[k] with at most 8 characters
    of 'ID[k]' and no prefix (f_liquid[1] -> liquid[1): read such a name,
    one with a bracket but no c_/f_/v_ prefix, as f_ID[k]."""
    out = []
    for n in names:
        m = re.fullmatch(r"([A-Za-z]\w*)\[(\d+)\]?", n)
        if m and not n.startswith(("c_", "f_", "v_")):
            n = "f_%s[%s]" % (m.group(1), m.group(2))
        out.append(n)
    return out


def liquid_conservation(path, fix_id=None):
    """Conservation numbers of fix liquid/bridge from a log.

    Finds the columns f_<ID>[1] and f_<ID>[7] by header name (ID = ``fix_id``,
    else ``liquid``, else the only f_X that has both). Returns a dict with
    fix_id, rows, total_first, total_last, relative_change_total,
    max_abs_relative_change (max |f[7]|) and final_relative_change.
    """
    blocks = [(untruncated_names(names), arr) for names, arr in read_thermo_blocks(path)]
    if not blocks:
        raise PostError("%s: no thermo block (no header line starting with 'Step')" % path)
    candidates = set()
    for names, _ in blocks:
        for n in names:
            m = re.fullmatch(r"f_(.+)\[7\]", n)
            if m and "f_%s[1]" % m.group(1) in names:
                candidates.add(m.group(1))
    if fix_id is None:
        if "liquid" in candidates:
            fix_id = "liquid"
        elif len(candidates) == 1:
            fix_id = candidates.pop()
        else:
            raise PostError("%s: cannot tell the liquid fix (%s); give --liquid-fix ID"
                            % (path, "candidates: " + ", ".join(sorted(candidates)) if candidates
                               else "no f_ID[1] and f_ID[7] columns"))
    c1, c7 = "f_%s[1]" % fix_id, "f_%s[7]" % fix_id
    tot, rel = [], []
    for names, arr in blocks:
        if c1 in names and c7 in names:
            tot.append(arr[:, names.index(c1)])
            rel.append(arr[:, names.index(c7)])
    if not tot:
        raise PostError("%s: no thermo block has the columns %s and %s" % (path, c1, c7))
    tot, rel = np.concatenate(tot), np.concatenate(rel)
    return {"fix_id": fix_id, "rows": int(len(tot)), "total_first": float(tot[0]),
            "total_last": float(tot[-1]),
            "relative_change_total": float((tot[-1] - tot[0]) / tot[0]) if tot[0] else math.nan,
            "max_abs_relative_change": float(np.max(np.abs(rel))),
            "final_relative_change": float(rel[-1])}


def timestep_from_log(path):
    """The last ``timestep X`` command echoed in a log, or None."""
    dt = None
    with open(path, errors="replace") as fh:
        for line in fh:
            m = re.match(r"\s*timestep\s+([-+0-9.eE]+)\s*(#.*)?$", line)
            if m:
                try:
                    dt = float(m.group(1))
                except ValueError:
                    pass
    return dt


#: bins.csv columns the continuum equation can be fitted to (see --fit-quantity).
FIT_QUANTITIES = ("bridge_liquid_content", "liquid_content", "bridge_volume_mean")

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


# -------------------------------------------------------------- pipeline ---

def _problem(args, table, bins_csv, duration, target_window="last"):
    """The continuum problem of the pipeline's domain and --fit-quantity (Python solver)."""
    return continuum.problem_from_table(
        table, bins_csv, q_column=args.fit_quantity, target_window=target_window, duration=duration,
        z_min=args.z_min_mm * 1e-3, z_max=args.z_max_mm * 1e-3 if args.z_max_mm is not None else math.inf)


def _solver_args(args, bins_csv, duration):
    """liquid-continuum options shared by every solve of the pipeline."""
    return (["--input", bins_csv, "--q-column", args.fit_quantity, "--duration", repr(duration),
             "--z-min-mm", args.z_min_mm, "--steps", args.steps]
            + (["--z-max-mm", args.z_max_mm] if args.z_max_mm is not None else []))


def _c_range(args):
    return tuple(float(v) for v in args.C_range_mm2.split(":"))


def _fit_all_windows(args, table, bins_csv, results, dt):
    """C fitted to every window after the first at once (Python solver): each window's
    q against the solution at its mean step. Returns (C [m^2], per-window list)."""
    t0 = np.mean(results[0].steps)
    problems = [_problem(args, table, bins_csv, (np.mean(r.steps) - t0) * dt, str(int(r.index)))
                for r in results[1:]]
    C = continuum.fit_c_multi(problems, _c_range(args), args.steps)
    per_window = []
    for r, prob in zip(results[1:], problems):
        res, n = continuum.residual(prob, continuum.solve(prob, C, args.steps))
        res0, _ = continuum.residual(prob, prob.q0)
        per_window.append({"window": int(r.index), "duration": prob.duration,
                           "rms_residual": math.sqrt(res / n) if n else None,
                           "rms_residual_no_transport": math.sqrt(res0 / n) if n else None})
    return C, per_window


def _python_report(prob, C, q):
    res, n = continuum.residual(prob, q)
    return {"C_mm2": C / continuum.MM2, "C_m2": C, "rms_residual": math.sqrt(res / n) if n else None,
            "integral_initial": prob.integral(prob.q0), "integral_final": prob.integral(q),
            "solver": "python"}


def _solve_at(args, table, bins_csv, solver, duration, C, csv_path, json_path):
    """The continuum solution at a given C [m^2] (no fit) against the last window:
    written to csv_path, its report to json_path and returned."""
    if solver:
        rep = continuum.run_solver(solver, _solver_args(args, bins_csv, duration) + [
            "--C-mm2", repr(C / continuum.MM2), "--target-window", "last", "--output", csv_path],
            json_path)
        rep["solver"] = solver
    else:
        prob = _problem(args, table, bins_csv, duration)
        q = continuum.solve(prob, C, args.steps)
        continuum.write_solution(csv_path, prob, q)
        rep = _python_report(prob, C, q)
        with open(json_path, "w") as fh:
            json.dump(rep, fh, indent=2)
    rep["output"] = csv_path
    return rep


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


def _find_dumps(run_dir, explicit, stem):
    if explicit:
        return explicit
    for pattern in ("%s*.dump" % stem, "%s*.dump.gz" % stem, "%s*.gz" % stem):
        if glob.glob(os.path.join(run_dir, pattern)):
            return [os.path.join(run_dir, pattern)]
    return None


def _find_log(run_dir, explicit):
    if explicit:
        return explicit
    for name in ("log.liggghts", "log.lammps", "log.txt"):
        p = os.path.join(run_dir, name)
        if os.path.exists(p):
            return p
    logs = sorted(glob.glob(os.path.join(run_dir, "log*")))
    return logs[0] if logs else None


def build_parser():
    p = argparse.ArgumentParser(
        prog="pipeline.py",
        description="Post-process a run folder: bin, fit the shear band, fit C of the continuum "
                    "model, draw the figures and print a summary (depletion in the band, C, "
                    "liquid conservation from the log).",
        epilog="Example: pipeline.py out/linear_run --geometry linear")
    p.add_argument("run_dir", help="folder with atoms*.dump[.gz], bridges*.dump[.gz] and log.liggghts")
    p.add_argument("--geometry", choices=bin_liquid.GEOMETRIES, required=True)
    p.add_argument("--atoms", nargs="+", help="atoms dumps (default: RUN_DIR/atoms*.dump[.gz])")
    p.add_argument("--bridges", nargs="+", help="bridge dumps (default: RUN_DIR/bridges*.dump[.gz])")
    p.add_argument("--bridge-columns", help="bridge column mapping (see bin_liquid.py)")
    p.add_argument("--log", help="LIGGGHTS log (default: RUN_DIR/log.liggghts)")
    p.add_argument("--liquid-fix", help="ID of fix liquid/bridge in the thermo columns (default: liquid)")
    p.add_argument("--out", help="output folder (default: RUN_DIR/post)")
    p.add_argument("--bin-width-mm", type=float, default=2.5)
    p.add_argument("--bin-height-mm", type=float, default=1.0)
    p.add_argument("--a-range-mm", help="binned x or r range LO:HI [mm]")
    p.add_argument("--z-range-mm", help="binned z range LO:HI [mm]")
    p.add_argument("--sector-angle", default="auto", help="circular: sector angle [rad] or auto")
    p.add_argument("--n-windows", type=int, default=4, help="windows of equal snapshot count (4)")
    p.add_argument("--windows", help="explicit windows A:B,C:D (first = initial, last = final)")
    p.add_argument("--initial-snapshot", action="store_true",
                   help="first window = the first snapshot alone (the state at t = 0, as the paper's "
                        "initial condition), the others split into N-1 windows")
    p.add_argument("--dt", type=float, help="timestep size [s] (default: from the log)")
    p.add_argument("--z-min-mm", type=float, default=0.625, help="continuum domain z > this [mm] (0.625)")
    p.add_argument("--z-max-mm", type=float, help="continuum domain z < this [mm] (default: all bins with data)")
    p.add_argument("--depletion-z-min-mm", type=float, default=3.0,
                   help="average the depletion over heights above this [mm] (3)")
    p.add_argument("--edge-factor", type=float, default=2.0,
                   help="band edges at x_c +- factor * W (2)")
    p.add_argument("--C-range-mm2", default="1e-4:10", help="search range of C [mm^2]")
    p.add_argument("--fit-all-windows", action="store_true",
                   help="fit C to every window after the first at once (each at its own time), "
                        "not only to the last: less noise on long runs (Python solver for the fit)")
    p.add_argument("--compare-c-mm2", type=float, default=0.0675,
                   help="also solve at this C and draw fig4_C<C>.png (paper: 0.0675; negative: skip)")
    p.add_argument("--fit-quantity", choices=FIT_QUANTITIES, default="bridge_liquid_content",
                   help="bins.csv column the continuum equation is fitted to: bridge liquid per "
                        "volume (default, conserved), liquid per volume by grain centre, or Q_b")
    p.add_argument("--steps", type=int, default=400, help="time steps of each continuum solve")
    p.add_argument("--solver", help="liquid-continuum binary (default: $LIQUID_CONTINUUM, build*/)")
    p.add_argument("--python-solver", action="store_true", help="use the Python solver")
    p.add_argument("--no-figures", action="store_true")
    add_progress_options(p)
    return p


def run_pipeline(args):
    """Run all steps; return the summary dict."""
    run_dir = args.run_dir
    if not os.path.isdir(run_dir):
        raise PostError("%s: not a folder" % run_dir)
    out = args.out or os.path.join(run_dir, "post")
    os.makedirs(out, exist_ok=True)
    atoms = _find_dumps(run_dir, args.atoms, "atoms")
    bridges = _find_dumps(run_dir, args.bridges, "bridges")
    if atoms is None:
        raise PostError("%s: no atoms*.dump[.gz] (give --atoms)" % run_dir)
    if bridges is None:
        raise PostError("%s: no bridges*.dump[.gz] (give --bridges)" % run_dir)
    log = _find_log(run_dir, args.log)
    summary = {"run_dir": run_dir, "geometry": args.geometry, "outputs": {}}
    notes = []

    dt = args.dt if args.dt else (timestep_from_log(log) if log else None)
    summary["dt"] = dt

    # 1. binning
    windows = args.windows
    if args.initial_snapshot and not windows:
        windows = initial_snapshot_windows(dumpio.list_timesteps(atoms), args.n_windows)
    ns = argparse.Namespace(
        geometry=args.geometry, bin_width_mm=args.bin_width_mm, bin_height_mm=args.bin_height_mm,
        a_range_mm=args.a_range_mm, z_range_mm=args.z_range_mm, depth_mm=None,
        sector_angle=args.sector_angle, axis_mm="0,0", from_step=None, to_step=None,
        windows=windows, n_windows=None if windows else args.n_windows,
        liquid_column=None, bridge_columns=args.bridge_columns, progress=args.progress)
    settings = bin_liquid.settings_from_args(ns)
    grid, results = bin_liquid.bin_run(settings, atoms, bridges)
    if len(results) < 2:
        raise PostError("need at least 2 windows (initial and final); have %d" % len(results))
    table = bin_liquid.results_table(grid, results, dt, None)
    bins_csv = os.path.join(out, "bins.csv")
    write_csv(bins_csv, table)
    summary["outputs"]["bins"] = bins_csv
    summary["windows"] = [{"index": r.index, "steps": [min(r.steps), max(r.steps)], "snapshots": len(r.steps)}
                          for r in results]
    if not args.no_figures:
        bin_liquid.plot_window(grid, results[-1], os.path.join(out, "bins.png"), args.geometry + " cell,")
        summary["outputs"]["bins_png"] = os.path.join(out, "bins.png")

    # 2. shear band (last window)
    last = int(results[-1].index)
    rows = rows_of_window(table, last)
    zs, fits = shear_band.fit_table(rows, args.geometry)
    band_csv = os.path.join(out, "band.csv")
    write_csv(band_csv, shear_band.fits_table(last, zs, fits), shear_band.CSV_COLUMNS)
    summary["outputs"]["band"] = band_csv
    bsum = shear_band.band_summary(zs, fits, args.geometry, shear_band.filling_height(rows),
                                   bin_liquid.CIRCULAR_R_SLIT)
    summary["band"] = bsum
    if not args.no_figures:
        shear_band.plot_band(rows, zs, fits, args.geometry, os.path.join(out, "band.png"), bsum,
                             "%s cell, window %d" % (args.geometry, last))
        summary["outputs"]["band_png"] = os.path.join(out, "band.png")

    # 3. depletion
    dep, per_z = depletion(rows, zs, fits, args.geometry, args.depletion_z_min_mm * 1e-3, args.edge_factor)
    first_rows = rows_of_window(table, int(results[0].index))
    dep0, _ = depletion(first_rows, zs, fits, args.geometry, args.depletion_z_min_mm * 1e-3, args.edge_factor)
    summary["depletion"] = {"value": dep, "initial_window_value": dep0, "per_height": per_z,
                            "z_min": args.depletion_z_min_mm * 1e-3, "edge_factor": args.edge_factor}

    # 4. continuum fit of C
    cont_csv = os.path.join(out, "continuum.csv")
    cont_json = os.path.join(out, "continuum.json")
    summary["continuum"] = None
    if dt is None:
        notes.append("no timestep size (no 'timestep' line in the log, no --dt): continuum fit skipped")
    else:
        duration = (np.mean(results[-1].steps) - np.mean(results[0].steps)) * dt
        solver = None if args.python_solver else continuum.find_solver(args.solver)
        c_all = None
        if args.fit_all_windows:
            c_all, per_window = _fit_all_windows(args, table, bins_csv, results, dt)
            rep = _solve_at(args, table, bins_csv, solver, duration, c_all, cont_csv, cont_json)
        elif solver:
            rep = continuum.run_solver(solver, _solver_args(args, bins_csv, duration) + [
                "--fit", "--C-range-mm2", args.C_range_mm2, "--output", cont_csv], cont_json)
            rep["solver"] = solver
        else:
            prob = _problem(args, table, bins_csv, duration)
            C = continuum.fit_c(prob, _c_range(args), args.steps)
            q = continuum.solve(prob, C, args.steps)
            continuum.write_solution(cont_csv, prob, q)
            rep = _python_report(prob, C, q)
            with open(cont_json, "w") as fh:
                json.dump(rep, fh, indent=2)
        if not solver:
            notes.append("liquid-continuum not found (build it, or set LIQUID_CONTINUUM): "
                         "used the Python solver")
        rep["duration"] = duration
        rep["quantity"] = args.fit_quantity
        rep["fit"] = "all windows" if c_all is not None else "last window"
        if c_all is not None:
            rep["per_window"] = per_window
        summary["continuum"] = rep
        summary["outputs"]["continuum"] = cont_csv
        if args.compare_c_mm2 is not None and args.compare_c_mm2 >= 0:
            stem = os.path.join(out, "continuum_C%g" % args.compare_c_mm2)
            summary["continuum_compare"] = _solve_at(args, table, bins_csv, solver, duration,
                                                     args.compare_c_mm2 * continuum.MM2,
                                                     stem + ".csv", stem + ".json")
            summary["continuum_compare"]["C_mm2"] = args.compare_c_mm2
            summary["outputs"]["continuum_compare"] = summary["continuum_compare"]["output"]

    # 5. conservation from the log
    summary["conservation"] = None
    if log is None:
        notes.append("no log file: liquid conservation not checked")
    else:
        summary["conservation"] = liquid_conservation(log, args.liquid_fix)
        summary["log"] = log

    # 6. figures
    if not args.no_figures:
        import figures
        if args.geometry == "linear":
            fa = ["fig4", "--bins", bins_csv, "--initial"] + (
                ["--continuum", cont_csv, "--continuum-quantity", args.fit_quantity,
                 "--c-mm2", "%.4g" % summary["continuum"]["C_mm2"]]
                if summary["continuum"] else []) + ["--out", os.path.join(out, "fig4.png")]
            figures.run(fa)
            summary["outputs"]["fig4"] = os.path.join(out, "fig4.png")
            cmp_ = summary.get("continuum_compare")
            if cmp_:
                png = os.path.join(out, "fig4_C%g.png" % cmp_["C_mm2"])
                figures.run(["fig4", "--bins", bins_csv, "--initial", "--continuum", cmp_["output"],
                             "--continuum-quantity", args.fit_quantity, "--c-mm2", "%g" % cmp_["C_mm2"],
                             "--out", png])
                summary["outputs"]["fig4_compare"] = png
        else:
            fa = ["fig3", "--label-m2", "this run", "--m2"] + list(bridges) + \
                ["--out", os.path.join(out, "fig3.png"), "--csv", os.path.join(out, "fig3.csv")]
            figures.run(fa)
            summary["outputs"]["fig3"] = os.path.join(out, "fig3.png")
        fb = ["fig2b", "--geometry", args.geometry, "--bridges"] + list(bridges) + ["--atoms"] + list(atoms) + \
            ["--slit-mm", "%g" % (25.0 if args.geometry == "linear" else 150.0),
             "--out", os.path.join(out, "fig2b.png")]
        if args.bridge_columns:
            fb += ["--bridge-columns", args.bridge_columns]
        figures.run(fb)
        summary["outputs"]["fig2b"] = os.path.join(out, "fig2b.png")
    summary["notes"] = notes
    with open(os.path.join(out, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=2, default=float)
    return summary


def format_summary(s):
    """The short text summary of a pipeline run."""
    lines = []
    w = s["windows"]
    lines.append("run %s (%s cell): %d windows, steps %d..%d"
                 % (s["run_dir"], s["geometry"], len(w), w[0]["steps"][0], w[-1]["steps"][1]))
    b = s["band"]
    a = "x" if s["geometry"] == "linear" else "R"
    if b.get("heights_fitted"):
        lines.append("shear band (last window): %s_c = %.2f mm at the surface, W = %.2f..%.2f mm "
                     "(%d/%d heights fitted)" % (a, b["surface_centre"] * 1e3, b["width_min"] * 1e3,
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
        rms = c.get("rms_residual")
        lines.append("continuum fit of %s: C = %.4g mm^2 (paper: 0.0675 mm^2), rms residual %s, "
                     "duration %.4g s [%s]" % (c.get("quantity", "?"), c["C_mm2"],
                                               "%.3g" % rms if rms is not None else "n/a",
                                               c["duration"], os.path.basename(str(c.get("solver")))))
    cc = s.get("continuum_compare")
    if c and cc and cc.get("rms_residual") is not None and c.get("rms_residual"):
        lines.append("continuum at C = %g mm^2: rms residual %.3g (%.2f x the fitted C's)"
                     % (cc["C_mm2"], cc["rms_residual"], cc["rms_residual"] / c["rms_residual"]))
    cons = s["conservation"]
    if cons:
        lines.append("liquid conservation (log, f_%s): max |f[7]| = %.3g, final f[7] = %.3g, "
                     "(f[1]_end - f[1]_0)/f[1]_0 = %.3g over %d rows"
                     % (cons["fix_id"], cons["max_abs_relative_change"], cons["final_relative_change"],
                        cons["relative_change_total"], cons["rows"]))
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
