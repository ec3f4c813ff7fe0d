#!/usr/bin/env python3
"""The one particle set every code of bench/peers/peers.py starts from: discs
of the paper's grading (6-9 mm, uniform in diameter) on a square lattice of
pitch dmax in the x-z plane (y = 0), inside a container with a floor at z = 0
and side walls at x = 0 and x = width.

  settle  a block filling the container's width: settles under gravity
  slump   a column at the left wall (width = height = the block's height)
          on a floor four times wider: collapses under gravity (a slump whose
          walls vanish at once)
  ground  a ground the ground deck made (--dump: its ground.dump, id type x
          y z radius), at rest in its container under its own gravity
          (--g; a scene's is 98.1 / lambda, decks/common/scene.in): the
          dense packing of the tunnel scenes

Writes particles.txt (x z radius mass), and scene.txt (width, height, n, dt,
contact constants) read by the input files of every code.  Mass is the
disc's, rho pi r^2 t with t = 1 m, as in the project (fix slab2d).
"""
import argparse
import math
import pathlib
import random
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent.parent / "post"))
import epb_post  # noqa: E402

RHO, THICKNESS, KN, KT, MU, DAMPING = 2600.0, 1.0, 1.5e8, 1.0e8, 0.5, 0.2
DMIN, DMAX, D50 = 0.006, 0.009, 0.0075


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", choices=["settle", "slump", "ground"], default="settle")
    ap.add_argument("--dump", type=pathlib.Path, help="ground: the ground deck's ground.dump")
    ap.add_argument("--g", type=float, default=9.81, help="[m/s2] gravity")
    ap.add_argument("--particles", type=int, default=20000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=pathlib.Path, required=True)
    a = ap.parse_args(argv)
    if a.particles < 1:
        raise SystemExit(f"make_scene.py: --particles must be >= 1, got {a.particles}")
    if a.scene == "ground":
        return ground(a)
    rnd = random.Random(a.seed)
    pitch = DMAX * 1.05
    cols = max(1, round(math.sqrt(a.particles)))
    rows = math.ceil(a.particles / cols)
    block_w = cols * pitch
    width = block_w if a.scene == "settle" else 4 * block_w
    height = rows * pitch
    lines = []
    for i in range(a.particles):
        r = 0.5 * rnd.uniform(DMIN, DMAX)
        x = (i % cols + 0.5) * pitch
        z = (i // cols + 0.5) * pitch
        lines.append(f"{x:.7f} {z:.7f} {r:.7f} {RHO * math.pi * r * r * THICKNESS:.9g}")
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "particles.txt").write_text("\n".join(lines) + "\n")
    write_scene(a.out, a.particles, width, 1.5 * height, a.g)
    print(f"make_scene.py: {a.scene}, {a.particles} discs, container {width:.3f} m wide -> {a.out}")


def write_scene(out, n, width, height, g):
    m50 = RHO * math.pi * (D50 / 2) ** 2 * THICKNESS
    m_min = RHO * math.pi * (DMIN / 2) ** 2 * THICKNESS
    scene = {"n": n, "width": width, "height": height, "dt": 0.1 * math.sqrt(m_min / KN),
             "kn": KN, "kt": KT, "mu": MU, "gamma_n": 2 * DAMPING * math.sqrt(KN * m50 / 2),
             "gamma_t": 2 * DAMPING * math.sqrt(KT * m50 / 2), "m50": m50, "dmax": DMAX, "g": g}
    (out / "scene.txt").write_text("".join(f"{k} {v:.9g}\n" for k, v in scene.items()))


def ground(a):
    """The discs of a ground dump, in the dump's box (x from 0 to its width)."""
    if a.dump is None or not a.dump.is_file():
        raise SystemExit(f"make_scene.py: --scene ground needs --dump, a ground.dump (got '{a.dump}')")
    p = epb_post.read_dump(a.dump)
    with open(a.dump) as f:
        lines = [next(f) for _ in range(9)]
    xlo, xhi = map(float, lines[5].split()[:2])
    zlo, zhi = map(float, lines[7].split()[:2])
    if abs(xlo) > 1e-12 or abs(zlo) > 1e-12:
        raise SystemExit(f"make_scene.py: --dump {a.dump}: box from x {xlo:g}, z {zlo:g}; a ground's starts at 0")
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "particles.txt").write_text("".join(
        f"{x:.9g} {z:.9g} {r:.9g} {RHO * math.pi * r * r * THICKNESS:.9g}\n"
        for x, z, r in zip(p["x"], p["z"], p["radius"])))
    write_scene(a.out, len(p["x"]), xhi, zhi, a.g)
    print(f"make_scene.py: ground, {len(p['x'])} discs from {a.dump}, container {xhi:.3f} m wide -> {a.out}")


if __name__ == "__main__":
    main()
