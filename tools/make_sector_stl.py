#!/usr/bin/env python3
"""Wall meshes (ASCII STL, metres) of a sector of the circular split-bottom
cell, for input_scripts/split_bottom_sector.in (fix wedge/periodic).

The walls cover the sector phi_lo <= phi <= phi_hi plus a margin beyond both
faces (grains near a face touch the wall there too):

    <prefix>_rotating.stl  inner cylinder r = r_in (0 <= z <= wall height)
                           + bottom ring r_in <= r <= r_slit at z = 0
    <prefix>_fixed.stl     bottom ring r_slit <= r <= r_out at z = 0
                           + outer cylinder r = r_out

The meshes stay in place; the deck gives the rotating one its surface
velocity (fix mesh/surface surface_ang_vel), so the box need hold only the
sector plus margin. Arcs are polygons with their vertices on the circle,
chords of at most --max-chord-mm at the outer wall.

Example:
    python3 tools/make_sector_stl.py --phi-hi 0.0873 --margin-mm 4 --outdir run/geometry
"""

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_split_bottom_stl import MM, cells, quad, write_stl  # noqa: E402


def arc_ring(r0, r1, z, phis, nr, up):
    """Flat annulus sector r0 <= r <= r1 at height z over the angles phis."""
    tris = []
    for p0, p1 in zip(phis[:-1], phis[1:]):
        for i in range(nr):
            ra = r0 + (r1 - r0) * i / nr
            rb = r0 + (r1 - r0) * (i + 1) / nr
            a = (ra * math.cos(p0), ra * math.sin(p0), z)
            b = (rb * math.cos(p0), rb * math.sin(p0), z)
            c = (rb * math.cos(p1), rb * math.sin(p1), z)
            d = (ra * math.cos(p1), ra * math.sin(p1), z)
            tris += quad(a, b, c, d) if up else quad(a, d, c, b)
    return tris


def arc_cylinder(r, z0, z1, phis, nz, outward):
    """Cylinder wall sector r from z0 to z1 over the angles phis."""
    tris = []
    for p0, p1 in zip(phis[:-1], phis[1:]):
        for i in range(nz):
            za = z0 + (z1 - z0) * i / nz
            zb = z0 + (z1 - z0) * (i + 1) / nz
            a = (r * math.cos(p0), r * math.sin(p0), za)
            b = (r * math.cos(p1), r * math.sin(p1), za)
            c = (r * math.cos(p1), r * math.sin(p1), zb)
            d = (r * math.cos(p0), r * math.sin(p0), zb)
            tris += quad(a, b, c, d) if outward else quad(a, d, c, b)
    return tris


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--r-in-mm", type=float, default=100.0, help="inner cylinder radius (100)")
    ap.add_argument("--r-slit-mm", type=float, default=150.0, help="slit radius (150)")
    ap.add_argument("--r-out-mm", type=float, default=180.0, help="outer wall radius (180)")
    ap.add_argument("--phi-lo", type=float, default=0.0, help="lower face angle [rad] (0)")
    ap.add_argument("--phi-hi", type=float, default=0.0873, help="upper face angle [rad] (0.0873)")
    ap.add_argument("--margin-mm", type=float, default=4.0,
                    help="arc length beyond each face at the inner radius (4)")
    ap.add_argument("--wall-height-mm", type=float, default=40.0, help="cylinder height (40)")
    ap.add_argument("--max-chord-mm", type=float, default=2.0, help="largest chord at r_out (2)")
    ap.add_argument("--dr-mm", type=float, default=50.0, help="largest radial cell (50)")
    ap.add_argument("--dz-mm", type=float, default=50.0, help="largest cell height (50)")
    ap.add_argument("--outdir", default=".", help="output folder")
    ap.add_argument("--prefix", default="sector", help="file name prefix (sector)")
    args = ap.parse_args(argv)
    r_in, r_slit, r_out = (args.r_in_mm * MM, args.r_slit_mm * MM, args.r_out_mm * MM)
    if not 0.0 < r_in < r_slit < r_out:
        sys.exit("make_sector_stl.py: error: need 0 < r_in < r_slit < r_out")
    if not 0.0 < args.phi_hi - args.phi_lo <= math.pi:
        sys.exit("make_sector_stl.py: error: need 0 < phi_hi - phi_lo <= pi")
    margin = args.margin_mm * MM / r_in
    lo, hi = args.phi_lo - margin, args.phi_hi + margin
    n = max(2, int(math.ceil((hi - lo) * r_out / (args.max_chord_mm * MM))))
    phis = [lo + (hi - lo) * k / n for k in range(n + 1)]
    h = args.wall_height_mm * MM
    nz = cells(h, args.dz_mm * MM)
    meshes = {
        "rotating": arc_cylinder(r_in, 0.0, h, phis, nz, True)
        + arc_ring(r_in, r_slit, 0.0, phis, cells(r_slit - r_in, args.dr_mm * MM), True),
        "fixed": arc_ring(r_slit, r_out, 0.0, phis, cells(r_out - r_slit, args.dr_mm * MM), True)
        + arc_cylinder(r_out, 0.0, h, phis, nz, False),
    }
    os.makedirs(args.outdir, exist_ok=True)
    for name, tris in meshes.items():
        path = os.path.join(args.outdir, f"{args.prefix}_{name}.stl")
        write_stl(path, f"{args.prefix}_{name}", tris)
    print(f"sector: {n} segments over {lo:.5f}..{hi:.5f} rad")


if __name__ == "__main__":
    main()
