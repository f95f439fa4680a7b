#!/usr/bin/env python3
"""The demo's post-processing on a real (tiny) deck run: post/pipeline.py on the folder
the deck test wrote, as tools/demo.sh calls it, must finish and report a shear band,
a fitted C and the liquid conservation of the run.

The pipeline takes the run's settings from the run.json the deck wrote (no options).

Usage: check_pipeline.py --run DIR --geometry linear [--solver liquid-continuum]
"""

import argparse
import json
import math
import os
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def fit_is_the_profile_minimum(rep):
    """The fitted C does at least as well as every C of its cost profile (an independent scan
    of the same range): a fit stuck in a local minimum, or reporting another C than the one it
    found, fails."""
    import csv
    with open(rep["profile"]) as f:
        rms = [float(r["rms_residual"]) for r in csv.DictReader(f)]
    return bool(rms) and rep["rms_residual"] <= min(rms) * (1 + 1e-6)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--run", required=True, help="run folder of a deck test")
    p.add_argument("--geometry", required=True, choices=("linear", "circular"))
    p.add_argument("--solver", help="liquid-continuum binary")
    args = p.parse_args(argv)
    out = os.path.join(args.run, "post_check")
    # the run's settings come from its run.json: no geometry, timestep or log options
    cmd = [sys.executable, os.path.join(REPO, "post", "pipeline.py"), args.run, "--n-windows", "3",
           "--no-c-of-z", "--out", out] + (["--solver", args.solver] if args.solver else [])
    r = subprocess.run(cmd, capture_output=True, text=True)
    sys.stdout.write(r.stdout)
    sys.stderr.write(r.stderr)
    failures = []

    def check(cond, message):
        if not cond:
            failures.append(message)

    check(r.returncode == 0, "pipeline.py exit status %d" % r.returncode)
    if r.returncode == 0:
        s = json.load(open(os.path.join(out, "summary.json")))
        check([w["snapshots"] for w in s["windows"]][0] == 1, "first window is not the t = 0 snapshot")
        c = s["continuum"]
        check(c is not None and math.isfinite(c["C_mm2"]) and c["C_mm2"] > 0, "no fitted C: %r" % (c,))
        cons = s["conservation"]
        check(cons is not None and cons["max_abs_relative_change"] < 1e-12,
              "liquid conservation from the fix's file: %r" % (cons,))
        check(cons is not None and cons.get("form") == "file", "conservation not read from the fix's file "
              "(run.json liquid_file): %r" % (cons,))
        check(s["geometry"] == args.geometry, "geometry %r from run.json" % s["geometry"])
        rs = json.load(open(os.path.join(args.run, "run.json")))
        check(abs(s["slit"] - rs["slit"]) < 1e-12 and abs(s["dt"] - rs["dt"]) < 1e-15,
              "slit or dt not the run's own")
        byq = s.get("continuum_by_quantity", {})
        for q in ("bridge_liquid_content", "bridge_volume_mean"):
            check(q in byq and math.isfinite(byq[q]["C_mm2"]) and byq[q]["C_mm2"] > 0, "no C fitted to " + q)
            if q in byq:
                check(fit_is_the_profile_minimum(byq[q]), "C fitted to %s is not the minimum of its "
                      "cost profile: %r" % (q, byq[q]))
        check(s["first_snapshot_at_rest"] == rs["first_snapshot_at_rest"], "rest snapshot flag")
        check(cons.get("bridges_first", 0) > 0, "no bridge count from the liquid file")
        check(s["band"].get("heights_fitted", 0) > 0, "no height of the shear band fitted")
        for name in ("bins.csv", "band.csv", "continuum.csv", "cost.png", "cost_bridge_volume_mean.csv",
                     "trend.csv", "trend.png", "fig4.png", "fig2b.png"):
            check(os.path.getsize(os.path.join(out, name)) > 100, "missing output " + name)
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
