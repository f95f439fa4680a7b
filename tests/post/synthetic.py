#!/usr/bin/env python3
"""Synthetic split-bottom runs for testing the post-processing chain.

``linear`` writes a linear-cell run folder: atoms and bridges dumps (per-file
or one multi-snapshot file, plain or gzip), a LIGGGHTS-style log with the
thermo columns of fix liquid/bridge and the run.json a deck writes. Grains are
placed at random inside every bin (``grains_per_bin`` per bin and snapshot)
and move with the erf velocity v_y = (V/2) erf((x - x_c)/W(z)) at their own
position (``exact_velocity``; else at their bin's centre, so that the binned
velocity field is known exactly), plus a Gaussian noise of ``velocity_noise`` V
on each grain's v_y if asked (the rattling of real grains). The bridge volumes of a snapshot at time t
are Q(x, z, t) at the bridge's position, the solution of the continuum equation
with a known C (the tests' oracle solver) from a uniform Q0 on a grid
``fine_a`` x ``fine_z`` times finer than the bins, with the exact |gamma_dot|
of the erf field at the fine cell centres (``exact_velocity``; else on the bins
with |gamma_dot| of the binned field): the chain bin -> fit C must give back C,
for any bin size that resolves the band.

``circular`` writes a circular-cell sector with omega(r, z) an erf profile
and bridge volumes with a prescribed depletion dip in the band (M2: deep,
M1: shallow), for the Fig. 3 tool.

The generated grains overlap freely; only the quantities the tools read are
meaningful. c_liquid of a grain = half the volume of each of its bridges
(no films), so the grains hold exactly the liquid of the bridges.
"""

import argparse
import gzip
import json
import math
import os
import sys
from dataclasses import asdict, dataclass

import numpy as np
from scipy.spatial import cKDTree
from scipy.special import erf

import bin_liquid
import fv_oracle
from postutil import HelpFormatter, run_main

ATOM_HEADER = "id type x y z vx vy vz radius c_liquid"
BRIDGE_HEADER = " ".join("c_br[%d]" % k for k in range(1, 10))


@dataclass
class LinearSpec:
    """Parameters of a synthetic linear-cell run (SI units)."""
    lx: float = 0.050
    ly: float = 0.004
    lz: float = 0.010
    bin_a: float = 2.5e-3
    bin_z: float = 1.0e-3
    grains_per_bin: int = 6
    bridges_per_bin: int = 3
    x_c: float = 0.025
    width0: float = 3.0e-3      # W at z = 0
    width1: float = 3.0e-3      # W grows by this much up to z = lz
    wall_speed: float = 0.1     # V: halves at -V/2 and +V/2
    dt: float = 2e-4
    total_steps: int = 100000
    n_snapshots: int = 12
    q0: float = 2e-11           # initial bridge volume [m^3]
    c_mm2: float = 0.0675
    z_min: float = 0.625e-3
    volume_noise: float = 0.0   # relative noise on bridge volumes
    # bridges per bin in the second half of the snapshots (0: bridges_per_bin);
    # more bridges share the same liquid, so Q_b falls everywhere while the
    # bridge liquid per volume still follows the continuum equation (as in a
    # sheared packing, where new contacts add bridges)
    bridges_per_bin_late: int = 0
    seed: int = 1
    exact_velocity: bool = True  # grains at the erf velocity of their own position
    velocity_noise: float = 0.0  # Gaussian noise on each grain's v_y, in units of V (rattling)
    fine_a: int = 8              # Q made on a grid this much finer in x (exact_velocity) ...
    fine_z: int = 2              # ... and in z
    label: str = "synthetic"

    def width(self, z):
        return self.width0 + self.width1 * np.asarray(z) / self.lz

    def velocity(self, x, z):
        return 0.5 * self.wall_speed * erf((np.asarray(x) - self.x_c) / self.width(z))

    def rate(self, x, z):
        """Exact |gamma_dot| = sqrt((dv/dx)^2 + (dv/dz)^2) of the erf field."""
        w = self.width(z)
        s = (np.asarray(x) - self.x_c) / w
        gx = self.wall_speed / (w * math.sqrt(math.pi)) * np.exp(-s * s)
        gz = -gx * s * self.width1 / self.lz
        return np.hypot(gx, gz)

    def steps(self):
        return np.rint(np.linspace(0, self.total_steps, self.n_snapshots)).astype(int)


@dataclass
class CircularSpec:
    """Parameters of a synthetic circular-cell sector (SI units)."""
    r_inner: float = 0.100
    r_outer: float = 0.180
    sector: float = 0.0873
    lz: float = 0.015
    bin_a: float = 4e-3
    bin_z: float = 1e-3
    grains_per_bin: int = 2
    bridges_per_bin: int = 3
    r_c: float = 0.150
    width0: float = 3e-3
    width1: float = 5e-3
    omega: float = 2 * math.pi / 600
    q0: float = 2e-11
    depletion: float = 0.5       # relative dip of Q at the band centre
    dip_width: float = 6e-3
    dt: float = 1e-4
    total_steps: int = 20000
    n_snapshots: int = 3
    seed: int = 2
    omega_noise: float = 0.0     # Gaussian noise on each grain's omega, in units of omega (rattling)

    def width(self, z):
        return self.width0 + self.width1 * np.asarray(z) / self.lz

    def steps(self):
        return np.rint(np.linspace(0, self.total_steps, self.n_snapshots)).astype(int)


def _open(path, gz):
    return gzip.open(path, "wt") if gz else open(path, "w")


def _write_snapshot(fh, step, kind, box, boundary, header, rows):
    fh.write("ITEM: TIMESTEP\n%d\n" % step)
    fh.write("ITEM: NUMBER OF %s\n%d\n" % ("ATOMS" if kind == "atoms" else "ENTRIES", len(rows)))
    fh.write("ITEM: BOX BOUNDS %s\n" % boundary)
    for lo, hi in box:
        fh.write("%.16e %.16e\n" % (lo, hi))
    fh.write("ITEM: %s %s\n" % ("ATOMS" if kind == "atoms" else "ENTRIES", header))
    fmt = " ".join(["%d", "%d"] + ["%.10e"] * (rows.shape[1] - 2)) + "\n" if len(rows) else ""
    for row in rows:
        fh.write(fmt % tuple(row))


class DumpWriter:
    """Writes snapshots per file (name.<step>.dump) or into one file."""

    def __init__(self, outdir, name, per_file=True, gz=False):
        self.outdir, self.name, self.per_file, self.gz = outdir, name, per_file, gz
        self.suffix = ".gz" if gz else ""
        self._fh = None

    def write(self, step, kind, box, boundary, header, rows):
        if self.per_file:
            path = os.path.join(self.outdir, "%s.%d.dump%s" % (self.name, step, self.suffix))
            with _open(path, self.gz) as fh:
                _write_snapshot(fh, step, kind, box, boundary, header, rows)
        else:
            if self._fh is None:
                self._fh = _open(os.path.join(self.outdir, "%s.dump%s" % (self.name, self.suffix)), self.gz)
            _write_snapshot(self._fh, step, kind, box, boundary, header, rows)

    def close(self):
        if self._fh is not None:
            self._fh.close()
            self._fh = None

    @property
    def pattern(self):
        if self.per_file:
            return os.path.join(self.outdir, "%s.*.dump%s" % (self.name, self.suffix))
        return os.path.join(self.outdir, "%s.dump%s" % (self.name, self.suffix))


def write_log(path, steps, totals, rel_changes, dt, fix_id="liquid", natoms=0):
    """A LIGGGHTS-like log with a thermo block containing f_<fix_id>[1..8]."""
    names = ["Step", "Atoms", "KinEng"] + ["f_%s[%d]" % (fix_id, k) for k in range(1, 9)]
    with open(path, "w") as fh:
        fh.write("LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2024-01-01 by synthetic.py)\n")
        fh.write("units           si\ntimestep        %g\n" % dt)
        fh.write("fix %s all liquid/bridge model migration liquid_content 0.01 mu 0.0\n" % fix_id)
        fh.write("thermo_style    custom step atoms ke %s\n" % " ".join(names[3:]))
        fh.write("run             %d\nSetting up run ...\nMemory usage per processor = 7.2 Mbytes\n"
                 % steps[-1])
        fh.write(" ".join(names) + " \n")
        total0 = totals[0]
        for s, rel in zip(steps, rel_changes):
            tot = total0 * (1.0 + rel)
            vals = [tot, tot, 0.0, 100.0, 3.0, 2.0, rel, 0.0]
            fh.write("%8d %8d %20.15e " % (s, natoms, 1e-6) + " ".join("%20.15e" % v for v in vals) + " \n")
        fh.write("Loop time of 12.345 on 2 procs for %d steps with %d atoms\n\n" % (steps[-1], natoms))
        fh.write("Pair  time (%) = 1.0 (10.0)\n")


def _random_in_bins(rng, grid, per_bin, third_lo, third_hi):
    """Random points, ``per_bin`` in each bin: (a, z, t, flat bin index).

    Circular grids: ``per_bin`` times the number of bins points drawn uniformly
    in volume over the whole grid (uniform density, Poisson counts per bin).
    """
    na, nz = grid.shape
    if grid.geometry == "circular":
        n = per_bin * na * nz
        lo2, hi2 = grid.a_edges[0] ** 2, grid.a_edges[-1] ** 2
        a = np.sqrt(lo2 + rng.random(n) * (hi2 - lo2))
        z = grid.z_edges[0] + rng.random(n) * (grid.z_edges[-1] - grid.z_edges[0])
        flat, _ = grid.locate(a, z)
    else:
        flat = np.repeat(np.arange(na * nz), per_bin)
        ia, iz = np.divmod(flat, nz)
        a = grid.a_edges[ia] + rng.random(len(flat)) * np.diff(grid.a_edges)[ia]
        z = grid.z_edges[iz] + rng.random(len(flat)) * np.diff(grid.z_edges)[iz]
    t = third_lo + rng.random(len(flat)) * (third_hi - third_lo)
    return a, z, t, flat


def _bridge_rows(rng, pos_cp, volumes, grain_pos, grain_ids, grain_radius):
    tree = cKDTree(grain_pos)
    _, nn = tree.query(pos_cp, k=2)
    n = len(volumes)
    gap = rng.random(n) * 1e-4
    R = grain_radius[nn[:, 0]]
    pressure = -0.05 / (0.5 * R)
    force = 2 * math.pi * R * 0.05 * np.exp(-gap / 5e-5)
    rows = np.column_stack([grain_ids[nn[:, 0]], grain_ids[nn[:, 1]], pos_cp, volumes, gap, pressure, force])
    return rows, nn


def _grain_liquid(nn, volumes, n_grains):
    liquid = np.zeros(n_grains)
    np.add.at(liquid, nn[:, 0], 0.5 * volumes)
    np.add.at(liquid, nn[:, 1], 0.5 * volumes)
    return liquid


def linear_fields(spec):
    """Grid, bin-centre velocity, |gamma_dot| and the continuum FVProblem of a spec."""
    grid = bin_liquid.Grid("linear", bin_liquid.uniform_edges(0.0, spec.lx, spec.bin_a),
                           bin_liquid.uniform_edges(0.0, spec.lz, spec.bin_z), spec.ly)
    ac, zc = np.meshgrid(grid.a_centres, grid.z_centres, indexing="ij")
    v = 0.5 * spec.wall_speed * erf((ac - spec.x_c) / spec.width(zc))
    g, _, _ = bin_liquid.strain_rate(grid, v)
    active = zc > spec.z_min
    problem = fv_oracle.FVProblem("linear", grid.a_centres, grid.z_centres, np.full(v.shape, spec.q0),
                                  [(1.0, g)], active)
    return grid, v, g, problem


def fine_problem(spec):
    """The fine grid's FVProblem with the exact rate (exact_velocity), its bin_liquid Grid."""
    fg = bin_liquid.Grid("linear", bin_liquid.uniform_edges(0.0, spec.lx, spec.bin_a / spec.fine_a),
                         bin_liquid.uniform_edges(0.0, spec.lz, spec.bin_z / spec.fine_z), spec.ly)
    ac, zc = np.meshgrid(fg.a_centres, fg.z_centres, indexing="ij")
    g = spec.rate(ac, zc)
    # the domain: the bins above z_min (as the pipeline's solve), in whole bins
    zbin = np.floor(zc / spec.bin_z) * spec.bin_z + 0.5 * spec.bin_z
    active = zbin > spec.z_min
    return fg, fv_oracle.FVProblem("linear", fg.a_centres, fg.z_centres, np.full(g.shape, spec.q0),
                                   [(1.0, g)], active)


def write_run_json(outdir, info):
    with open(os.path.join(outdir, "run.json"), "w") as fh:
        json.dump(info, fh, indent=2)


def make_linear_run(outdir, spec=None, per_file=True, gz=False, fix_id="liquid", log=True, run_json=True):
    """Write a synthetic linear-cell run into ``outdir``; return a dict of facts."""
    spec = spec or LinearSpec()
    os.makedirs(outdir, exist_ok=True)
    rng = np.random.default_rng(spec.seed)
    grid, v, g, problem = linear_fields(spec)
    if spec.exact_velocity:
        fgrid, problem = fine_problem(spec)
    else:
        fgrid = grid
    steps = spec.steps()
    box = [(0.0, spec.lx), (0.0, spec.ly), (0.0, spec.lz)]
    atoms_w = DumpWriter(outdir, "atoms", per_file, gz)
    bridges_w = DumpWriter(outdir, "bridges", per_file, gz)
    totals, q_fields = [], []
    for step in steps:
        t = step * spec.dt
        if t > 0:
            prob = fv_oracle.FVProblem("linear", problem.a, problem.z, problem.q0,
                                       [(t, problem.segments[0][1])], problem.active)
            q = fv_oracle.solve(prob, spec.c_mm2 * fv_oracle.MM2, steps=400)
            q = np.where(problem.active, q, spec.q0)
        else:
            q = np.full(problem.q0.shape, spec.q0)
        q_fields.append(q)
        gx, gz_, gy, gflat = _random_in_bins(rng, grid, spec.grains_per_bin, 0.0, spec.ly)
        n = len(gx)
        radius = 0.735e-3 + rng.random(n) * (0.925e-3 - 0.735e-3)
        ids = rng.permutation(n) + 1
        vy = spec.velocity(gx, gz_) if spec.exact_velocity else v.ravel()[gflat]
        if spec.velocity_noise:
            vy = vy + spec.velocity_noise * spec.wall_speed * rng.standard_normal(len(vy))
        gpos = np.column_stack([gx, gy, gz_])
        per_bin = spec.bridges_per_bin
        if spec.bridges_per_bin_late and 2 * step > spec.total_steps:
            per_bin = spec.bridges_per_bin_late
        bx, bz, by, bflat = _random_in_bins(rng, grid, per_bin, 0.0, spec.ly)
        qflat, _ = fgrid.locate(bx, bz)
        vol = q.ravel()[qflat] * spec.bridges_per_bin / per_bin
        if spec.volume_noise:
            vol = vol * (1 + spec.volume_noise * rng.standard_normal(len(vol)))
        rows_b, nn = _bridge_rows(rng, np.column_stack([bx, by, bz]), vol, gpos, ids, radius)
        liquid = _grain_liquid(nn, vol, n)
        totals.append(liquid.sum())
        rows_a = np.column_stack([ids, np.ones(n), gx, gy, gz_, np.zeros(n), vy, np.zeros(n), radius, liquid])
        atoms_w.write(int(step), "atoms", box, "ff pp ff", ATOM_HEADER, rows_a)
        bridges_w.write(int(step), "local", box, "ff pp ff", BRIDGE_HEADER, rows_b)
    atoms_w.close()
    bridges_w.close()
    rel = [0.0] + [1e-15 * (k % 3 - 1) for k in range(1, len(steps))]
    rel[-1] = 2.5e-15
    if log:
        write_log(os.path.join(outdir, "log.liggghts"), steps, totals, rel, spec.dt, fix_id,
                  spec.grains_per_bin * grid.shape[0] * grid.shape[1])
    if run_json:
        write_run_json(outdir, {"deck": "synthetic.py", "geometry": "linear", "label": spec.label,
                                "lx": spec.lx, "ly": spec.ly, "height": spec.lz, "slit": spec.x_c,
                                "speed": spec.wall_speed, "dt": spec.dt,
                                "shear_per_step": spec.dt * spec.wall_speed, "shear_unit": "m",
                                "first_shear_step": int(steps[0]),
                                "fix_id": fix_id, "atoms_dump": os.path.basename(atoms_w.pattern),
                                "bridges_dump": os.path.basename(bridges_w.pattern),
                                "log": "log.liggghts"})
    return {"spec": asdict(spec), "steps": steps.tolist(), "grid": grid, "velocity": v, "gamma_dot": g,
            "q_fields": q_fields, "totals": totals, "rel_changes": rel,
            "atoms": atoms_w.pattern, "bridges": bridges_w.pattern,
            "log": os.path.join(outdir, "log.liggghts") if log else None}


def circular_profile(spec, r, z, depletion):
    """Bridge volume Q(r, z) with a Gaussian dip of relative depth ``depletion`` at R_c(z)."""
    return spec.q0 * (1.0 - depletion * np.exp(-((r - spec.r_c) / spec.dip_width) ** 2)
                      + 0.0 * np.asarray(z))


def make_circular_run(outdir, spec=None, depletion=None, per_file=True, gz=False, name_suffix="", run_json=False):
    """Write a synthetic circular-sector run into ``outdir``; return a dict of facts. run_json:
    also the run.json a sector deck writes (the drive's period 2 pi / omega, no snapshot at rest)."""
    spec = spec or CircularSpec()
    depletion = spec.depletion if depletion is None else depletion
    os.makedirs(outdir, exist_ok=True)
    rng = np.random.default_rng(spec.seed)
    grid = bin_liquid.Grid("circular", bin_liquid.uniform_edges(spec.r_inner, spec.r_outer, spec.bin_a),
                           bin_liquid.uniform_edges(0.0, spec.lz, spec.bin_z), spec.sector)
    box = [(0.0, spec.r_outer), (0.0, spec.r_outer * math.sin(spec.sector)), (0.0, spec.lz)]
    atoms_w = DumpWriter(outdir, "atoms" + name_suffix, per_file, gz)
    bridges_w = DumpWriter(outdir, "bridges" + name_suffix, per_file, gz)
    totals = []
    for step in spec.steps():
        r, z, phi, flat = _random_in_bins(rng, grid, spec.grains_per_bin, 0.0, spec.sector)
        n = len(r)
        x, y = r * np.cos(phi), r * np.sin(phi)
        om = spec.omega * (0.5 - 0.5 * erf((r - spec.r_c) / spec.width(z)))
        if spec.omega_noise:
            om = om + spec.omega_noise * spec.omega * rng.standard_normal(n)
        vx, vy = -om * y, om * x
        radius = 0.775e-3 + rng.random(n) * 0.15e-3
        ids = np.arange(1, n + 1)
        br, bz, bphi, _ = _random_in_bins(rng, grid, spec.bridges_per_bin, 0.0, spec.sector)
        vol = circular_profile(spec, br, bz, depletion)
        cp = np.column_stack([br * np.cos(bphi), br * np.sin(bphi), bz])
        rows_b, nn = _bridge_rows(rng, cp, vol, np.column_stack([x, y, z]), ids, radius)
        liquid = _grain_liquid(nn, vol, n)
        totals.append(liquid.sum())
        rows_a = np.column_stack([ids, np.ones(n), x, y, z, vx, vy, np.zeros(n), radius, liquid])
        atoms_w.write(int(step), "atoms", box, "ff ff ff", ATOM_HEADER, rows_a)
        bridges_w.write(int(step), "local", box, "ff ff ff", BRIDGE_HEADER, rows_b)
    atoms_w.close()
    bridges_w.close()
    if run_json:
        write_run_json(outdir, {"deck": "synthetic.py", "geometry": "circular", "model": "migration",
                                "r_inner": spec.r_inner, "r_outer": spec.r_outer, "slit": spec.r_c,
                                "height": spec.lz, "sector_angle": spec.sector, "rmin": 0.775e-3,
                                "rmax": 0.925e-3, "period": 2 * math.pi / spec.omega, "dt": spec.dt,
                                "shear_per_step": spec.dt * spec.omega / (2 * math.pi), "shear_unit": "turns",
                                "first_snapshot_at_rest": False, "first_shear_step": int(spec.steps()[0]),
                                "youngs": 1e6, "atoms_dump": os.path.basename(atoms_w.pattern),
                                "bridges_dump": os.path.basename(bridges_w.pattern)})
    return {"spec": asdict(spec), "grid": grid, "depletion": depletion, "totals": totals,
            "atoms": atoms_w.pattern, "bridges": bridges_w.pattern}


def main(argv=None):
    p = argparse.ArgumentParser(
        formatter_class=HelpFormatter,
        prog="synthetic.py",
        description="Write a synthetic split-bottom run (dumps and log) for testing the "
                    "post-processing tools.")
    p.add_argument("geometry", choices=("linear", "circular"))
    p.add_argument("outdir")
    p.add_argument("--gzip", action="store_true", help="gzip the dumps")
    p.add_argument("--single-file", action="store_true", help="all snapshots in one file per dump")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--depletion", type=float, help="circular: relative dip of Q in the band (0.5)")
    p.add_argument("--c-mm2", type=float, default=0.0675, help="linear: C used to make the data")
    args = p.parse_args(argv)
    if args.geometry == "linear":
        info = make_linear_run(args.outdir, LinearSpec(seed=args.seed, c_mm2=args.c_mm2),
                               not args.single_file, args.gzip)
    else:
        info = make_circular_run(args.outdir, CircularSpec(seed=args.seed), args.depletion,
                                 not args.single_file, args.gzip)
    print("wrote %s and %s" % (info["atoms"], info["bridges"]))


if __name__ == "__main__":
    sys.exit(run_main(main, prog="synthetic.py"))
