#!/usr/bin/env python3
"""A run folder cut at a shear: a view of SRC up to TURNS (or --step), for post/pipeline.py.

  run_view.py SRC DST --shear S      the shear S in the run's unit (turns or m, run.json)
  run_view.py SRC DST --step N       up to time step N

DST gets SRC's run.json (with ``view_of`` and the cut), the fix's file (liquid.txt) up to the
cut's step, and symbolic links to SRC's atom and bridge dumps (also .gz) at steps up to it.
The cut's step is first_shear_step + S / shear_per_step. It refuses a SRC that has not got
there yet: neither its fix file nor its dumps reach the step, and it has no final restart
file (DECK.restart, which says it ran its whole shear). Used by tools/paper_runs.sh rate-sector
to measure the limits of the rate sweep at the film-flow runs' shear.
"""

import argparse
import glob
import json
import os
import re

from postutil import HelpFormatter, PostError, run_main
from runinfo import read_run_settings

DUMP_STEP = re.compile(r"\.(\d+)\.dump(\.gz)?$")


def cut_step(settings, shear=None, step=None):
    """The last step of the view."""
    if step is not None:
        return int(step)
    for key in ("first_shear_step", "shear_per_step"):
        if settings.get(key) is None:
            raise PostError("run.json has no %s: give --step" % key)
    return int(settings["first_shear_step"] + round(shear / settings["shear_per_step"]))


def fix_file_rows(path):
    with open(path) as fh:
        return fh.readlines()


def row_step(line):
    words = line.split()
    if not words or line.startswith("#"):
        return None
    return int(float(words[0]))


def dump_paths(src, settings):
    """(step, path) of every atom and bridge dump of the run (also .gz)."""
    out = []
    for key, default in (("atoms_dump", "atoms.*.dump"), ("bridges_dump", "bridges.*.dump")):
        pattern = settings.get(key, default)
        for path in sorted(glob.glob(os.path.join(src, pattern)) + glob.glob(os.path.join(src, pattern + ".gz"))):
            m = DUMP_STEP.search(os.path.basename(path))
            if m:
                out.append((int(m.group(1)), path))
    return out


def make_view(src, dst, shear=None, step=None):
    """Writes the view; returns (last step, number of linked dumps)."""
    settings = read_run_settings(src)
    if not settings:
        raise PostError("%s: no run.json" % src)
    last = cut_step(settings, shear, step)
    name = settings.get("liquid_file", "liquid.txt")
    rows = fix_file_rows(os.path.join(src, name))
    reached = max([s for s in map(row_step, rows) if s is not None] or [0])
    dumps = dump_paths(src, settings)
    reached = max([reached] + [step for step, _ in dumps])
    total = settings.get("turns") if settings.get("shear_unit") == "turns" else settings.get("disp")
    if settings.get("deck") and os.path.exists(os.path.join(src, settings["deck"] + ".restart")) and \
            total is not None and settings.get("shear_per_step") and settings.get("first_shear_step") is not None:
        # finished (its final restart file): it got to its whole shear
        reached = max(reached, int(settings["first_shear_step"] + round(total / settings["shear_per_step"])))
    if reached < last:
        raise PostError("%s: not at the cut yet (its fix file ends at step %d, the cut is at %d)"
                        % (src, reached, last))
    os.makedirs(dst, exist_ok=True)
    for name_in_dst in os.listdir(dst):  # an earlier view's links (another cut)
        path = os.path.join(dst, name_in_dst)
        if os.path.islink(path) and DUMP_STEP.search(name_in_dst):
            os.remove(path)
    linked = 0
    for dump_step, path in dumps:
        if dump_step <= last:
            os.symlink(os.path.abspath(path), os.path.join(dst, os.path.basename(path)))
            linked += 1
    if linked == 0:
        raise PostError("%s: no dump at or before step %d" % (src, last))
    with open(os.path.join(dst, name), "w") as fh:
        fh.writelines(r for r in rows if row_step(r) is None or row_step(r) <= last)
    view = dict(settings, view_of=os.path.abspath(src), view_last_step=last)
    if shear is not None and settings.get("shear_unit") == "turns":
        view["turns"] = shear
    elif shear is not None and settings.get("shear_unit") == "m":
        view["disp"] = shear
    with open(os.path.join(dst, "run.json"), "w") as fh:
        json.dump(view, fh, indent=1)
    return last, linked


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=HelpFormatter)
    p.add_argument("src", help="run folder (run.json, the fix's file, dumps)")
    p.add_argument("dst", help="folder of the view (made if missing)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--shear", type=float, help="cut at this shear (run.json's shear_unit)")
    g.add_argument("--step", type=int, help="cut at this time step")
    args = p.parse_args(argv)
    last, linked = make_view(args.src, args.dst, args.shear, args.step)
    print("%s: %s up to step %d (%d dumps)" % (args.dst, args.src, last, linked))


if __name__ == "__main__":
    raise SystemExit(run_main(main))
