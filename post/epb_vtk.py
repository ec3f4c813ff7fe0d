"""VTK files through VTK's own Python bindings (the `vtk` module of Debian's
python3-paraview, VTK 9.2, or of python3-vtk9: the two packages conflict,
either serves), the library pyvista wraps and ParaView is built on: what
these write, ParaView's PVD and XML readers and pyvista open unchanged.

A tunnel case's VTK series (post/write_pvd.py writes it from the deck's text
dumps) is XML PolyData, in prototype units (UNITS):

  particles_<m>.vtp   one vertex per disc at (x, 0, z); point data id, type,
                      radius, conditioned (0/1), asleep (0/1), displacement,
                      velocity, force (3-vectors)
  machine_<m>.vtp     the machine meshes as triangles; cell data part
                      (PARTS: 0 shield, 1 cutterhead, 2 bulkhead, 3 lining)
                      and velocity
  forces_<m>.vtp      one line per particle contact, centre to centre; cell
                      data force (magnitude), force_vector, id1, id2

  read_vtk(path)                  points, point / cell / field arrays of a
                                  legacy .vtk or XML .vtp / .vtu file
  particles_polydata(p, c, lam)   the particles of a field dump (and its contacts)
  machine_polydata(parts, lam)    the machine meshes, translated to the face
  force_chain_polydata(c, lam)    the contacts of a contacts dump
  write_polydata(path, poly)      an XML .vtp file
  write_pvd(path, entries)        a ParaView collection (.pvd) of such files
"""
import pathlib
from xml.sax.saxutils import quoteattr

import numpy as np

# model metres -> prototype metres is division by lambda (decks/common/scene.in);
# a model at 1/N under N g runs the prototype's motion at the same speeds (its
# lengths and times both scale by lambda, doc/scaling.md), and its force per
# metre of slab is stress x length, so prototype force = model force / lambda
UNITS = ("prototype units: lengths m (model m / lambda); velocities m/s (equal to the model's: "
         "N g on 1/N scales lengths and times alike); forces N per m of slab thickness "
         "(model N / lambda); face position m")
PARTS = ("shield", "cutterhead", "bulkhead", "lining")
CONDITIONED_TYPE = 2  # decks/common/material.in: 1 soil, 2 conditioned soil (fix region_friction)


def _vtk():
    try:
        import vtk  # noqa: F401  (python3-paraview or python3-vtk9)
        from vtk.util import numpy_support
    except ImportError as e:
        raise SystemExit(f"epb_vtk: VTK's Python bindings are missing ({e}); "
                         "apt-get install python3-paraview (or python3-vtk9)")
    return vtk, numpy_support


def read_vtk(path):
    """{'points': (n, 3) array, 'point_data': {name: array}, 'cell_data':
    {name: array}, 'field_data': {name: array or list of str}, 'cells':
    number of cells} of one VTK file.  Raises ValueError naming the file when
    VTK cannot read it."""
    vtk, ns = _vtk()
    path = pathlib.Path(path)
    if path.suffix == ".vtp":
        reader = vtk.vtkXMLPolyDataReader()
    elif path.suffix == ".vtu":
        reader = vtk.vtkXMLUnstructuredGridReader()
    else:
        reader = vtk.vtkGenericDataObjectReader()
        reader.ReadAllScalarsOn()
        reader.ReadAllVectorsOn()
        reader.ReadAllFieldsOn()
    if not path.is_file():
        raise ValueError(f"{path}: no such VTK file")
    reader.SetFileName(str(path))
    reader.Update()
    data = reader.GetOutput()
    if data is None or data.GetNumberOfPoints() == 0:
        raise ValueError(f"{path}: VTK read no points from it")

    def arrays(fields):
        out = {}
        for k in range(fields.GetNumberOfArrays()):
            a = fields.GetAbstractArray(k)
            if isinstance(a, vtk.vtkStringArray):
                out[a.GetName()] = [a.GetValue(i) for i in range(a.GetNumberOfValues())]
            elif a is not None:
                out[a.GetName()] = ns.vtk_to_numpy(a)
        return out

    return {"points": ns.vtk_to_numpy(data.GetPoints().GetData()), "point_data": arrays(data.GetPointData()),
            "cell_data": arrays(data.GetCellData()), "field_data": arrays(data.GetFieldData()),
            "cells": data.GetNumberOfCells()}


def _add(fields, name, values, dtype=np.float64):
    """A named VTK array (a 3-vector for an (n, 3) array) into fields."""
    vtk, ns = _vtk()
    a = ns.numpy_to_vtk(np.ascontiguousarray(values, dtype=dtype), deep=True)
    a.SetName(name)
    fields.AddArray(a)


def _cells(offsets, connectivity):
    vtk, ns = _vtk()
    cells = vtk.vtkCellArray()
    cells.SetData(ns.numpy_to_vtk(np.asarray(offsets, dtype=np.int64), deep=True, array_type=vtk.VTK_ID_TYPE),
                  ns.numpy_to_vtk(np.asarray(connectivity, dtype=np.int64), deep=True, array_type=vtk.VTK_ID_TYPE))
    return cells


def _polydata(points, field):
    """PolyData on points (n, 3) with field data UNITS and the values of field."""
    vtk, ns = _vtk()
    pts = vtk.vtkPoints()
    pts.SetData(ns.numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float64), deep=True))
    poly = vtk.vtkPolyData()
    poly.SetPoints(pts)
    units = vtk.vtkStringArray()
    units.SetName("units")
    units.InsertNextValue(UNITS)
    poly.GetFieldData().AddArray(units)
    for name, value in field.items():
        _add(poly.GetFieldData(), name, np.atleast_1d(value))
    return poly


def _plane(x, z, lam):
    """Prototype points (x, 0, z) / lambda of model x, z."""
    return np.c_[x, np.zeros_like(x), z] / lam


def contact_force_sums(ids, c):
    """Net particle contact force on each particle (ids sorted, as
    epb_post.read_dump gives them): the sum of the forces of its contacts in
    the contacts dump c (epb_post.read_contacts), each of which acts on its
    first particle (id1) and, reversed, on its second; (n, 2) of x, z [model
    N per m of slab].  Contacts with the machine and container walls are not
    in the dump (compute pair/gran/local) and not in the sums."""
    f = np.zeros((len(ids), 2))
    if "id1" not in c or len(c["id1"]) == 0:
        return f
    i, j = (np.searchsorted(ids, c[k]) for k in ("id1", "id2"))
    i, j = np.minimum(i, len(ids) - 1), np.minimum(j, len(ids) - 1)
    if not (np.array_equal(ids[i], c["id1"]) and np.array_equal(ids[j], c["id2"])):
        raise ValueError("a contact names a particle the field dump lacks")
    fc = np.c_[c["fx"], c["fz"]]
    np.add.at(f, i, fc)
    np.add.at(f, j, -fc)
    return f


def particles_polydata(p, c, lam, face=None):
    """The discs of a field dump p (epb_post.read_dump of field_<m>.dump:
    id type x z radius v_ux v_uz vx vz [v_asleep_atom]) as vertices, with
    the net contact force from its contacts dump c (None: no force array),
    in prototype units (lam: the scene's lambda; face: the face position
    [prototype m], kept as field data)."""
    vtk, _ = _vtk()
    n = len(p["id"])
    poly = _polydata(_plane(p["x"], p["z"], lam), {"lambda": lam, **({"face_position": face} if face is not None else {})})
    poly.SetVerts(_cells(np.arange(n + 1), np.arange(n)))
    pd = poly.GetPointData()
    _add(pd, "id", p["id"], np.int64)
    _add(pd, "type", p["type"], np.int32)
    _add(pd, "radius", p["radius"] / lam)
    _add(pd, "conditioned", p["type"] == CONDITIONED_TYPE, np.int32)
    if "v_asleep_atom" in p:
        _add(pd, "asleep", p["v_asleep_atom"] != 0, np.int32)
    _add(pd, "displacement", _plane(p["v_ux"], p["v_uz"], lam))
    _add(pd, "velocity", _plane(p["vx"], p["vz"], 1.0))
    if c is not None:
        f = contact_force_sums(p["id"], c)
        _add(pd, "force", _plane(f[:, 0], f[:, 1], lam))
    pd.SetActiveVectors("displacement")
    return poly


def force_chain_polydata(c, lam):
    """One line cell per contact of a contacts dump c (epb_post.read_contacts),
    from the centre of one disc to the other's (on y = 0), prototype units:
    cell data force (magnitude), force_vector (fx, 0, fz, on the first
    particle), id1, id2.  In ParaView, colour or Tube-filter by force."""
    n = len(c["x1"])
    pts = np.zeros((2 * n, 3))
    pts[0::2] = _plane(c["x1"], c["z1"], lam)
    pts[1::2] = _plane(c["x2"], c["z2"], lam)
    poly = _polydata(pts, {"lambda": lam})
    poly.SetLines(_cells(np.arange(0, 2 * n + 1, 2), np.arange(2 * n)))
    cd = poly.GetCellData()
    _add(cd, "force", np.hypot(c["fx"], c["fz"]) / lam)
    _add(cd, "force_vector", _plane(c["fx"], c["fz"], lam))
    for k in ("id1", "id2"):
        if k in c:
            _add(cd, k, c[k], np.int64)
    cd.SetActiveScalars("force")
    return poly


def read_stl(path):
    """The triangles of an ASCII STL file (meshes/make_meshes.py), (n, 3, 3)."""
    verts = [line.split()[1:4] for line in pathlib.Path(path).read_text().splitlines()
             if line.strip().startswith("vertex")]
    return np.array(verts, dtype=float).reshape(-1, 3, 3)


def machine_parts(run, shift):
    """[(part name, triangles [model m])] of the machine meshes of a tunnel
    case (run/machine/<part>.stl, drawn at the start) translated along x by
    shift (the face's advance since: fix tunnel_advance moves every mesh by
    translation only); parts without a file (no lining) are left out."""
    out = []
    for name in PARTS:
        f = pathlib.Path(run) / "machine" / f"{name}.stl"
        if f.is_file():
            t = read_stl(f)
            t[:, :, 0] += shift
            out.append((name, t))
    return out


def machine_polydata(parts, lam, velocities, face=None):
    """The machine meshes parts (machine_parts) as triangles in prototype
    units, cell data part (index into PARTS, also field data part_names) and
    velocity (velocities: {part name: advance speed [m/s] along x}).  Each
    triangle keeps its own three points, so point data would be per part too."""
    vtk, _ = _vtk()
    tris = np.concatenate([t for _, t in parts])
    pts = tris.reshape(-1, 3) / lam
    poly = _polydata(pts, {"lambda": lam, **({"face_position": face} if face is not None else {})})
    n = len(tris)
    poly.SetPolys(_cells(np.arange(0, 3 * n + 1, 3), np.arange(3 * n)))
    part = np.concatenate([np.full(len(t), PARTS.index(name)) for name, t in parts])
    v = np.zeros((n, 3))
    v[:, 0] = [velocities.get(PARTS[k], 0.0) for k in part]
    cd = poly.GetCellData()
    _add(cd, "part", part, np.int32)
    _add(cd, "velocity", v)
    cd.SetActiveScalars("part")
    names = vtk.vtkStringArray()
    names.SetName("part_names")
    for name in PARTS:
        names.InsertNextValue(name)
    poly.GetFieldData().AddArray(names)
    return poly


def write_polydata(path, poly):
    """poly as an XML PolyData file (.vtp), binary, zlib-compressed."""
    vtk, _ = _vtk()
    writer = vtk.vtkXMLPolyDataWriter()
    writer.SetFileName(str(path))
    writer.SetInputData(poly)
    writer.SetDataModeToBinary()
    if writer.Write() != 1:
        raise ValueError(f"{path}: VTK could not write it")
    return pathlib.Path(path)


def write_force_chains(path, c, lam):
    """Every contact of a contacts dump as VTK lines (force_chain_polydata)."""
    return write_polydata(path, force_chain_polydata(c, lam))


def write_pvd(path, entries):
    """A ParaView collection: entries [(time, file name relative to path's
    folder)], one DataSet each; ParaView's time slider and
    pyvista.PVDReader step through them."""
    rows = [f'    <DataSet timestep="{t:.12g}" part="0" file={quoteattr(name)}/>' for t, name in entries]
    text = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
            "  <Collection>", *rows, "  </Collection>", "</VTKFile>", ""]
    path = pathlib.Path(path)
    path.write_text("\n".join(text))
    return path
