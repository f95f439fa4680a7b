#!/usr/bin/env python3
"""Where the runs of a sweep stand: for every run folder (one with run.json; a folder
without one stands for its subfolders that have one), its model and mu, whether it is
finished (its deck's final restart), kept by an earlier sitting (runs/keep.sh: KEPT) or how
far its shear has got (the last row of the fix's file against the deck's disp or turns),
its newest restart file, the time LIGGGHTS estimates is left (the last CPULeft of
RUN.screen), whether it is post-processed (post/summary.json), and its liquid balance.

usage: run_status.py DIR [DIR ...] [--csv FILE]
"""

import argparse
import math
import os
import re
import sys
import time

import numpy as np

from postutil import HelpFormatter, PostError, run_main, write_csv
from runinfo import find_liquid_source, liquid_series, read_run_settings

STATES = {"finished": 0, "kept": 1, "running": 2, "not started": 3, "view": 4}


def run_dirs(paths):
    """The run folders among PATHS: a folder with run.json, else its subfolders with one."""
    out = []
    for p in paths:
        if os.path.exists(os.path.join(p, "run.json")):
            out.append(p)
            continue
        if not os.path.isdir(p):
            raise PostError("%s: no such folder" % p)
        subs = sorted(os.path.join(p, d) for d in os.listdir(p)
                      if os.path.exists(os.path.join(p, d, "run.json")))
        if not subs:
            raise PostError("%s: no run.json in it or in its subfolders" % p)
        out.extend(subs)
    return out


def target_of(settings):
    """The deck's measured shear and its unit: (disp, 'm') or (turns, 'turns')."""
    unit = settings.get("shear_unit", "m")
    target = settings.get("turns") if unit == "turns" else settings.get("disp")
    return (float(target) if target is not None else math.nan), unit


def cpu_left(screen):
    """The last CPULeft [s] of a LIGGGHTS screen file (thermo rows after a header that ends
    with CPULeft); None without one."""
    if not os.path.exists(screen):
        return None
    left, in_block = None, False
    with open(screen, errors="replace") as fh:
        for line in fh:
            words = line.split()
            if words and words[0] == "Step":
                in_block = words[-1] == "CPULeft"
                continue
            if in_block and words and re.fullmatch(r"\d+", words[0]):
                try:
                    left = float(words[-1])
                except ValueError:
                    pass
    return left


def newest_restart(run_dir):
    paths = [os.path.join(run_dir, "shear.restart.%d" % k) for k in (1, 2)]
    paths = [p for p in paths if os.path.exists(p)]
    return max(paths, key=os.path.getmtime) if paths else None


def status_of(run_dir, now=None):
    """A dict describing the run (see the module's docstring)."""
    now = time.time() if now is None else now
    s = read_run_settings(run_dir)
    target, unit = target_of(s)
    final = [f for f in os.listdir(run_dir) if re.fullmatch(r"split_bottom_\w+\.restart", f)]
    kept = os.path.exists(os.path.join(run_dir, "KEPT"))
    row = {"run": os.path.basename(os.path.normpath(run_dir)), "model": s.get("model", "?"),
           "mu": float(s.get("mu", 0) or 0), "target": target, "unit": unit, "shear": math.nan,
           "step": math.nan, "balance": math.nan, "cpu_left": math.nan, "restart_age": math.nan,
           "post": os.path.exists(os.path.join(run_dir, "post", "summary.json"))}
    src = find_liquid_source(run_dir, s)
    if src is not None:
        series, _, _ = liquid_series(src, s.get("fix_id"))
        step = int(series["step"][-1])
        row["step"] = step
        if s.get("first_shear_step") is not None and s.get("shear_per_step"):
            row["shear"] = max(0.0, (step - s["first_shear_step"]) * float(s["shear_per_step"]))
        if "balance" in series:
            row["balance"] = float(np.max(np.abs(series["balance"])))
    restart = newest_restart(run_dir)
    if restart:
        row["restart_age"] = (now - os.path.getmtime(restart)) / 60.0
    left = cpu_left(os.path.normpath(run_dir) + ".screen")
    if s.get("view_of"):
        row["state"] = "view"  # post/run_view.py: another run cut at a shear
        row["view_of"] = os.path.basename(os.path.normpath(s["view_of"]))
    elif final:
        row["state"] = "finished"
    elif kept:
        row["state"] = "kept"
    elif src is None and restart is None:
        row["state"] = "not started"
    else:
        row["state"] = "running"
        row["cpu_left"] = left / 60.0 if left is not None else math.nan
    return row


def describe(row):
    what = "%-26s %-9s mu = %-9.3g" % (row["run"][:26], row["model"], row["mu"])
    if row["state"] in ("finished", "kept"):
        state = row["state"] + (" and post-processed" if row["post"] else ", not post-processed")
        if row["state"] == "kept":
            state = "kept (results of a finished run, runs/keep.sh)"
    elif row["state"] == "not started":
        state = "not started"
    elif row["state"] == "view":
        state = "a view of %s cut at %.3g %s (post/run_view.py)%s" % (
            row["view_of"], row["target"], row["unit"], ", post-processed" if row["post"] else "")
    else:
        frac = row["shear"] / row["target"] if row["target"] > 0 else math.nan
        state = "at %.3g of %g %s (%.0f %%), step %d" % (row["shear"], row["target"], row["unit"], 100 * frac,
                                                         row["step"]) if math.isfinite(row["shear"]) \
            else "started (no shear yet)"
        if math.isfinite(row["restart_age"]):
            state += ", newest restart %.0f min old" % row["restart_age"]
        if math.isfinite(row["cpu_left"]):
            state += ", %.0f min left at its last thermo line (CPULeft)" % row["cpu_left"]
    bal = ", liquid balance %.1e" % row["balance"] if math.isfinite(row["balance"]) else ""
    return "%s %s%s" % (what, state, bal)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=HelpFormatter)
    p.add_argument("dirs", nargs="+", metavar="DIR", help="run folders, or folders of them")
    p.add_argument("--csv", help="also write the table (state: %s)" %
                   ", ".join("%d %s" % (v, k) for k, v in STATES.items()))
    args = p.parse_args(argv)
    rows = [status_of(d) for d in run_dirs(args.dirs)]
    for r in rows:
        print(describe(r))
    count = {k: sum(r["state"] == k for r in rows) for k in STATES}
    print("%d runs: %d finished, %d kept, %d to go on, %d not started" % (
        len(rows), count["finished"], count["kept"], count["running"], count["not started"])
        + (", %d views of other runs" % count["view"] if count["view"] else ""))
    if args.csv:
        cols = ("state", "mu", "target", "shear", "step", "balance", "cpu_left", "restart_age", "post")
        write_csv(args.csv, {k: np.array([float(STATES[r[k]]) if k == "state" else float(r[k]) for r in rows])
                             for k in cols})
    return 0


if __name__ == "__main__":
    sys.exit(run_main(main))
