#!/usr/bin/env python3
"""The fast contact path (pair gran/disc2d, -var contact fast) against the
stock one (LIGGGHTS's pair gran, -var contact stock), on the decks users run:

  tunnel  the tiny tunnel drive from 0.3 to 0.45 m (soil, conditioned soil,
          container and machine contacts, sliding and sticking; deletion by
          chamber_delete, type switches by region_friction, re-neighbouring,
          and on 2 ranks migration and ghost pairs) on both paths: every
          history row and every output file identical, the end restart file
          (positions, velocities, spins, contact history) byte for byte up to
          the sign of zeros; then
          the stock path's 0.45 m restart driven on to 0.6 m by both paths
          (the contact history read back from a restart the other path
          wrote): again identical
  walls   the container as plane walls against meshes (the fast path's
          default against the reference), on the same drive: the A/B/C
          histories part no more than the reference parts from itself at
          another neighbour skin (round-off growing in a chaotic flow), and
          the bookkeeping is exact on both
  machine the machine as segments (fix wall/disc2d) against meshes
          (wall/gran), eight discs pressed on its walls in every way the
          tunnel has (plate faces across the meshes' seams, a spoke's face
          and its free edge in the slot, the shield-cutterhead corner, the
          bulkhead, lining and invert), sliding and spinning as the machine
          advances: every disc's position, velocity, spin, force and torque
          after 2 000 steps within 1e-12 of the column's largest value; then
          the tunnel drive with the segment machine against the mesh one:
          the A/B/C histories part no more than the reference from itself
          at another skin, and the bookkeeping is exact; a mesh machine's
          restart resumed with segments, the reverse refused in one line
  ground_walls  the ground deck's container as plane walls against meshes
          (one tiny layer deposited, compacted by the plate and settled):
          the discs' final positions part no more than the reference parts
          from itself at another neighbour skin, and the ground's mean
          planar void ratio agrees to the same measure
  shear   a short simple shear (frictional soil on a rough platen, servo):
          shear.csv and the specimen identical
  slump   a small slump (frictionless and frictional walls, friction 0.3):
          slump.csv and the final heap identical
  errors  what the fast path refuses, each in one line naming the style or
          deck, the argument and the value

Both paths run with the container and the machine as meshes in the tunnel
comparison (the walls and machine modes compare the walls).  The kernel computes the stock model's arithmetic in the stock order, so the
paths are expected to agree to the last bit, not only within a tolerance; a
difference is reported with its largest relative size.

  test_contact_path.py {tunnel|walls|machine|ground_walls|shear|slump|errors} --np N [--ground DIR]
"""
import filecmp
import pathlib
import shutil
import sys

import numpy as np

from epb_testlib import DECKS, check, deck_defaults, epb_post, history, main_np, run, workdir

NP = main_np()
MODES = ("tunnel", "walls", "machine", "ground_walls", "shear", "slump", "errors")
MODE = next((a for a in sys.argv[1:] if a in MODES), None)
PATHS = ("stock", "fast")


def numbers(path):
    """Every number of a text output, in order (for the size of a difference)."""
    out = []
    for word in pathlib.Path(path).read_text().split():
        try:
            out.append(float(word.strip(",")))
        except ValueError:
            for part in word.split(","):
                try:
                    out.append(float(part))
                except ValueError:
                    pass
    return out


def largest_relative_difference(a, b):
    na, nb = numbers(a), numbers(b)
    if len(na) != len(nb):
        return f"{len(na)} against {len(nb)} numbers"
    worst = max((abs(x - y) / max(abs(x), abs(y), 1e-300) for x, y in zip(na, nb)), default=0.0)
    return f"largest relative difference {worst:.3g}"


def signed_zeros_only(a, b):
    """Whether two binary files differ only in the sign of zeros: the stock
    model adds terms that are zero on the slab (the y components), which can
    leave a -0.0 where the fast path keeps +0.0 (an 8-byte word of zeros
    whose top byte is 0x80; equal as numbers)."""
    x, y = a.read_bytes(), b.read_bytes()
    if len(x) != len(y):
        return False, f"{len(x)} against {len(y)} bytes"
    diffs = [k for k in range(len(x)) if x[k] != y[k]]
    for k in diffs:
        word_x, word_y = x[k - 7:k + 1], y[k - 7:k + 1]
        if not ({x[k], y[k]} == {0x00, 0x80} and word_x[:7] == bytes(7) and word_y[:7] == bytes(7)):
            return False, f"byte {k} differs ({x[k]:#x} against {y[k]:#x})"
    return True, f"identical up to {len(diffs)} signed zeros"


KERNEL_LINE = "pair gran/disc2d: disc contact kernel"


def ran_on(contact, text, what):
    """The run's log says which pair computed it: the kernel announces itself."""
    used = KERNEL_LINE in text
    check(used == (contact == "fast"), f"disc kernel announced in the {contact} run ({what})",
          contact == "fast", used)


def same_files(dirs, names, what):
    for name in names:
        a, b = (d / name for d in dirs)
        check(a.exists() and b.exists(), f"{name} written on both paths ({what})", "both", f"{a.exists()}, {b.exists()}")
        if name.endswith(".restart"):
            same, detail = signed_zeros_only(a, b)
        else:
            same = filecmp.cmp(a, b, shallow=False)
            detail = "identical" if same else largest_relative_difference(a, b)
        check(same, f"{name}, stock against fast path ({what}, {NP} rank(s))", "identical", detail)


def tiny_drive():
    ground = pathlib.Path(sys.argv[sys.argv.index("--ground") + 1]).resolve()
    return {"scene": "tiny", "ground": ground, "speed": 0.4, "chamber_length": 0.25, "openings": 1,
            "milestones": [0.45], "last_milestone": 0.6, "mu_cond": 0.1, "python": sys.executable,
            "progress": 100000}


def tunnel():
    case = tiny_drive()
    first = {}
    for contact in PATHS:
        out = workdir(f"path_{contact}")
        _, text = run(DECKS / "tunnel/in.tunnel", dict(case, out=out, contact=contact, walls="mesh", machine="mesh"),
                      np=NP, cwd=out)
        ran_on(contact, text, "tunnel")
        first[contact] = out
    dirs = [first[c] for c in PATHS]
    rows = history(dirs[0])
    check(rows[-1]["particles"] < rows[-1]["initial"], "particles excavated in the drive", "> 0",
          rows[-1]["initial"] - rows[-1]["particles"])
    same_files(dirs, ["history.csv", "field_0.45.dump", "contacts_0.45.dump", "tunnel_end.restart"], "0.3 -> 0.45 m")

    # the stock path's restart, driven on by each path
    second = {}
    for contact in PATHS:
        out = workdir(f"resume_{contact}")
        shutil.copy(first["stock"] / "resume.in", out / "resume.in")
        _, text = run(DECKS / "tunnel/in.tunnel",
                      dict(case, out=out, contact=contact, walls="mesh", machine="mesh", resume=1,
                           restart_file=first["stock"] / "tunnel_end.restart", milestones=[0.6]), np=NP, cwd=out)
        ran_on(contact, text, "tunnel resumed")
        second[contact] = out
    same_files([second[c] for c in PATHS], ["history.csv", "field_0.6.dump", "contacts_0.6.dump",
                                            "tunnel_end.restart"], "resumed 0.45 -> 0.6 m from a stock restart")
    for d in list(first.values()) + list(second.values()):
        shutil.rmtree(d)


def drives_part(variants, what):
    """The tiny drive with each variant's variables; the first two are the
    reference and the reference at a skin 1.1x (the round-off floor), the
    others must part from the reference no more than 3x that floor."""
    case = tiny_drive()
    runs = {}
    for name, extra in variants:
        out = workdir(what)
        run(DECKS / "tunnel/in.tunnel", dict(case, out=out, **extra), np=NP, cwd=out)
        runs[name] = history(out)
        shutil.rmtree(out)
    for name, rows in runs.items():
        bad = sum(1 for r in rows if r["accounted"] != r["initial"])
        check(bad == 0, f"rows where present + removed != initial ({what} {name})", 0, bad)

    def parting(a, b):
        return max(abs(x[k] - y[k]) for x, y in zip(a, b) for k in ("ax", "az", "bx", "bz", "cx", "cz"))
    names = list(runs)
    floor = parting(runs[names[0]], runs[names[1]])
    for name in names[2:]:
        got = parting(runs[names[0]], runs[name])
        check(len(runs[name]) == len(runs[names[0]]), f"history rows, {what} {name} against {names[0]}",
              len(runs[names[0]]), len(runs[name]))
        check(got <= 3 * floor + 1e-9, f"largest A/B/C difference [m], {what} {name} against {names[0]}",
              f"<= 3 x the skin floor {floor:.3g} + 1e-9", f"{got:.3g}")


def walls():
    skin, = deck_defaults("skin")
    mesh = {"walls": "mesh", "machine": "mesh"}
    drives_part([("mesh", mesh), ("mesh, skin x1.1", dict(mesh, skin=1.1 * skin)),
                 ("planes", {"walls": "planes", "machine": "mesh"}),
                 ("segments", {"walls": "segments", "machine": "mesh"})], "container")


def machine():
    columns = ("x", "z", "vx", "vz", "omegay", "fx", "fz", "tqy")
    ends = {}
    for kind in ("mesh", "segments"):
        out = workdir(f"machine_{kind}")
        run(DECKS.parent / "tests/decks/machine_walls.in",
            {"decks": DECKS, "out": out, "python": sys.executable, "machine": kind, "steps": 2000}, np=NP, cwd=out)
        rows = [l.split() for l in (out / "discs.dump").read_text().splitlines()[9:]]
        ends[kind] = np.array(sorted([[float(v) for v in r] for r in rows]))
        shutil.rmtree(out)
    check(ends["mesh"].shape == ends["segments"].shape == (8, 9), "discs at the end, meshes and segments",
          "8 each", f"{len(ends['mesh'])}, {len(ends['segments'])}")
    for k, name in enumerate(columns, start=1):
        a, b = ends["mesh"][:, k], ends["segments"][:, k]
        scale = max(np.max(np.abs(a)), 1e-300)
        worst = float(np.max(np.abs(a - b))) / scale
        check(worst <= 1e-12, f"{name} of the discs, segments against meshes ({NP} rank(s))",
              "<= 1e-12 of the largest value", f"{worst:.3g}")
    skin, = deck_defaults("skin")
    mesh = {"walls": "planes", "machine": "mesh"}
    drives_part([("mesh", mesh), ("mesh, skin x1.1", dict(mesh, skin=1.1 * skin)),
                 ("segments", {"walls": "planes", "machine": "segments"})], "machine")
    resumed_across_machines()


def resumed_across_machines():
    """A mesh machine's restart resumes with the segments (their place is the
    travel); a segment machine's cannot resume with meshes (they would stay
    where the file draws them) and is refused in one line."""
    case = tiny_drive()
    for first, then, ok in (("mesh", "segments", True), ("segments", "mesh", False)):
        out = workdir(f"machine_resume_{first}")
        run(DECKS / "tunnel/in.tunnel", dict(case, out=out, machine=first), np=NP, cwd=out)
        shutil.copy(out / "tunnel_end.restart", out / "mid.restart")
        rc, text = run(DECKS / "tunnel/in.tunnel",
                       dict(case, out=out, machine=then, resume=1, restart_file=out / "mid.restart", milestones=[0.6]),
                       np=NP, cwd=out, expect_ok=False)
        if ok:
            rows = history(out)
            check(rc == 0 and rows[-1]["accounted"] == rows[-1]["initial"],
                  f"a {first} machine's restart resumed with {then}, to 0.6 m", "exit 0, every particle accounted",
                  f"exit {rc}, {rows[-1]['accounted']} of {rows[-1]['initial']}")
        else:
            lines = [l for l in text.splitlines() if l.startswith("ERROR")]
            want = "restart file was written with 0 machine meshes, this deck has 4"
            check(rc != 0 and lines and want in lines[0], f"a {first} machine's restart resumed with {then}",
                  f"ERROR: ... {want} ...", lines[0] if lines else f"exit {rc}, no ERROR line")
        shutil.rmtree(out)


def ground_walls():
    skin, = deck_defaults("skin")
    layer = {"scene": "tiny", "layers": 1, "settle_max": 2, "python": sys.executable}
    grounds = {}
    for name, extra in (("mesh", {"walls": "mesh"}), ("mesh, skin x1.1", {"walls": "mesh", "skin": 1.1 * skin}),
                        ("mesh, skin x0.9", {"walls": "mesh", "skin": 0.9 * skin}), ("planes", {"walls": "planes"})):
        out = workdir("ground_walls")
        run(DECKS / "ground/in.ground", dict(layer, out=out, **extra), np=NP, cwd=out)
        p = epb_post.read_dump(out / "ground.dump")
        order = np.argsort(p["id"])
        _, _, _, e_mean = epb_post.planar_void_ratio_bands(p, 5)
        grounds[name] = (np.column_stack([p["x"][order], p["z"][order]]), e_mean)
        shutil.rmtree(out)
    counts = {name: len(xz) for name, (xz, _) in grounds.items()}
    check(len(set(counts.values())) == 1, "discs in each ground", "the same count", counts)

    def parting(a, b):
        return float(np.max(np.abs(grounds[a][0] - grounds[b][0]))), abs(grounds[a][1] - grounds[b][1])
    # the floor: how far the reference parts from itself when only round-off
    # differs (two neighbour skins), the larger of the two
    floor, e_floor = (max(x) for x in zip(parting("mesh", "mesh, skin x1.1"), parting("mesh", "mesh, skin x0.9")))
    got, e_got = parting("mesh", "planes")
    check(got <= 3 * floor + 1e-9, "largest disc position difference [m], ground container planes against meshes",
          f"<= 3 x the skin floor {floor:.3g} + 1e-9", f"{got:.3g}")
    # a void ratio is one number per run, so its floor from two reruns is
    # itself noisy: 0.002 (a fifth of a tiny ground's band scatter, +/-0.01)
    # is accepted as well
    check(e_got <= max(3 * e_floor, 0.002), "mean planar void ratio of the ground, planes against meshes",
          f"<= 3 x the skin floor {e_floor:.3g} or 0.002", f"{e_got:.3g}")


def both_paths(deck, variables, files, what):
    """Run `deck` on each path and compare the files it writes."""
    outs = []
    for contact in PATHS:
        out = workdir(f"{what}_{contact}")
        _, text = run(DECKS / deck, dict(variables, out=out, contact=contact, python=sys.executable), np=NP, cwd=out)
        ran_on(contact, text, what)
        outs.append(out)
    same_files(outs, files, what)
    for d in outs:
        shutil.rmtree(d)


def shear():
    both_paths("shear/in.shear", {"mu_soil": 0.5, "width": 0.1, "height": 0.05, "shear_strain": 0.03, "gain": 0.5},
               ["specimen.dump", "shear.csv"], "shear")


def slump():
    both_paths("slump/in.slump", {"mu_soil": 0.3, "col_width": 0.04, "col_height": 0.06, "floor": 0.2,
                                  "lift_speed": 0.5}, ["slump.csv", "slump.dump"], "slump")


def errors():
    one_disc = DECKS.parent / "tests/decks/bad_fix.in"
    cases = [
        ({"fixline": "pair_style gran/disc2d model hooke/stiffness"},
         "pair gran/disc2d: takes no arguments (its law is fixed: hooke/stiffness, tangential history, "
         "absolute damping), got 'model'"),
        ({"fixline": "unfix slab"}, "pair gran/disc2d: needs fix slab2d on group all (it computes forces in x-z only)"),
        ({"fixline": "unfix slab", "contact": "stock", "integrator": "nve/disc2d"},
         "fix nve/disc2d integrate: needs fix slab2d on the same group (or all)"),
        ({"fixline": "print ok", "contact": "gpu"}, "deck slab: 'contact' must be fast|stock, got 'gpu'"),
        ({"fixline": "print ok", "boundary": "f p f"},
         "pair gran/disc2d: needs a non-periodic y boundary (boundary X f Z): it drops the y distance, so a disc "
         "would meet its own periodic image"),
    ]
    for variables, message in cases:
        rc, text = run(one_disc, variables, np=NP, expect_ok=False)
        lines = [l for l in text.splitlines() if l.startswith("ERROR")]
        check(rc != 0 and lines and message in lines[0], f"refusal of {variables}", f"ERROR: {message}",
              lines[0] if lines else f"exit {rc}, no ERROR line")


if __name__ == "__main__":
    if MODE is None:
        sys.exit(f"test_contact_path.py: give a mode, one of {', '.join(MODES)}")
    {"tunnel": tunnel, "walls": walls, "machine": machine, "ground_walls": ground_walls, "shear": shear, "slump": slump, "errors": errors}[MODE]()
