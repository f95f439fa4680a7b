#!/usr/bin/env python3
"""Figures of the paper's kind, one PNG per command.

  figures.py fig3  --m2 GLOB [--m2 GLOB ...] --m1 GLOB [...] --out fig3.png
      Circular cell: liquid content (bridge liquid per sample volume, %) vs
      distance from the outer wall, bridges with contact point above z = 3.4 mm,
      M2 vs M1 runs (each GLOB one run; several runs per model are averaged).
  figures.py fig4  --bins bins.csv --continuum continuum.csv --out fig4.png
      Linear cell: Q_b vs x at several heights, simulation (symbols) and
      continuum solution (lines).
  figures.py fig2b --bridges GLOB [--atoms GLOB] --geometry G --out fig2b.png
      A thin slice through the cell (in y for linear, in phi for circular) with
      the bridges drawn as segments from their contact point to the centres of
      their two grains (markers if no atoms dump is given), line width and
      brightness following the bridge volume.
  figures.py trend --geometry G --run LABEL=GLOB [--run ...] --band-mm LO:HI
                   --outside-mm LO:HI[,LO:HI] --out trend.png
      Depletion vs shear: per bridge snapshot, the liquid content (bridge liquid
      per volume) in the band over that outside it, and the same ratio of the
      bridge numbers (the contact number), for each run (e.g. M2 and M1).
Axes are in mm, volumes in mm^3.
"""

import argparse
import math
import sys

import numpy as np

import dumpio
from bin_liquid import sector_span
from postutil import (PostError, add_progress_options, parse_range, read_csv, require_columns,
                      rows_of_window, run_main, select_window, write_csv)


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _read_last(patterns, mapping, n_last=1, from_step=None, progress=None):
    """Bridge snapshots to average: all from ``from_step`` on, else the last ``n_last``.

    The timesteps are scanned first so that only the selected snapshots are parsed.
    """
    if from_step is not None:
        return list(dumpio.read_bridges(patterns, mapping, from_step=from_step, progress=progress))
    steps = dumpio.list_timesteps(patterns)
    chosen = set(steps[-max(1, n_last):])
    return list(dumpio.read_bridges(patterns, mapping, want=lambda s: s in chosen, progress=progress))


# ---------------------------------------------------------------- Fig. 3 ---

def liquid_profile(snapshots, r_edges, z_min, z_top=None, sector=None, axis=(0.0, 0.0)):
    """Bridge liquid per sample volume vs r for bridges with contact point z > z_min.

    Per snapshot: sum of bridge volumes in each r bin (z_min < z < z_top) over
    the bin volume (ring area x (z_top - z_min) x sector/2pi x 2pi); averaged over
    snapshots. ``z_top`` defaults to the highest contact point, ``sector`` to
    the angular span of the contact points. Returns (content array, z_top, sector).
    """
    if not snapshots:
        raise PostError("no bridge snapshot selected")
    all_z = np.concatenate([s.columns["z"] for s in snapshots])
    if z_top is None:
        z_top = float(all_z.max()) if len(all_z) else z_min
    if z_top <= z_min:
        raise PostError("no bridge above z = %.3g mm" % (z_min * 1e3))
    if sector is None:
        x = np.concatenate([s.columns["x"] for s in snapshots])
        y = np.concatenate([s.columns["y"] for s in snapshots])
        sector = sector_span(x, y, axis)
        if sector > 1.9 * math.pi:
            sector = 2 * math.pi
    vol = 0.5 * sector * (r_edges[1:] ** 2 - r_edges[:-1] ** 2) * (z_top - z_min)
    contents = []
    for s in snapshots:
        c = s.columns
        r = np.hypot(c["x"] - axis[0], c["y"] - axis[1])
        m = (c["z"] > z_min) & (c["z"] <= z_top)
        liquid, _ = np.histogram(r[m], bins=r_edges, weights=c["volume"][m])
        contents.append(liquid / vol)
    return np.mean(contents, axis=0), z_top, sector


def fig3(args):
    """Liquid content vs distance from the outer wall, M2 vs M1 (circular cell)."""
    r_edges = np.arange(args.r_inner_mm, args.r_outer_mm + 1e-9, args.bin_mm) * 1e-3
    if len(r_edges) < 2:
        raise PostError("--bin-mm larger than the r range")
    r_c = 0.5 * (r_edges[1:] + r_edges[:-1])
    distance_mm = (args.r_outer_mm * 1e-3 - r_c) * 1e3
    sector = None if args.sector_angle in (None, "auto") else float(args.sector_angle)
    z_top = args.z_top_mm * 1e-3 if args.z_top_mm else None
    mapping = dumpio.parse_bridge_columns(args.bridge_columns)
    sets = [("M2", args.label_m2, args.m2), ("M1", args.label_m1, args.m1)]
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
    table = {"distance_from_outer_wall": distance_mm * 1e-3, "r": r_c}
    style = {"M2": dict(color="C3", marker="o"), "M1": dict(color="C0", marker="s")}
    for key, label, runs in sets:
        if not runs:
            continue
        profiles = []
        for run in runs:
            snaps = _read_last(run, mapping, args.last, args.from_step, args.progress)
            prof, _, _ = liquid_profile(snaps, r_edges, args.z_min_mm * 1e-3, z_top, sector)
            profiles.append(prof)
        profiles = np.array(profiles)
        mean = profiles.mean(axis=0)
        if args.normalize:
            scale = np.nanmean(mean)
            profiles = profiles / scale
            mean = mean / scale
        y = mean if args.normalize else 100 * mean
        ax.plot(distance_mm, y, "-", lw=1.5, ms=4, label="%s (%d run%s)" % (label, len(runs), "s" * (len(runs) > 1)),
                **style[key])
        if len(runs) > 1:
            sd = profiles.std(axis=0) * (1 if args.normalize else 100)
            ax.fill_between(distance_mm, y - sd, y + sd, color=style[key]["color"], alpha=0.2, lw=0)
        table["content_" + key] = mean
    ax.axvline(args.r_outer_mm - args.r_slit_mm, color="0.5", ls="--", lw=1)
    ax.text(args.r_outer_mm - args.r_slit_mm, ax.get_ylim()[1], " slit", va="top", color="0.4", fontsize=9)
    ax.set_xlabel("distance from the outer wall [mm]")
    ax.set_ylabel("liquid content (normalised)" if args.normalize else "liquid content [% of sample volume]")
    ax.set_title("bridges above z = %.1f mm" % args.z_min_mm)
    ax.set_xlim(0, args.r_outer_mm - args.r_inner_mm)
    ax.legend()
    fig.savefig(args.out, dpi=args.dpi)
    plt.close(fig)
    if args.csv:
        write_csv(args.csv, table)
    return table


# ---------------------------------------------------------------- Fig. 4 ---

def _nearest_rows(zs_available, wanted):
    out = []
    for z in wanted:
        k = int(np.argmin(np.abs(zs_available - z)))
        if zs_available[k] not in out:
            out.append(zs_available[k])
    return out


def _to_bridge_volume(bins, window, quantity, cont, col):
    """Continuum values cont[col] of field ``quantity`` as mean bridge volumes:
    q * Q_b / q_sim of the same bin in ``window`` (NaN where q_sim is 0 or missing)."""
    rows = rows_of_window(bins, window)
    key = {(round(float(x) * 1e7), round(float(z) * 1e7)): k for k, (x, z) in enumerate(zip(rows["x"], rows["z"]))}
    out = np.full(len(cont[col]), np.nan)
    for k, (x, z) in enumerate(zip(cont["x"], cont["z"])):
        j = key.get((round(float(x) * 1e7), round(float(z) * 1e7)))
        if j is None:
            continue
        q_sim = rows[quantity][j]
        if np.isfinite(q_sim) and q_sim > 0:
            out[k] = cont[col][k] * rows["bridge_volume_mean"][j] / q_sim
    return out


def fig4(args):
    """Q_b vs x at several z: simulation (symbols) vs continuum (lines)."""
    bins = read_csv(args.bins)
    require_columns(bins, ["window", "x", "z", "bridge_volume_mean"], args.bins)
    w = select_window(bins, args.window, args.bins)
    rows = rows_of_window(bins, w)
    cont = read_csv(args.continuum) if args.continuum else None
    if cont is not None:
        require_columns(cont, ["x", "z", "q_end"], args.continuum)
        if args.continuum_quantity != "bridge_volume_mean":
            require_columns(bins, [args.continuum_quantity], args.bins)
            cont = dict(cont)
            cont["q_end"] = _to_bridge_volume(bins, w, args.continuum_quantity, cont, "q_end")
            if "q0" in cont:
                cont["q0"] = _to_bridge_volume(bins, select_window(bins, "first", args.bins),
                                               args.continuum_quantity, cont, "q0")
    zs = np.unique(rows["z"])
    if cont is not None:
        zs = np.unique(cont["z"])
    if args.z_mm:
        wanted = [float(v) * 1e-3 for v in args.z_mm.split(",")]
    else:
        wanted = list(np.linspace(zs[0], zs[-1], min(5, len(zs))))
    picked = _nearest_rows(zs, wanted)
    scale = 1e9
    ylabel = r"mean bridge volume $Q_b$ [mm$^3$]"
    if args.normalize:
        w0 = select_window(bins, "first", args.bins)
        q0 = rows_of_window(bins, w0)["bridge_volume_mean"]
        scale = 1.0 / np.nanmean(q0)
        ylabel = r"$Q_b / \langle Q_b(t=0)\rangle$"
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 4.6), constrained_layout=True)
    cmap = plt.get_cmap("viridis")
    for k, z in enumerate(picked):
        c = cmap(k / max(len(picked) - 1, 1) * 0.9)
        m = np.isclose(rows["z"], z, rtol=0, atol=1e-9)
        x = rows["x"][m]
        order = np.argsort(x)
        ax.plot(x[order] * 1e3, rows["bridge_volume_mean"][m][order] * scale, "o", ms=5, mfc="none",
                mew=1.3, color=c, label="z = %.1f mm" % (z * 1e3))
        if cont is not None:
            mc = np.isclose(cont["z"], z, rtol=0, atol=1e-9)
            xo = np.argsort(cont["x"][mc])
            ax.plot(cont["x"][mc][xo] * 1e3, cont["q_end"][mc][xo] * scale, "-", lw=1.6, color=c)
            if args.initial:
                ax.plot(cont["x"][mc][xo] * 1e3, cont["q0"][mc][xo] * scale, ":", lw=1, color=c)
    ax.set_xlabel("x [mm]")
    ax.set_ylabel(ylabel)
    note = "symbols: simulation (window %d)" % w + (";\nlines: continuum" if cont is not None else "")
    if cont is not None and args.continuum_quantity != "bridge_volume_mean":
        note += " of %s, shown as $Q_b$" % args.continuum_quantity.replace("_", " ")
    if args.initial and cont is not None:
        note += "; dotted: initial"
    if args.c_mm2 is not None:
        note += r"; $C$ = %.4g mm$^2$" % args.c_mm2
    ax.set_title(note, fontsize=9)
    ax.legend(fontsize=8, ncol=2)
    fig.savefig(args.out, dpi=args.dpi)
    plt.close(fig)


# ----------------------------------------------------------------- trend ---

def _region_mask(a, ranges):
    m = np.zeros(len(a), dtype=bool)
    for lo, hi in ranges:
        m |= (a >= lo) & (a < hi)
    return m


def _parse_ranges(text, name):
    ranges = []
    for part in text.split(","):
        lo, hi = parse_range(part, 1e-3, name)
        if lo is None or hi is None or not hi > lo:
            raise PostError("%s %r: expected LO:HI with LO < HI [mm]" % (name, part))
        ranges.append((lo, hi))
    return ranges


def band_ratios(snapshot, geometry, band, outside, z_min, axis=(0.0, 0.0)):
    """(liquid ratio, bridge-number ratio) of one bridge snapshot: bridge liquid per unit
    a-length in the band ranges over that outside them (contact points with z > z_min;
    a = x or r, per unit a-length weighted by r for the circular cell), and the same
    for the number of bridges. Both are 1 for a uniform cell."""
    c = snapshot.columns
    a = c["x"] if geometry == "linear" else np.hypot(c["x"] - axis[0], c["y"] - axis[1])
    up = c["z"] > z_min

    def measure(ranges):
        if geometry == "linear":
            return sum(hi - lo for lo, hi in ranges)
        return sum(0.5 * (hi * hi - lo * lo) for lo, hi in ranges)

    mb, mo = up & _region_mask(a, band), up & _region_mask(a, outside)
    if not mb.any() or not mo.any():
        return math.nan, math.nan
    lb, lo_ = c["volume"][mb].sum() / measure(band), c["volume"][mo].sum() / measure(outside)
    nb, no = mb.sum() / measure(band), mo.sum() / measure(outside)
    return float(lb / lo_) if lo_ > 0 else math.nan, float(nb / no)


def trend(args):
    """Band-to-outside ratios of liquid content and bridge number vs shear, per run."""
    band = _parse_ranges(args.band_mm, "--band-mm")
    outside = _parse_ranges(args.outside_mm, "--outside-mm")
    axis = tuple(float(v) * 1e-3 for v in args.axis_mm.split(","))
    mapping = dumpio.parse_bridge_columns(args.bridge_columns)
    runs = []
    for spec in args.run:
        if "=" not in spec:
            raise PostError("--run %r: expected LABEL=GLOB" % spec)
        label, pattern = spec.split("=", 1)
        runs.append((label, pattern))
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.2), constrained_layout=True)
    table = {"run": [], "step": [], "shear": [], "liquid_ratio": [], "bridge_ratio": []}
    for k, (label, pattern) in enumerate(runs):
        rows = []
        for snap in dumpio.read_bridges([pattern], mapping, progress=args.progress):
            lr, br = band_ratios(snap, args.geometry, band, outside, args.z_min_mm * 1e-3, axis)
            rows.append((snap.timestep, lr, br))
        if not rows:
            raise PostError("--run %s: no bridge snapshot in %s" % (label, pattern))
        rows.sort()
        steps = np.array([r[0] for r in rows], dtype=float)
        shear = (steps - steps[0]) * args.shear_per_step
        lr = np.array([r[1] for r in rows])
        br = np.array([r[2] for r in rows])
        color = "C%d" % (3 if k == 0 else k - 1)
        ax.plot(shear, lr, "o-", ms=3, lw=1.4, color=color, label="%s: liquid content" % label)
        ax.plot(shear, br, "--", lw=1.2, color=color, label="%s: bridge number" % label)
        for j in range(len(rows)):
            table["run"].append(k)
            table["step"].append(steps[j])
            table["shear"].append(shear[j])
            table["liquid_ratio"].append(lr[j])
            table["bridge_ratio"].append(br[j])
    ax.axhline(1.0, color="0.6", lw=0.8)
    ax.set_xlabel(args.shear_label)
    ax.set_ylabel("band / outside")
    ax.set_title("band %s mm vs %s mm, bridges above z = %.1f mm"
                 % (args.band_mm, args.outside_mm, args.z_min_mm), fontsize=9)
    ax.legend(fontsize=8)
    fig.savefig(args.out, dpi=args.dpi)
    plt.close(fig)
    if args.csv:
        write_csv(args.csv, {k: np.array(v, dtype=float) for k, v in table.items()})
    return table


# --------------------------------------------------------------- Fig. 2b ---

def _pick_snapshot(snapshots):
    """The first snapshot of an iterator, or None."""
    for s in snapshots:
        return s
    return None


def slice_bridges(bridges, geometry, slab, centre, axis=(0.0, 0.0), box=None):
    """Mask of bridges in the slab and their in-plane coordinates (a, z).

    Linear: |y - centre| < slab/2 (minimum image if y is periodic); plane (x, z).
    Circular: |r (phi - centre)| < slab/2 (arc length); plane (r, z).
    """
    x, y, z = bridges["x"], bridges["y"], bridges["z"]
    if geometry == "linear":
        d = y - centre
        if box is not None and box.periodic(1):
            ly = box.hi[1] - box.lo[1]
            d = d - ly * np.round(d / ly)
        return np.abs(d) < 0.5 * slab, x, z
    r = np.hypot(x - axis[0], y - axis[1])
    phi = np.arctan2(y - axis[1], x - axis[0])
    dphi = np.angle(np.exp(1j * (phi - centre)))
    return np.abs(r * dphi) < 0.5 * slab, r, z


def fig2b(args):
    """Slice with bridges as line segments, width and brightness ~ volume."""
    from matplotlib.collections import LineCollection
    from matplotlib.colors import LinearSegmentedColormap, Normalize

    mapping = dumpio.parse_bridge_columns(args.bridge_columns)
    step = args.step
    if step is None:
        steps = dumpio.list_timesteps(args.bridges)
        step = steps[-1] if steps else None
    bsnap = _pick_snapshot(dumpio.read_bridges(args.bridges, mapping, want=lambda s: s == step,
                                               progress=args.progress))
    if bsnap is None:
        raise PostError("no bridge snapshot%s" % ("" if args.step is None else " at step %d" % args.step))
    b = bsnap.columns
    box = bsnap.box
    axis = tuple(float(v) * 1e-3 for v in args.axis_mm.split(","))
    if args.geometry == "linear":
        centre = args.slab_center_mm * 1e-3 if args.slab_center_mm is not None else \
            0.5 * (box.lo[1] + box.hi[1])
    else:
        if args.phi_center is not None:
            centre = args.phi_center
        else:
            phi = np.arctan2(b["y"] - axis[1], b["x"] - axis[0])
            centre = float(np.angle(np.mean(np.exp(1j * phi)))) if len(phi) else 0.0
    sel, a_cp, z_cp = slice_bridges(b, args.geometry, args.slab_mm * 1e-3, centre, axis, box)
    vol = b["volume"][sel]
    a_cp, z_cp = a_cp[sel], z_cp[sel]
    segments, seg_vol, markers = [], [], np.ones(len(vol), bool)
    grains = None
    if args.atoms:
        asnap = _pick_snapshot(dumpio.read_atoms(args.atoms, required=("id", "x", "y", "z"),
                                                 want=lambda s: s == bsnap.timestep, progress=args.progress))
        if asnap is None:
            raise PostError("no atoms snapshot at step %d (the bridge snapshot)" % bsnap.timestep)
        if "id_i" not in b or "id_j" not in b:
            raise PostError("the bridge dump has no grain ID columns (id_i, id_j)")
        at = asnap.columns
        order = np.argsort(at["id"])
        ids_sorted = at["id"][order]
        if args.geometry == "linear":
            ga, gz = at["x"], at["z"]
        else:
            ga, gz = np.hypot(at["x"] - axis[0], at["y"] - axis[1]), at["z"]
        max_len = args.max_segment_mm * 1e-3
        for end in ("id_i", "id_j"):
            ids = b[end][sel]
            k = np.searchsorted(ids_sorted, ids)
            k = np.clip(k, 0, len(ids_sorted) - 1)
            found = ids_sorted[k] == ids
            gi = order[k]
            ea, ez = ga[gi], gz[gi]
            length = np.hypot(ea - a_cp, ez - z_cp)
            ok = found & (length < max_len)
            markers &= ~ok
            for s in np.nonzero(ok)[0]:
                segments.append([(a_cp[s] * 1e3, z_cp[s] * 1e3), (ea[s] * 1e3, ez[s] * 1e3)])
                seg_vol.append(vol[s])
        if args.grains:
            gsel, gaa, gzz = slice_bridges({"x": at["x"], "y": at["y"], "z": at["z"]}, args.geometry,
                                           args.slab_mm * 1e-3 + 2 * 0.925e-3, centre, axis, asnap.box)
            grains = (gaa[gsel], gzz[gsel], at.get("radius", np.full(len(gsel), 0.85e-3))[gsel])
    plt = _pyplot()
    cmap = LinearSegmentedColormap.from_list("liquid", ["#0b3d0b", "#3fae2a", "#d8ff8a"])
    vref = np.percentile(vol, 95) if len(vol) else 1.0
    norm = Normalize(vmin=0, vmax=vref * 1e9)
    a_lo, a_hi = (a_cp.min(), a_cp.max()) if len(a_cp) else (0, 1)
    if args.geometry == "linear":
        a_lo, a_hi = box.lo[0], box.hi[0]
    z_lo = min(box.lo[2], z_cp.min()) if len(z_cp) else box.lo[2]
    z_hi = z_cp.max() + 1e-3 if len(z_cp) else box.hi[2]
    width_mm = (a_hi - a_lo) * 1e3
    height_mm = (z_hi - z_lo) * 1e3
    fig_w = 10.0
    fig, ax = plt.subplots(figsize=(fig_w, max(2.5, 0.85 * fig_w * height_mm / max(width_mm, 1e-9) + 0.9)),
                           constrained_layout=True)
    ax.set_facecolor("black")
    if grains is not None:
        from matplotlib.collections import EllipseCollection
        ec = EllipseCollection(2e3 * grains[2], 2e3 * grains[2], np.zeros(len(grains[2])), units="xy",
                               offsets=np.column_stack([grains[0] * 1e3, grains[1] * 1e3]),
                               offset_transform=ax.transData, facecolors="none", edgecolors="0.35",
                               linewidths=0.4)
        ax.add_collection(ec)
    lw_max = args.max_linewidth
    if segments:
        sv = np.array(seg_vol)
        lc = LineCollection(segments, linewidths=0.25 + lw_max * np.clip(sv / vref, 0, 1.5),
                            colors=cmap(norm(sv * 1e9)), capstyle="round")
        ax.add_collection(lc)
    if markers.any():
        mv = vol[markers]
        ax.scatter(a_cp[markers] * 1e3, z_cp[markers] * 1e3, s=4 + 30 * np.clip(mv / vref, 0, 1.5),
                   c=mv * 1e9, cmap=cmap, norm=norm, linewidths=0)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, label=r"bridge volume [mm$^3$]", shrink=0.9, pad=0.01)
    if args.slit_mm is not None:
        ax.axvline(args.slit_mm, color="0.6", ls="--", lw=0.8)
    ax.set_xlim(a_lo * 1e3, a_hi * 1e3)
    ax.set_ylim(z_lo * 1e3, z_hi * 1e3)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]" if args.geometry == "linear" else "r [mm]")
    ax.set_ylabel("z [mm]")
    thin = "y" if args.geometry == "linear" else r"$r\,\phi$"
    ax.set_title("step %d: %d bridges in a %.1f mm slice in %s%s"
                 % (bsnap.timestep, len(vol), args.slab_mm, thin,
                    "" if args.atoms else " (contact points only)"), fontsize=10)
    fig.savefig(args.out, dpi=args.dpi, facecolor="white")
    plt.close(fig)
    return {"bridges": int(len(vol)), "segments": len(segments), "markers": int(markers.sum())}


# ------------------------------------------------------------------ CLI ---

def build_parser():
    p = argparse.ArgumentParser(
        prog="figures.py",
        description="Figures of the paper's kind (PNG): fig3 (circular cell, liquid content vs "
                    "distance from the outer wall, M2 vs M1), fig4 (linear cell, Q_b vs x at "
                    "several z, simulation vs continuum), fig2b (slice with the bridge network).")
    sub = p.add_subparsers(dest="figure", required=True, metavar="{fig3,fig4,fig2b,trend}")

    f3 = sub.add_parser("fig3", help="liquid content vs distance from the outer wall (circular)")
    f3.add_argument("--m2", action="append", nargs="+", default=[], metavar="GLOB",
                    help="bridge dumps (files or globs) of one M2 run; repeat --m2 for more runs")
    f3.add_argument("--m1", action="append", nargs="+", default=[], metavar="GLOB",
                    help="bridge dumps (files or globs) of one M1 run; repeat --m1 for more runs")
    f3.add_argument("--label-m2", default="Simulation M2")
    f3.add_argument("--label-m1", default="Simulation M1")
    f3.add_argument("--last", type=int, default=1, help="average the last N snapshots of each run (1)")
    f3.add_argument("--from-step", type=int, help="average all snapshots from this step on")
    f3.add_argument("--z-min-mm", type=float, default=3.4, help="bridges above this height [mm] (3.4)")
    f3.add_argument("--z-top-mm", type=float, help="top of the sample [mm] (default: highest bridge)")
    f3.add_argument("--r-inner-mm", type=float, default=100.0)
    f3.add_argument("--r-outer-mm", type=float, default=180.0)
    f3.add_argument("--r-slit-mm", type=float, default=150.0)
    f3.add_argument("--bin-mm", type=float, default=2.0, help="radial bin size [mm] (2)")
    f3.add_argument("--sector-angle", default="auto", help="sector angle [rad] or auto")
    f3.add_argument("--normalize", action="store_true", help="divide each profile by its mean")
    f3.add_argument("--csv", help="also write the profiles as CSV")

    f4 = sub.add_parser("fig4", help="Q_b vs x at several z, simulation and continuum (linear)")
    f4.add_argument("--bins", required=True, help="CSV of bin_liquid.py")
    f4.add_argument("--continuum", help="CSV of liquid-continuum (x, z, q0, q_end)")
    f4.add_argument("--window", default="last", help="simulation window (last)")
    f4.add_argument("--z-mm", help="heights [mm], comma separated (default: 5 spread over the grid)")
    f4.add_argument("--normalize", action="store_true", help="divide by the initial mean Q_b")
    f4.add_argument("--initial", action="store_true", help="also draw the initial Q (dotted)")
    f4.add_argument("--c-mm2", type=float, help="C to quote in the title [mm^2]")
    f4.add_argument("--continuum-quantity", default="bridge_volume_mean",
                    help="bins.csv column the continuum was solved for (bridge_volume_mean); any "
                         "other (e.g. bridge_liquid_content) is drawn as Q_b = q * (Q_b / q) of the "
                         "bin in the shown window (q_end) and in the first window (q0)")

    f2 = sub.add_parser("fig2b", help="slice through the cell with the bridge network")
    f2.add_argument("--bridges", nargs="+", required=True, metavar="DUMP")
    f2.add_argument("--atoms", nargs="+", metavar="DUMP",
                    help="atoms dumps: segments to the grain centres (else markers)")
    f2.add_argument("--geometry", choices=("linear", "circular"), required=True)
    f2.add_argument("--step", type=int, help="snapshot (default: the last)")
    f2.add_argument("--slab-mm", type=float, default=2.0, help="slice thickness [mm] (2)")
    f2.add_argument("--slab-center-mm", type=float, help="linear: y of the slice [mm] (box middle)")
    f2.add_argument("--phi-center", type=float, help="circular: phi of the slice [rad] (mean)")
    f2.add_argument("--axis-mm", default="0,0", help="circular: axis position X,Y [mm]")
    f2.add_argument("--slit-mm", type=float, help="draw the slit at this x or r [mm]")
    f2.add_argument("--grains", action="store_true", help="outline the grains of the slice")
    f2.add_argument("--max-linewidth", type=float, default=2.5, help="line width of a large bridge [pt]")
    f2.add_argument("--max-segment-mm", type=float, default=2.5,
                    help="longer projected segments are drawn as markers (periodic images) [mm]")

    ft = sub.add_parser("trend", help="band/outside ratios of liquid and bridge number vs shear")
    ft.add_argument("--geometry", choices=("linear", "circular"), required=True)
    ft.add_argument("--run", action="append", required=True, metavar="LABEL=GLOB",
                    help="one run's bridge dumps (repeat: e.g. M2=... M1=...)")
    ft.add_argument("--band-mm", required=True, metavar="LO:HI", help="x or r range(s) of the band [mm]")
    ft.add_argument("--outside-mm", required=True, metavar="LO:HI[,LO:HI]",
                    help="x or r range(s) outside the band [mm]")
    ft.add_argument("--z-min-mm", type=float, default=3.4, help="bridges above this z [mm] (3.4)")
    ft.add_argument("--axis-mm", default="0,0", help="circular: axis position X,Y [mm]")
    ft.add_argument("--shear-per-step", type=float, default=1.0,
                    help="shear per timestep for the x axis, e.g. dt/period (turns) or dt*V (m) (1: steps)")
    ft.add_argument("--shear-label", default="timesteps since the first snapshot", help="x axis label")
    ft.add_argument("--csv", help="also write the ratios as CSV")

    for sp_ in (f3, f4, f2, ft):
        sp_.add_argument("--out", required=True, help="output PNG")
        sp_.add_argument("--dpi", type=int, default=150)
        if sp_ is not f4:
            sp_.add_argument("--bridge-columns", help="bridge column mapping (see bin_liquid.py)")
            add_progress_options(sp_)
    return p


def run(argv=None):
    """Parse the arguments and draw the figure; returns the parsed arguments."""
    args = build_parser().parse_args(argv)
    if args.figure == "fig3":
        if not args.m2 and not args.m1:
            raise PostError("fig3 needs --m2 and/or --m1 bridge dumps")
        fig3(args)
    elif args.figure == "fig4":
        fig4(args)
    elif args.figure == "trend":
        trend(args)
    else:
        fig2b(args)
    return args


def main(argv=None):
    args = run(argv)
    print("figure -> %s" % args.out)


if __name__ == "__main__":
    sys.exit(run_main(main, prog="figures.py"))
