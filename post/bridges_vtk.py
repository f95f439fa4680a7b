#!/usr/bin/env python3
"""The liquid-bridge network as VTK polydata, for ParaView (the paper's Fig. 2b in 3D).

Reads the atoms dump (``dump custom ... id ... x y z ... radius``) and the
bridges dump (``dump local`` of ``compute liquid/bridge/local``) of the same
run and writes, for every timestep found in both, one polydata file with a
line per bridge from the centre of grain i to the centre of grain j:

- cell data (one value per bridge): ``volume`` [m^3], ``gap`` [m, negative:
  overlap], ``pressure`` [Pa, Laplace pressure, negative: suction],
  ``force`` [N, capillary force], ``id_i``, ``id_j``;
- point data (both ends of every line): ``id``, ``radius`` [m] and, if the
  atoms dump has it, ``liquid`` [m^3] (compute liquid/atom).

Across a periodic boundary the line goes to the periodic image of grain j
nearest to grain i, so that no line spans the box. A bridge whose grain is
missing from the atoms dump (e.g. an atoms dump of a group) is left out and
counted in the summary.

Output: ``bridges_<step>.vtp`` (VTK XML PolyData, default) or
``bridges_<step>.vtk`` (legacy VTK, ``--format vtk``), ASCII, plus a
``bridges.pvd`` collection that ParaView opens as a time series. No VTK
library is needed. See doc/paraview_bridges.md.

Example::

    post/bridges_vtk.py --atoms 'out/demo/atoms.*.dump' --bridges 'out/demo/bridges.*.dump' \\
        --out out/demo/vtk_bridges --dt 1e-5
"""

import argparse
import os
import sys

import numpy as np

from dumpio import atoms_columns, iter_snapshots, parse_bridge_columns, read_bridges
from postutil import PostError, add_progress_options, run_main

#: Cell arrays written per bridge: (name in the file, canonical bridge column, unit).
CELL_ARRAYS = (("volume", "volume", "m^3"), ("gap", "gap", "m"), ("pressure", "pressure", "Pa"),
               ("force", "force", "N"))


def minimum_image(delta, box):
    """Shift the vectors ``delta`` (n x 3) by box lengths along periodic axes
    so that each component lies within half a box length."""
    delta = np.array(delta, dtype=float, copy=True)
    lengths = box.lengths
    for d in range(3):
        if box.periodic(d) and lengths[d] > 0.0:
            delta[:, d] -= lengths[d] * np.round(delta[:, d] / lengths[d])
    return delta


def bridge_network(atoms, bridges, box):
    """Lines of the bridge network of one snapshot.

    ``atoms``: canonical atom columns (id, x, y, z, radius, optionally liquid);
    ``bridges``: canonical bridge columns (id_i, id_j, volume, gap, pressure,
    force). Returns (points (2n x 3), point_data, cell_data, n_missing): line
    k joins points 2k (grain i) and 2k+1 (grain j's nearest image).
    """
    if "id" not in atoms:
        raise PostError("the atoms dump has no id column (needed to find the bridges' grains)")
    for name in ("id_i", "id_j"):
        if name not in bridges:
            raise PostError("the bridges dump has no %s column" % name)
    ids = atoms["id"]
    order = np.argsort(ids, kind="stable")
    sorted_ids = ids[order]

    def lookup(tags):
        pos = np.searchsorted(sorted_ids, tags)
        pos = np.clip(pos, 0, max(len(sorted_ids) - 1, 0))
        found = (len(sorted_ids) > 0) & (sorted_ids[pos] == tags) if len(tags) else np.zeros(0, bool)
        return order[pos] if len(sorted_ids) else pos, found

    i, found_i = lookup(bridges["id_i"])
    j, found_j = lookup(bridges["id_j"])
    keep = found_i & found_j
    n_missing = int(np.count_nonzero(~keep))
    i, j = i[keep], j[keep]
    xyz = np.column_stack([atoms["x"], atoms["y"], atoms["z"]]) if len(ids) else np.zeros((0, 3))
    start = xyz[i]
    end = start + minimum_image(xyz[j] - xyz[i], box)
    n = len(i)
    points = np.empty((2 * n, 3))
    points[0::2] = start
    points[1::2] = end

    def both_ends(values):
        out = np.empty(2 * n, dtype=values.dtype)
        out[0::2] = values[i]
        out[1::2] = values[j]
        return out

    point_data = {"id": both_ends(ids)}
    for name in ("radius", "liquid"):
        if name in atoms:
            point_data[name] = both_ends(np.asarray(atoms[name], dtype=float))
    cell_data = {"id_i": bridges["id_i"][keep], "id_j": bridges["id_j"][keep]}
    for name, column, _unit in CELL_ARRAYS:
        if column in bridges:
            cell_data[name] = np.asarray(bridges[column], dtype=float)[keep]
    return points, point_data, cell_data, n_missing


def _vtk_type(values):
    return "Int64" if np.issubdtype(values.dtype, np.integer) else "Float64"


def _ascii(values):
    if np.issubdtype(values.dtype, np.integer):
        return " ".join(str(int(v)) for v in np.ravel(values))
    return " ".join(repr(float(v)) for v in np.ravel(values))


def write_vtp(path, points, point_data, cell_data):
    """VTK XML PolyData (ASCII), a line per pair of consecutive points."""
    n = len(points) // 2
    out = ['<?xml version="1.0"?>',
           '<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">',
           '  <PolyData>',
           '    <Piece NumberOfPoints="%d" NumberOfVerts="0" NumberOfLines="%d" '
           'NumberOfStrips="0" NumberOfPolys="0">' % (2 * n, n),
           '      <Points>',
           '        <DataArray type="Float64" NumberOfComponents="3" format="ascii">%s</DataArray>'
           % _ascii(points),
           '      </Points>',
           '      <PointData Scalars="radius">' if "radius" in point_data else '      <PointData>']
    for name, values in point_data.items():
        out.append('        <DataArray type="%s" Name="%s" format="ascii">%s</DataArray>'
                   % (_vtk_type(values), name, _ascii(values)))
    out += ['      </PointData>', '      <CellData Scalars="volume">']
    for name, values in cell_data.items():
        out.append('        <DataArray type="%s" Name="%s" format="ascii">%s</DataArray>'
                   % (_vtk_type(values), name, _ascii(values)))
    out += ['      </CellData>',
            '      <Lines>',
            '        <DataArray type="Int64" Name="connectivity" format="ascii">%s</DataArray>'
            % _ascii(np.arange(2 * n)),
            '        <DataArray type="Int64" Name="offsets" format="ascii">%s</DataArray>'
            % _ascii(2 * np.arange(1, n + 1)),
            '      </Lines>',
            '    </Piece>',
            '  </PolyData>',
            '</VTKFile>']
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def write_legacy_vtk(path, points, point_data, cell_data, title="liquid bridges"):
    """Legacy VTK POLYDATA (ASCII), as LIGGGHTS' dump custom/vtk writes atoms."""
    n = len(points) // 2

    def array(name, values):
        if np.issubdtype(values.dtype, np.integer):
            return ["SCALARS %s int 1" % name, "LOOKUP_TABLE default", _ascii(values)]
        return ["SCALARS %s double 1" % name, "LOOKUP_TABLE default", _ascii(values)]

    out = ["# vtk DataFile Version 3.0", title, "ASCII", "DATASET POLYDATA",
           "POINTS %d double" % (2 * n)]
    out += [_ascii(p) for p in points]
    out.append("LINES %d %d" % (n, 3 * n))
    out += ["2 %d %d" % (2 * k, 2 * k + 1) for k in range(n)]
    out.append("CELL_DATA %d" % n)
    for name, values in cell_data.items():
        out += array(name, values)
    out.append("POINT_DATA %d" % (2 * n))
    for name, values in point_data.items():
        out += array(name, values)
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def write_pvd(path, entries):
    """ParaView collection: ``entries`` = [(time, file name relative to path)]."""
    out = ['<?xml version="1.0"?>',
           '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
           '  <Collection>']
    out += ['    <DataSet timestep="%r" group="" part="0" file="%s"/>' % (float(t), name)
            for t, name in entries]
    out += ['  </Collection>', '</VTKFile>']
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def build_parser():
    parser = argparse.ArgumentParser(
        prog="bridges_vtk.py",
        description="Write the liquid-bridge network (dump local of compute liquid/bridge/local) "
                    "as VTK polydata for ParaView: a line per bridge between the two grain "
                    "centres, with volume [m^3], gap [m], pressure [Pa] and force [N] as cell "
                    "data, one file per timestep found in both dumps, and a .pvd time series.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--atoms", required=True,
                        help="atoms dump(s) with id, x, y, z (and radius, c_liq...): a file or a "
                             "quoted glob such as 'atoms.*.dump'")
    parser.add_argument("--bridges", required=True,
                        help="bridge dump(s) of compute liquid/bridge/local (dump local), file or "
                             "quoted glob")
    parser.add_argument("--out", required=True,
                        help="output folder (created if missing)")
    parser.add_argument("--format", choices=("vtp", "vtk"), default="vtp",
                        help="vtp: VTK XML PolyData; vtk: legacy VTK (as dump custom/vtk)")
    parser.add_argument("--prefix", default="bridges", help="file name prefix: PREFIX_<step>.vtp")
    parser.add_argument("--dt", type=float, default=None,
                        help="timestep [s]: the .pvd times become step x dt in s "
                             "(default: the step number)")
    parser.add_argument("--from-step", type=int, default=None, help="first timestep to convert")
    parser.add_argument("--to-step", type=int, default=None, help="last timestep to convert")
    parser.add_argument("--bridge-columns", default=None,
                        help="column mapping of the bridges dump if it is not the compute's "
                             "order (see post/dumpio.py), e.g. 'id_i,id_j,x,y,z,volume,gap,"
                             "pressure,force'")
    parser.add_argument("--liquid-column", default=None,
                        help="per-atom liquid column of the atoms dump (default: c_liquid, "
                             "c_liquid[1], c_liq or the first c_liquid* column; none found: no "
                             "liquid array)")
    add_progress_options(parser)
    return parser


def convert(atoms_patterns, bridges_patterns, out_dir, fmt="vtp", prefix="bridges", dt=None,
            from_step=None, to_step=None, mapping=None, liquid_column=None, progress=None,
            log=sys.stdout):
    """Write one polydata file per common timestep and the .pvd; returns the
    list of (step, file path, number of bridges written, number left out)."""
    os.makedirs(out_dir, exist_ok=True)
    required = ("id_i", "id_j", "volume")
    bridges = {s.timestep: s for s in read_bridges(bridges_patterns, mapping, required=required,
                                                   from_step=from_step, to_step=to_step,
                                                   progress=progress, label="reading bridges")}
    written, entries = [], []
    for snap in iter_snapshots(atoms_patterns, kind="atoms", want=lambda step: step in bridges,
                               progress=progress, label="reading atoms"):
        column = liquid_column
        if column is None and "c_liq" in snap.columns:  # the example deck's name
            column = "c_liq"
        atoms = atoms_columns(snap, column, required=("id", "x", "y", "z"))
        b = bridges[snap.timestep]
        points, point_data, cell_data, n_missing = bridge_network(atoms, b.columns, snap.box)
        name = "%s_%d.%s" % (prefix, snap.timestep, fmt)
        path = os.path.join(out_dir, name)
        (write_vtp if fmt == "vtp" else write_legacy_vtk)(path, points, point_data, cell_data)
        written.append((snap.timestep, path, len(points) // 2, n_missing))
        entries.append((snap.timestep * dt if dt else snap.timestep, name))
    if not written:
        raise PostError("no timestep is in both the atoms and the bridges dumps (bridges: %s)"
                        % (", ".join(str(s) for s in sorted(bridges)[:8]) or "none"))
    pvd = os.path.join(out_dir, "%s.pvd" % prefix)
    if fmt == "vtp":
        write_pvd(pvd, entries)
    nb = sum(w[2] for w in written)
    nm = sum(w[3] for w in written)
    log.write("wrote %d snapshot(s), %d bridge lines in all (%d left out: grain not in the atoms "
              "dump) to %s%s\n" % (len(written), nb, nm, out_dir,
                                   "; open %s in ParaView" % pvd if fmt == "vtp" else ""))
    return written


def main(argv=None):
    args = build_parser().parse_args(argv)
    mapping = parse_bridge_columns(args.bridge_columns)
    convert(args.atoms, args.bridges, args.out, args.format, args.prefix, args.dt,
            args.from_step, args.to_step, mapping, args.liquid_column, args.progress)


if __name__ == "__main__":
    sys.exit(run_main(main))
