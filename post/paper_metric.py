#!/usr/bin/env python3
"""Fig. 3's depletion measured the paper's way, one row per post-processed sector run.

The paper (Mani et al., PRL 108, 248001, Fig. 3) reads its depletion off the radial profile
of the liquid per sample volume of the bridges above z = 3.4 mm: the band's minimum against
the far field. This tool does the same on the profile post/pipeline.py writes
(RUN/post/profile.csv: the last bridge snapshot, bins of 2.5 mm in r, rows with centre
z > 3.4 mm):

  far field    mean of the bins whose centre lies FAR (2-16 mm and 50-78 mm) from the outer
               wall (the plateaus left and right of the band; the walls' first bins left out)
  minimum      the lowest bin whose centre lies in BAND (16-50 mm from the outer wall; the
               slit is at 30 mm); "3-bin": the lowest mean of three neighbouring bins centred
               there (less noise, a shallower minimum)
  depletion    1 - minimum / far field

and, on the same rows and bins of the last window of RUN/post/bins.csv, the same metric for
the number of bridges per sample volume: the contact-number dip (what M1's liquid follows).
Beside them: the band/outside bridge-number ratio of the pipeline's trend (the README's
metric), the band width W(z) of erf fits to the binned omega of bins.csv (post/shear_band.py;
at each height the median over the sheared windows, robust against one snapshot's misfit; where
the pipeline ran with --rate-average pooled, its band.csv: the fits to the pooled velocities) at
the lowest fitted height, at mid
filling and at the top, the inertial number I and P/E at mid filling computed
from the measured band (not from an assumed W):

  gamma_dot = R_c |Delta omega| / (sqrt(pi) W)     (the erf profile's largest slope)
  P         = rho_s phi g (H - z)                  (the weight of the grains above z; phi the
                                                    band column's mean solid fraction)
  I         = gamma_dot d / sqrt(P / rho_s),  d = rmin + rmax (mean diameter)

the same from the dumps at the last window's last snapshot (every bridge above z_min, and
the 3.4-14 mm slab), with each one's value at the first snapshot (the offset of the metric
with no shear: a minimum over noisy bins); and from summary.json the Q_b depletion (the README's metric), C fitted to the bridge liquid
per volume with its residual over the no-transport one. --profile-csv takes a profile
(e.g. doc/results/sector_8turns_fig3.csv) and a column instead of a run folder.

The grains' rattling (rattling(); section 5 of doc/results/fig3_level.md): the sd of
omega = v_phi / r over the grains above 3 mm far from the band (r - R_s in -45..-15 mm, at
rest, and 10..25 mm, turning with the drive), over the drive's Omega = 2 pi / period, from the
atoms dump at the last window's last snapshot (columns rattling_inner, rattling_outer; with
--series --rattling at every snapshot). The pipeline's |gamma_dot| from each window's own
velocities fails once this is a few tenths (a slow drive: the rattling keeps its size);
pipeline.py --rate-average pooled is the remedy (rate_average says which a row used).

--series reads a run's bridge dumps itself (no pipeline needed) and gives the metric of
every snapshot on the run's dump grid: liquid and bridge number per sample volume of the
bridges above z_min, in r bins of 2.5 mm from run.json's r_inner to r_outer (bin volume
proportional to r dr: the rows' height cancels in the ratio). Its rows are the pipeline's
profile of one-snapshot windows, up to the pipeline's row rule (rows with centre above
z_min, so from 3 mm for z_min = 3.4 mm, and up to run.json's height, 15 mm, where this
takes every bridge above z_min). Both divide by a column's area, not by its filled height:
where the band's dilation lifts the surface above it, the bridges of that heap count as
band liquid. --z-max-mm 14 measures a slab the packing fills everywhere instead.

Example: paper_metric.py RUN1 RUN2 ... --csv table.csv
"""

import argparse
import json
import math
import os

import numpy as np

import csv

from postutil import HelpFormatter, PostError, read_csv, run_main

FAR_MM = ((2.0, 16.0), (50.0, 78.0))
BAND_MM = (16.0, 50.0)
G = 9.81
#: the rattling's regions, far from the band: r - R_s in these ranges [mm] (inner: at rest;
#: outer: turning with the drive; 105-135 and 160-175 mm in the paper's cell)
RATTLING_MM = ((-45.0, -15.0), (10.0, 25.0))
RATTLING_Z_MIN = 3e-3   # [m]: grains above the bottom layer, which the rings hold


def _in(x, lo, hi):
    return (x >= lo) & (x <= hi)


def paper_depletion(dist_mm, content, far=FAR_MM, band=BAND_MM, nbins=1):
    """1 - (band minimum) / (far-field mean) of a radial profile.

    dist_mm: bin centres [mm from the outer wall]; content: the profile (any unit). nbins = 1:
    the lowest bin centred in ``band``; nbins = 3: the lowest mean of a bin centred in band and
    its two neighbours (in distance order). Returns dict(far, minimum, at_mm, depletion)."""
    d = np.asarray(dist_mm, dtype=float)
    y = np.asarray(content, dtype=float)
    if d.shape != y.shape or d.ndim != 1:
        raise PostError("paper_depletion: distance and content of different shapes")
    order = np.argsort(d)
    d, y = d[order], y[order]
    sel = np.zeros(len(d), dtype=bool)
    for lo, hi in far:
        sel |= _in(d, lo, hi)
    sel &= np.isfinite(y)
    if not sel.any():
        raise PostError("paper_depletion: no bin in the far field %s mm" % (far,))
    ff = float(y[sel].mean())
    if nbins == 1:
        yy = y
    elif nbins == 3:
        yy = np.full(len(y), np.nan)
        yy[1:-1] = (y[:-2] + y[1:-1] + y[2:]) / 3.0
    else:
        raise PostError("paper_depletion: nbins must be 1 or 3")
    cand = _in(d, band[0], band[1]) & np.isfinite(yy)
    if not cand.any():
        raise PostError("paper_depletion: no bin in the band %s mm" % (band,))
    k = np.nonzero(cand)[0][np.argmin(yy[cand])]
    if not ff > 0:
        raise PostError("paper_depletion: far field %g not positive" % ff)
    return {"far": ff, "minimum": float(yy[k]), "at_mm": float(d[k]), "depletion": 1.0 - float(yy[k]) / ff}


def last_window_rows(bins):
    w = bins["window"]
    m = w == np.nanmax(w)
    return {k: v[m] for k, v in bins.items()}


def column_profile(rows, numerator, z_min, r_outer):
    """Per radial column of the rows with centre z > z_min up to the highest row holding a
    bridge (as the pipeline's profile): sum(numerator) / sum(bin_volume). Returns the
    distances from the outer wall [mm] and the profile."""
    z = rows["z"]
    top = np.nanmax(z[rows["n_bridges"] > 0]) if (rows["n_bridges"] > 0).any() else -np.inf
    sel = (z > z_min) & (z <= top + 1e-12)
    r = rows["r"][sel]
    num = rows[numerator][sel]
    vol = rows["bin_volume"][sel]
    rs = np.unique(r)
    prof = np.array([num[r == x].sum() / vol[r == x].sum() for x in rs])
    return (r_outer - rs) * 1e3, prof


def band_heights(band, want_z, which="median"):
    """The erf band at the fitted heights nearest to each of ``want_z``: [(z, W, a_c,
    amplitude)] [m, m, m, rad/s]. which = "last": the last window's fit; "median" (default):
    the median over the sheared windows (window > 0) of each height's fits, which a single
    snapshot's misfit (W of a fraction of a grain, or of the whole cell) does not move."""
    w = band["window"]
    ok = band["ok"] > 0
    m = ok & ((w == np.nanmax(w)) if which == "last" else (w > 0))
    if not m.any():
        return []
    zs = np.unique(band["z"][m])
    out = []
    for zz in want_z:
        z0 = zs[int(np.argmin(np.abs(zs - zz)))]
        k = m & (np.abs(band["z"] - z0) < 1e-12)
        out.append((float(z0), float(np.median(band["width"][k])), float(np.median(band["a_c"][k])),
                    float(np.median(band["amplitude"][k]))))
    return out


def sheared_band_fits(bins):
    """The erf band (shear_band.fit_table) of every sheared window (window > 0) of a circular
    run's bins.csv, as one fits_table dict (the pipeline's band.csv holds the last window's
    only)."""
    import shear_band
    parts = []
    for w in np.unique(bins["window"]):
        if w <= 0:
            continue
        m = bins["window"] == w
        rows = {k: v[m] for k, v in bins.items()}
        zs, fits = shear_band.fit_table(rows, "circular")
        parts.append(shear_band.fits_table(int(w), zs, fits))
    if not parts:
        raise PostError("bins.csv: no sheared window")
    return {k: np.concatenate([p[k] for p in parts]).astype(float) for k in parts[0]}


def inertial_number(r_c, d_omega, width, d_mean, phi, height, z, rho=2500.0):
    """I at height z of an erf band: gamma_dot = R_c |d_omega| / (sqrt(pi) W), P = rho phi g (H - z)."""
    gdot = abs(r_c * d_omega) / (math.sqrt(math.pi) * width)
    p = rho * phi * G * (height - z)
    if p <= 0:
        return math.nan, gdot, p
    return gdot * d_mean / math.sqrt(p / rho), gdot, p


def rattling(cols, omega_drive, r_slit, z_min, regions=RATTLING_MM):
    """The grains' rattling in one atoms snapshot: the sd of omega = v_phi / r of the grains
    above z_min in each region of ``regions`` (r - R_s [mm], far from the band, where the mean
    flow is uniform), in units of the drive's Omega. Returns (inner, outer); NaN where a
    region holds fewer than two grains. A slow drive keeps the rattling's absolute size, so
    this grows with the period (fig3_level.md, section 5)."""
    import bin_liquid
    r, z, _, omega = bin_liquid.grain_coordinates(cols, "circular")
    out = []
    for lo, hi in regions:
        sel = (z > z_min) & (r > r_slit + lo * 1e-3) & (r < r_slit + hi * 1e-3) & np.isfinite(omega)
        out.append(float(np.std(omega[sel]) / abs(omega_drive)) if sel.sum() > 1 else math.nan)
    return tuple(out)


def dumps_by_step(run_dir, rs, name, default):
    """{step: path} of a run's dumps (run.json's NAME pattern, else DEFAULT; also .gz) on its
    dump grid (the first shear step and multiples of dump_every: a continued start is not)."""
    import glob
    import re
    every, s0 = rs.get("dump_every"), rs.get("first_shear_step", 0)
    pattern = os.path.join(run_dir, rs.get(name, default))
    out = {}
    for path in glob.glob(pattern) + glob.glob(pattern + ".gz"):
        st = int(re.search(r"\.(\d+)\.dump", path).group(1))
        if st == s0 or not every or st % int(every) == 0:
            out[st] = path
    return dict(sorted(out.items()))


def rattling_of_step(run_dir, rs, step, z_min=RATTLING_Z_MIN):
    """rattling() of the run's atoms dump at STEP: (inner, outer), NaN without that dump or
    without a period in run.json."""
    import dumpio
    path = dumps_by_step(run_dir, rs, "atoms_dump", "atoms.*.dump").get(int(step))
    if path is None or not rs.get("period"):
        return math.nan, math.nan
    for snap in dumpio.read_atoms([path], required=("x", "y", "z", "vx", "vy")):
        if int(snap.timestep) == int(step):
            return rattling(snap.columns, 2 * math.pi / float(rs["period"]), float(rs.get("slit", 0.150)), z_min)
    return math.nan, math.nan


def run_row(run_dir, z_min, rho, youngs_default, post_name="post"):
    post = os.path.join(run_dir, post_name)
    with open(os.path.join(run_dir, "run.json")) as fh:
        rs = json.load(fh)
    with open(os.path.join(post, "summary.json")) as fh:
        sm = json.load(fh)
    prof = read_csv(os.path.join(post, "profile.csv"))
    liq = paper_depletion(prof["distance_from_outer_wall"] * 1e3, prof["content"])
    liq3 = paper_depletion(prof["distance_from_outer_wall"] * 1e3, prof["content"], nbins=3)
    rows = last_window_rows(read_csv(os.path.join(post, "bins.csv")))
    r_outer = float(rs["r_outer"])
    dist, nb = column_profile(rows, "n_bridges", z_min, r_outer)
    con = paper_depletion(dist, nb)
    height = float(rs["height"])
    d_mean = float(rs["rmin"]) + float(rs["rmax"])
    pooled = sm.get("rate_average") == "pooled"  # the band of the pooled velocities: band.csv
    band = read_csv(os.path.join(post, "band.csv")) if pooled else sheared_band_fits(read_csv(os.path.join(post, "bins.csv")))
    fitted = band_heights(band, [0.0, height / 2, height], "last" if pooled else "median")
    row = {"run": os.path.basename(os.path.normpath(run_dir)), "model": rs.get("model", ""),
           "turns": sm["windows"][-1].get("shear", [math.nan, math.nan])[-1] if sm.get("windows") else math.nan,
           "period_s": rs.get("period", math.nan), "youngs_Pa": rs.get("youngs", youngs_default),
           "depletion_paper": liq["depletion"], "depletion_paper_3bin": liq3["depletion"],
           "minimum_at_mm": liq["at_mm"], "contact_dip_paper": con["depletion"],
           "bridge_ratio": sm.get("trend", {}).get("bridge_ratio_last", math.nan),
           "liquid_ratio": sm.get("trend", {}).get("liquid_ratio_last", math.nan),
           "depletion_Qb": sm.get("depletion", {}).get("value", math.nan)}
    for tag, f in zip(("bottom", "mid", "top"), fitted or [None] * 3):
        row["W_%s_mm" % tag] = f[1] * 1e3 if f else math.nan
        row["z_%s_mm" % tag] = f[0] * 1e3 if f else math.nan
    if fitted:
        zc, W, ac, amp = fitted[1]
        col = rows["z"] < height
        near = np.abs(rows["r"] - ac) <= max(W, 1.25e-3)
        phi = float(np.nanmean(rows["solid_fraction"][col & near & (rows["z"] >= zc)]))
        I, gdot, p = inertial_number(ac, amp, W, d_mean, phi, height, zc, rho)
        row.update({"phi_band": phi, "gamma_dot_mid": gdot, "P_mid_Pa": p, "I_mid": I,
                    "P_over_E_mid": p / float(row["youngs_Pa"])})
    else:
        row.update({"phi_band": math.nan, "gamma_dot_mid": math.nan, "P_mid_Pa": math.nan,
                    "I_mid": math.nan, "P_over_E_mid": math.nan})
    # the same metric from the dumps at the last window's last snapshot: every bridge above z_min,
    # and the 3.4-14 mm slab (no dilation heap), and the first snapshot's value (the metric's
    # offset with no shear: the minimum of noisy bins)
    last_step = sm["windows"][-1]["steps"][-1] if sm.get("windows") else None
    for tag, zmax in (("dumps", math.inf), ("slab14", 0.014)):
        try:
            ser = series_rows(run_dir, z_min, zmax)
        except PostError:
            ser = []
        at = [r for r in ser if last_step is None or r["step"] <= last_step]
        row["depletion_%s" % tag] = at[-1]["depletion_paper"] if at else math.nan
        row["contact_dip_%s" % tag] = at[-1]["contact_dip_paper"] if at else math.nan
        row["depletion_%s_t0" % tag] = ser[0]["depletion_paper"] if ser else math.nan
    row["rattling_inner"], row["rattling_outer"] = (rattling_of_step(run_dir, rs, last_step)
                                                    if last_step is not None else (math.nan, math.nan))
    row["rate_average"] = sm.get("rate_average", "window")
    cont = sm.get("continuum", {})
    row["C_mm2"] = cont.get("C_mm2", math.nan)
    row["C_residual_ratio"] = cont.get("residual_over_no_transport", math.nan)
    cq = sm.get("continuum_by_quantity", {}).get("bridge_volume_mean", {})
    row["C_Qb_mm2"] = cq.get("C_mm2", math.nan)
    row["C_Qb_residual_ratio"] = cq.get("residual_over_no_transport", math.nan)
    cmp_ = sm.get("continuum_compare", {})
    row["paperC_residual_ratio"] = cmp_.get("residual_over_no_transport", math.nan) if cmp_ else math.nan
    return row


COLUMNS = ["run", "model", "turns", "period_s", "youngs_Pa", "depletion_paper", "depletion_paper_3bin",
           "minimum_at_mm", "contact_dip_paper", "depletion_dumps", "contact_dip_dumps", "depletion_dumps_t0",
           "depletion_slab14", "contact_dip_slab14", "depletion_slab14_t0", "bridge_ratio", "liquid_ratio", "depletion_Qb",
           "W_bottom_mm", "W_mid_mm", "W_top_mm", "z_bottom_mm", "z_mid_mm", "z_top_mm", "phi_band",
           "gamma_dot_mid", "P_mid_Pa", "I_mid", "P_over_E_mid", "rattling_inner", "rattling_outer",
           "rate_average", "C_mm2", "C_residual_ratio", "C_Qb_mm2", "C_Qb_residual_ratio", "paperC_residual_ratio"]


def fmt(v):
    if isinstance(v, str):
        return v
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return "%.4g" % v


def write_table(path, rows, names):
    """CSV of dict rows (text cells as they are, numbers to 6 significant digits)."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(names)
        for r in rows:
            w.writerow([r[n] if isinstance(r[n], str) else ("nan" if r[n] is None or not math.isfinite(r[n])
                        else "%.6g" % r[n]) for n in names])


def snapshot_profiles(r, z, volume, r_inner, r_outer, z_min, bin_mm=2.5, z_max=math.inf):
    """One bridge snapshot: (distance from the outer wall [mm] of the bin centres, liquid per
    unit r dr (bridge volume), bridges per unit r dr), bridges with z_min < z < z_max."""
    n = int(round((r_outer - r_inner) / (bin_mm * 1e-3)))
    edges = np.linspace(r_inner, r_outer, n + 1)
    cent = 0.5 * (edges[1:] + edges[:-1])
    area = 0.5 * (edges[1:] ** 2 - edges[:-1] ** 2)
    sel = (z > z_min) & (z < z_max)
    liq = np.histogram(r[sel], edges, weights=volume[sel])[0] / area
    num = np.histogram(r[sel], edges)[0] / area
    return (r_outer - cent) * 1e3, liq, num


def series_rows(run_dir, z_min, z_max=math.inf, with_rattling=False):
    """The paper's metric of every bridge snapshot of a run on its dump grid; with_rattling:
    also the grains' rattling (rattling()) of the atoms dump of the same step."""
    import dumpio
    with open(os.path.join(run_dir, "run.json")) as fh:
        rs = json.load(fh)
    every, s0 = rs.get("dump_every"), rs.get("first_shear_step", 0)
    paths = dumps_by_step(run_dir, rs, "bridges_dump", "bridges.*.dump")
    if not paths:
        raise PostError("%s: no bridge dumps %s" % (run_dir, rs.get("bridges_dump", "bridges.*.dump")))
    rows = []
    for path in paths.values():
        for snap in dumpio.read_bridges([path]):
            st = int(snap.timestep)
            if st != s0 and every and st % int(every):
                continue  # off the run's dump grid (a continued start)
            c = snap.columns
            r = np.hypot(c["x"], c["y"])
            dist, liq, num = snapshot_profiles(r, c["z"], c["volume"], float(rs["r_inner"]),
                                               float(rs["r_outer"]), z_min, z_max=z_max)
            a, a3, n = paper_depletion(dist, liq), paper_depletion(dist, liq, nbins=3), paper_depletion(dist, num)
            rows.append({"run": os.path.basename(os.path.normpath(run_dir)), "step": float(st),
                         "shear": (st - s0) * float(rs.get("shear_per_step", math.nan)),
                         "depletion_paper": a["depletion"], "depletion_paper_3bin": a3["depletion"],
                         "minimum_at_mm": a["at_mm"], "contact_dip_paper": n["depletion"],
                         "n_bridges": float(len(r))})
            if with_rattling:
                rows[-1]["rattling_inner"], rows[-1]["rattling_outer"] = rattling_of_step(run_dir, rs, st)
    return rows


def plot_series(rows, path, title=""):
    """The series of each run against its shear: the liquid's depletion (solid) and the
    contact-number dip (dashed), in percent. Returns the figure's axes (for the tests)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
    runs = []
    for r in rows:
        if r["run"] not in runs:
            runs.append(r["run"])
    for k, run in enumerate(runs):
        sel = [r for r in rows if r["run"] == run]
        x = [r["shear"] for r in sel]
        color = "C%d" % (k % 10)
        ax.plot(x, [100 * r["depletion_paper"] for r in sel], "o-", color=color, ms=4,
                label="%s: liquid per sample volume" % run)
        ax.plot(x, [100 * r["contact_dip_paper"] for r in sel], "s--", color=color, ms=3, mfc="white",
                label="%s: bridge number per sample volume" % run)
    ax.axhline(50, color="0.5", ls=":", lw=1)
    ax.annotate("paper, M2 after 8 turns (about 50 %)", (0, 50), xytext=(2, 2), textcoords="offset points",
                fontsize=7, color="0.4")
    ax.set_xlabel("shear [%s]" % "turns")
    ax.set_ylabel("band minimum against the far field [%]")
    ax.set_title(title or "Fig. 3's depletion, the paper's metric, per snapshot", fontsize=9)
    ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=2)
    fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return ax


SERIES_COLUMNS = ["run", "step", "shear", "depletion_paper", "depletion_paper_3bin", "minimum_at_mm",
                  "contact_dip_paper", "n_bridges"]
RATTLING_COLUMNS = ["rattling_inner", "rattling_outer"]


def main(argv=None):
    p = argparse.ArgumentParser(prog="paper_metric.py", formatter_class=HelpFormatter,
                                description=__doc__.split("\n\n")[0], epilog=__doc__.split("\n\n", 1)[1])
    p.add_argument("runs", nargs="*", help="post-processed run folders (run.json, post/summary.json, "
                                            "post/profile.csv, post/bins.csv)")
    p.add_argument("--profile-csv", help="a profile CSV (distance_from_outer_wall [m] and columns) instead")
    p.add_argument("--column", action="append", default=[], help="with --profile-csv: the columns to measure")
    p.add_argument("--series", action="store_true", help="every bridge snapshot of each run, from its dumps")
    p.add_argument("--rattling", action="store_true",
                   help="--series: also the grains' rattling of each snapshot's atoms dump: the sd of "
                        "omega over the grains above 3 mm far from the band (r - R_s in -45..-15 and "
                        "10..25 mm), over the drive's Omega (the run rows always have it, at the last "
                        "window's last snapshot)")
    p.add_argument("--plot", help="--series: draw the series into this PNG")
    p.add_argument("--title", default="", help="--plot: the figure's title")
    p.add_argument("--z-max-mm", type=float, default=math.inf,
                   help="--series: bridges below this height only (e.g. 14: a slab the packing fills "
                        "everywhere, so that the band's dilation heap above it does not count)")
    p.add_argument("--z-min-mm", type=float, default=3.4, help="bridges above this height (the paper's)")
    p.add_argument("--density", type=float, default=2500.0, help="grain density [kg/m^3] (the decks')")
    p.add_argument("--post", default="post", help="the pipeline's output folder in each run folder "
                                                  "(pipeline.py --out RUN/NAME)")
    p.add_argument("--csv", help="write the table here")
    a = p.parse_args(argv)
    if a.profile_csv:
        t = read_csv(a.profile_csv)
        if "distance_from_outer_wall" not in t:
            raise PostError("%s: no distance_from_outer_wall column" % a.profile_csv)
        cols = a.column or [c for c in t if c.startswith("content")]
        rows = []
        for c in cols:
            if c not in t:
                raise PostError("%s: no column %s" % (a.profile_csv, c))
            one = paper_depletion(t["distance_from_outer_wall"] * 1e3, t[c])
            three = paper_depletion(t["distance_from_outer_wall"] * 1e3, t[c], nbins=3)
            rows.append({"column": c, "far": one["far"], "minimum": one["minimum"], "at_mm": one["at_mm"],
                         "depletion": one["depletion"], "depletion_3bin": three["depletion"]})
            print("%-24s depletion %.1f %% (3-bin %.1f %%), minimum at %.2f mm, far field %.4g"
                  % (c, 100 * one["depletion"], 100 * three["depletion"], one["at_mm"], one["far"]))
        if a.csv:
            write_table(a.csv, rows, list(rows[0]))
        return 0
    if not a.runs:
        raise PostError("give run folders or --profile-csv")
    if a.series:
        rows = [r for run in a.runs for r in series_rows(run, a.z_min_mm * 1e-3, a.z_max_mm * 1e-3, a.rattling)]
        names = SERIES_COLUMNS + (RATTLING_COLUMNS if a.rattling else [])
        print(" ".join("%-12s" % c[:12] for c in names))
        for r in rows:
            print(" ".join("%-12s" % fmt(r[c])[:12] for c in names))
        if a.csv:
            write_table(a.csv, rows, names)
        if a.plot:
            plot_series(rows, a.plot, a.title)
        return 0
    table = [run_row(r, a.z_min_mm * 1e-3, a.density, math.nan, a.post) for r in a.runs]
    print(" ".join("%-12s" % c[:12] for c in COLUMNS))
    for r in table:
        print(" ".join("%-12s" % fmt(r[c])[:12] for c in COLUMNS))
    if a.csv:
        write_table(a.csv, table, COLUMNS)
    return 0


if __name__ == "__main__":
    raise SystemExit(run_main(main))
