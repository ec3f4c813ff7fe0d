"""VTK files through VTK's own Python bindings (python3-vtk9), the library
pyvista wraps and ParaView is built on: what these read back, pyvista's
`pyvista.read` and ParaView open unchanged.

  read_vtk(path)                    points and point / cell arrays of a
                                    legacy .vtk (LIGGGHTS dump custom/vtk,
                                    mesh/vtk) or XML .vtp / .vtu file
  write_force_chains(path, c)       contact force chains as XML PolyData
                                    lines (.vtp), one cell per contact
"""
import pathlib

import numpy as np


def _vtk():
    try:
        import vtk  # noqa: F401  (python3-vtk9)
        from vtk.util import numpy_support
    except ImportError as e:
        raise SystemExit(f"epb_vtk: VTK's Python bindings are missing ({e}); apt-get install python3-vtk9")
    return vtk, numpy_support


def read_vtk(path):
    """{'points': (n, 3) array, 'point_data': {name: array}, 'cell_data':
    {name: array}, 'cells': number of cells} of one VTK file.  Raises
    ValueError naming the file when VTK cannot read it."""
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
        return {fields.GetArrayName(k): ns.vtk_to_numpy(fields.GetArray(k))
                for k in range(fields.GetNumberOfArrays()) if fields.GetArray(k) is not None}

    return {"points": ns.vtk_to_numpy(data.GetPoints().GetData()), "point_data": arrays(data.GetPointData()),
            "cell_data": arrays(data.GetCellData()), "cells": data.GetNumberOfCells()}


def write_force_chains(path, x1, z1, x2, z2, fx, fz):
    """One line cell per contact, from the centre of one disc to the other's
    (on the slab plane y = 0), with cell data 'force' (magnitude) and
    'force_vector' (fx, 0, fz): in ParaView, colour or Tube-filter by force."""
    vtk, ns = _vtk()
    n = len(x1)
    pts = np.zeros((2 * n, 3))
    pts[0::2, 0], pts[0::2, 2], pts[1::2, 0], pts[1::2, 2] = x1, z1, x2, z2
    points = vtk.vtkPoints()
    points.SetData(ns.numpy_to_vtk(pts, deep=True))
    conn = np.arange(2 * n, dtype=np.int64)
    offsets = np.arange(0, 2 * n + 1, 2, dtype=np.int64)
    lines = vtk.vtkCellArray()
    lines.SetData(ns.numpy_to_vtk(offsets, deep=True, array_type=vtk.VTK_ID_TYPE),
                  ns.numpy_to_vtk(conn, deep=True, array_type=vtk.VTK_ID_TYPE))
    poly = vtk.vtkPolyData()
    poly.SetPoints(points)
    poly.SetLines(lines)
    force = ns.numpy_to_vtk(np.hypot(fx, fz), deep=True)
    force.SetName("force")
    vec = ns.numpy_to_vtk(np.c_[fx, np.zeros(n), fz], deep=True)
    vec.SetName("force_vector")
    poly.GetCellData().AddArray(force)
    poly.GetCellData().AddArray(vec)
    poly.GetCellData().SetActiveScalars("force")
    writer = vtk.vtkXMLPolyDataWriter()
    writer.SetFileName(str(path))
    writer.SetInputData(poly)
    writer.SetDataModeToBinary()
    if writer.Write() != 1:
        raise ValueError(f"{path}: VTK could not write it")
