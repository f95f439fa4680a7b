#!/usr/bin/env python3
"""The wet pre-shear of the linear deck removes the bridge-count transient.

From the packing of the first deck test, the linear deck shears twice for the
same displacement: once from the pressed packing (-var preshear_mode none) and
once after a wet pre-shear (-var preshear_mode wet, preshear_disp). Each run is
checked by run_deck.py (conservation, dumps, run.json). From the pressed
packing the bridge count grows by tens of percent over the first millimetres
(bridges form at new contacts and live on up to s_c beyond contact); after the
pre-shear the measurement starts on the steady network: the growth over the
measured shear must be below a third of the other's.

Usage: check_preshear.py --exe liggghts-liquid --packing packed.restart --outdir DIR
                         [--mpiexec mpirun] [--np 2] [--var NAME VALUE ...]
"""

import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import run_deck  # noqa: E402


def bridge_counts(run_dir):
    """The bridge counts of the measured shear: the rows of the fix's file (run.json's
    liquid_file) from run.json's first_shear_step on (the wet pre-shear's rows come before)."""
    with open(os.path.join(run_dir, "run.json")) as fh:
        rs = json.load(fh)
    series = run_deck.runinfo.read_fix_file(os.path.join(run_dir, rs["liquid_file"]))
    return list(series["bridges"][series["step"] >= rs["first_shear_step"]])


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--exe", required=True)
    p.add_argument("--deck", default=os.path.join(run_deck.REPO, "input_scripts", "split_bottom_linear.in"))
    p.add_argument("--packing", required=True, help="packed.restart of an earlier run (same lx, ly)")
    p.add_argument("--outdir", required=True)
    p.add_argument("--mpiexec", default="mpirun")
    p.add_argument("--np", type=int, default=2)
    p.add_argument("--python", default=sys.executable)
    p.add_argument("--preshear-disp", default="0.003", help="wet pre-shear [m]")
    p.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"))
    args = p.parse_args(argv)
    growth = {}
    for mode in ("none", "wet"):
        out = os.path.join(args.outdir, mode)
        deck_args = ["--exe", args.exe, "--deck", args.deck, "--outdir", out, "--mpiexec", args.mpiexec,
                     "--np", str(args.np), "--python", args.python,
                     "--var", "from", "packing", "--var", "packing", os.path.abspath(args.packing),
                     "--var", "preshear_mode", mode, "--var", "preshear_disp", args.preshear_disp]
        for name, value in args.var:
            deck_args += ["--var", name, value]
        if run_deck.main(deck_args) != 0:
            print("check_preshear.py: error: the %s run failed its checks" % mode)
            return 1
        n = bridge_counts(out)
        growth[mode] = n[-1] / n[0] - 1.0
        print("%s: bridges %d -> %d over the measured shear (%+.1f %%)" % (mode, n[0], n[-1], 100 * growth[mode]))
    ok = growth["none"] > 0.1 and growth["wet"] < growth["none"] / 3.0
    if not ok:
        print("check_preshear.py: error: the wet pre-shear did not remove the transient "
              "(growth %.3f with, %.3f without)" % (growth["wet"], growth["none"]))
        return 1
    print("ok: the wet pre-shear cuts the bridge-count growth from %.1f %% to %.1f %%"
          % (100 * growth["none"], 100 * growth["wet"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
