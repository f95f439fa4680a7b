#!/usr/bin/env python3
"""Is C a constant of the run? C fitted over successive intervals of the shear.

  c_intervals.py RUN --every S [--windows-per-interval N] [--csv c_intervals.csv]
                 [-- PIPELINE OPTIONS]

The pipeline fits C to the whole run: the continuum equation solved from the first
snapshot, compared with every later window. If C were a material constant, the same fit
over [0, S], [S, 2S], ... (each solved from the interval's own first snapshot, with the
rate of that interval) would give the same C within the scatter. This tool runs
post/pipeline.py once per interval (``--windows``: the snapshot at the interval's start
alone, then the rest of the interval in N - 1 windows of equal count; tables only, into
RUN/post_intervals/<from>_<to>) and prints C of both definitions, the relative residuals
and the depletion at the interval's end, with the range of C over which the residual stays
within --tolerance (5 %) of its minimum (how well the interval determines C); --csv
writes the table. Options after ``--`` go to the pipeline (e.g. the linear cell's
--z-range-mm 0:19 --bin-height-mm 2 --solver build/liquid-continuum). The shear is in the
run's unit (run.json: m or turns).

Example: c_intervals.py out/seed1 --every 2 -- --z-range-mm 0:19 --bin-height-mm 2
"""

import argparse
import contextlib
import json
import math
import os
import sys

import numpy as np

import bin_liquid
import dumpio
import pipeline
from postutil import HelpFormatter, PostError, read_csv, run_main, write_csv
from runinfo import find_dumps, read_run_settings

QUANTITIES = (("bridge_liquid_content", "C_liquid", "res_liquid"), ("bridge_volume_mean", "C_qb", "res_qb"))


def dump_steps(run_dir, settings):
    """The run's snapshot steps on its dump grid (as the pipeline takes them)."""
    atoms = find_dumps(run_dir, None, "atoms", settings.get("atoms_dump"))
    if atoms is None:
        raise PostError("%s: no atoms*.dump[.gz]" % run_dir)
    steps = dumpio.list_timesteps(atoms)
    off = set(bin_liquid.off_grid_steps(steps, settings.get("first_shear_step"), settings.get("dump_every")))
    return [s for s in steps if s not in off]


def shear_of(settings, step):
    return (step - settings["first_shear_step"]) * settings["shear_per_step"]


def interval_windows(steps, settings, lo, hi, n):
    """--windows of one interval [lo, hi] of the shear: its first snapshot alone, then the
    others up to hi in n - 1 windows of equal count; None if it holds fewer than n."""
    sel = [s for s in steps if lo - 1e-9 <= shear_of(settings, s) <= hi + 1e-9]
    if len(sel) < n:
        return None
    return pipeline.initial_snapshot_windows(sel, n)


def cost_range(profile_csv, tolerance):
    """C range [mm^2] over which the fit's relative residual stays within (1 + tolerance)
    of its minimum, from the cost profile (liquid-continuum --profile), interpolated in
    log C; (None, None) without a profile. An end at the profile's edge is that edge."""
    if not profile_csv or not os.path.exists(profile_csv):
        return None, None
    t = read_csv(profile_csv)
    c, r = np.log(np.asarray(t["C_mm2"], float)), np.asarray(t["relative_rms_residual"], float)
    k = int(np.argmin(r))
    limit = r[k] * (1.0 + tolerance)

    def crossing(step):
        j = k
        while 0 <= j + step < len(r) and r[j + step] <= limit:
            j += step
        if not 0 <= j + step < len(r):
            return float(np.exp(c[j]))
        a, b = j, j + step  # r[a] <= limit < r[b]
        f = (limit - r[a]) / (r[b] - r[a])
        return float(np.exp(c[a] + f * (c[b] - c[a])))
    return crossing(-1), crossing(+1)


def intervals(settings, steps, every):
    if every <= 0:
        raise PostError("--every must be positive")
    shears = sorted(shear_of(settings, s) for s in steps)
    # the last dump may lie up to one dump spacing before the run's end
    spacing = max(shears[-1] - shears[-2], 0.0) if len(shears) > 1 else 0.0
    end = shears[-1] + spacing
    k, out = 0, []
    while (k + 1) * every <= end + 1e-9 * every:
        out.append((k * every, (k + 1) * every))
        k += 1
    if not out:
        raise PostError("the run reaches %.4g only, less than one interval of %g" % (end, every))
    return out


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    extra = []
    if "--" in argv:
        k = argv.index("--")
        argv, extra = argv[:k], argv[k + 1:]
    p = argparse.ArgumentParser(prog="c_intervals.py", formatter_class=HelpFormatter,
                                description=__doc__.split("\n\n")[0])
    p.add_argument("run_dir", help="run folder (with run.json)")
    p.add_argument("--every", type=float, required=True, help="interval length in the run's shear unit")
    p.add_argument("--windows-per-interval", type=int, default=5,
                   help="windows of each interval, the first being its first snapshot")
    p.add_argument("--tolerance", type=float, default=0.05,
                   help="C range printed: where the relative residual is within this fraction of its minimum")
    p.add_argument("--csv", help="also write the table as CSV")
    args = p.parse_args(argv)
    if args.windows_per_interval < 2:
        raise PostError("--windows-per-interval must be at least 2 (the start and one window)")
    if args.tolerance < 0:
        raise PostError("--tolerance must not be negative")
    rs = read_run_settings(args.run_dir)
    for key in ("first_shear_step", "shear_per_step"):
        if rs.get(key) is None:
            raise PostError("%s: run.json has no %s" % (args.run_dir, key))
    steps = dump_steps(args.run_dir, rs)
    rows = []
    for lo, hi in intervals(rs, steps, args.every):
        w = interval_windows(steps, rs, lo, hi, args.windows_per_interval)
        if w is None:
            print("%g-%g: fewer than %d snapshots, skipped" % (lo, hi, args.windows_per_interval))
            continue
        out = os.path.join(args.run_dir, "post_intervals", "%g_%g" % (lo, hi))
        os.makedirs(out, exist_ok=True)
        with open(os.path.join(out, "summary.txt"), "w") as fh, contextlib.redirect_stdout(fh):
            pipeline.main([args.run_dir, "--out", out, "--windows", w, "--no-figures", "--no-c-of-z",
                           "--no-progress"] + extra)
        with open(os.path.join(out, "summary.json")) as fh:
            s = json.load(fh)
        row = {"shear_from": lo, "shear_to": hi, "depletion": (s.get("depletion") or {}).get("value")}
        for q, c, r in QUANTITIES:
            fit = (s.get("continuum_by_quantity") or {}).get(q) or {}
            row[c], row[r] = fit.get("C_mm2"), fit.get("residual_over_no_transport")
            row[c + "_lo"], row[c + "_hi"] = cost_range(fit.get("profile"), args.tolerance)
        rows.append(row)
    unit = rs.get("shear_unit", "")
    fmt = lambda v, f="%.4g": (f % v) if v is not None and math.isfinite(v) else "n/a"  # noqa: E731
    rng = lambda r, c: "%s..%s" % (fmt(r[c + "_lo"], "%.2g"), fmt(r[c + "_hi"], "%.2g"))  # noqa: E731
    print("%-12s %9s %13s %6s %9s %13s %6s %8s" % ("shear [%s]" % unit, "C_liq", "range", "res", "C_Q_b",
                                                  "range", "res", "deplet."))
    for r in rows:
        print("%-12s %9s %13s %6s %9s %13s %6s %7s%%" % (
            "%g-%g" % (r["shear_from"], r["shear_to"]), fmt(r["C_liquid"]), rng(r, "C_liquid"),
            fmt(r["res_liquid"], "%.2f"), fmt(r["C_qb"]), rng(r, "C_qb"), fmt(r["res_qb"], "%.2f"),
            fmt(None if r["depletion"] is None else 100 * r["depletion"], "%.1f")))
    print("(range: C [mm^2] where the relative residual is within %g %% of its minimum)" % (100 * args.tolerance))
    if args.csv:
        write_csv(args.csv, {k: np.array([math.nan if r[k] is None else r[k] for r in rows], float)
                             for k in ("shear_from", "shear_to", "C_liquid", "C_liquid_lo", "C_liquid_hi",
                                       "res_liquid", "C_qb", "C_qb_lo", "C_qb_hi", "res_qb", "depletion")})
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, prog="c_intervals.py"))
