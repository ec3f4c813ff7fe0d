#!/usr/bin/env python3
"""Side-by-side copies of a ground (its full-precision data file) as one LAMMPS data
file, for throughput runs on a large dense scene (bench/decks/in.hold): the
copies keep the ground's contacts and stresses; only the count grows.

  tile_ground.py GROUND_DIR --copies N --out DATA   (prints the width in m)
"""
import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "post"))
import epb_post  # noqa: E402


def read_atoms(path):
    """(type, diameter, x, z) of every disc of a ground's data file."""
    return [a[1:] for a in epb_post.read_data_atoms(path)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ground", type=pathlib.Path, help="folder with ground.data (decks/ground/in.ground)")
    ap.add_argument("--copies", type=int, default=1)
    ap.add_argument("--out", type=pathlib.Path, required=True)
    a = ap.parse_args(argv)
    if a.copies < 1:
        sys.exit(f"tile_ground.py: --copies must be >= 1, got {a.copies}")
    atoms = read_atoms(a.ground / "ground.data")
    # the ground's own width: its right wall touches its rightmost disc
    width = max(x + d / 2 for _, d, x, _ in atoms)
    height = max(z + d / 2 for _, d, _, z in atoms)
    n = len(atoms) * a.copies
    rmax = max(d / 2 for _, d, _, _ in atoms)
    lines = [f"epb-dem bench/tile_ground.py: {a.copies} copies of {a.ground}", "",
             f"{n} atoms", "4 atom types", "",
             f"0 {a.copies * width:.17g} xlo xhi", f"{-rmax:.12g} {rmax:.12g} ylo yhi",
             f"0 {1.2 * height:.12g} zlo zhi", "", "Atoms", ""]
    k = 0
    for c in range(a.copies):
        for t, d, x, z in atoms:
            k += 1
            # diameter and a density; fix slab2d sets the disc mass from the radius
            lines.append(f"{k} {t} {d:.17g} 2600 {x + c * width:.17g} 0 {z:.17g}")
    a.out.write_text("\n".join(lines) + "\n")
    print(f"{a.copies * width:.17g}")


if __name__ == "__main__":
    main()
