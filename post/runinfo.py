"""What a run folder says about its run: the deck's settings (run.json) and the
liquid bookkeeping of fix liquid/bridge (its ``file`` output, liquid.log or the log).

run.json is written by the split-bottom decks (input_scripts/split_bottom_*.in)
into the run folder: geometry, sizes, radii, slit, speed or period, timestep,
shear per step, the fix ID, the dump and log names (doc/split_bottom_cells.md,
"run.json"). Every post tool takes its defaults from there; options override.

Liquid bookkeeping, read by column name in one of three forms:
  * fix liquid/bridge ``file PATH N``: whitespace-separated text whose first line
    is ``# step time total_liquid bridge_liquid film_liquid bridges ruptures
    formations balance suction_pressure ...`` (more columns may follow);
  * liquid.log of the older decks (``fix print`` with a title line
    ``Step v_shear_disp f_ID[1] ... f_ID[8]``);
  * the LIGGGHTS log's thermo blocks (f_ID[k], or LIGGGHTS 3.8's header cut to
    8 characters: liquid[1 for f_liquid[1]).
The vector of the fix: [1] total liquid, [2] bridge liquid, [3] film liquid,
[4] bridges, [5] ruptures, [6] formations, [7] balance (relative change of the
total since the start), [8] suction pressure (M1) (doc/fix_liquid_bridge.md).
"""

import glob
import json
import math
import os
import re

import numpy as np

from postutil import PostError

#: Names of fix liquid/bridge's vector entries 1..8, as its ``file`` output heads them.
FIX_VECTOR_NAMES = ("total_liquid", "bridge_liquid", "film_liquid", "bridges", "ruptures",
                    "formations", "balance", "suction_pressure")

RUN_JSON = "run.json"


def read_run_settings(run_dir=None, path=None):
    """The deck's settings of a run: run_dir/run.json (or ``path``) as a dict; {} if absent."""
    if path is None:
        if run_dir is None:
            return {}
        path = os.path.join(run_dir, RUN_JSON)
        if not os.path.exists(path):
            return {}
    try:
        with open(path) as fh:
            data = json.load(fh)
    except ValueError as exc:
        raise PostError("%s: not valid JSON (%s)" % (path, exc)) from None
    if not isinstance(data, dict):
        raise PostError("%s: expected a JSON object" % path)
    data["_path"] = path
    return data


def read_thermo_blocks(path):
    """Thermo blocks of a LIGGGHTS/LAMMPS log: list of (column names, 2-d array).

    A block starts at a header line whose first word is ``Step`` and ends at
    ``Loop time`` (or a line that is not a row of numbers of the right length,
    e.g. a WARNING, which is skipped).
    """
    blocks = []
    names, rows = None, []
    with open(path, errors="replace") as fh:
        for line in fh:
            tokens = line.split()
            if not tokens:
                continue
            if tokens[0] == "Step" and len(tokens) > 1:
                if names and rows:
                    blocks.append((names, np.array(rows)))
                names, rows = tokens, []
                continue
            if names is None:
                continue
            if line.startswith("Loop time"):
                if rows:
                    blocks.append((names, np.array(rows)))
                names, rows = None, []
                continue
            if len(tokens) == len(names):
                try:
                    rows.append([float(t) for t in tokens])
                except ValueError:
                    pass
    if names and rows:
        blocks.append((names, np.array(rows)))
    return blocks


def untruncated_names(names):
    """LIGGGHTS 3.8 heads a thermo column f_ID[k] with at most 8 characters
    of 'ID[k]' and no prefix (f_liquid[1] -> liquid[1): read such a name,
    one with a bracket but no c_/f_/v_ prefix, as f_ID[k]."""
    out = []
    for n in names:
        m = re.fullmatch(r"([A-Za-z]\w*)\[(\d+)\]?", n)
        if m and not n.startswith(("c_", "f_", "v_")):
            n = "f_%s[%s]" % (m.group(1), m.group(2))
        out.append(n)
    return out


def is_fix_file(path):
    """True if the file starts with the ``# step time ...`` header of fix liquid/bridge ``file``."""
    with open(path, errors="replace") as fh:
        for line in fh:
            if line.strip():
                t = line.split()
                return len(t) >= 3 and t[0] == "#" and t[1] == "step"
    return False


def read_fix_file(path):
    """The ``file`` output of fix liquid/bridge: dict column name -> float array.

    The first line is ``# step time NAME ...``; the rows are whitespace-separated
    numbers (a row of the wrong length, e.g. cut by a crash, is skipped; further
    ``#`` lines, e.g. the header repeated by a continued run, are skipped). A run
    continued from a restart appends rows from the restart's step on: the earlier
    rows of those steps (written after the restart file, before the run stopped) are
    replaced by the continued run's.
    """
    names, rows = None, []
    with open(path, errors="replace") as fh:
        for lineno, line in enumerate(fh, 1):
            t = line.split()
            if not t:
                continue
            if t[0] == "#":
                if names is None:
                    names = t[1:]
                continue
            if names is None:
                raise PostError("%s:%d: data before the '# step time ...' header" % (path, lineno))
            if len(t) != len(names):
                continue
            try:
                row = [float(x) for x in t]
                while rows and rows[-1][0] >= row[0]:  # continued from an earlier restart
                    rows.pop()
                rows.append(row)
            except ValueError:
                raise PostError("%s:%d: non-numeric field in %r" % (path, lineno, line.strip())) from None
    if names is None:
        raise PostError("%s: no '# step time ...' header line" % path)
    for need in ("step", "total_liquid", "balance"):
        if need not in names:
            raise PostError("%s: no column %s in the header (have: %s)" % (path, need, " ".join(names)))
    arr = np.array(rows, dtype=float).reshape(len(rows), len(names))
    return {n: arr[:, k].copy() for k, n in enumerate(names)}


def liquid_series(path, fix_id=None):
    """The fix's bookkeeping over the run from ``path`` in any of the three forms.

    Returns (dict name -> array with 'step' and the FIX_VECTOR_NAMES present, fix ID
    or None for the fix's own file, form: 'file', 'fix print' or 'thermo')."""
    if is_fix_file(path):
        return read_fix_file(path), fix_id, "file"
    blocks = [(untruncated_names(names), arr) for names, arr in read_thermo_blocks(path)]
    if not blocks:
        raise PostError("%s: neither a fix liquid/bridge file ('# step time ...') nor a thermo block "
                        "(no header line starting with 'Step')" % path)
    candidates = set()
    for names, _ in blocks:
        for n in names:
            m = re.fullmatch(r"f_(.+)\[7\]", n)
            if m and "f_%s[1]" % m.group(1) in names:
                candidates.add(m.group(1))
    if fix_id is None:
        if "liquid" in candidates:
            fix_id = "liquid"
        elif len(candidates) == 1:
            fix_id = candidates.pop()
        else:
            raise PostError("%s: cannot tell the liquid fix (%s); give --liquid-fix ID"
                            % (path, "candidates: " + ", ".join(sorted(candidates)) if candidates
                               else "no f_ID[1] and f_ID[7] columns"))
    c1, c7 = "f_%s[1]" % fix_id, "f_%s[7]" % fix_id
    parts = {}
    for names, arr in blocks:
        if c1 in names and c7 in names:
            parts.setdefault("step", []).append(arr[:, 0])
            for k, name in enumerate(FIX_VECTOR_NAMES, 1):
                col = "f_%s[%d]" % (fix_id, k)
                if col in names:
                    parts.setdefault(name, []).append(arr[:, names.index(col)])
    if not parts:
        raise PostError("%s: no thermo block has the columns %s and %s" % (path, c1, c7))
    n = len(parts["step"])
    out = {k: np.concatenate(v) for k, v in parts.items() if len(v) == n}
    form = "fix print" if os.path.basename(path).startswith("liquid") else "thermo"
    return out, fix_id, form


#: Where a run folder keeps the fix's bookkeeping, newest form first: the fix's
#: ``file`` (the decks: liquid.txt), the ``fix print`` liquid.log of older decks.
LIQUID_FILE_NAMES = ("liquid.txt", "liquid.log")


def find_dumps(run_dir, explicit, stem, settings_name=None):
    """The dump pattern(s) of a run folder: EXPLICIT if given, else run.json's name
    (SETTINGS_NAME) if it matches, else STEM*.dump, STEM*.dump.gz, STEM*.gz; None if none."""
    if explicit:
        return explicit
    if settings_name:
        p = os.path.join(run_dir, settings_name)
        if glob.glob(p):
            return [p]
    for pattern in ("%s*.dump" % stem, "%s*.dump.gz" % stem, "%s*.gz" % stem):
        if glob.glob(os.path.join(run_dir, pattern)):
            return [os.path.join(run_dir, pattern)]
    return None


def find_liquid_source(run_dir, settings=None):
    """The fix's bookkeeping of a run folder: the file run.json names (``liquid_file``;
    ``liquid_log`` of older run folders), else liquid.txt or liquid.log; None if none
    exists with content (the caller may fall back to the log)."""
    settings = settings or {}
    names = [settings.get(k) for k in ("liquid_file", "liquid_log")] + list(LIQUID_FILE_NAMES)
    for name in names:
        if name:
            p = os.path.join(run_dir, name)
            if os.path.exists(p) and os.path.getsize(p) > 0:
                return p
    return None


def liquid_conservation(path, fix_id=None, from_step=None):
    """Conservation numbers of fix liquid/bridge from its file, liquid.log or a log.

    Rows before ``from_step`` (e.g. run.json's first_shear_step: a pre-shear's rows in
    the fix's file) are left out when later rows exist. Returns a dict with fix_id,
    source, form, rows, total_first, total_last, relative_change_total,
    max_abs_relative_change (max |balance|), final_relative_change and, where the file
    has them, bridges_first/_last/_max.
    """
    d, fix_id, form = liquid_series(path, fix_id)
    if from_step is not None and "step" in d and np.any(d["step"] >= from_step):
        keep = d["step"] >= from_step
        d = {k: v[keep] for k, v in d.items()}
    tot, rel = d["total_liquid"], d["balance"]
    out = {"fix_id": fix_id, "source": path, "form": form, "rows": int(len(tot)),
           "total_first": float(tot[0]), "total_last": float(tot[-1]),
           "relative_change_total": float((tot[-1] - tot[0]) / tot[0]) if tot[0] else math.nan,
           "max_abs_relative_change": float(np.max(np.abs(rel))),
           "final_relative_change": float(rel[-1])}
    if "bridges" in d and len(d["bridges"]):
        b = d["bridges"]
        out.update(bridges_first=float(b[0]), bridges_last=float(b[-1]), bridges_max=float(b.max()))
    return out


def timestep_from_log(path):
    """The last ``timestep X`` command echoed in a log, or None."""
    dt = None
    with open(path, errors="replace") as fh:
        for line in fh:
            m = re.match(r"\s*timestep\s+([-+0-9.eE]+)\s*(#.*)?$", line)
            if m:
                try:
                    dt = float(m.group(1))
                except ValueError:
                    pass
    return dt
