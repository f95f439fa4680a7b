#!/usr/bin/env python3
"""C of several runs side by side, with the mean and its scatter.

Reads the summary.json the pipeline wrote for each run (RUN/post/summary.json or the
file itself) and prints, per run, C fitted to the bridge liquid per volume and to Q_b
[mm^2], the relative rms residuals, the depletion and the bridge count at the start and
the end; then for each definition the mean, the standard deviation and the standard
error of the mean over the runs. --csv writes the table.

--band prints the shear band instead (band centre and width at the surface from the erf
fit [mm], the depletion [%], the band/outside ratios of liquid and of bridge number of the
last window), with the mean and scatter per group: e.g. a full ring against sectors of it,
--by sector_angle.

--extrapolate-rigid fits C linear in P/E (run.json's pressure over youngs) through the runs
(a stiffness sweep) and prints C at P/E -> 0, rigid grains, with its standard error: from
the residual scatter of the line, or, with --seed-scatter SEEDS.csv (this tool's CSV of
independent runs at one P/E and the same displacement), from the seeds' standard deviation
taken as every point's error (with the line's chi^2 per degree of freedom, which says
whether the points scatter more than the seeds do). --fit-json writes the fit (for
figures.py stiffness).

Example: runs_table.py out/seed1/linear_m2 out/seed2/linear_m2 out/seed3/linear_m2
"""

import argparse
import json
import math
import os
import sys

import numpy as np

from postutil import HelpFormatter, PostError, read_csv, run_main, write_csv

QUANTITIES = (("bridge_liquid_content", "C (bridge liquid) [mm^2]"), ("bridge_volume_mean", "C (Q_b) [mm^2]"))


def load(path):
    p = path
    if os.path.isdir(p):
        p = os.path.join(p, "post", "summary.json") if not os.path.exists(os.path.join(p, "summary.json")) \
            else os.path.join(p, "summary.json")
    if not os.path.exists(p):
        raise PostError("%s: no summary.json (run post/pipeline.py first)" % path)
    with open(p) as fh:
        return json.load(fh)


def stats(values):
    v = np.array([x for x in values if x is not None and math.isfinite(x)])
    if len(v) == 0:
        return math.nan, math.nan, math.nan
    sd = float(v.std(ddof=1)) if len(v) > 1 else math.nan
    return float(v.mean()), sd, sd / math.sqrt(len(v)) if len(v) > 1 else math.nan


def main(argv=None):
    p = argparse.ArgumentParser(prog="runs_table.py", formatter_class=HelpFormatter,
                                description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+", help="run folders (or their summary.json)")
    p.add_argument("--csv", help="also write the table as CSV")
    p.add_argument("--by", help="group by this run.json key (e.g. youngs) instead of one group")
    p.add_argument("--band", action="store_true", help="the shear band and band/outside ratios instead of C")
    p.add_argument("--extrapolate-rigid", action="store_true",
                   help="also fit C linear in P/E (run.json's pressure / youngs) over the runs and give C at "
                        "P/E -> 0 (rigid grains) with its standard error")
    p.add_argument("--seed-scatter", metavar="CSV",
                   help="with --extrapolate-rigid: this tool's CSV of seeds at one setting; their sd of C "
                        "is every point's error")
    p.add_argument("--fit-json", help="with --extrapolate-rigid: write the fit as JSON")
    args = p.parse_args(argv)
    if (args.seed_scatter or args.fit_json) and not args.extrapolate_rigid:
        raise PostError("--seed-scatter and --fit-json belong to --extrapolate-rigid")
    if args.band:
        return band_table(args)
    rows = []
    for r in args.runs:
        s = load(r)
        byq = s.get("continuum_by_quantity") or {}
        cons = s.get("conservation") or {}
        key = group_key(s, args.by)
        rows.append({"run": os.path.basename(os.path.normpath(s.get("run_dir") or r)), "group": key,
                     "C_liquid": (byq.get("bridge_liquid_content") or {}).get("C_mm2"),
                     "C_qb": (byq.get("bridge_volume_mean") or {}).get("C_mm2"),
                     "res_liquid": (byq.get("bridge_liquid_content") or {}).get("residual_over_no_transport"),
                     "res_qb": (byq.get("bridge_volume_mean") or {}).get("residual_over_no_transport"),
                     "depletion": (s.get("depletion") or {}).get("value"),
                     "bridges_first": cons.get("bridges_first"), "bridges_last": cons.get("bridges_last"),
                     "p_over_e": pressure_over_youngs(s),
                     "shear": (s["windows"][-1].get("shear_text") if s.get("windows") else None)})
    fmt = lambda v, f="%.4g": (f % v) if v is not None and math.isfinite(v) else "n/a"  # noqa: E731
    print("%-28s %-22s %10s %8s %10s %8s %9s %s" % ("run", "sheared", "C_liq", "res", "C_Q_b", "res",
                                                    "deplet.", "bridges"))
    for r in rows:
        print("%-28s %-22s %10s %8s %10s %8s %8s%% %s -> %s" % (
            r["run"][:28], r["shear"] or "", fmt(r["C_liquid"]), fmt(r["res_liquid"], "%.2f"), fmt(r["C_qb"]),
            fmt(r["res_qb"], "%.2f"), fmt(100 * r["depletion"] if r["depletion"] is not None else None, "%.1f"),
            fmt(r["bridges_first"], "%d"), fmt(r["bridges_last"], "%d")))
    groups = sorted({r["group"] for r in rows}, key=lambda g: (g is None, g))
    for g in groups:
        sel = [r for r in rows if r["group"] == g]
        for col, label in (("C_liquid", "C fitted to the bridge liquid per volume"), ("C_qb", "C fitted to Q_b")):
            m, sd, se = stats([r[col] for r in sel])
            print("%s%s: %s mm^2, sd %s, standard error %s over %d run(s)"
                  % ("" if g is None else "%s = %s: " % (args.by, g), label, fmt(m), fmt(sd), fmt(se), len(sel)))
    if args.extrapolate_rigid:
        fit = rigid_extrapolation(rows, seed_sd(args.seed_scatter) if args.seed_scatter else None)
        if args.fit_json:
            with open(args.fit_json, "w") as fh:
                json.dump(fit, fh, indent=1)
    if args.csv:
        write_csv(args.csv, {k: np.array([np.nan if r[k] is None else r[k] for r in rows], dtype=float)
                             for k in ("C_liquid", "C_qb", "res_liquid", "res_qb", "depletion", "bridges_first",
                                       "bridges_last", "p_over_e")})
    return 0


def run_setting(summary, key):
    """run.json's `key` for this run, or None."""
    rs = summary.get("run_settings")
    return json.load(open(rs)).get(key) if rs and os.path.exists(rs) else None


def pressure_over_youngs(summary):
    """P/E of the run (run.json's pressure over youngs), or None."""
    P, E = run_setting(summary, "pressure"), run_setting(summary, "youngs")
    return float(P) / float(E) if P is not None and E else None


def linear_fit(x, y, sigma=None):
    """Least squares y = c0 + a x: (c0, se of c0, a, se of a, chi^2 per dof). Without sigma the
    standard errors come from the residual scatter (NaN with fewer than 3 points) and chi^2 is
    NaN; with sigma (every point's error) they are sigma's propagation, chi^2 = residuals over
    sigma."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    n = len(x)
    if n < 2 or np.ptp(x) == 0:
        raise PostError("a fit in P/E needs at least 2 runs at different P/E")
    xm = x.mean()
    sxx = float(np.sum((x - xm) ** 2))
    a = float(np.sum((x - xm) * (y - y.mean())) / sxx)
    c0 = float(y.mean() - a * xm)
    rss = float(np.sum((y - c0 - a * x) ** 2))
    chi2 = rss / sigma ** 2 / (n - 2) if sigma and n > 2 else math.nan
    if sigma:
        s2 = sigma ** 2
    elif n < 3:
        return c0, math.nan, a, math.nan, chi2
    else:
        s2 = rss / (n - 2)
    return c0, math.sqrt(s2 * (1.0 / n + xm * xm / sxx)), a, math.sqrt(s2 / sxx), chi2


def seed_sd(path):
    """Standard deviation of C (both definitions) over the runs of a runs_table CSV."""
    t = read_csv(path)
    out = {}
    for col in ("C_liquid", "C_qb"):
        v = np.asarray(t.get(col, []), float)
        v = v[np.isfinite(v)]
        if len(v) < 2:
            raise PostError("%s: %s of at least 2 runs needed for a scatter" % (path, col))
        out[col] = float(v.std(ddof=1))
    return out


def rigid_extrapolation(rows, sigmas=None):
    """C at P/E -> 0 for both definitions, from a straight line in P/E through the runs;
    ``sigmas`` (per definition) the points' error from seeds, else the line's scatter."""
    out = {}
    for col, label in (("C_liquid", "C fitted to the bridge liquid per volume"), ("C_qb", "C fitted to Q_b")):
        pts = [(r["p_over_e"], r[col]) for r in rows if r["p_over_e"] is not None and r[col] is not None]
        if len(pts) < 2:
            print("%s at P/E -> 0: n/a (needs 2 runs with run.json pressure and youngs)" % label)
            continue
        xs, ys = zip(*pts)
        sigma = sigmas[col] if sigmas else None
        c0, se, a, se_a, chi2 = linear_fit(xs, ys, sigma)
        fmt = lambda v: ("%.4g" % v) if math.isfinite(v) else "n/a"  # noqa: E731
        err = ("; errors: the seeds' sd %s mm^2 per point, chi^2 per dof %s" % (fmt(sigma), fmt(chi2))
               if sigma else "")
        print("%s at P/E -> 0 (rigid grains; linear in P/E over %d runs, P/E %.3g..%.3g): %s mm^2, "
              "standard error %s; slope %s mm^2 per unit P/E (se %s)%s"
              % (label, len(pts), min(xs), max(xs), fmt(c0), fmt(se), fmt(a), fmt(se_a), err))
        out[col] = {"C0_mm2": c0, "se_mm2": se, "slope_mm2": a, "slope_se_mm2": se_a, "runs": len(pts),
                    "sigma_mm2": sigma, "chi2_per_dof": chi2 if math.isfinite(chi2) else None,
                    "p_over_e": list(xs), "C_mm2": list(ys)}
    return out


def group_key(summary, key):
    """The value of run.json's `key` for this run (None without --by or run.json)."""
    return run_setting(summary, key) if key else None


BAND_COLUMNS = (("centre_mm", "band centre at the surface [mm]"), ("width_mm", "band width W at the surface [mm]"),
                ("depletion_pct", "depletion [%]"), ("liquid_ratio", "band/outside liquid ratio"),
                ("bridge_ratio", "band/outside bridge-number ratio"))


def band_row(summary, path, key):
    band, dep, trend = (summary.get(k) or {} for k in ("band", "depletion", "trend"))
    scaled = lambda v, f: None if v is None else f * v  # noqa: E731
    return {"run": os.path.basename(os.path.normpath(summary.get("run_dir") or path)),
            "group": group_key(summary, key),
            "shear": summary["windows"][-1].get("shear_text") if summary.get("windows") else None,
            "centre_mm": scaled(band.get("surface_centre"), 1e3), "width_mm": scaled(band.get("surface_width"), 1e3),
            "depletion_pct": scaled(dep.get("value"), 100.0), "liquid_ratio": trend.get("liquid_ratio_last"),
            "bridge_ratio": trend.get("bridge_ratio_last")}


def as_number(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return np.nan


def band_table(args):
    rows = [band_row(load(r), r, args.by) for r in args.runs]
    fmt = lambda v, f="%.4g": (f % v) if v is not None and math.isfinite(v) else "n/a"  # noqa: E731
    gfmt = lambda g: "" if g is None else (fmt(g) if isinstance(g, (int, float)) else str(g))  # noqa: E731
    print("%-28s %-12s %-24s %9s %8s %8s %8s %8s" % ("run", args.by or "", "sheared", "centre", "W", "deplet.",
                                                      "liq.rat", "br.rat"))
    for r in rows:
        print("%-28s %-12s %-24s %9s %8s %7s%% %8s %8s" % (
            r["run"][:28], gfmt(r["group"]), (r["shear"] or "")[:24],
            fmt(r["centre_mm"]), fmt(r["width_mm"]), fmt(r["depletion_pct"], "%.1f"),
            fmt(r["liquid_ratio"], "%.3f"), fmt(r["bridge_ratio"], "%.3f")))
    groups = sorted({r["group"] for r in rows}, key=lambda g: (g is None, str(g) if isinstance(g, str) else g))
    for g in groups:
        sel = [r for r in rows if r["group"] == g]
        for col, label in BAND_COLUMNS:
            m, sd, se = stats([r[col] for r in sel])
            print("%s%s: %s, sd %s, standard error %s over %d run(s)"
                  % ("" if g is None else "%s = %s: " % (args.by, g), label, fmt(m), fmt(sd), fmt(se), len(sel)))
    if args.csv:
        if any(isinstance(r["group"], str) for r in rows):  # e.g. --by model: the groups' order above
            cols = {"group_index": np.array([groups.index(r["group"]) for r in rows])}
        else:
            cols = {"group": np.array([as_number(r["group"]) for r in rows])}
        cols.update({c: np.array([np.nan if r[c] is None else r[c] for r in rows], dtype=float)
                     for c, _ in BAND_COLUMNS})
        write_csv(args.csv, cols)
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main, prog="runs_table.py"))
