#!/usr/bin/env python3
"""A tunnel case as one compressed file, to carry a long case from one
machine to the next between legs: its newest restart that reads back whole
and every other file of its folder (history, fields, logs, what the deck
wrote to resume), the older restarts left out.  Unpacked into a runs
folder, the case resumes from that restart as an interrupted one does
(post/run_demo.py, ./epb study: the same --runs, scene, seed and
--tunnel-var).

  case_pack.py pack runs/medium/tunnel_mu0.5 data/campaign/medium_seed1/tunnel_mu0.5.tar.xz --exe build/liggghts-epb
  case_pack.py unpack data/campaign/medium_seed1/tunnel_mu0.5.tar.xz runs/medium/tunnel_mu0.5

Packing writes to a temporary name and renames, so a stop while packing
leaves the previous pack whole.  Text files go in with the runs folder's
absolute path taken out (the logs then name the case's files relative to
the runs folder, as a committed log does).  Unpacking refuses a folder that already
holds a restart (the case there may be further on): move it away first.
Paths in the pack are relative to the case folder.

The VTK files of the milestones (vtk/*.vtp) are left out: they are made
from the pack's own dumps (post/write_pvd.py) and were 60 % of a medium
case's pack.  Unpacking writes them again, with the case's speed and
lining (its tunnel_vars.txt, else the deck's defaults) and its last
milestone (milestones.txt), as a straight run to that milestone writes them.
"""
import argparse
import io
import lzma
import os
import pathlib
import sys
import tarfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402
import run_demo  # noqa: E402
import write_pvd  # noqa: E402

RESTARTS = ("tunnel_a.restart", "tunnel_b.restart", "tunnel_end.restart")


def pack(case, dest, exe):
    if not (case / "scene.csv").is_file():
        sys.exit(f"case_pack: '{case}' is not a tunnel case's folder (no scene.csv)")
    newest = run_demo.newest_whole_restart(exe, case, f"case {case}")
    if newest is None:
        sys.exit(f"case_pack: '{case}' holds no restart that reads back whole: nothing to resume from")
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = dest.with_name(dest.name + ".part")
    skip = {dest.resolve(), tmp.resolve()}
    # the runs folder the case lies in (RUNS/SCENE/tunnel_muMU): the logs
    # name their files under it, and the pack names them relative to it
    prefix = str(case.resolve().parents[1]) + "/"
    with tarfile.open(tmp, "w:xz") as tar:
        for f in sorted(case.rglob("*")):
            # regular files only, not the pack itself nor a file a stop left half written
            if not f.is_file() or f.is_symlink() or f.resolve() in skip or f.name.endswith(".part"):
                continue
            if rebuilt_on_unpack(f.relative_to(case)):
                continue
            if f.name not in RESTARTS or f == newest:
                add(tar, f, str(f.relative_to(case)), prefix)
    os.replace(tmp, dest)
    print(f"case_pack: {case} -> {dest} ({dest.stat().st_size / 1e6:.1f} MB, restart {newest.name})")


def rebuilt_on_unpack(name):
    """A milestone's VTK file: made from the dumps, not packed."""
    return name.parts[0] == "vtk" and name.suffix == ".vtp"


def rebuild_vtk(case):
    """The case's vtk/ from its dumps, with the deck variables it ran with."""
    if not epb_post.milestone_dumps(case):
        return
    given = dict(ln.split("=", 1) for ln in (case / "tunnel_vars.txt").read_text().split()) \
        if (case / "tunnel_vars.txt").exists() else {}
    milestones = case / "milestones.txt"
    last = max(map(float, milestones.read_text().split())) if milestones.exists() else None
    options = {"last_milestone": last}
    if "speed" in given:
        options["speed"] = float(given["speed"])
    if "lining" in given:
        options["lining"] = given["lining"]
    entries = write_pvd.write_series(case, **options)
    print(f"case_pack: vtk/ written from the dumps of {len(entries['particles'])} milestone(s) (post/write_pvd.py)")


def add(tar, f, name, prefix):
    """f into tar as name; a text file (no NUL byte in its first 64 kB) with
    the runs folder's absolute prefix taken out of it."""
    data = f.read_bytes()
    if b"\0" in data[:65536]:
        tar.add(f, arcname=name, recursive=False)
        return
    data = data.replace(prefix.encode(), b"")
    info = tar.gettarinfo(f, arcname=name)
    info.size = len(data)
    tar.addfile(info, io.BytesIO(data))


def unpack(src, case):
    if any((case / r).exists() for r in RESTARTS):
        sys.exit(f"case_pack: '{case}' already holds a restart (its case may be further on than the pack): "
                 "move it away first")
    try:
        tar = tarfile.open(src, "r:xz")
        members = tar.getmembers()
    except FileNotFoundError:
        sys.exit(f"case_pack: no pack '{src}'")
    except (tarfile.ReadError, EOFError, OSError, lzma.LZMAError) as e:
        sys.exit(f"case_pack: '{src}' is not a pack, or one cut short (an xz tar of post/case_pack.py pack): {e}")
    with tar:
        for m in members:
            if m.name.startswith(("/", "..")) or ".." in pathlib.PurePath(m.name).parts:
                sys.exit(f"case_pack: '{src}' holds '{m.name}', outside its case folder: refused")
            if not (m.isfile() or m.isdir()):
                sys.exit(f"case_pack: '{src}' holds '{m.name}', not a plain file or folder (a link?): refused")
        case.mkdir(parents=True, exist_ok=True)
        tar.extractall(case)
    print(f"case_pack: {src} -> {case}")
    rebuild_vtk(case)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    p = sub.add_parser("pack")
    p.add_argument("case", type=pathlib.Path)
    p.add_argument("dest", type=pathlib.Path)
    p.add_argument("--exe", required=True, type=epb_post.executable, help="reads the restarts back to choose one")
    u = sub.add_parser("unpack")
    u.add_argument("src", type=pathlib.Path)
    u.add_argument("case", type=pathlib.Path)
    a = ap.parse_args(argv)
    if a.what == "pack":
        pack(a.case, a.dest, a.exe)
    else:
        unpack(a.src, a.case)


if __name__ == "__main__":
    main()
