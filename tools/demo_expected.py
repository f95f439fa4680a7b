#!/usr/bin/env python3
"""The end of tools/demo.sh: the values expected for the demo's default
displacement (0.1 m) next to the ones this run obtained.

Usage: tools/demo_expected.py OUT_DIR DISPLACEMENT_M

Reads OUT_DIR/post/summary.json (post/pipeline.py), OUT_DIR/run.json (the
deck's settings: the first shear step) and the liquid figures of fix
liquid/bridge's file (run.json's liquid_file, liquid.txt; the liquid.log of
older run folders); the expected values and where they come from: REFERENCE
below. Ruptures are counted from the first shear step (the fix counts from its
definition, before the wet pre-shear).
"""

import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "post"))
import runinfo  # noqa: E402  (the reader of the fix's file)

# Expected for the demo's settings (linear cell, 4 087 grains, M2,
# P = 100 Pa, V = 15 mm/s) after 0.1 m of shear, from the measurements of
# doc/split_bottom_cells.md ("Linear cell, measured" and the table of "The
# fast setting"): erf band fits over 10-30 mm of shear, 325 ruptures per mm,
# 12 900 bridges in steady shear; the depletion from the continuum estimate
# in WHY below. Ranges: what another machine or MPI layout should give (the
# trajectories of a granular shear differ in detail between builds, these
# averages do not); a value outside them means something changed.
REFERENCE_DISP = 0.1
REFERENCE = [
    # key, label, unit, scale, expected value, low, high
    ("x_c", "shear band centre at the surface (slit at 25 mm)", "mm", 1e3, 25.0e-3, 23.0e-3, 27.0e-3),
    ("w_min", "band width W near the bottom", "mm", 1e3, 4.5e-3, 2.0e-3, 6.0e-3),
    ("w_max", "band width W at the surface", "mm", 1e3, 9.8e-3, 6.5e-3, 12.0e-3),
    ("depletion", "depletion of Q_b in the band centre vs its edges", "%", 100.0, 0.03, -0.10, 0.15),
    ("ruptures", "bridge ruptures during the shear (325 per mm)", "", 1.0, 32500, 27000, 38000),
    ("bridges", "bridges at the end", "", 1.0, 12900, 12000, 13800),
    ("conservation", "total liquid, max relative change", "", 1.0, None, None, 1e-12),
]

WHY = """\
Why 0.1 m shows little depletion: liquid leaves the band by the continuum
law dQ/dt = C Laplacian(|gamma_dot| Q), so the relative change of Q in a band
of width W is about C / W^2 per unit of shear strain. With the paper's
C = 0.0675 mm^2 and W = 3-9 mm that is 1e-3 to 7e-3 per unit strain; 0.1 m of
displacement shears the band by a strain of about 0.1 m / (sqrt(pi) W), 6-20,
hence a few per cent of depletion above z = 3 mm (more only near the bottom,
where the band is narrowest), within the scatter of the bins. The
paper's 50 % needs about 8 m (tools/paper_runs.sh linear, 1.5 h on 2 cores;
doc/split_bottom_cells.md). What 0.1 m does show: a shear band above the
slit, ruptures and re-formations by the thousand, and liquid conserved to
round-off."""


def liquid_during_shear(out):
    """The fix's figures from run.json's first shear step on: dict name -> array
    (step, bridges, ruptures, balance, ...), or None without a liquid file."""
    rs = runinfo.read_run_settings(out)
    path = runinfo.find_liquid_source(out, rs)
    if path is None:
        return None
    d, _, _ = runinfo.liquid_series(path, rs.get("fix_id"))
    s0 = rs.get("first_shear_step")
    if s0 is not None and (d["step"] >= s0).any():
        d = {k: v[d["step"] >= s0] for k, v in d.items()}
    return d if len(d["step"]) else None


def obtained(out):
    values = {}
    summary_path = os.path.join(out, "post", "summary.json")
    if os.path.exists(summary_path):
        with open(summary_path) as fh:
            s = json.load(fh)
        band = s.get("band") or {}
        values["x_c"] = band.get("surface_centre")
        values["w_min"] = band.get("width_min")
        values["w_max"] = band.get("width_max")
        values["depletion"] = (s.get("depletion") or {}).get("value")
    d = liquid_during_shear(out)
    if d is not None:
        values["bridges"] = float(d["bridges"][-1])
        values["ruptures"] = float(d["ruptures"][-1] - d["ruptures"][0])
        values["conservation"] = float(max(abs(d["balance"])))
    return values


def fmt(value, scale, unit):
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    v = value * scale
    if unit == "" and abs(v) < 1e-3 and v != 0.0:
        return "%.1e" % v
    if unit == "":
        return "%d" % round(v)
    return "%.1f %s" % (v, unit)


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    out, disp = argv[1], float(argv[2])
    got = obtained(out)
    reference = abs(disp - REFERENCE_DISP) < 1e-9
    print()
    if reference:
        print("expected for %g m of shear (measurements in doc/split_bottom_cells.md) and "
              "obtained:" % disp)
    else:
        print("obtained for %g m of shear (the expected values below are for the default "
              "%g m only):" % (disp, REFERENCE_DISP))
    print("  %-52s %-26s %s" % ("", "expected", "this run"))
    for key, label, unit, scale, ref, low, high in REFERENCE:
        if not reference:
            expected = "-"
        elif ref is not None and low is not None:
            expected = "%s (%s to %s)" % (fmt(ref, scale, unit), fmt(low, scale, unit).split()[0],
                                          fmt(high, scale, unit).split()[0])
        elif high is not None:
            expected = "< %s" % fmt(high, scale, unit)
        else:
            expected = fmt(ref, scale, unit)
        value = got.get(key)
        flag = ""
        if reference and value is not None and high is not None and value > high:
            flag = "  <- outside the expected range"
        if reference and value is not None and low is not None and value < low:
            flag = "  <- outside the expected range"
        print("  %-52s %-26s %s%s" % (label, expected, fmt(value, scale, unit), flag))
    print()
    print(WHY)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
