"""Small helpers shared by the post-processing scripts.

Nothing here holds state between calls: a progress bar is an object the
caller creates, CSV helpers take and return plain dicts of numpy arrays.

Conventions used by every script in post/:
  * CSV files are in SI units (m, m/s, m^3, 1/s); command-line lengths carry
    their unit in the option name (``--bin-width-mm``).
  * A data error (malformed dump, missing column) ends the program with
    ``<prog>: error: <message>`` on stderr and exit status 1; a usage error
    (bad option) is argparse's, exit status 2.
"""

import argparse
import csv
import math
import os
import sys
import time

import numpy as np


class PostError(Exception):
    """A data or input error that a script reports as ``error: ...``."""


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """--help shows every option's default: appended as "(default: X)" unless the help
    text already says it or there is none (None, store_true's False)."""

    def _get_help_string(self, action):
        text = action.help or ""
        if "%(default)" in text or "default" in text or action.default in (None, False, argparse.SUPPRESS) \
                or not action.option_strings:
            return text
        return text + " (default: %(default)s)"


class ProgressBar:
    """A text progress bar on a stream (stderr by default).

    ``enabled`` is True, False or None (auto: only when the stream is a
    terminal and the work is at least ``min_total`` units, so that logs of
    batch jobs stay clean).  Call :meth:`update` with the amount done so far
    and :meth:`close` at the end.
    """

    def __init__(self, total, label="reading", enabled=None, stream=None,
                 min_total=4 << 20, width=30, interval=0.2):
        self.total = max(float(total), 1.0)
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        if enabled is None:
            isatty = getattr(self.stream, "isatty", lambda: False)()
            enabled = bool(isatty) and total >= min_total
        self.enabled = enabled
        self.width = width
        self.interval = interval
        self._last = 0.0
        self._shown = False

    def update(self, done, note=""):
        """Redraw the bar for ``done`` units of ``total`` (rate limited)."""
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self._last < self.interval and done < self.total:
            return
        self._last = now
        frac = min(max(done / self.total, 0.0), 1.0)
        full = int(round(frac * self.width))
        bar = "#" * full + "-" * (self.width - full)
        self.stream.write("\r%s [%s] %3d%% %s" % (self.label, bar, int(100 * frac), note))
        self.stream.flush()
        self._shown = True

    def close(self):
        """Finish the bar's line (if one was drawn)."""
        if self.enabled and self._shown:
            self.update(self.total)
            self.stream.write("\n")
            self.stream.flush()
            self._shown = False


def progress_iter(items, label, enabled=None):
    """Iterate over ``items`` with a tqdm progress bar on stderr when tqdm is installed
    (Debian: python3-tqdm) and ``enabled`` is True, or None and stderr is a terminal;
    plain iteration otherwise (no tqdm: silently none)."""
    items = list(items)
    if enabled is False or (enabled is None and not sys.stderr.isatty()):
        return iter(items)
    try:
        from tqdm import tqdm
    except ImportError:
        return iter(items)
    return iter(tqdm(items, desc=label, leave=False, file=sys.stderr))


def add_progress_options(parser):
    """Add ``--progress`` / ``--no-progress`` to an argparse parser."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--progress", dest="progress", action="store_true", default=None,
                       help="always show a progress bar on stderr")
    group.add_argument("--no-progress", dest="progress", action="store_false",
                       help="never show a progress bar (default: only on a terminal for "
                            "dumps larger than 4 MiB)")


def run_main(main, argv=None, prog=None):
    """Run ``main(argv)`` and turn PostError/OSError into ``error:`` + exit 1.

    Returns the exit status (for ``sys.exit(run_main(main))``).
    """
    prog = prog or os.path.basename(sys.argv[0])
    try:
        result = main(argv)
        return 0 if result is None else int(result)
    except PostError as exc:
        sys.stderr.write("%s: error: %s\n" % (prog, exc))
        return 1
    except OSError as exc:
        where = (" " + exc.filename) if getattr(exc, "filename", None) else ""
        sys.stderr.write("%s: error:%s: %s\n" % (prog, where, exc.strerror or exc))
        return 1
    except KeyboardInterrupt:
        sys.stderr.write("%s: interrupted\n" % prog)
        return 130


def parse_range(text, scale=1.0, name="range"):
    """Parse ``LO:HI`` (either side may be empty) into floats times ``scale``.

    Empty sides come back as None.
    """
    if text is None:
        return None, None
    parts = text.split(":")
    if len(parts) != 2:
        raise PostError("%s %r: expected LO:HI" % (name, text))
    out = []
    for p in parts:
        p = p.strip()
        if p == "":
            out.append(None)
            continue
        try:
            out.append(float(p) * scale)
        except ValueError:
            raise PostError("%s %r: %r is not a number" % (name, text, p)) from None
    if out[0] is not None and out[1] is not None and out[1] <= out[0]:
        raise PostError("%s %r: HI must be larger than LO" % (name, text))
    return out[0], out[1]


def parse_windows(text):
    """Parse ``a:b,c:d`` into a list of (from_step, to_step) (inclusive).

    Empty sides mean open ends: ``:1000`` or ``5000:``.
    """
    windows = []
    for item in text.split(","):
        item = item.strip()
        if not item:
            continue
        parts = item.split(":")
        if len(parts) != 2:
            raise PostError("window %r: expected FROM:TO" % item)
        bounds = []
        for p in parts:
            p = p.strip()
            if p == "":
                bounds.append(None)
                continue
            try:
                bounds.append(int(float(p)))
            except ValueError:
                raise PostError("window %r: %r is not a step number" % (item, p)) from None
        if bounds[0] is not None and bounds[1] is not None and bounds[1] < bounds[0]:
            raise PostError("window %r: TO is before FROM" % item)
        windows.append((bounds[0], bounds[1]))
    if not windows:
        raise PostError("no window in %r" % text)
    return windows


def _format_value(v):
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    v = float(v)
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return "%.10g" % v


def write_csv(path, columns, names=None):
    """Write a dict of equal-length 1-d arrays as a CSV with a header line.

    ``names`` fixes the column order (default: the dict's order). NaN is
    written as ``nan``.
    """
    names = list(names) if names is not None else list(columns)
    arrays = [np.asarray(columns[n]) for n in names]
    n = len(arrays[0]) if arrays else 0
    for name, a in zip(names, arrays):
        if len(a) != n:
            raise ValueError("column %s has %d rows, expected %d" % (name, len(a), n))
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(names)
        for i in range(n):
            w.writerow([_format_value(a[i]) for a in arrays])


def read_csv(path):
    """Read a numeric CSV with a header line into a dict of float arrays.

    Lines starting with ``#`` are skipped. A non-numeric cell is an error
    naming the file and line.
    """
    with open(path, newline="") as fh:
        rows = [(i + 1, r) for i, r in enumerate(csv.reader(fh))
                if r and not r[0].lstrip().startswith("#")]
    if not rows:
        raise PostError("%s: empty CSV file (no header line)" % path)
    header = [h.strip() for h in rows[0][1]]
    data = []
    for lineno, r in rows[1:]:
        if len(r) != len(header):
            raise PostError("%s:%d: %d fields, the header has %d" % (path, lineno, len(r), len(header)))
        try:
            data.append([float(x) for x in r])
        except ValueError:
            raise PostError("%s:%d: non-numeric field in %r" % (path, lineno, ",".join(r))) from None
    arr = np.array(data, dtype=float).reshape(len(data), len(header))
    return {name: arr[:, k].copy() for k, name in enumerate(header)}


def require_columns(table, names, path):
    """Raise PostError unless every name is a column of ``table``."""
    missing = [n for n in names if n not in table]
    if missing:
        raise PostError("%s: missing column(s) %s (have: %s)"
                        % (path, ", ".join(missing), ", ".join(table)))


def select_window(table, which, path="CSV"):
    """Return the window number selected by ``which`` ('first', 'last' or int)."""
    require_columns(table, ["window"], path)
    windows = np.unique(table["window"].astype(int))
    if which in (None, "last"):
        return int(windows[-1])
    if which == "first":
        return int(windows[0])
    try:
        w = int(which)
    except (TypeError, ValueError):
        raise PostError("window %r: expected first, last or a number" % which) from None
    if w < 0:
        w = int(windows[w])
    if w not in windows:
        raise PostError("%s: no window %d (have %s)" % (path, w, ", ".join(map(str, windows))))
    return w


def rows_of_window(table, window):
    """The rows of ``table`` (dict of arrays) belonging to one window."""
    mask = table["window"].astype(int) == int(window)
    return {k: v[mask] for k, v in table.items()}
