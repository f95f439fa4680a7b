#!/usr/bin/env python3
"""Error-function fit of the shear band at each height of a binned velocity field.

Model (Fenistein & van Hecke 2003), at each height z:

    u(a) = u_low + (u_high - u_low) * (1/2 + 1/2 erf((a - a_c) / W))

with a = x and u = v_y for the linear cell, a = r and u = omega = v_phi / r for
the circular cell. Normalised, u / U = 1/2 + 1/2 erf((a - a_c)/W) with
U = u_high - u_low (negative when the moving side is at small a, e.g. the
circular cell whose inner part rotates). W is the erf width: the strain rate
across the band is a Gaussian of standard deviation W / sqrt(2).

Literature law (Fenistein, van de Meent & van Hecke, PRL 92, 094301, 2004;
quoted in doc/physics.md section 4, *check before relying on it*): at the surface
of a circular cell of filling height H and slit radius R_s,
1 - R_c/R_s = (H/R_s)^(5/2), and the surface width grows roughly as H^(2/3).
Here only one H is simulated, so the comparison is the surface centre against
the law and the growth exponent of W(z) with height as an indication.

Input: the CSV of bin_liquid.py. Output: a CSV (one row per height) and a PNG.
"""

import argparse
import math
import sys
from dataclasses import dataclass

import numpy as np
from scipy.optimize import curve_fit
from scipy.special import erf

from postutil import (HelpFormatter, PostError, read_csv, require_columns, rows_of_window, run_main,
                      select_window, write_csv)


def erf_profile(a, a_c, width, u_low, u_high):
    """u_low + (u_high - u_low) (1/2 + 1/2 erf((a - a_c)/width))."""
    return u_low + (u_high - u_low) * (0.5 + 0.5 * erf((np.asarray(a) - a_c) / width))


@dataclass
class BandFit:
    """Result of one erf fit; errors are 1-sigma from the fit covariance."""
    a_c: float = math.nan
    width: float = math.nan
    u_low: float = math.nan
    u_high: float = math.nan
    a_c_err: float = math.nan
    width_err: float = math.nan
    rms: float = math.nan
    n_points: int = 0
    ok: bool = False
    message: str = ""

    @property
    def amplitude(self):
        return self.u_high - self.u_low


def _initial_guess(a, u, u_low, u_high):
    k = max(1, len(a) // 6)
    lo = np.mean(u[:k]) if u_low is None else u_low
    hi = np.mean(u[-k:]) if u_high is None else u_high
    amp = hi - lo
    if amp == 0:
        return lo, hi, 0.5 * (a[0] + a[-1]), 0.1 * (a[-1] - a[0])
    s = (u - lo) / amp
    # centre: where the normalised profile crosses 1/2 (first crossing)
    above = np.nonzero(s >= 0.5)[0]
    if len(above) and above[0] > 0:
        i = above[0]
        t = (0.5 - s[i - 1]) / (s[i] - s[i - 1]) if s[i] != s[i - 1] else 0.5
        a_c = a[i - 1] + t * (a[i] - a[i - 1])
    else:
        a_c = 0.5 * (a[0] + a[-1])
    # width: from the span between the 0.16 and 0.84 levels (erf(+-0.7) ~ +-0.68)
    inside = np.nonzero((s > 0.16) & (s < 0.84))[0]
    span = (a[inside[-1]] - a[inside[0]]) if len(inside) > 1 else 2 * np.median(np.diff(a))
    return lo, hi, a_c, max(span / 1.4, 0.5 * np.median(np.diff(a)))


def fit_band(a, u, u_low=None, u_high=None, min_points=5):
    """Least-squares erf fit of u(a); plateaus u_low/u_high are fitted unless given.

    Points with a non-finite u are ignored. Returns a BandFit (``ok`` False
    with a message when there are too few points, no contrast between the
    plateaus or the fit does not converge).
    """
    a = np.asarray(a, dtype=float)
    u = np.asarray(u, dtype=float)
    good = np.isfinite(a) & np.isfinite(u)
    a, u = a[good], u[good]
    order = np.argsort(a)
    a, u = a[order], u[order]
    res = BandFit(n_points=len(a))
    nfree = 2 + (u_low is None) + (u_high is None)
    if len(a) < max(min_points, nfree + 1):
        res.message = "too few points (%d)" % len(a)
        return res
    lo0, hi0, a_c0, w0 = _initial_guess(a, u, u_low, u_high)
    span = a[-1] - a[0]
    scale = max(np.max(np.abs(u)), 1e-300)
    if abs(hi0 - lo0) < 1e-9 * scale or scale == 1e-300:
        res.message = "no velocity contrast across the profile"
        return res

    def model(x, *p):
        k = 2
        lo = p[k] if u_low is None else u_low
        k += u_low is None
        hi = p[k] if u_high is None else u_high
        return erf_profile(x, p[0], p[1], lo, hi)

    p0 = [a_c0, w0] + ([lo0] if u_low is None else []) + ([hi0] if u_high is None else [])
    lower = [a[0] - span, 1e-6 * span] + [-np.inf] * (nfree - 2)
    upper = [a[-1] + span, 10 * span] + [np.inf] * (nfree - 2)
    p0[0] = min(max(p0[0], lower[0]), upper[0])
    p0[1] = min(max(p0[1], 2e-6 * span), 5 * span)
    try:
        popt, pcov = curve_fit(model, a, u, p0=p0, bounds=(lower, upper), maxfev=20000)
    except (RuntimeError, ValueError) as exc:
        res.message = "fit failed: %s" % exc
        return res
    perr = np.sqrt(np.clip(np.diag(pcov), 0, np.inf)) if np.all(np.isfinite(pcov)) else \
        np.full(len(popt), np.nan)
    res.a_c, res.width = float(popt[0]), float(popt[1])
    k = 2
    res.u_low = float(popt[k]) if u_low is None else float(u_low)
    k += u_low is None
    res.u_high = float(popt[k]) if u_high is None else float(u_high)
    res.a_c_err, res.width_err = float(perr[0]), float(perr[1])
    res.rms = float(np.sqrt(np.mean((model(a, *popt) - u) ** 2)))
    res.ok = True
    return res


@dataclass
class BandField:
    """A smooth band over the whole (a, z) field (see fit_band_field); ``params`` =
    (c0, c1, c2, w0, w1, w2, u_low, u_high), z in units of ``z_scale``; W = w0 + w1 t + w2 t^2."""
    params: np.ndarray = None
    z_scale: float = 1.0
    rms: float = math.nan
    n_points: int = 0
    ok: bool = False
    message: str = ""

    def centre(self, z):
        c = self.params
        t = np.asarray(z, dtype=float) / self.z_scale
        return c[0] + t * (c[1] + t * c[2])

    def width(self, z):
        c = self.params
        t = np.asarray(z, dtype=float) / self.z_scale
        return c[3] + t * (c[4] + t * c[5])

    def velocity(self, a, z):
        """u(a, z) of the fitted field (v_y, or omega in the circular cell)."""
        c = self.params
        return erf_profile(a, self.centre(z), self.width(z), c[6], c[7])

    def gradients(self, a, z):
        """(du/da, du/dz) of the fitted field, analytic."""
        c = self.params
        t = np.asarray(z, dtype=float) / self.z_scale
        w = self.width(z)
        xi = (np.asarray(a, dtype=float) - self.centre(z)) / w
        du_dxi = (c[7] - c[6]) / math.sqrt(math.pi) * np.exp(-xi * xi)
        dc_dz = (c[1] + 2 * c[2] * t) / self.z_scale
        dw_dz = (c[4] + 2 * c[5] * t) / self.z_scale
        return du_dxi / w, -du_dxi * (dc_dz + xi * dw_dz) / w


def fit_band_field(a, z, u, weight=None, min_rows=3):
    """Least-squares fit of one erf band to a whole velocity field u(a, z):

        u = u_low + (u_high - u_low) (1/2 + 1/2 erf((a - a_c(z)) / W(z))),
        a_c(z) = c0 + c1 t + c2 t^2,  W(z) = w0 + w1 t + w2 t^2,  t = z / z_scale,

    the row-by-row model of fit_band with the centre and the width smooth in z and one
    pair of plateaus (the two sides' speeds). ``weight`` (e.g. grains per bin) weighs the
    points' squared residuals. Returns a BandField (``ok`` False with a message when fewer
    than ``min_rows`` rows can be fitted one by one for the start, the fit fails, or W is
    not positive at every fitted height)."""
    from scipy.optimize import least_squares

    a, z, u = (np.asarray(v, dtype=float).ravel() for v in (a, z, u))
    wt = np.ones_like(u) if weight is None else np.asarray(weight, dtype=float).ravel()
    good = np.isfinite(a) & np.isfinite(z) & np.isfinite(u) & np.isfinite(wt) & (wt > 0)
    a, z, u, wt = a[good], z[good], u[good], wt[good]
    res = BandField(n_points=len(a))
    rows = [(zz, fit_band(a[z == zz], u[z == zz])) for zz in np.unique(z)]
    rows = [(zz, f) for zz, f in rows if f.ok and f.width > 0]
    if len(rows) < min_rows:
        res.message = "only %d row(s) could be fitted one by one" % len(rows)
        return res
    z_scale = max(float(np.max(np.abs(z))), 1e-300)
    t = np.array([zz for zz, _ in rows]) / z_scale
    deg = min(2, len(rows) - 1)
    pc = np.polyfit(t, [f.a_c for _, f in rows], deg)[::-1]
    pw = np.polyfit(t, [f.width for _, f in rows], deg)[::-1]
    pc, pw = np.append(pc, np.zeros(3 - len(pc))), np.append(pw, np.zeros(3 - len(pw)))
    lo = float(np.median([f.u_low for _, f in rows]))
    hi = float(np.median([f.u_high for _, f in rows]))
    field = BandField(z_scale=z_scale)
    sw = np.sqrt(wt)

    def resid(p):
        field.params = p
        return sw * (field.velocity(a, z) - u)

    try:
        sol = least_squares(resid, np.concatenate([pc, pw, [lo, hi]]), method="lm", max_nfev=4000)
    except (ValueError, RuntimeError) as exc:
        res.message = "fit failed: %s" % exc
        return res
    if not sol.success or not np.all(np.isfinite(sol.x)):
        res.message = "fit did not converge: %s" % sol.message
        return res
    res.params, res.z_scale = sol.x, z_scale
    if np.any(res.width(np.unique(z)) <= 0):
        res.message = "the fitted width is not positive at every height"
        return res
    res.ok = True
    res.rms = float(np.sqrt(np.sum(wt * (res.velocity(a, z) - u) ** 2) / np.sum(wt)))
    return res


def literature_surface_centre(height, r_slit):
    """R_c at the surface from 1 - R_c/R_s = (H/R_s)^(5/2) [m]."""
    return r_slit * (1.0 - (height / r_slit) ** 2.5)


def power_law_exponent(z, w):
    """Exponent p of a least-squares fit w = k z^p (finite, positive points only)."""
    z = np.asarray(z, float)
    w = np.asarray(w, float)
    ok = np.isfinite(z) & np.isfinite(w) & (z > 0) & (w > 0)
    if ok.sum() < 2:
        return math.nan
    return float(np.polyfit(np.log(z[ok]), np.log(w[ok]), 1)[0])


def filling_height(rows, z_name="z"):
    """Top of the packing: upper edge of the highest bin row whose mean solid
    fraction is at least half the median of the filled rows [m] (NaN if unknown)."""
    if "solid_fraction" not in rows or "z_hi" not in rows:
        return math.nan
    zs = np.unique(rows[z_name])
    phi = np.array([np.nanmean(rows["solid_fraction"][rows[z_name] == z])
                    if np.any(np.isfinite(rows["solid_fraction"][rows[z_name] == z])) else np.nan
                    for z in zs])
    filled = phi[np.isfinite(phi) & (phi > 0)]
    if not len(filled):
        return math.nan
    ok = np.nonzero(np.isfinite(phi) & (phi >= 0.5 * np.median(filled)))[0]
    top = zs[ok[-1]]
    zhi = rows["z_hi"][rows[z_name] == top][0]
    zlo = rows["z_lo"][rows[z_name] == zs[0]][0]
    return float(zhi - zlo)


def fit_table(rows, geometry, u_low=None, u_high=None, min_points=5, z_min=None):
    """Fit every height of one window's rows; returns (list of z, list of BandFit)."""
    a_name = "x" if geometry == "linear" else "r"
    u_name = "velocity" if geometry == "linear" else "omega"
    zs, fits = [], []
    for z in np.unique(rows["z"]):
        if z_min is not None and z < z_min:
            continue
        m = rows["z"] == z
        fits.append(fit_band(rows[a_name][m], rows[u_name][m], u_low, u_high, min_points))
        zs.append(float(z))
    return zs, fits


def detect_geometry(table, path="CSV"):
    """'linear' if the CSV has an x column, 'circular' if it has r."""
    if "x" in table:
        return "linear"
    if "r" in table:
        return "circular"
    raise PostError("%s: neither an x nor an r column (not a bin_liquid.py CSV?)" % path)


def band_summary(zs, fits, geometry, height=math.nan, r_slit=None):
    """Dictionary of summary numbers (surface centre, widths, law comparison)."""
    ok = [(z, f) for z, f in zip(zs, fits) if f.ok]
    out = {"heights_fitted": len(ok), "heights": len(zs)}
    if not ok:
        return out
    z_top, f_top = ok[-1]
    out.update(surface_z=z_top, surface_centre=f_top.a_c, surface_width=f_top.width,
               width_min=min(f.width for _, f in ok), width_max=max(f.width for _, f in ok),
               amplitude=float(np.median([f.amplitude for _, f in ok])),
               width_exponent=power_law_exponent([z for z, _ in ok], [f.width for _, f in ok]),
               filling_height=height)
    if geometry == "circular" and r_slit is not None and np.isfinite(height):
        out["law_surface_centre"] = literature_surface_centre(height, r_slit)
    return out


def plot_band(rows, zs, fits, geometry, path, summary=None, title="", slit=None):
    """PNG: normalised profiles with fits (left), centre and width vs z (right); the slit
    (x or R_s [m]) marked in both when given."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a_name = "x" if geometry == "linear" else "r"
    c_name = "x_c" if geometry == "linear" else "R_c"
    u_name = "velocity" if geometry == "linear" else "omega"
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    ok = [(z, f) for z, f in zip(zs, fits) if f.ok]
    cmap = plt.get_cmap("viridis")
    pick = ok if len(ok) <= 6 else [ok[i] for i in np.linspace(0, len(ok) - 1, 6).round().astype(int)]
    for k, (z, f) in enumerate(pick):
        m = rows["z"] == z
        a = rows[a_name][m]
        base, amp = min(f.u_low, f.u_high), abs(f.amplitude)
        u = (rows[u_name][m] - base) / amp
        c = cmap(k / max(len(pick) - 1, 1))
        ax0.plot(a * 1e3, u, "o", ms=4, color=c, label="z = %.1f mm" % (z * 1e3))
        aa = np.linspace(a.min(), a.max(), 300)
        ax0.plot(aa * 1e3, (erf_profile(aa, f.a_c, f.width, f.u_low, f.u_high) - base) / amp,
                 "-", color=c, lw=1.2)
    ax0.set_xlabel("%s [mm]" % a_name)
    ax0.set_ylabel(r"$(v_y - v_{min})/V$" if geometry == "linear" else r"$\omega/\Omega$")
    ax0.set_title("profiles (symbols) and erf fits (lines)")
    if slit is not None:
        ax0.axvline(slit * 1e3, color="0.5", ls="--", lw=0.8)
        ax0.text(slit * 1e3, 1.02, " slit", color="0.4", fontsize=8, va="bottom")
    if pick:
        ax0.legend(fontsize=8)
    if ok:
        z_mm = np.array([z for z, _ in ok]) * 1e3
        ax1.errorbar(z_mm, [f.a_c * 1e3 for _, f in ok], yerr=[f.a_c_err * 1e3 for _, f in ok],
                     fmt="o-", color="C0", label=r"centre $%s$" % c_name)
        ax1.set_xlabel("z [mm]")
        ax1.set_ylabel(r"centre $%s$ [mm]" % c_name, color="C0")
        centres = np.array([f.a_c for _, f in ok]) * 1e3
        mid, half = 0.5 * (centres.max() + centres.min()), 0.5 * (centres.max() - centres.min())
        half = max(1.2 * half, 1.0)
        ax1.set_ylim(mid - half, mid + half)
        ax1.ticklabel_format(axis="y", useOffset=False)
        ax2 = ax1.twinx()
        ax2.errorbar(z_mm, [f.width * 1e3 for _, f in ok], yerr=[f.width_err * 1e3 for _, f in ok],
                     fmt="s-", color="C3", label="width W")
        ax2.set_ylabel("width W [mm]", color="C3")
        if summary and "law_surface_centre" in summary:
            ax1.axhline(summary["law_surface_centre"] * 1e3, color="C0", ls=":",
                        label=r"law: $1-R_c/R_s=(H/R_s)^{5/2}$")
        if slit is not None:
            ax1.axhline(slit * 1e3, color="0.5", ls="--", lw=0.8, label="slit (%.1f mm)" % (slit * 1e3))
            lo_, hi_ = ax1.get_ylim()
            ax1.set_ylim(min(lo_, slit * 1e3 - 1), max(hi_, slit * 1e3 + 1))
        ax1.legend(loc="upper left", fontsize=8)
        ax2.legend(loc="lower right", fontsize=8)
    ax1.set_title("band centre and width vs height")
    if title:
        fig.suptitle(title)
    fig.savefig(path, dpi=130)
    plt.close(fig)


CSV_COLUMNS = ("window", "z", "a_c", "a_c_err", "width", "width_err", "u_low", "u_high",
               "amplitude", "rms", "n_points", "ok")


def fits_table(window, zs, fits):
    """CSV columns of the fits of one window."""
    return {
        "window": np.full(len(zs), window, dtype=int),
        "z": np.array(zs),
        "a_c": np.array([f.a_c for f in fits]),
        "a_c_err": np.array([f.a_c_err for f in fits]),
        "width": np.array([f.width for f in fits]),
        "width_err": np.array([f.width_err for f in fits]),
        "u_low": np.array([f.u_low for f in fits]),
        "u_high": np.array([f.u_high for f in fits]),
        "amplitude": np.array([f.amplitude for f in fits]),
        "rms": np.array([f.rms for f in fits]),
        "n_points": np.array([f.n_points for f in fits], dtype=int),
        "ok": np.array([int(f.ok) for f in fits], dtype=int),
    }


def build_parser():
    p = argparse.ArgumentParser(
        prog="shear_band.py",
        formatter_class=HelpFormatter,
        description="Fit v(x)/V = 1/2 + 1/2 erf((x - x_c)/W) (linear cell) or "
                    "omega(r)/Omega = 1/2 + 1/2 erf((r - R_c)/W) (circular cell) at each height "
                    "of the binned velocity field of bin_liquid.py; write centre and width per "
                    "height (CSV, SI units) and a PNG; compare with the split-bottom literature "
                    "law (check before relying on it).",
        epilog="Example: shear_band.py bins.csv --window last --csv band.csv --png band.png")
    p.add_argument("bins", help="CSV written by bin_liquid.py")
    p.add_argument("--window", default="last", help="window to fit: first, last, N or 'all'")
    p.add_argument("--v-low", type=float,
                   help="fix the plateau at small x/r [m/s, or 1/s for omega] (default: fitted)")
    p.add_argument("--v-high", type=float, help="fix the plateau at large x/r (default: fitted)")
    p.add_argument("--min-points", type=int, default=5, help="minimum bins per height")
    p.add_argument("--z-min-mm", type=float, help="skip heights below this [mm]")
    p.add_argument("--height-mm", type=float,
                   help="filling height H [mm] for the literature law (default: from solid fraction)")
    p.add_argument("--r-slit-mm", type=float, help="slit: x (linear) or R_s (circular) [mm] "
                                                   "(default: run.json next to BINS' folder, else 25 / 150)")
    p.add_argument("--csv", default="band.csv", help="output CSV")
    p.add_argument("--png", default="band.png", help="output PNG ('' for none)")
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    table = read_csv(args.bins)
    geometry = detect_geometry(table, args.bins)
    a_name = "x" if geometry == "linear" else "r"
    require_columns(table, ["window", "z", a_name, "velocity", "omega"], args.bins)
    if args.window == "all":
        windows = [int(w) for w in np.unique(table["window"])]
    else:
        windows = [select_window(table, args.window, args.bins)]
    z_min = args.z_min_mm * 1e-3 if args.z_min_mm is not None else None
    if args.r_slit_mm is None:
        import os
        from runinfo import read_run_settings
        d = os.path.dirname(os.path.abspath(args.bins))
        rs = read_run_settings(d) or read_run_settings(os.path.dirname(d))
        args.r_slit_mm = 1e3 * rs.get("slit", 0.025 if geometry == "linear" else 0.150)
    parts = []
    summary = None
    for w in windows:
        rows = rows_of_window(table, w)
        zs, fits = fit_table(rows, geometry, args.v_low, args.v_high, args.min_points, z_min)
        parts.append(fits_table(w, zs, fits))
        height = args.height_mm * 1e-3 if args.height_mm else filling_height(rows)
        summary = band_summary(zs, fits, geometry, height, args.r_slit_mm * 1e-3)
        print_summary(w, summary, geometry)
    out = {k: np.concatenate([p[k] for p in parts]) for k in CSV_COLUMNS}
    write_csv(args.csv, out, CSV_COLUMNS)
    print("fits -> %s" % args.csv)
    if args.png:
        rows = rows_of_window(table, windows[-1])
        zs, fits = fit_table(rows, geometry, args.v_low, args.v_high, args.min_points, z_min)
        plot_band(rows, zs, fits, geometry, args.png, summary,
                  title="%s cell, window %d" % (geometry, windows[-1]), slit=args.r_slit_mm * 1e-3)
        print("plot -> %s" % args.png)


def print_summary(window, s, geometry):
    """Print the fit summary of one window."""
    a = "x" if geometry == "linear" else "r"
    if not s.get("heights_fitted"):
        print("window %d: no height could be fitted" % window)
        return
    print("window %d: %d/%d heights fitted; surface (z = %.2f mm): %s_c = %.3f mm, W = %.3f mm; "
          "W from %.3f to %.3f mm; W ~ z^%.2f"
          % (window, s["heights_fitted"], s["heights"], s["surface_z"] * 1e3, a,
             s["surface_centre"] * 1e3, s["surface_width"] * 1e3, s["width_min"] * 1e3,
             s["width_max"] * 1e3, s["width_exponent"]))
    if "law_surface_centre" in s:
        print("  literature (check before relying on it): H = %.2f mm gives R_c = %.3f mm at the "
              "surface (1 - R_c/R_s = (H/R_s)^(5/2)); measured %.3f mm. Surface width ~ H^(2/3) "
              "needs several filling heights." % (s["filling_height"] * 1e3,
                                                  s["law_surface_centre"] * 1e3,
                                                  s["surface_centre"] * 1e3))


if __name__ == "__main__":
    sys.exit(run_main(main, prog="shear_band.py"))
