#!/usr/bin/env python3
"""Write a loose grid of discs (spheres on y = 0) as a LIGGGHTS data file.

Diameters follow a grading curve given by mass (percent passing against
diameter), as in the paper's Fig. 1a; the default curve is the paper's 6-9 mm
grading (d50 7.6 mm, Cu = d60/d10 = 1.3).  Positions are a staggered, jittered grid at a
pitch of the largest diameter, so no two particles touch; gravity then packs
them.  Everything is derived from --seed and the geometry, never from MPI
ranks, so serial and parallel runs read the same particles.

  make_packing.py --x0 0 --x1 1 --z0 0 --z1 0.1 --out layer.data [--first-id 1]
"""
import argparse
import bisect
import math
import pathlib
import random
import sys

# Paper's grading (Fig. 1a), by mass: (diameter [m], fraction passing).
PAPER_GRADING = [(0.0060, 0.0), (0.0061, 0.10), (0.0076, 0.50), (0.0079, 0.60), (0.0090, 1.0)]


def inverse_grading(curve, u):
    """Diameter at mass fraction passing u, linear between the curve's points."""
    fracs = [p for _, p in curve]
    k = min(max(bisect.bisect_left(fracs, u), 1), len(curve) - 1)
    (d0, p0), (d1, p1) = curve[k - 1], curve[k]
    return d0 + (d1 - d0) * (u - p0) / (p1 - p0) if p1 > p0 else d1


def sample_diameters(curve, n, rng):
    """n diameters whose area-weighted distribution follows the mass curve:
    a disc's mass goes as d^2, so a mass sample is kept with weight (dmin/d)^2."""
    dmin = curve[0][0]
    out = []
    while len(out) < n:
        d = inverse_grading(curve, rng.random())
        if rng.random() < (dmin / d) ** 2:
            out.append(d)
    return out


def parse_curve(text, scale):
    pts = []
    for item in text.split(","):
        d, p = item.split(":")
        pts.append((float(d) * scale, float(p)))
    if any(b[0] < a[0] or b[1] < a[1] for a, b in zip(pts, pts[1:])) or pts[0][1] != 0 or pts[-1][1] != 1:
        sys.exit(f"make_packing.py: --grading must rise from 0 to 1 in diameter order, got '{text}'")
    return pts


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    for k in ("x0", "x1", "z0", "z1"):
        ap.add_argument("--" + k, type=float, required=True, help="[m] region to fill")
    ap.add_argument("--box", type=float, nargs=6, metavar=("XLO", "XHI", "YLO", "YHI", "ZLO", "ZHI"),
                    help="[m] simulation box written in the header (default: the region)")
    ap.add_argument("--grading", default="paper",
                    help="mass grading as d:fraction_passing,... in metres, e.g. 0.006:0,0.0076:0.5,0.009:1; "
                         "'paper' is the paper's 6-9 mm curve (Fig. 1a)")
    ap.add_argument("--size-scale", type=float, default=1.0, help="multiplies every diameter")
    ap.add_argument("--count", type=int, default=0, help="number of particles (default: fill the region)")
    ap.add_argument("--solid-area", type=float, default=0.0,
                    help="[m2] instead of --count: add discs until their total area reaches this")
    ap.add_argument("--type", type=int, default=1)
    ap.add_argument("--density", type=float, default=2600.0, help="[kg/m3] (fix slab2d sets disc masses)")
    ap.add_argument("--pitch", type=float, default=0.0,
                    help="[m] grid pitch (default 1.02 x largest diameter); a row that must tile a periodic "
                         "width exactly uses width / n")
    ap.add_argument("--periodic-x", action="store_true",
                    help="x0..x1 spans a periodic box: rows may stagger across the seam (default: keep every "
                         "disc inside x0..x1, where walls are)")
    ap.add_argument("--first-id", type=int, default=1)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=pathlib.Path, required=True)
    a = ap.parse_args(argv)
    if a.size_scale <= 0:
        sys.exit(f"make_packing.py: --size-scale must be > 0, got {a.size_scale}")
    text = ",".join(f"{d}:{p}" for d, p in PAPER_GRADING) if a.grading == "paper" else a.grading
    curve = parse_curve(text, a.size_scale)
    pitch = a.pitch or curve[-1][0] * 1.02
    if pitch < curve[-1][0]:
        sys.exit(f"make_packing.py: --pitch {pitch} is below the largest diameter {curve[-1][0]}")
    # The row stagger (+/- pitch/8) must not push the end discs through a side
    # wall: without a periodic seam the grid keeps pitch/8 clear at each end.
    # (A disc that starts 1 mm into a wall carries 1/2 kn (1 mm)^2 = 75 J.)
    margin = 0.0 if a.periodic_x else pitch / 8.0
    nx = int((a.x1 - a.x0 - 2.0 * margin) / pitch + 1e-9)
    nz = int((a.z1 - a.z0) / pitch + 1e-9)
    capacity = nx * nz
    rng = random.Random(a.seed)
    if a.solid_area > 0:
        diam = []
        while sum(math.pi * d * d / 4 for d in diam) < a.solid_area:
            diam += sample_diameters(curve, 1, rng)
        n = len(diam)
    else:
        n = a.count or capacity
        diam = sample_diameters(curve, n, rng) if n > 0 else []
    if n <= 0 or n > capacity:
        sys.exit(f"make_packing.py: {n} particles do not fit: the region holds 1..{capacity} at pitch {pitch:g} m")
    xlo, xhi, ylo, yhi, zlo, zhi = a.box or (a.x0, a.x1, -pitch, pitch, a.z0, a.z1)
    lines = ["epb-dem packing (make_packing.py)", "", f"{n} atoms", "4 atom types", "",
             # the box exactly as given (repr): rounded to fewer digits, a bound
             # could round past the deck's own box, and read_data refuses that
             f"{xlo!r} {xhi!r} xlo xhi", f"{ylo!r} {yhi!r} ylo yhi", f"{zlo!r} {zhi!r} zlo zhi",
             "", "Atoms", ""]
    for k in range(n):
        ix, iz = k % nx, k // nx
        # Rows staggered and jittered within the free space of each cell:
        # particles dropped in exact columns would stack as a square lattice.
        slack = (pitch - diam[k]) / 2.0
        x = a.x0 + margin + pitch * (ix + 0.5 + 0.25 * (iz % 2) - 0.125) + rng.uniform(-slack, slack) * 0.5
        z = a.z0 + pitch * (iz + 0.5)
        lines.append(f"{a.first_id + k} {a.type} {diam[k]:.9g} {a.density:.9g} {x:.9g} 0 {z:.9g}")
    a.out.write_text("\n".join(lines) + "\n")
    print(f"{n} particles, ids {a.first_id}..{a.first_id + n - 1}, top row z = {a.z0 + pitch * (nz):.6g} m")


if __name__ == "__main__":
    main()
