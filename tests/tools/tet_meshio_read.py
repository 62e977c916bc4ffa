# SPDX-License-Identifier: MIT
"""Reads a volume mesh file back with a reader independent of skinmesh, for test_tet_io.cpp.

  tet_meshio_read.py FILE [--vertices N] [--tets N] [--faces N] [--regions R,R,...]
                          [--markers M,M,...] [--kinds K,K,...]

meshio (Debian's python3-meshio) reads FILE: MEDIT .mesh (cell data "medit:ref"), Gmsh .msh
("gmsh:physical", whose every tag must have a physical name of its dimension), TetGen
.node/.ele (meshio takes either name and reads both; "tetgen:ref") and .vtu ("region",
"marker"). meshio reads no TetGen .face and no FETK MCSF .m: those are parsed here from the
formats' descriptions (the .face: "f 1" then "i a b c marker", 1-based; MCSF: the vert=[...]
rows "id chart x y z" and the simp=[...] rows "id grp mat t0 t1 t2 t3 a b c d", 0-based, the
faces being the distinct vertex triples with a non-zero type).

Checks: the counts given; every index in range; every tetrahedron positively oriented (the
signed volume det(b - a, c - a, d - a) of the coordinates read, exact: a float filter, then
fractions); the set of regions of the tetrahedra, of markers of the faces and of kinds of the
vertices equal to the sets given. Prints "FAIL ..." per failure and exits 1, else one "OK" line.
"""
import os
import sys
from fractions import Fraction

try:
    import meshio
    import numpy as np
except ImportError as e:
    print("FAIL python3-meshio (with numpy) is required: %s (interpreter %s)" % (e, sys.executable))
    sys.exit(2)

failures = []


def fail(what):
    failures.append(what)
    print("FAIL " + what)


def parse_args(argv):
    if len(argv) < 2:
        print(__doc__)
        sys.exit(2)
    opts = {"file": argv[1]}
    i = 2
    while i < len(argv):
        key = argv[i]
        if key not in ("--vertices", "--tets", "--faces", "--regions", "--markers", "--kinds") or \
                i + 1 >= len(argv):
            print("tet_meshio_read.py: bad argument %r" % key)
            sys.exit(2)
        value = argv[i + 1]
        if key in ("--vertices", "--tets", "--faces"):
            opts[key[2:]] = int(value)
        else:
            opts[key[2:]] = set(int(x) for x in value.split(",") if x != "")
        i += 2
    return opts


def blocks(mesh, cell_type, name):
    """The cells of one type and their values of the cell data `name` (None if absent)."""
    cells, values = [], []
    have = name in mesh.cell_data
    for k, block in enumerate(mesh.cells):
        if block.type != cell_type:
            continue
        cells.append(np.asarray(block.data, dtype=np.int64))
        if have:
            values.append(np.asarray(mesh.cell_data[name][k], dtype=np.int64).ravel())
    width = 4 if cell_type == "tetra" else 3
    c = np.concatenate(cells) if cells else np.zeros((0, width), dtype=np.int64)
    v = None
    if have:
        v = np.concatenate(values) if values else np.zeros(0, dtype=np.int64)
    return c, v


def read_tetgen_face(path):
    with open(path) as f:
        rows = [line.split("#")[0].split() for line in f]
    rows = [r for r in rows if r]
    if not rows:
        fail("%s: empty" % path)
        return np.zeros((0, 3), dtype=np.int64), np.zeros(0, dtype=np.int64)
    count, nmarkers = int(rows[0][0]), int(rows[0][1])
    if nmarkers != 1:
        fail("%s: %d boundary markers per face, 1 expected" % (path, nmarkers))
    body = rows[1:]
    if len(body) != count:
        fail("%s: %d face rows for a count of %d" % (path, len(body), count))
    faces, markers = [], []
    for j, r in enumerate(body):
        if len(r) != 5 or int(r[0]) != j + 1:
            fail("%s: face row %d is not 'i a b c marker' with i = %d" % (path, j + 1, j + 1))
            continue
        faces.append([int(x) - 1 for x in r[1:4]])
        markers.append(int(r[4]))
    return np.array(faces, dtype=np.int64).reshape(-1, 3), np.array(markers, dtype=np.int64)


def read_mcsf(path):
    """points, tets, regions, faces, markers of an MCSF file (no kinds: MCSF has none)."""
    text = open(path).read()
    lines = [line.split("%")[0].strip() for line in text.splitlines()]
    header, verts, simps, section = {}, [], [], None
    for line in lines:
        if not line:
            continue
        if section is None:
            if line.startswith("vert=["):
                section = verts
            elif line.startswith("simp=["):
                section = simps
            elif "=" in line:
                key, value = line.rstrip(";").split("=", 1)
                header[key.strip()] = value.strip()
            continue
        if line.startswith("];"):
            section = None
            continue
        section.append(line.split())
    if header.get("mcsf_begin") != "1" or header.get("mcsf_end") != "1":
        fail("%s: no mcsf_begin=1 ... mcsf_end=1" % path)
    if header.get("dim") != "3" or header.get("dimii") != "3":
        fail("%s: dim and dimii must be 3" % path)
    if int(header.get("vertices", -1)) != len(verts) or \
            int(header.get("simplices", -1)) != len(simps):
        fail("%s: the vertices/simplices counts do not match the rows" % path)
    points = []
    for j, r in enumerate(verts):
        if len(r) != 5 or int(r[0]) != j:
            fail("%s: vert row %d is not 'id chart x y z' with id %d" % (path, j, j))
            continue
        points.append([float(x) for x in r[2:5]])
    tets, regions, marked = [], [], {}
    for j, r in enumerate(simps):
        if len(r) != 11 or int(r[0]) != j:
            fail("%s: simp row %d is not 'id grp mat t0..t3 v0..v3' with id %d" % (path, j, j))
            continue
        t = [int(x) for x in r[7:11]]
        tets.append(t)
        regions.append(int(r[2]))
        for i in range(4):
            ftype = int(r[3 + i])
            if ftype == 0:
                continue
            key = tuple(sorted(t[:i] + t[i + 1:]))
            if marked.setdefault(key, ftype) != ftype:
                fail("%s: face %s has types %d and %d" % (path, key, marked[key], ftype))
    faces = np.array([list(k) for k in sorted(marked)], dtype=np.int64).reshape(-1, 3)
    markers = np.array([marked[k] for k in sorted(marked)], dtype=np.int64)
    return (np.array(points, dtype=float).reshape(-1, 3),
            np.array(tets, dtype=np.int64).reshape(-1, 4),
            np.array(regions, dtype=np.int64), faces, markers)


def read(path):
    """points, tets, regions, faces, markers, kinds (None where the format has none)."""
    stem, ext = os.path.splitext(path)
    ext = ext.lower()
    if ext == ".m":
        return read_mcsf(path) + (None,)
    if ext in (".node", ".ele", ".face"):
        mesh = meshio.read(stem + ".node", file_format="tetgen")
        tets, regions = blocks(mesh, "tetra", "tetgen:ref")
        faces, markers = read_tetgen_face(stem + ".face")
        kinds = mesh.point_data.get("tetgen:ref")
        return mesh.points, tets, regions, faces, markers, kinds
    mesh = meshio.read(path)
    if ext == ".mesh":
        tets, regions = blocks(mesh, "tetra", "medit:ref")
        faces, markers = blocks(mesh, "triangle", "medit:ref")
        return mesh.points, tets, regions, faces, markers, mesh.point_data.get("medit:ref")
    if ext == ".msh":
        tets, regions = blocks(mesh, "tetra", "gmsh:physical")
        faces, markers = blocks(mesh, "triangle", "gmsh:physical")
        named = set((int(v[1]), int(v[0])) for v in mesh.field_data.values())
        for dim, values in ((3, regions), (2, markers)):
            for tag in set(values.tolist()) if values is not None else ():
                if (dim, tag) not in named:
                    fail("%s: physical group %d of dimension %d has no name" % (path, tag, dim))
        return mesh.points, tets, regions, faces, markers, None
    if ext == ".vtu":
        tets, regions = blocks(mesh, "tetra", "region")
        faces, markers = blocks(mesh, "triangle", "marker")
        return mesh.points, tets, regions, faces, markers, mesh.point_data.get("kind")
    print("tet_meshio_read.py: unknown extension %r" % ext)
    sys.exit(2)


def det3(u, v, w):
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + \
        u[2] * (v[0] * w[1] - v[1] * w[0])


def orientations(p, tets):
    """The sign of det(b - a, c - a, d - a) per tetrahedron, exact: in floats where the value
    clears a bound far above the rounding error of the differences and products (a few ulps of
    the product of the edges' largest components), else in fractions of the doubles read."""
    signs = np.zeros(len(tets), dtype=int)
    if len(tets) == 0:
        return signs
    a, b, c, d = (p[tets[:, k]] for k in range(4))
    u, v, w = b - a, c - a, d - a
    with np.errstate(over="ignore", invalid="ignore"):
        det = det3(u.T, v.T, w.T)
        scale = np.abs(u).max(axis=1) * np.abs(v).max(axis=1) * np.abs(w).max(axis=1)
        sure = np.isfinite(det) & np.isfinite(scale) & (np.abs(det) > 1e-10 * scale)
    signs[sure] = np.sign(det[sure]).astype(int)
    for j in np.nonzero(~sure)[0]:
        q = [[Fraction(float(x)) for x in p[i]] for i in tets[j]]
        e = [[q[k][m] - q[0][m] for m in range(3)] for k in (1, 2, 3)]
        x = det3(*e)
        signs[j] = (x > 0) - (x < 0)
    return signs


def main():
    opts = parse_args(sys.argv)
    path = opts["file"]
    points, tets, regions, faces, markers, kinds = read(path)
    n = len(points)
    for key, got in (("vertices", n), ("tets", len(tets)), ("faces", len(faces))):
        if key in opts and opts[key] != got:
            fail("%s: %d %s, %d expected" % (path, got, key, opts[key]))
    for name, cells in (("tetrahedron", tets), ("face", faces)):
        if len(cells) and (cells.min() < 0 or cells.max() >= n):
            fail("%s: a %s has a vertex index out of range" % (path, name))
            return
    signs = orientations(np.asarray(points, dtype=float), tets)
    for j in np.nonzero(signs <= 0)[0]:
        fail("%s: tetrahedron %d %s is not positively oriented" % (path, j, tets[j].tolist()))
    for key, values, what in (("regions", regions, "tetrahedra"), ("markers", markers, "faces"),
                              ("kinds", kinds, "vertices")):
        if key not in opts:
            continue
        if values is None:
            fail("%s: the file carries no %s of its %s" % (path, key, what))
            continue
        count = len(tets) if key == "regions" else (len(faces) if key == "markers" else n)
        if len(values) != count:
            fail("%s: %d %s for %d %s" % (path, len(values), key, count, what))
        got = set(int(x) for x in np.asarray(values).ravel())
        if got != opts[key]:
            fail("%s: %s %s, %s expected" % (path, key, sorted(got), sorted(opts[key])))
    if not failures:
        print("OK %s: %d vertices, %d tetrahedra, %d faces" % (path, n, len(tets), len(faces)))


main()
sys.exit(1 if failures else 0)
