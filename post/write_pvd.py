#!/usr/bin/env python3
"""A tunnel case's VTK series for ParaView and pyvista, written with VTK's
own XML writer from the deck's text dumps (post/epb_vtk.py has the arrays;
doc/vtk_outputs.md), in prototype units, one file per milestone m:

  vtk/particles_<m>.vtp  from field_<m>.dump (+ contacts_<m>.dump: the force)
  vtk/machine_<m>.vtp    machine/*.stl moved to the face at m
  vtk/forces_<m>.vtp     from contacts_<m>.dump
  vtk/particles.pvd, vtk/machine.pvd, vtk/forces.pvd: the series, the face
                         position m [prototype m] as time (ParaView's time
                         slider, pyvista.PVDReader)

The tunnel deck runs it after every milestone, with its speed, last
milestone and lining; a file newer than its dumps is kept (an earlier
milestone's machine velocity is what it was then), so run on a finished case
it writes what is missing (with --force, everything) from the same values,
which for a case of another run are given here.

  write_pvd.py CASE [--speed 0.1] [--last-milestone M] [--lining still|moving] [--force]
"""
import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402
import epb_vtk  # noqa: E402

SERIES = ("particles", "machine", "forces")


def machine_velocities(milestone, speed, last_milestone, lining):
    """{part: x velocity [m/s]} at a milestone: the advance speed while the
    machine drives (every milestone before the last), 0 once it has stopped
    at the last (fix tunnel_advance holds it at its target); a still lining
    is at rest throughout (doc/fix_tunnel_advance.md)."""
    v = speed if milestone < last_milestone - 1e-9 else 0.0
    return {part: (0.0 if part == "lining" and lining == "still" else v) for part in epb_vtk.PARTS}


def stale(target, *sources):
    """target is missing or older than one of the sources that exist."""
    if not target.exists():
        return True
    t = target.stat().st_mtime
    return any(s.exists() and s.stat().st_mtime > t for s in sources)


def write_series(run, speed=0.1, last_milestone=None, lining="still", force=False,
                 read_field=epb_post.read_dump, read_contacts=epb_post.read_contacts):
    """Writes the case's VTK files that are missing or older than their
    dumps (force: all) and its three .pvd series; returns {series: [(time,
    file name)]}."""
    run = pathlib.Path(run)
    sc = epb_post.read_scene(run)
    lam = sc["lambda"]
    folder = run / "vtk"
    folder.mkdir(exist_ok=True)
    ms = epb_post.milestone_dumps(run)
    if last_milestone is None:
        last_milestone = ms[-1][0] if ms else 0.0
    stls = sorted((run / "machine").glob("*.stl"))
    entries = {s: [] for s in SERIES}
    for m, text in ms:
        field, contacts = run / f"field_{text}.dump", run / f"contacts_{text}.dump"
        files = {s: folder / f"{s}_{text}.vtp" for s in SERIES}
        have_contacts = contacts.exists()
        if force or stale(files["particles"], field, contacts):
            c = read_contacts(contacts) if have_contacts else None
            epb_vtk.write_polydata(files["particles"], epb_vtk.particles_polydata(read_field(field), c, lam, m))
        if have_contacts and (force or stale(files["forces"], contacts)):
            epb_vtk.write_polydata(files["forces"], epb_vtk.force_chain_polydata(read_contacts(contacts), lam))
        # (not against the STL files: the deck redraws them, the same, on every
        # run, a resumed one too)
        if stls and (force or stale(files["machine"], field)):
            # the face at the milestone (within one step's advance): m lambda
            parts = epb_vtk.machine_parts(run, m * lam - sc["embed"])
            v = machine_velocities(m, speed, last_milestone, lining)
            epb_vtk.write_polydata(files["machine"], epb_vtk.machine_polydata(parts, lam, v, m))
        for s in SERIES:
            if files[s].exists():
                entries[s].append((m, files[s].name))
    for s in SERIES:
        epb_vtk.write_pvd(folder / f"{s}.pvd", entries[s])
    return entries


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case", type=pathlib.Path, help="a tunnel case's folder (its vtk/ folder is taken as the case)")
    ap.add_argument("--speed", type=float, default=0.1, help="the machine's advance speed [m/s] (deck speed)")
    ap.add_argument("--last-milestone", type=float, default=None,
                    help="where the machine stopped [prototype m] (deck last_milestone; default the case's last field)")
    ap.add_argument("--lining", choices=("still", "moving"), default="still", help="deck lining")
    ap.add_argument("--force", action="store_true", help="rewrite every file, not only the missing or older ones")
    a = ap.parse_args(argv)
    run = a.case.parent if a.case.name == "vtk" and not (a.case / "scene.csv").exists() else a.case
    if not (run / "scene.csv").is_file():
        sys.exit(f"write_pvd.py: {run} is not a tunnel case (no scene.csv)")
    if a.speed < 0:
        sys.exit(f"write_pvd.py: --speed must be >= 0, got {a.speed:g}")
    entries = write_series(run, a.speed, a.last_milestone, a.lining, a.force)
    print("write_pvd.py: " + ", ".join(f"vtk/{s}.pvd ({len(e)} files)" for s, e in entries.items()))


if __name__ == "__main__":
    main()
