#!/usr/bin/env python3
"""ParaView / pyvista collections of a tunnel case's VTK files: writes
vtk/particles.pvd and vtk/machine.pvd, one DataSet per milestone file
(particles_<m>.vtk, machine_<m>.vtk) with the face position m [prototype m]
as its time, so ParaView's time slider (or pyvista.PVDReader) steps through
the advance.  The tunnel deck runs it after every milestone; standard
library only (the deck's python need not have numpy).

  write_pvd.py VTK_FOLDER
"""
import argparse
import pathlib
from xml.sax.saxutils import quoteattr


def milestone_files(folder, stem):
    """(face position, file name) of every stem_<m>.vtk in folder, by position."""
    found = []
    for f in pathlib.Path(folder).glob(f"{stem}_*.vtk"):
        try:
            found.append((float(f.stem[len(stem) + 1:]), f.name))
        except ValueError:
            continue
    return sorted(found)


def write_pvd(folder, stem):
    folder = pathlib.Path(folder)
    rows = [f'    <DataSet timestep="{m:g}" part="0" file={quoteattr(name)}/>'
            for m, name in milestone_files(folder, stem)]
    text = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1">', "  <Collection>", *rows,
            "  </Collection>", "</VTKFile>", ""]
    path = folder / f"{stem}.pvd"
    path.write_text("\n".join(text))
    return path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder", type=pathlib.Path, help="a tunnel case's vtk/ folder")
    a = ap.parse_args(argv)
    for stem in ("particles", "machine"):
        write_pvd(a.folder, stem)


if __name__ == "__main__":
    main()
