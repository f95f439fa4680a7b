#!/usr/bin/env python3
"""Streaming reader for LIGGGHTS/LAMMPS text dumps (``dump custom`` and ``dump local``).

A dump is a sequence of snapshots::

    ITEM: TIMESTEP
    1000
    ITEM: NUMBER OF ATOMS            (dump local: ITEM: NUMBER OF ENTRIES)
    3
    ITEM: BOX BOUNDS pp pp ff        (triclinic: ITEM: BOX BOUNDS xy xz yz pp pp ff)
    0 0.05
    0 0.018
    0 0.019
    ITEM: ATOMS id type x y z ...    (dump local: ITEM: ENTRIES c_br[1] ...)
    <n rows>

Files may be plain or gzip (detected from the content, not the name), hold one
or many snapshots, and several files (a glob such as ``atoms.*.dump``) are read
in natural order of their names (``atoms.100.dump`` before ``atoms.1000.dump``).

:func:`iter_snapshots` yields :class:`Snapshot` tuples ``(timestep, box,
columns)``; ``columns`` maps the header names to numpy arrays (``id``, ``type``
and ``c_br[1]``/``c_br[2]`` style ID columns stay float; use :func:`as_ids`).
:func:`read_atoms` and :func:`read_bridges` add the column conventions of this
package (canonical names, scaled coordinates, the bridge column order).

A malformed file raises :class:`DumpFormatError`, whose message names the file
and the line.

Command line: ``dumpio.py FILE...`` prints a one-line summary per snapshot.
"""

import argparse
import glob
import gzip
import io
import os
import re
import sys
import zlib
from typing import Dict, NamedTuple, Optional

import numpy as np

from postutil import HelpFormatter, PostError, ProgressBar, add_progress_options, run_main

#: Canonical bridge columns of ``compute liquid/bridge/local`` in dump order.
BRIDGE_COLUMNS = ("id_i", "id_j", "x", "y", "z", "volume", "gap", "pressure", "force")

#: Columns the atoms dump of this package provides (order may vary).
ATOM_COLUMNS = ("id", "type", "x", "y", "z", "vx", "vy", "vz", "radius", "c_liquid")


class DumpFormatError(PostError):
    """A malformed dump; ``path`` and ``line`` locate the problem."""

    def __init__(self, path, line, message):
        self.path = path
        self.line = line
        self.message = message
        where = "%s:%d" % (path, line) if line else str(path)
        super().__init__("%s: %s" % (where, message))


class Box(NamedTuple):
    """Simulation box of one snapshot: lower/upper bounds (m), boundary flags."""
    lo: np.ndarray
    hi: np.ndarray
    boundary: str
    tilt: Optional[np.ndarray] = None

    @property
    def lengths(self):
        """Box edge lengths hi - lo."""
        return self.hi - self.lo

    def periodic(self, dim):
        """True if dimension ``dim`` (0, 1, 2) is periodic ('pp')."""
        flags = self.boundary.split()
        return len(flags) > dim and flags[dim] == "pp"


class Snapshot(NamedTuple):
    """One snapshot: ``(timestep, box, columns)``; ``kind`` is 'atoms' or 'local'."""
    timestep: int
    box: Box
    columns: Dict[str, np.ndarray]
    kind: str = "atoms"
    path: str = ""


def natural_key(path):
    """Sort key that orders embedded numbers numerically."""
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", path)]


def expand_paths(patterns):
    """Expand a pattern or list of patterns (globs allowed) into existing files.

    Each pattern's matches are sorted naturally; patterns keep their order.
    A pattern that matches nothing is an error.
    """
    if isinstance(patterns, (str, os.PathLike)):
        patterns = [patterns]
    paths = []
    for pattern in patterns:
        pattern = os.fspath(pattern)
        if glob.has_magic(pattern):
            matches = sorted(glob.glob(pattern), key=natural_key)
            if not matches:
                raise PostError("%s: no file matches this pattern" % pattern)
            paths.extend(matches)
        else:
            if not os.path.exists(pattern):
                raise PostError("%s: no such file" % pattern)
            paths.append(pattern)
    return paths


def _open_text(path):
    """Open a plain or gzip file as text; return (text stream, raw binary file)."""
    raw = open(path, "rb")
    magic = raw.read(2)
    raw.seek(0)
    if magic == b"\x1f\x8b":
        binary = gzip.GzipFile(fileobj=raw, mode="rb")
    else:
        binary = raw
    text = io.TextIOWrapper(binary, encoding="ascii", errors="replace")
    return text, raw


class _LineReader:
    """Line iterator that knows the file name and the current line number."""

    def __init__(self, path, stream):
        self.path = path
        self.stream = stream
        self.lineno = 0

    def next(self, what):
        """Return the next line (without newline); error at EOF naming ``what``."""
        line = self.stream.readline()
        if not line:
            raise DumpFormatError(self.path, self.lineno + 1,
                                  "unexpected end of file, expected %s" % what)
        self.lineno += 1
        return line.rstrip("\r\n")

    def peek_eof(self):
        """Skip blank lines; return the next line or None at EOF."""
        while True:
            line = self.stream.readline()
            if not line:
                return None
            self.lineno += 1
            if line.strip():
                return line.rstrip("\r\n")

    def error(self, message, line=None):
        return DumpFormatError(self.path, self.lineno if line is None else line, message)


def _parse_int(reader, line, what):
    try:
        return int(line.strip())
    except ValueError:
        raise reader.error("expected %s (an integer), found %r" % (what, line)) from None


def _parse_rows(reader, lines, first_line, ncols):
    """Parse data rows into an (n, ncols) float array with file:line errors."""
    n = len(lines)
    if n == 0:
        return np.zeros((0, ncols))
    try:
        arr = np.loadtxt(lines, dtype=float, ndmin=2, comments=None)
        if arr.shape == (n, ncols):
            return arr
    except ValueError:
        pass
    # Something is wrong: find the first offending line for the message.
    for k, line in enumerate(lines):
        tokens = line.split()
        if len(tokens) != ncols:
            raise reader.error("expected %d values (as in the ITEM header), found %d: %r"
                               % (ncols, len(tokens), line[:80]), first_line + k)
        for t in tokens:
            try:
                float(t)
            except ValueError:
                raise reader.error("%r is not a number" % t, first_line + k) from None
    raise reader.error("could not parse the data rows", first_line)


def _read_snapshot(reader, first, want):
    """Read one snapshot whose ``ITEM: TIMESTEP`` line is ``first``.

    ``want(timestep)`` says whether to parse the rows (else they are skipped).
    Returns a Snapshot or None (skipped).
    """
    if first.strip() != "ITEM: TIMESTEP":
        raise reader.error("expected 'ITEM: TIMESTEP', found %r" % first[:80])
    timestep = _parse_int(reader, reader.next("the timestep"), "the timestep")
    count = None
    kind = None
    box = None
    while True:
        line = reader.next("an ITEM line")
        if not line.startswith("ITEM:"):
            raise reader.error("expected an ITEM line, found %r" % line[:80])
        item = line[5:].strip()
        if item in ("NUMBER OF ATOMS", "NUMBER OF ENTRIES"):
            kind = "atoms" if item.endswith("ATOMS") else "local"
            count = _parse_int(reader, reader.next("the number of rows"), "the number of rows")
            if count < 0:
                raise reader.error("negative number of rows %d" % count)
        elif item.startswith("BOX BOUNDS"):
            flags = item[len("BOX BOUNDS"):].split()
            triclinic = len(flags) >= 3 and flags[0] == "xy"
            if triclinic:
                flags = flags[3:]
            lo, hi, tilt = np.zeros(3), np.zeros(3), np.zeros(3)
            for d in range(3):
                bl = reader.next("box bounds")
                try:
                    vals = [float(v) for v in bl.split()]
                except ValueError:
                    raise reader.error("box bounds must be numbers, found %r" % bl) from None
                if len(vals) not in (2, 3) or (triclinic and len(vals) != 3):
                    raise reader.error("expected 'lo hi' box bounds, found %r" % bl)
                lo[d], hi[d] = vals[0], vals[1]
                if len(vals) == 3:
                    tilt[d] = vals[2]
            box = Box(lo, hi, " ".join(flags), tilt if triclinic else None)
        elif item in ("TIME", "UNITS"):
            reader.next("the %s value" % item.lower())
        elif item.startswith("ATOMS") or item.startswith("ENTRIES"):
            header_kind = "atoms" if item.startswith("ATOMS") else "local"
            names = item.split()[1:]
            if count is None:
                raise reader.error("%s header before the NUMBER OF ... line" % item.split()[0])
            if header_kind != kind:
                raise reader.error("ITEM: %s does not match the NUMBER OF ... line" % item.split()[0])
            if not names:
                raise reader.error("ITEM: %s has no column names" % item.split()[0])
            if len(set(names)) != len(names):
                raise reader.error("duplicate column names in %r" % line)
            if box is None:
                box = Box(np.full(3, np.nan), np.full(3, np.nan), "")
            first_row = reader.lineno + 1
            lines = [reader.next("%d data rows (got %d)" % (count, k)) for k in range(count)]
            if not want(timestep):
                return None
            arr = _parse_rows(reader, lines, first_row, len(names))
            columns = {name: arr[:, k].copy() for k, name in enumerate(names)}
            return Snapshot(timestep, box, columns, kind, reader.path)
        else:
            raise reader.error("unknown item %r" % line[:80])


def iter_snapshots(patterns, kind=None, from_step=None, to_step=None, want=None,
                   progress=None, label=None):
    """Yield the snapshots of one or several dump files, in file order.

    ``kind`` ('atoms' or 'local') checks that every snapshot is of that kind.
    ``from_step``/``to_step`` (inclusive) or a predicate ``want(step)`` select
    snapshots; the rows of the others are skipped without parsing.
    ``progress``: True/False/None (auto) shows a progress bar on stderr.
    """
    paths = expand_paths(patterns)

    def selected(step):
        if from_step is not None and step < from_step:
            return False
        if to_step is not None and step > to_step:
            return False
        return want(step) if want is not None else True

    sizes = [os.path.getsize(p) for p in paths]
    bar = ProgressBar(sum(sizes), label=label or ("reading %s" % os.path.basename(paths[0])),
                      enabled=progress)
    done = 0
    try:
        for path, size in zip(paths, sizes):
            text, raw = _open_text(path)
            with text:
                reader = _LineReader(path, text)
                try:
                    while True:
                        first = reader.peek_eof()
                        if first is None:
                            break
                        snap = _read_snapshot(reader, first, selected)
                        bar.update(done + raw.tell(), "step %s" % (snap.timestep if snap else ""))
                        if snap is None:
                            continue
                        if kind is not None and snap.kind != kind:
                            raise DumpFormatError(path, reader.lineno,
                                                  "this is a dump %s snapshot, expected a dump %s"
                                                  % (snap.kind, kind))
                        yield snap
                except (EOFError, gzip.BadGzipFile, zlib.error, OSError) as exc:
                    raise DumpFormatError(path, reader.lineno + 1,
                                          "cannot read (corrupt or truncated gzip?): %s" % exc) from None
            done += size
    finally:
        bar.close()


def list_timesteps(patterns, progress=None):
    """Timesteps of all snapshots, in file order, without parsing the rows."""
    steps = []

    def record(step):
        steps.append(step)
        return False

    for _ in iter_snapshots(patterns, want=record, progress=progress, label="scanning"):
        pass
    return steps


def as_ids(values):
    """Convert an ID column (floats in the dump) to int64."""
    return np.rint(values).astype(np.int64)


def _find_liquid_column(names, requested):
    if requested is not None:
        return requested if requested in names else None
    for candidate in ("c_liquid", "c_liquid[1]", "f_liquid", "liquid"):
        if candidate in names:
            return candidate
    for n in names:
        if n.startswith("c_liquid"):
            return n
    return None


def atoms_columns(snap, liquid_column=None, required=("x", "y", "z")):
    """Canonical atom columns of a snapshot.

    Positions come from x/y/z, else unwrapped xu/yu/zu, else scaled xs/ys/zs
    (converted with the box). The liquid column (default: ``c_liquid`` or
    ``c_liquid[1]``) is returned as ``liquid``. Missing required columns
    raise DumpFormatError naming the file.
    """
    cols = snap.columns
    out = {}
    for d, axis in enumerate("xyz"):
        if axis in cols:
            out[axis] = cols[axis]
        elif axis + "u" in cols:
            out[axis] = cols[axis + "u"]
        elif axis + "s" in cols:
            out[axis] = snap.box.lo[d] + cols[axis + "s"] * (snap.box.hi[d] - snap.box.lo[d])
    for name in ("id", "type", "vx", "vy", "vz", "radius"):
        if name in cols:
            out[name] = cols[name]
    liquid = _find_liquid_column(list(cols), liquid_column)
    if liquid is not None:
        out["liquid"] = cols[liquid]
    missing = [r for r in required if r not in out]
    if missing:
        names = ["c_liquid" if m == "liquid" else m for m in missing]
        if liquid_column and "liquid" in missing:
            names[missing.index("liquid")] = liquid_column
        raise DumpFormatError(snap.path, 0, "snapshot at step %d lacks column(s) %s (header has: %s)"
                              % (snap.timestep, ", ".join(names), " ".join(cols)))
    if "id" in out:
        out["id"] = as_ids(out["id"])
    return out


def parse_bridge_columns(text):
    """Parse a ``--bridge-columns`` mapping into {canonical name: column spec}.

    The text is a comma list; item k is either a canonical name (meaning
    column k+1) or ``name=SPEC`` where SPEC is a 1-based column number or a
    header label (e.g. ``volume=c_br[6]``). Canonical names: %s.
    Returns None for None (use the default order).
    """
    if text is None:
        return None
    mapping = {}
    for k, item in enumerate(text.split(",")):
        item = item.strip()
        if not item:
            continue
        if "=" in item:
            name, spec = (s.strip() for s in item.split("=", 1))
            spec = int(spec) if spec.isdigit() else spec
        else:
            name, spec = item, k + 1
        if name in ("-", "_", "skip"):
            continue
        if name not in BRIDGE_COLUMNS:
            raise PostError("--bridge-columns: unknown name %r (use %s)" % (name, ", ".join(BRIDGE_COLUMNS)))
        mapping[name] = spec
    return mapping


parse_bridge_columns.__doc__ = parse_bridge_columns.__doc__ % ", ".join(BRIDGE_COLUMNS)


def bridges_columns(snap, mapping=None, required=("x", "y", "z", "volume")):
    """Canonical bridge columns (see BRIDGE_COLUMNS) of a dump local snapshot.

    Default mapping: column k of the ENTRIES header is BRIDGE_COLUMNS[k]
    (the order of compute liquid/bridge/local), whatever the header labels.
    """
    names = list(snap.columns)
    if mapping is None:
        mapping = {name: k + 1 for k, name in enumerate(BRIDGE_COLUMNS) if k < len(names)}
    out = {}
    for name, spec in mapping.items():
        if isinstance(spec, int):
            if spec < 1 or spec > len(names):
                raise DumpFormatError(snap.path, 0, "bridge column %s=%d: the dump has only %d columns"
                                      % (name, spec, len(names)))
            out[name] = snap.columns[names[spec - 1]]
        else:
            if spec not in snap.columns:
                raise DumpFormatError(snap.path, 0, "bridge column %s=%s: no such header label (have: %s)"
                                      % (name, spec, " ".join(names)))
            out[name] = snap.columns[spec]
    missing = [r for r in required if r not in out]
    if missing:
        raise DumpFormatError(snap.path, 0, "bridge snapshot at step %d: no column for %s "
                              "(the dump has %d columns: %s)"
                              % (snap.timestep, ", ".join(missing), len(names), " ".join(names)))
    for name in ("id_i", "id_j"):
        if name in out:
            out[name] = as_ids(out[name])
    return out


def read_atoms(patterns, liquid_column=None, required=("x", "y", "z"), **kwargs):
    """Yield (timestep, box, canonical atom columns) from atoms dumps."""
    for snap in iter_snapshots(patterns, kind="atoms", **kwargs):
        yield Snapshot(snap.timestep, snap.box, atoms_columns(snap, liquid_column, required),
                       snap.kind, snap.path)


def read_bridges(patterns, mapping=None, required=("x", "y", "z", "volume"), **kwargs):
    """Yield (timestep, box, canonical bridge columns) from dump local files."""
    for snap in iter_snapshots(patterns, kind="local", **kwargs):
        yield Snapshot(snap.timestep, snap.box, bridges_columns(snap, mapping, required),
                       snap.kind, snap.path)


def main(argv=None):
    """Command line: summarise the snapshots of dump files."""
    parser = argparse.ArgumentParser(
        formatter_class=HelpFormatter,
        prog="dumpio.py",
        description="Check and summarise LIGGGHTS text dumps (plain or gzip, "
                    "one or many snapshots per file): one line per snapshot.")
    parser.add_argument("files", nargs="+", help="dump files or quoted globs ('atoms.*.dump')")
    parser.add_argument("--from-step", type=int, help="first timestep to show")
    parser.add_argument("--to-step", type=int, help="last timestep to show")
    add_progress_options(parser)
    args = parser.parse_args(argv)
    n = 0
    for snap in iter_snapshots(args.files, from_step=args.from_step, to_step=args.to_step,
                               progress=args.progress):
        rows = len(next(iter(snap.columns.values()))) if snap.columns else 0
        print("%s step %d: %s, %d rows, box %s..%s, columns %s"
              % (snap.path, snap.timestep, snap.kind, rows,
                 np.array2string(snap.box.lo, precision=4), np.array2string(snap.box.hi, precision=4),
                 " ".join(snap.columns)))
        n += 1
    print("%d snapshot(s)" % n)


if __name__ == "__main__":
    sys.exit(run_main(main, prog="dumpio.py"))
