#!/usr/bin/env python3
"""Python side of the continuum model dQ/dt = C Laplacian(|gamma_dot| Q).

* :func:`find_solver` / :func:`run_solver`: locate and run the C++ program
  ``liquid-continuum`` (built from post/continuum/) and read its JSON report.
* A reference implementation of the same finite-volume scheme in numpy/scipy
  (:class:`FVProblem`, :func:`solve`, :func:`fit_c`), used by the tests to
  cross-check the C++ program, to make synthetic data, and as a fallback
  when the program is not built (``--python``).

Scheme (identical in both): cells of a uniform (a, z) grid, a = x or r;
V_P dQ_P/dt = C sum_f T_f (u_N - u_P), u = g Q, T_f = face area / distance;
faces that do not join two active cells carry no flux (Neumann boundaries).
Time: backward Euler or Crank-Nicolson (first step as two backward-Euler half
steps). sum V Q is conserved to round-off.

Command line: same options as liquid-continuum (see ``--help``); runs the C++
program if found (``--solver``, $LIQUID_CONTINUUM, build folders, PATH), else
the Python implementation.
"""

import argparse
import glob
import json
import math
import os
import shutil
import subprocess
import sys
import warnings
from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np
import scipy.sparse as sp
from scipy.optimize import minimize_scalar
from scipy.sparse.linalg import splu

from postutil import PostError, read_csv, require_columns, run_main, select_window, write_csv

MM2 = 1e-6
PAPER_C_MM2 = 0.0675
REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def find_solver(explicit=None):
    """Path of liquid-continuum: explicit, $LIQUID_CONTINUUM, <repo>/build*/, PATH; or None."""
    candidates = []
    if explicit:
        candidates.append(explicit)
    if os.environ.get("LIQUID_CONTINUUM"):
        candidates.append(os.environ["LIQUID_CONTINUUM"])
    candidates += sorted(glob.glob(os.path.join(REPO_ROOT, "build*", "liquid-continuum")),
                         key=os.path.getmtime, reverse=True)
    which = shutil.which("liquid-continuum")
    if which:
        candidates.append(which)
    for c in candidates:
        if os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    if explicit:
        raise PostError("%s: not an executable liquid-continuum" % explicit)
    return None


def run_solver(binary, args, report_path, quiet=True):
    """Run ``binary args... --report report_path``; return the parsed report.

    A non-zero exit raises PostError carrying the program's error message.
    """
    cmd = [binary] + [str(a) for a in args] + ["--report", report_path]
    if quiet:
        cmd.append("--quiet")
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        msg = proc.stderr.strip() or proc.stdout.strip()
        raise PostError("liquid-continuum failed (exit %d): %s" % (proc.returncode, msg))
    if not quiet and proc.stdout:
        sys.stdout.write(proc.stdout)
    with open(report_path) as fh:
        return json.load(fh)


@dataclass
class FVProblem:
    """Continuum problem on a uniform grid; arrays have shape (na, nz)."""
    geometry: str
    a: np.ndarray
    z: np.ndarray
    q0: np.ndarray
    segments: List[tuple]          # (duration, rate array)
    active: np.ndarray
    target: Optional[np.ndarray] = None
    a_name: str = "x"
    info: dict = field(default_factory=dict)

    @property
    def da(self):
        return float(self.a[1] - self.a[0]) if len(self.a) > 1 else self.info.get("da", 1.0)

    @property
    def dz(self):
        return float(self.z[1] - self.z[0]) if len(self.z) > 1 else self.info.get("dz", 1.0)

    @property
    def duration(self):
        return sum(d for d, _ in self.segments)

    def volumes(self):
        """Cell volumes per unit depth (linear) or per radian (circular)."""
        v = np.full((len(self.a), len(self.z)), self.da * self.dz)
        if self.geometry == "circular":
            v *= self.a[:, None]
        return v

    def integral(self, q):
        """sum V Q over the active cells."""
        return float(np.sum((self.volumes() * np.where(self.active, q, 0.0))[self.active]))


def transport_operator(problem, rate):
    """Sparse A (active cells, row-major order) with V dQ/dt = C A Q."""
    na, nz = len(problem.a), len(problem.z)
    slot = -np.ones((na, nz), dtype=int)
    idx = np.argwhere(problem.active)
    slot[problem.active] = np.arange(len(idx))
    da, dz = problem.da, problem.dz
    g = np.maximum(np.where(problem.active, rate, 0.0), 0.0)
    rows, cols, vals = [], [], []

    def couple(s1, s2, T, g1, g2):
        ok = (s1 >= 0) & (s2 >= 0)
        s1, s2, T, g1, g2 = s1[ok], s2[ok], T[ok], g1[ok], g2[ok]
        rows.extend([s1, s1, s2, s2])
        cols.extend([s2, s1, s1, s2])
        vals.extend([T * g2, -T * g1, T * g1, -T * g2])

    if na > 1:
        if problem.geometry == "circular":
            Ta = (0.5 * (problem.a[:-1] + problem.a[1:]) * dz / da)[:, None] * np.ones((1, nz))
        else:
            Ta = np.full((na - 1, nz), dz / da)
        couple(slot[:-1].ravel(), slot[1:].ravel(), Ta.ravel(), g[:-1].ravel(), g[1:].ravel())
    if nz > 1:
        if problem.geometry == "circular":
            Tz = (problem.a * da / dz)[:, None] * np.ones((1, nz - 1))
        else:
            Tz = np.full((na, nz - 1), da / dz)
        couple(slot[:, :-1].ravel(), slot[:, 1:].ravel(), Tz.ravel(), g[:, :-1].ravel(), g[:, 1:].ravel())
    n = len(idx)
    if not rows:
        return sp.csc_matrix((n, n))
    return sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(n, n))


def solve(problem, C, steps=400, scheme="cn"):
    """Q at the end of the segments (array (na, nz), NaN outside the domain)."""
    vol = problem.volumes()[problem.active]
    q = problem.q0[problem.active].astype(float).copy()
    V = sp.diags(vol).tocsc()
    total = problem.duration
    first = True
    for duration, rate in problem.segments:
        if duration <= 0 or len(q) == 0:
            continue
        n = max(1, int(round(steps * duration / total)))
        dt = duration / n
        A = C * transport_operator(problem, rate)

        def advance(q, dt, theta, count):
            lu = splu((V - theta * dt * A).tocsc())
            rhs = (V + (1 - theta) * dt * A).tocsr()
            for _ in range(count):
                q = lu.solve(rhs @ q)
            return q

        if scheme == "cn" and first:
            q = advance(q, 0.5 * dt, 1.0, 2)
            n -= 1
        first = False
        if n > 0:
            q = advance(q, dt, 1.0 if scheme == "be" else 0.5, n)
    out = np.full(problem.q0.shape, np.nan)
    out[problem.active] = q
    return out


def residual(problem, q):
    """Sum of squares of q - target over active cells with target data; and their count."""
    if problem.target is None:
        return math.nan, 0
    m = problem.active & np.isfinite(problem.target)
    d = q[m] - problem.target[m]
    return float(np.sum(d * d)), int(m.sum())


def fit_c(problem, c_range_mm2=(1e-4, 10.0), steps=400, scheme="cn"):
    """Least-squares C [m^2] against problem.target (log-grid scan + bounded Brent)."""
    return fit_c_multi([problem], c_range_mm2, steps, scheme, xatol=1e-6)


def fit_c_multi(problems, c_range_mm2=(1e-4, 10.0), steps=400, scheme="cn", xatol=1e-4):
    """Least-squares C [m^2] against several targets at once: the sum over ``problems`` (the
    same initial state, each with its own duration and target, e.g. every window of a run).
    A 17-point scan in log C, then a bounded Brent search around the best point."""
    lo, hi = (math.log10(c * MM2) for c in c_range_mm2)

    def f(x):
        return sum(residual(p, solve(p, 10.0 ** x, steps, scheme))[0] for p in problems)

    xs = np.linspace(lo, hi, 17)
    fs = [f(x) for x in xs]
    k = int(np.argmin(fs))
    a, b = xs[max(k - 1, 0)], xs[min(k + 1, len(xs) - 1)]
    r = minimize_scalar(f, bounds=(a, b), method="bounded", options={"xatol": xatol})
    x = r.x if r.fun <= fs[k] else xs[k]
    return 10.0 ** x


def _grid_axis(values, lo=None, hi=None, name="x"):
    c = np.unique(values[np.isfinite(values)])
    if len(c) > 1:
        tol = 1e-9 * max(abs(c[-1] - c[0]), abs(c[-1]))
        keep = np.concatenate([[True], np.diff(c) > tol])
        c = c[keep]
    if len(c) == 0:
        raise PostError("column %s has no finite value" % name)
    if len(c) > 1:
        d = (c[-1] - c[0]) / (len(c) - 1)
        if np.any(np.abs(np.diff(c) - d) > 1e-6 * d):
            raise PostError("the %s bin centres are not uniformly spaced" % name)
        return c, d
    if lo is None:
        raise PostError("a single %s value and no %s_lo/_hi columns" % (name, name))
    return c, float(hi[0] - lo[0])


def problem_from_table(table, path="CSV", geometry="auto", q_column="bridge_volume_mean",
                       rate_column="gamma_dot", initial_window="first", rate_window="mean",
                       target_window="last", duration=None, duration_column=None,
                       z_min=0.625e-3, z_max=math.inf, target_table=None, want_target=True):
    """FVProblem from a bin_liquid.py table, with the semantics of liquid-continuum."""
    if geometry == "auto":
        if "x" in table:
            geometry = "linear"
        elif "r" in table:
            geometry = "circular"
        else:
            raise PostError("%s: neither an x nor an r column" % path)
    a_name = "x" if geometry == "linear" else "r"
    require_columns(table, ["window", a_name, "z", q_column, rate_column], path)
    a, da = _grid_axis(table[a_name], table.get(a_name + "_lo"), table.get(a_name + "_hi"), a_name)
    z, dz = _grid_axis(table["z"], table.get("z_lo"), table.get("z_hi"), "z")
    ids = np.unique(table["window"].astype(int))
    w0 = select_window(table, initial_window, path)
    w1 = select_window(table, target_window, path)

    def fld(tab, w, col):
        out = np.full((len(a), len(z)), np.nan)
        m = tab["window"].astype(int) == w
        ia = np.rint((tab[a_name][m] - a[0]) / da).astype(int)
        iz = np.rint((tab["z"][m] - z[0]) / dz).astype(int)
        out[ia, iz] = tab[col][m]
        return out

    def wval(w, col):
        return float(table[col][table["window"].astype(int) == w][0])

    if duration is None and duration_column:
        duration = wval(w1, duration_column) - wval(w0, duration_column)
    if duration is None or not np.isfinite(duration) or duration < 0:
        raise PostError("no valid duration (give duration or duration_column)")
    span = [int(w) for w in ids if min(w0, w1) <= w <= max(w0, w1)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", category=RuntimeWarning)  # nanmean of all-NaN cells
        if rate_window == "mean":
            segments = [(duration, np.nanmean([fld(table, w, rate_column) for w in span], axis=0))]
        elif rate_window == "piecewise":
            if len(span) < 2:
                segments = [(duration, fld(table, span[0], rate_column))]
            else:
                mids = [wval(w, "step_mean") for w in span]
                total = mids[-1] - mids[0]
                segments = []
                for k in range(len(span) - 1):
                    g = np.nanmean([fld(table, span[k], rate_column), fld(table, span[k + 1], rate_column)],
                                   axis=0)
                    segments.append((duration * (mids[k + 1] - mids[k]) / total, g))
        else:
            segments = [(duration, fld(table, select_window(table, rate_window, path), rate_column))]
    q0 = fld(table, w0, q_column)
    target = None
    if want_target:
        if target_table is not None:
            target = fld(target_table, select_window(target_table, target_window), q_column)
        else:
            target = fld(table, w1, q_column)
    zz = np.broadcast_to(z[None, :], q0.shape)
    active = (zz > z_min) & (zz < z_max) & np.isfinite(q0)
    for _, g in segments:
        active &= np.isfinite(g)
    q0 = np.where(active, q0, 0.0)
    segments = [(d, np.where(active, g, 0.0)) for d, g in segments]
    return FVProblem(geometry, a, z, q0, segments, active, target, a_name,
                     {"da": da, "dz": dz, "initial_window": w0, "target_window": w1})


def write_solution(path, problem, q):
    """CSV with the columns of liquid-continuum's output (active cells)."""
    ia, iz = np.nonzero(problem.active)
    duration = problem.duration
    rate = sum(d * g for d, g in problem.segments) / duration if duration > 0 else problem.segments[0][1]
    tgt = problem.target if problem.target is not None else np.full(q.shape, np.nan)
    write_csv(path, {problem.a_name: problem.a[ia], "z": problem.z[iz], "q0": problem.q0[ia, iz],
                     "rate": rate[ia, iz], "q_end": q[ia, iz], "q_target": tgt[ia, iz]})


def build_parser():
    p = argparse.ArgumentParser(
        prog="continuum.py",
        description="Solve dQ/dt = C Laplacian(|gamma_dot| Q) on a bin_liquid.py grid and "
                    "optionally fit C; runs the C++ liquid-continuum if found, else a Python "
                    "implementation of the same scheme. Options as liquid-continuum.")
    p.add_argument("--input", required=True)
    p.add_argument("--geometry", default="auto", choices=("auto", "linear", "circular"))
    p.add_argument("--q-column", default="bridge_volume_mean")
    p.add_argument("--rate-column", default="gamma_dot")
    p.add_argument("--initial-window", default="first")
    p.add_argument("--rate-window", default="mean")
    p.add_argument("--target-window", default=None)
    p.add_argument("--target")
    p.add_argument("--duration", type=float)
    p.add_argument("--duration-column")
    p.add_argument("--z-min-mm", type=float, default=0.625)
    p.add_argument("--z-max-mm", type=float)
    p.add_argument("--C-mm2", type=float, default=PAPER_C_MM2)
    p.add_argument("--fit", action="store_true")
    p.add_argument("--C-range-mm2", default="1e-4:10")
    p.add_argument("--steps", type=int, default=400)
    p.add_argument("--scheme", choices=("cn", "be"), default="cn")
    p.add_argument("--output", default="continuum.csv")
    p.add_argument("--report")
    p.add_argument("--solver", help="path of liquid-continuum")
    p.add_argument("--python", action="store_true", help="use the Python implementation")
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    if args.duration is None and not args.duration_column:
        raise PostError("give --duration or --duration-column")
    binary = None if args.python else find_solver(args.solver)
    if binary:
        opts = ["--input", args.input, "--geometry", args.geometry, "--q-column", args.q_column,
                "--rate-column", args.rate_column, "--initial-window", args.initial_window,
                "--rate-window", args.rate_window, "--z-min-mm", args.z_min_mm, "--C-mm2", args.C_mm2,
                "--C-range-mm2", args.C_range_mm2, "--steps", args.steps, "--scheme", args.scheme,
                "--output", args.output]
        for flag, val in (("--target-window", args.target_window), ("--target", args.target),
                          ("--duration", args.duration), ("--duration-column", args.duration_column),
                          ("--z-max-mm", args.z_max_mm)):
            if val is not None:
                opts += [flag, val]
        if args.fit:
            opts.append("--fit")
        report = args.report or args.output + ".json"
        run_solver(binary, opts, report, quiet=False)
        return
    table = read_csv(args.input)
    target_table = read_csv(args.target) if args.target else None
    want = args.fit or args.target is not None or args.target_window is not None
    prob = problem_from_table(table, args.input, args.geometry, args.q_column, args.rate_column,
                              args.initial_window, args.rate_window, args.target_window or "last",
                              args.duration, args.duration_column, args.z_min_mm * 1e-3,
                              args.z_max_mm * 1e-3 if args.z_max_mm else math.inf, target_table, want)
    lo, hi = (float(v) for v in args.C_range_mm2.split(":"))
    C = fit_c(prob, (lo, hi), args.steps, args.scheme) if args.fit else args.C_mm2 * MM2
    q = solve(prob, C, args.steps, args.scheme)
    write_solution(args.output, prob, q)
    res, n = residual(prob, q)
    print("(python implementation) C = %.6g mm^2%s, rms residual %s, integral %.12g -> %.12g"
          % (C / MM2, " (fitted)" if args.fit else "", "%.6g" % math.sqrt(res / n) if n else "n/a",
             prob.integral(prob.q0), prob.integral(q)))
    if args.report:
        with open(args.report, "w") as fh:
            json.dump({"C_mm2": C / MM2, "C_m2": C, "fitted": args.fit,
                       "rms_residual": math.sqrt(res / n) if n else None,
                       "integral_initial": prob.integral(prob.q0), "integral_final": prob.integral(q),
                       "output": args.output}, fh, indent=2)


if __name__ == "__main__":
    sys.exit(run_main(main, prog="continuum.py"))
