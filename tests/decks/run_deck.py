#!/usr/bin/env python3
"""Run a split-bottom deck scaled down and check that it ran.

Used by tests/decks/CMakeLists.txt (CTest), runnable by hand:

    /usr/bin/python3 tests/decks/run_deck.py --exe build/liggghts-liquid \\
        --deck input_scripts/split_bottom_linear.in --outdir /tmp/deck_linear \\
        --np 2 --var ly_mm 9 --var height_mm 8 --var disp 0.0015 --var speed 0.1

The deck runs in --outdir (its -var outdir), with the repository's tools/
folder passed as -var tools, so nothing is written into the source tree.
Checks, on the deck's log and outputs:

* the run ended without error, with thermo lines of the shear run (the
  block whose header has f_liquid[1] .. f_liquid[8]);
* the fix's own file (run.json's liquid_file, fix liquid/bridge ``file``) has
  the documented header and rows from run.json's first_shear_step on, no
  liquid.log is written; the file's bridge count is the thermo's at the same
  steps, and (step - first_shear_step) x shear_per_step is the deck's
  v_shear_disp (v_turns_done);
* total liquid conserved: |balance| (f_liquid[7]) < 1e-12 on every row of
  the file and line of the thermo, and total_liquid constant to 1e-11;
* bridges exist (f_liquid[4] > 0) and the bridge dumps have rows;
* the atom dumps and bridge dumps parse (post/dumpio.py), the atoms dump
  has the column c_liquid, and the liquid of the first atoms dump adds up
  to the total liquid f_liquid[1];
* the VTK dumps, the packing restart (not for -var from continue) and the
  final restart exist;
* run.json parses and holds the run's own settings: geometry, slit, dt, shear
  per step (dt x speed, or dt / period), fix ID and dump names, the first shear
  step (that of the first dump).

Exit status 0 on success, 1 with a message on failure.
"""

import argparse
import glob
import json
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "post"))

import dumpio  # noqa: E402  (the repository's dump reader)
import runinfo  # noqa: E402  (the reader of the fix's file)

#: The columns of fix liquid/bridge's file after step and time (doc/fix_liquid_bridge.md, Output).
FIX_FILE_COLUMNS = ("total_liquid", "bridge_liquid", "film_liquid", "bridges", "ruptures", "formations",
                    "balance", "suction_pressure", "added", "removed", "lost_bridges")


class CheckError(Exception):
    pass


def check(cond, message):
    if not cond:
        raise CheckError(message)


def mpi_command(mpiexec, np_):
    cmd = [mpiexec, "-np", str(np_)]
    try:
        version = subprocess.run([mpiexec, "--version"], capture_output=True, text=True,
                                 timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        version = ""
    if "Open MPI" in version or "OpenRTE" in version:
        cmd.append("--oversubscribe")  # CI machines may have fewer cores than ranks
    return cmd


def thermo_name(keyword):
    """How LIGGGHTS 3.8 heads a thermo column c_/f_/v_ID[i]: at most 8
    characters of ID[i] (f_liquid[7] -> liquid[7)."""
    if keyword[:2] in ("c_", "f_", "v_"):
        return keyword[2:10]
    return keyword


def thermo_blocks(log_path):
    """Thermo blocks of a LIGGGHTS log: list of (header, rows), rows as floats."""
    blocks = []
    header = None
    with open(log_path, errors="replace") as f:
        for line in f:
            words = line.split()
            if words and words[0] == "Step":
                header = words
                blocks.append((header, []))
                continue
            if header is None:
                continue
            if line.startswith("Loop time"):
                header = None
                continue
            if len(words) != len(header):
                continue  # warnings and other text between thermo lines
            try:
                blocks[-1][1].append([float(w) for w in words])
            except ValueError:
                continue
    return blocks


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--exe", required=True, help="liggghts-liquid")
    p.add_argument("--deck", required=True, help="input script")
    p.add_argument("--outdir", required=True, help="run folder (emptied first)")
    p.add_argument("--mpiexec", default="mpirun")
    p.add_argument("--np", type=int, default=2, help="MPI ranks (2)")
    p.add_argument("--python", default=sys.executable, help="python3 for the STL generator")
    p.add_argument("--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                   help="deck variable (repeatable)")
    p.add_argument("--copy", action="append", default=[], metavar="FILE",
                   help="copy FILE into the run folder first (repeatable)")
    p.add_argument("--min-thermo", type=int, default=3, help="thermo lines of the shear run")
    p.add_argument("--timeout", type=float, default=900.0)
    args = p.parse_args(argv)

    outdir = os.path.abspath(args.outdir)
    if os.path.isdir(outdir):
        shutil.rmtree(outdir)
    os.makedirs(outdir)
    for path in args.copy:
        shutil.copy(path, outdir)
    variables = dict(args.var)
    log = os.path.join(outdir, "log.liggghts")
    cmd = mpi_command(args.mpiexec, args.np) + [
        os.path.abspath(args.exe), "-in", os.path.abspath(args.deck), "-log", log,
        "-echo", "none",  # no -screen none: LIGGGHTS' mesh reader writes to the screen
        "-var", "outdir", outdir,
        "-var", "tools", os.path.join(REPO, "tools"),
        "-var", "python", args.python]
    for name, value in args.var:
        cmd += ["-var", name, value]
    print(" ".join(cmd), flush=True)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    try:
        proc = subprocess.run(cmd, cwd=outdir, env=env, capture_output=True, text=True,
                              timeout=args.timeout)
    except subprocess.TimeoutExpired:
        print(f"run_deck.py: error: the deck did not finish within {args.timeout} s")
        return 1

    try:
        log_text = open(log, errors="replace").read() if os.path.exists(log) else ""
        errors = [l for l in log_text.splitlines() if l.startswith("ERROR")]
        check(proc.returncode == 0 and not errors,
              "the deck failed (exit %d): %s\n%s" % (proc.returncode, " | ".join(errors),
                                                      (proc.stdout + proc.stderr)[-3000:]))

        # thermo of the shear run: the last block with the liquid figures
        # (LIGGGHTS' header keeps 8 characters: f_liquid[7] -> liquid[7)
        blocks = [(h, r) for h, r in thermo_blocks(log)
                  if thermo_name("f_liquid[7]") in h and thermo_name("f_liquid[8]") in h]
        check(blocks, "no thermo block with f_liquid[1..8] in " + log)
        header, screen_rows = blocks[-1]
        check(len(screen_rows) >= args.min_thermo,
              f"only {len(screen_rows)} thermo lines in the shear run (want >= {args.min_thermo})")
        # run.json: the deck's settings (checked in full below); its first shear step and
        # shear per step give the displacement of a row of the fix's file
        rj = os.path.join(outdir, "run.json")
        check(os.path.exists(rj), "no run.json")
        try:
            rs = json.load(open(rj))
        except ValueError as e:
            raise CheckError("run.json is not valid JSON: %s" % e)
        for key in ("geometry", "slit", "dt", "shear_per_step", "fix_id", "atoms_dump", "bridges_dump",
                    "first_shear_step", "first_snapshot_at_rest", "preshear", "liquid_file"):
            check(key in rs, "run.json lacks " + key)
        check("liquid_log" not in rs, "run.json still names a liquid_log")

        # the same figures with full names and 15 digits: the fix's own file (fix liquid/bridge
        # file ... N), its rows from the first shear step on
        liquid_file = os.path.join(outdir, rs["liquid_file"])
        check(os.path.exists(liquid_file), "no %s (run.json liquid_file)" % rs["liquid_file"])
        check(not os.path.exists(os.path.join(outdir, "liquid.log")), "the deck still writes liquid.log")
        with open(liquid_file) as fh:
            names = fh.readline().split()
        check(names == ["#", "step", "time"] + list(FIX_FILE_COLUMNS),
              "%s header %r" % (rs["liquid_file"], " ".join(names)))
        series = runinfo.read_fix_file(liquid_file)
        s0 = rs["first_shear_step"]
        shear = series["step"] >= s0
        check(int(shear.sum()) >= args.min_thermo - 1,
              "%s has %d rows from the first shear step %d on" % (rs["liquid_file"], shear.sum(), s0))
        f1 = list(series["total_liquid"][shear])
        f4 = list(series["bridges"][shear])
        # conservation on every row of the file (the pre-shear's too) and of the screen thermo
        scol = {name: k for k, name in enumerate(blocks[-1][0])}
        f7 = list(series["balance"])
        f7 += [r[scol[thermo_name("f_liquid[7]")]] for h, rr in blocks for r in rr]
        worst7 = max(abs(v) for v in f7)
        check(worst7 < 1e-12, f"liquid not conserved: max |f_liquid[7]| = {worst7:.3e}")
        drift1 = abs(f1[-1] - f1[0]) / f1[0]
        check(f1[0] > 0 and drift1 < 1e-11,
              f"total liquid f_liquid[1] changed by {drift1:.3e} (relative)")
        check(min(f4) > 0, f"no bridges: f_liquid[4] = {min(f4)}")
        # the file and the thermo agree row by row: same bridge count; the displacement
        # (step - first_shear_step) x shear_per_step is the deck's v_shear_disp / v_turns_done
        by_step = {int(st): k for k, st in enumerate(series["step"])}
        disp_col = next((scol[thermo_name(v)] for v in ("v_shear_disp", "v_turns_done")
                         if thermo_name(v) in scol), None)
        check(disp_col is not None, "no shear displacement (v_shear_disp, v_turns_done) in the thermo")
        matched = 0
        for r in screen_rows:
            k = by_step.get(int(r[0]))
            if k is None:
                continue
            matched += 1
            check(series["bridges"][k] == r[scol[thermo_name("f_liquid[4]")]],
                  "step %d: %s bridges %g, thermo %g" % (r[0], rs["liquid_file"], series["bridges"][k],
                                                         r[scol[thermo_name("f_liquid[4]")]]))
            derived = (r[0] - s0) * rs["shear_per_step"]
            check(abs(derived - r[disp_col]) <= 1e-9 * abs(r[disp_col]) + 1e-15,
                  "step %d: displacement from run.json %.12g, thermo %.12g" % (r[0], derived, r[disp_col]))
        check(matched >= args.min_thermo - 1,
              "only %d thermo steps of the shear in %s" % (matched, rs["liquid_file"]))
        steps = (int(screen_rows[0][0]), int(screen_rows[-1][0]))
        # the thermo line at the start of the shear: bridges there
        f4_start = int(screen_rows[0][scol[thermo_name("f_liquid[4]")]])
        f1_start = screen_rows[0][scol[thermo_name("f_liquid[1]")]]

        # dumps
        atoms = sorted(glob.glob(os.path.join(outdir, "atoms.*.dump")), key=dumpio.natural_key)
        bridges = sorted(glob.glob(os.path.join(outdir, "bridges.*.dump")), key=dumpio.natural_key)
        check(atoms, "no atoms.*.dump")
        check(bridges, "no bridges.*.dump")
        snaps = list(dumpio.iter_snapshots(atoms, kind="atoms"))
        check(len(snaps) == len(atoms), "an atoms dump did not parse")
        for name in dumpio.ATOM_COLUMNS:
            check(name in snaps[0].columns, f"atoms dump lacks the column {name}")
        natoms = len(snaps[0].columns["id"])
        check(natoms > 0, "empty atoms dump")
        first = snaps[0]
        continued = variables.get("from") == "continue"
        if not continued:
            check(first.timestep == steps[0],
                  f"first atoms dump at step {first.timestep}, shear run starts at {steps[0]}")
        else:  # no snapshot at the restart's step: the dumps stay on the run's grid
            every = rs.get("dump_every")
            check(every and all(snap.timestep % every == 0 for snap in snaps),
                  f"continued run (from step {steps[0]}): atoms dumps at steps "
                  f"{[snap.timestep for snap in snaps]}, not all on the dump grid (dump_every {every})")
        total_dump = float(first.columns["c_liquid"].sum())
        rel = abs(total_dump - f1_start) / f1_start
        check(rel < 1e-8, f"sum of c_liquid {total_dump:.9e} != f_liquid[1] {f1_start:.9e} ({rel:.2e})")
        bsnaps = list(dumpio.iter_snapshots(bridges, kind="local"))
        check(len(bsnaps) == len(bridges), "a bridges dump did not parse")
        nbridges = [len(s.columns["c_br[6]"]) for s in bsnaps]
        check(min(nbridges) > 0, "a bridges dump has no rows")
        # the fix's counts at the first snapshot's step (a continued run: a thermo row there, if any)
        at_first = [r for r in screen_rows if int(r[scol["Step"]]) == bsnaps[0].timestep] if continued \
            else [screen_rows[0]]
        if at_first:
            f4_start = int(at_first[0][scol[thermo_name("f_liquid[4]")]])
            check(f4_start == nbridges[0],
                  f"bridges dump rows {nbridges[0]} != f_liquid[4] {f4_start} at step {bsnaps[0].timestep}")
        volumes = bsnaps[-1].columns["c_br[6]"]
        check(all(v > 0 and math.isfinite(v) for v in volumes), "bridge volumes must be > 0")
        # the dumped bridges hold the fix's bridge liquid (f_liquid[2]) at the shear's start:
        # the dump and the fix's bookkeeping agree in sum, to the dump's 6 digits (%g; one
        # missing bridge of thousands is a few 1e-4)
        if at_first:
            f2_start = at_first[0][scol[thermo_name("f_liquid[2]")]]
            dumped = float(bsnaps[0].columns["c_br[6]"].sum())
            check(abs(dumped - f2_start) <= 5e-6 * f2_start,
                  f"sum of dumped bridge volumes {dumped:.9e} != f_liquid[2] {f2_start:.9e} at step "
                  f"{bsnaps[0].timestep}")

        # run.json: the rest of the deck's settings for the post-processing
        if variables.get("from") != "continue":  # a continued run starts at its restart's step
            check(rs["first_shear_step"] == steps[0],
                  f"run.json first_shear_step {rs['first_shear_step']} != first thermo step {steps[0]}")
        else:
            check(rs["first_shear_step"] <= steps[0], "run.json first_shear_step after the continued run's start")
        check(rs["fix_id"] == "liquid", "run.json fix_id")
        dt_log = [float(l.split()[1]) for l in log_text.splitlines() if l.startswith("timestep ")]
        if rs["geometry"] == "linear":
            check(abs(rs["slit"] - 0.5 * rs["lx"]) < 1e-12, "run.json slit is not lx / 2")
            check(abs(rs["shear_per_step"] - rs["dt"] * rs["speed"]) < 1e-12 * rs["dt"] * rs["speed"] + 1e-300,
                  "run.json shear_per_step != dt x speed")
        else:
            check(abs(rs["shear_per_step"] - rs["dt"] / rs["period"]) < 1e-9 * rs["dt"] / rs["period"],
                  "run.json shear_per_step != dt / period")
        at_rest = rs["preshear"] == 0 or rs.get("preshear_mode") == "none"
        check(rs["first_snapshot_at_rest"] == at_rest, "run.json first_snapshot_at_rest")
        if dt_log:
            check(abs(dt_log[-1] - rs["dt"]) < 1e-9 * rs["dt"], "run.json dt != the deck's timestep")

        vtk = glob.glob(os.path.join(outdir, "vtk", "atoms_*.vtk"))
        check(vtk, "no vtk/atoms_*.vtk")
        if variables.get("from") != "continue":
            check(os.path.exists(os.path.join(outdir, "packed.restart")), "no packed.restart")
        check(glob.glob(os.path.join(outdir, "split_bottom_*.restart")), "no final restart file")
    except CheckError as e:
        print(f"run_deck.py: error: {e}")
        return 1
    except dumpio.PostError as e:
        print(f"run_deck.py: error: an output does not parse: {e}")
        return 1

    print(f"ok: {natoms} grains, shear steps {steps[0]}..{steps[1]} ({len(screen_rows)} thermo lines), "
          f"bridges {f4_start} -> {int(f4[-1])}, ruptures {int(series['ruptures'][-1])}, "
          f"formations {int(series['formations'][-1])}, max |f_liquid[7]| {worst7:.2e}, "
          f"{len(atoms)} atoms / {len(bridges)} bridges / {len(vtk)} vtk dumps, run.json ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
