"""ParaView's own view of .pvd series, for tests/test_vtk.py: run by
`pvbatch --force-offscreen-rendering pv_series.py OUT.json A.pvd [B.pvd ...]`.
Each series is opened with paraview.simple.OpenDataFile (the reader ParaView's
File > Open picks), updated at every timestep it reports, and fetched; OUT.json
gets, per series: the reader's name, its timesteps and, per timestep, the
dataset class, point and cell counts, each array's components, and the
values of every array (and the point coordinates) at the first, middle and
last point and cell.  ParaView's reader errors go to stderr and leave an empty
dataset, which the test then reports."""
import json
import sys

from paraview import servermanager
from paraview.simple import OpenDataFile


def tuples(fields, k):
    return {fields.GetArrayName(i): list(fields.GetArray(i).GetTuple(k)) for i in range(fields.GetNumberOfArrays())}


def arrays(fields):
    return {fields.GetArrayName(i): fields.GetArray(i).GetNumberOfComponents() for i in range(fields.GetNumberOfArrays())}


def main():
    out, paths = sys.argv[1], sys.argv[2:]
    result = {}
    for path in paths:
        reader = OpenDataFile(path)
        if reader is None:
            result[path] = {"reader": None}
            continue
        times = [float(t) for t in reader.TimestepValues] if reader.TimestepValues else []
        steps = []
        for t in times:
            reader.UpdatePipeline(t)
            data = servermanager.Fetch(reader)
            if data is not None and data.IsA("vtkMultiBlockDataSet") and data.GetNumberOfBlocks():
                data = data.GetBlock(0)
            if data is None:
                steps.append({"time": t, "class": None})
                continue
            n, m = data.GetNumberOfPoints(), data.GetNumberOfCells()
            step = {"time": t, "class": data.GetClassName(), "points": n, "cells": m,
                    "point_arrays": arrays(data.GetPointData()), "cell_arrays": arrays(data.GetCellData()),
                    "point_samples": {}, "cell_samples": {}}
            for k in sorted({0, n // 2, n - 1}) if n else []:
                step["point_samples"][k] = {"xyz": list(data.GetPoint(k)), **tuples(data.GetPointData(), k)}
            for k in sorted({0, m // 2, m - 1}) if m else []:
                step["cell_samples"][k] = tuples(data.GetCellData(), k)
            steps.append(step)
        result[path] = {"reader": reader.GetXMLName(), "times": times, "steps": steps}
    with open(out, "w") as f:
        json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
