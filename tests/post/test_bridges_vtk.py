"""post/bridges_vtk.py: the bridge network as VTK polydata.

Hand-written dumps with known grains and bridges; the written files are
parsed back (XML with ElementTree, legacy VTK by hand) and every count and
value is compared with the input: line end points at the grain centres
(nearest periodic image across the periodic x boundary), cell data in
bridge order, point data of both ends, bridges with a grain missing from the
atoms dump left out, only timesteps present in both dumps converted.
"""

import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import bridges_vtk

BOX = "ITEM: BOX BOUNDS pp pp ff\n0 0.01\n0 0.01\n0 0.02\n"

# id type x y z radius c_liq
ATOMS = {
    1: (1, 0.0005, 0.005, 0.001, 0.0005, 1.0e-12),
    2: (1, 0.0015, 0.005, 0.001, 0.0005, 2.0e-12),
    3: (2, 0.0097, 0.005, 0.001, 0.00045, 3.0e-12),  # across x = 0 from grain 1
    4: (2, 0.0015, 0.006, 0.002, 0.00045, 4.0e-12),
}
# id_i id_j x y z volume gap pressure force
BRIDGES = [
    (1, 2, 0.001, 0.005, 0.001, 1.5e-12, -1.0e-6, -120.0, 1.1e-4),
    (3, 1, 0.0, 0.005, 0.001, 2.5e-12, 2.0e-5, -80.0, 0.9e-4),   # periodic
    (2, 4, 0.0015, 0.0055, 0.0015, 0.5e-12, 1.0e-5, -300.0, 0.5e-4),
    (4, 9, 0.0015, 0.0065, 0.0025, 0.7e-12, 1.0e-5, -310.0, 0.4e-4),  # grain 9 not dumped
]


def write_atoms(path, steps):
    with open(path, "w") as f:
        for step in steps:
            f.write("ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n%d\n%s" % (step, len(ATOMS), BOX))
            f.write("ITEM: ATOMS id type x y z radius c_liq\n")
            for tag, (t, x, y, z, r, liq) in ATOMS.items():
                f.write("%d %d %r %r %r %r %r\n" % (tag, t, x, y, z, r, liq))


def write_bridges(path, steps, rows=BRIDGES):
    with open(path, "w") as f:
        for step in steps:
            f.write("ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ENTRIES\n%d\n%s" % (step, len(rows), BOX))
            f.write("ITEM: ENTRIES c_br[1] c_br[2] c_br[3] c_br[4] c_br[5] c_br[6] c_br[7] "
                    "c_br[8] c_br[9]\n")
            for row in rows:
                f.write("%d %d " % row[:2] + " ".join(repr(v) for v in row[2:]) + "\n")


def expected_lines():
    """(start, end, id_i, id_j, volume, gap, pressure, force) of the kept bridges."""
    out = []
    for (i, j, _x, _y, _z, v, s, p, fc) in BRIDGES:
        if i not in ATOMS or j not in ATOMS:
            continue
        a = np.array(ATOMS[i][1:4])
        b = np.array(ATOMS[j][1:4])
        d = b - a
        d[0] -= 0.01 * round(d[0] / 0.01)  # x periodic, box 0.01
        out.append((a, a + d, i, j, v, s, p, fc))
    return out


def parse_vtp(path):
    piece = ET.parse(path).getroot().find("PolyData/Piece")

    def arrays(section):
        node = piece.find(section)
        return {a.get("Name"): np.array((a.text or "").split(), dtype=float) for a in node.findall("DataArray")}

    points = np.array((piece.find("Points/DataArray").text or "").split(), dtype=float).reshape(-1, 3)
    lines = arrays("Lines")
    return (int(piece.get("NumberOfPoints")), int(piece.get("NumberOfLines")), points,
            arrays("PointData"), arrays("CellData"), lines)


def parse_legacy(path):
    words = open(path).read().split("\n")
    k = words.index("DATASET POLYDATA") + 1
    npts = int(words[k].split()[1])
    points = np.array([list(map(float, w.split())) for w in words[k + 1:k + 1 + npts]])
    k += 1 + npts
    nlines = int(words[k].split()[1])
    conn = [list(map(int, w.split())) for w in words[k + 1:k + 1 + nlines]]
    k += 1 + nlines
    data, section = {"CELL_DATA": {}, "POINT_DATA": {}}, None
    while k < len(words):
        w = words[k].split()
        if w and w[0] in data:
            section = w[0]
            k += 1
        elif w and w[0] == "SCALARS":
            data[section][w[1]] = np.array(words[k + 2].split(), dtype=float)
            k += 3
        else:
            k += 1
    return points, conn, data["CELL_DATA"], data["POINT_DATA"]


@pytest.fixture
def dumps(tmp_path):
    atoms = tmp_path / "atoms.dump"
    bridges = tmp_path / "bridges.dump"
    write_atoms(atoms, [0, 1000])
    write_bridges(bridges, [0, 500, 1000])  # 500 has no atoms snapshot
    return str(atoms), str(bridges)


def check_lines(points, cells, point_data, expected):
    assert len(points) == 2 * len(expected)
    for k, (a, b, i, j, v, s, p, fc) in enumerate(expected):
        np.testing.assert_allclose(points[2 * k], a, rtol=0, atol=1e-15)
        np.testing.assert_allclose(points[2 * k + 1], b, rtol=0, atol=1e-15)
        assert cells["id_i"][k] == i and cells["id_j"][k] == j
        assert cells["volume"][k] == pytest.approx(v, rel=1e-15)
        assert cells["gap"][k] == pytest.approx(s, rel=1e-15)
        assert cells["pressure"][k] == pytest.approx(p, rel=1e-15)
        assert cells["force"][k] == pytest.approx(fc, rel=1e-15)
        assert point_data["id"][2 * k] == i and point_data["id"][2 * k + 1] == j
        assert point_data["radius"][2 * k] == ATOMS[i][4]
        assert point_data["radius"][2 * k + 1] == ATOMS[j][4]
        assert point_data["liquid"][2 * k] == ATOMS[i][5]
        assert point_data["liquid"][2 * k + 1] == ATOMS[j][5]
    # no line spans more than a grain distance (periodic image chosen)
    lengths = np.linalg.norm(points[1::2] - points[0::2], axis=1)
    assert np.all(lengths < 0.002)


def test_vtp_round_trip(dumps, tmp_path):
    atoms, bridges = dumps
    out = tmp_path / "vtp"
    written = bridges_vtk.convert(atoms, bridges, str(out), dt=1e-5, progress=False,
                                  log=open(os.devnull, "w"))
    assert [w[0] for w in written] == [0, 1000]
    assert all(w[2] == 3 and w[3] == 1 for w in written)
    expected = expected_lines()
    assert len(expected) == 3
    for step in (0, 1000):
        npts, nlines, points, point_data, cells, lines = parse_vtp(out / ("bridges_%d.vtp" % step))
        assert (npts, nlines) == (6, 3)
        np.testing.assert_array_equal(lines["connectivity"], np.arange(6))
        np.testing.assert_array_equal(lines["offsets"], [2, 4, 6])
        check_lines(points, cells, point_data, expected)
    # the periodic bridge (3, 1): grain 1's image at x = 0.0105, 0.8 mm from grain 3
    _n, _l, points, _pd, _c, _li = parse_vtp(out / "bridges_0.vtp")
    assert points[3][0] == pytest.approx(0.0105)
    pvd = ET.parse(out / "bridges.pvd").getroot()
    sets = pvd.findall("Collection/DataSet")
    assert [s.get("file") for s in sets] == ["bridges_0.vtp", "bridges_1000.vtp"]
    assert [float(s.get("timestep")) for s in sets] == pytest.approx([0.0, 1000 * 1e-5])
    assert not (out / "bridges_500.vtp").exists()


def test_legacy_round_trip(dumps, tmp_path):
    atoms, bridges = dumps
    out = tmp_path / "legacy"
    bridges_vtk.convert(atoms, bridges, str(out), fmt="vtk", from_step=1000, progress=False,
                        log=open(os.devnull, "w"))
    assert sorted(os.listdir(out)) == ["bridges_1000.vtk"]
    points, conn, cells, point_data = parse_legacy(out / "bridges_1000.vtk")
    assert conn == [[2, 0, 1], [2, 2, 3], [2, 4, 5]]
    check_lines(points, cells, point_data, expected_lines())


def test_empty_snapshot_is_a_valid_file(tmp_path):
    atoms, bridges = tmp_path / "a.dump", tmp_path / "b.dump"
    write_atoms(atoms, [0])
    write_bridges(bridges, [0], rows=[])
    bridges_vtk.convert(str(atoms), str(bridges), str(tmp_path / "o"), progress=False,
                        log=open(os.devnull, "w"))
    npts, nlines, points, _pd, cells, _l = parse_vtp(tmp_path / "o" / "bridges_0.vtp")
    assert (npts, nlines, len(points), len(cells["volume"])) == (0, 0, 0, 0)


def test_command_line(dumps, tmp_path):
    atoms, bridges = dumps
    script = os.path.join(bridges_vtk.__file__)
    help_text = subprocess.run([sys.executable, script, "--help"], stdout=subprocess.PIPE,
                               text=True, check=True).stdout
    assert "default: vtp" in help_text and "m^3" in help_text
    run = subprocess.run([sys.executable, script, "--atoms", atoms, "--bridges", bridges,
                          "--out", str(tmp_path / "cli")], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    assert run.returncode == 0, run.stderr
    assert "wrote 2 snapshot(s), 6 bridge lines in all (2 left out" in run.stdout
    # no common timestep: a one-line error, exit 1
    other = tmp_path / "late.dump"
    write_bridges(other, [7])
    run = subprocess.run([sys.executable, script, "--atoms", atoms, "--bridges", str(other),
                          "--out", str(tmp_path / "none")], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    assert run.returncode == 1 and "error: no timestep is in both" in run.stderr
