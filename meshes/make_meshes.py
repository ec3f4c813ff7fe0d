#!/usr/bin/env python3
"""Write the wall meshes of the quasi-2D scenes as ASCII STL, from parameters.

Every wall of a slab scene is a line in the x-z plane extruded across the slab
(y from -half_thickness to +half_thickness): two triangles per segment.

  make_meshes.py box     --width W --height H --out DIR      container walls + compaction plate
  make_meshes.py machine --diameter D --depth-ratio 3 ... --out DIR

The machine is drawn at advance 0 (cutterhead at x = embed); fix
tunnel_advance moves it.  Files: shield.stl (crown and invert plates, the
lining, no tail void: they start at x = -travel, so that at every
advance up to --travel they line the tunnel from the left boundary to the
cutterhead; the box must reach that far to the left),
cutterhead.stl (solid parts between the openings), bulkhead.stl (closes the
chamber at its back).  The machine's segments themselves, unsplit, also go
to segments.txt (one line each: part x0 z0 x1 z1), which fix wall/disc2d
reads: the mesh and the segment machine are one geometry.  The box's
container walls (base, left, right; not the plate) go to its segments.txt
the same way.
See doc/machine_geometry.md.
"""
import argparse
import math
import pathlib
import sys


def strip(p0, p1, half):
    """Two triangles spanning segment p0-p1 (x, z) across y in [-half, half]."""
    (x0, z0), (x1, z1) = p0, p1
    a, b = (x0, -half, z0), (x1, -half, z1)
    c, d = (x1, half, z1), (x0, half, z0)
    return [(a, b, c), (a, c, d)]


def split(p0, p1, max_len):
    """The segment p0-p1 in pieces no longer than max_len: LIGGGHTS bins mesh
    elements by their bounding box and warns of highly skewed elements; a
    long thin strip of two triangles is both."""
    n = max(1, math.ceil(math.dist(p0, p1) / max_len))
    pts = [(p0[0] + (p1[0] - p0[0]) * k / n, p0[1] + (p1[1] - p0[1]) * k / n) for k in range(n + 1)]
    return list(zip(pts[:-1], pts[1:]))


def write_stl(path, name, segments, half, max_len):
    lines = [f"solid {name}"]
    pieces = [q for p0, p1 in segments for q in split(p0, p1, max_len)]
    for p0, p1 in pieces:
        for tri in strip(p0, p1, half):
            u = [tri[1][k] - tri[0][k] for k in range(3)]
            v = [tri[2][k] - tri[0][k] for k in range(3)]
            n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
            norm = math.sqrt(sum(c * c for c in n)) or 1.0
            lines.append("  facet normal %.9e %.9e %.9e" % tuple(c / norm for c in n))
            lines.append("    outer loop")
            for vert in tri:
                lines.append("      vertex %.9e %.9e %.9e" % vert)
            lines.append("    endloop")
            lines.append("  endfacet")
    lines.append(f"endsolid {name}")
    path.write_text("\n".join(lines) + "\n")


def box_segments(width, height, wall_height):
    top = height * wall_height
    return {
        "base": [((0.0, 0.0), (width, 0.0))],
        "left": [((0.0, 0.0), (0.0, top))],
        "right": [((width, 0.0), (width, top))],
        # compaction plate of the under-compaction method (decks/ground), drawn
        # at z = 0; the deck places it above each layer and lowers it
        "plate": [((0.0, 0.0), (width, 0.0))],
    }


def cutterhead_solids(diameter, opening_ratio, openings):
    """Solid z-intervals (relative to the axis) of a cutterhead of `openings`
    equal slots whose heights total opening_ratio * diameter; the solid part is
    shared equally by the openings+1 spokes, the outer two against the shield."""
    solid = (1.0 - opening_ratio) * diameter / (openings + 1)
    slot = opening_ratio * diameter / openings
    z, out = -diameter / 2.0, []
    for k in range(openings + 1):
        out.append((z, z + solid))
        z += solid + (slot if k < openings else 0.0)
    return out


def choose_openings(a):
    """The slot count: a number, or auto (the most slots, at least 1, each at
    least min_slot d50 wide at this opening ratio); a slot narrower than the
    largest disc is refused (no disc could ever pass it)."""
    if a.openings == "auto":
        if not a.d50 > 0.0:
            sys.exit("make_meshes.py machine: --openings auto needs --d50 > 0")
        n = max(1, int(math.floor(a.opening_ratio * a.diameter / (a.min_slot * a.d50) + 1e-9)))
    else:
        try:
            n = int(a.openings)
        except ValueError:
            sys.exit(f"make_meshes.py machine: --openings must be a whole number >= 1 or auto, got '{a.openings}'")
        if n < 1:
            sys.exit(f"make_meshes.py machine: --openings must be a whole number >= 1 or auto, got '{a.openings}'")
    slot = a.opening_ratio * a.diameter / n
    if a.dmax > 0.0 and slot < a.dmax:
        sys.exit(f"make_meshes.py machine: --openings {a.openings} makes slots {slot:.4g} m wide, narrower than the "
                 f"largest disc ({a.dmax:.4g} m): use fewer openings (auto: slots of at least {a.min_slot:g} d50)")
    return n, slot


def write_slots(path, n, slot, a):
    """slots.in, for the tunnel deck: the slot count and width it drew."""
    d50 = a.d50 if a.d50 > 0.0 else float("nan")
    path.write_text(f"# drawn by meshes/make_meshes.py machine --openings {a.openings}\n"
                    f"variable openings_n index {n}\n"
                    f"variable slot_width index {slot:.12g}\n"
                    f"variable slot_d50 index {slot / d50:.6g}\n"
                    f"variable slot_passes index {int(slot / d50 >= a.min_slot - 1e-9)}\n")


def machine_segments(a):
    r = a.diameter / 2.0
    zc = a.ground_height - a.depth_ratio * a.diameter
    xf = a.embed
    xb = xf - a.chamber_length
    if zc - r <= 0.0:
        sys.exit(f"make_meshes.py machine: --depth-ratio {a.depth_ratio} puts the invert below the base")
    if xb <= 0.0:
        sys.exit(f"make_meshes.py machine: --chamber-length {a.chamber_length} >= --embed {a.embed}")
    if not 0.0 < a.opening_ratio < 1.0:
        sys.exit(f"make_meshes.py machine: --opening-ratio must be in (0, 1), got {a.opening_ratio}")
    # The plates reach back to x = -travel so that, advanced by
    # `travel`, they still line the tunnel from the left boundary (x = 0).
    x_end = -abs(a.travel)
    cutter = [((xf, zc + lo), (xf, zc + hi))
              for lo, hi in cutterhead_solids(a.diameter, a.opening_ratio, a.n_openings)]
    bulkhead = [((xb, zc - r), (xb, zc + r))]
    if not a.shield_length:
        # one pair of plates, shield and lining alike
        shield = [((x_end, zc + r), (xf, zc + r)), ((x_end, zc - r), (xf, zc - r))]
        return {"shield": shield, "cutterhead": cutter, "bulkhead": bulkhead}
    # shield plates over the machine, lining plates behind its tail (a
    # separate mesh, so that fix tunnel_advance can keep it still)
    x_tail = xf - a.shield_length
    if a.shield_length < a.chamber_length or x_tail <= x_end:
        sys.exit(f"make_meshes.py machine: --shield-length {a.shield_length} must cover the chamber "
                 f"({a.chamber_length}) and end before the lining's end at x {x_end:g}")
    shield = [((x_tail, zc + r), (xf, zc + r)), ((x_tail, zc - r), (xf, zc - r))]
    # the lining sits --lining-inset inside the shield's radius: two coplanar
    # meshes meeting edge to edge would both push a disc on the seam (wall/gran
    # merges contacts within a mesh, not across meshes); an inset far larger
    # than a contact's overlap, far smaller than a disc, leaves the seam to
    # the shield's edge alone
    ri = r - a.lining_inset
    lining = [((x_end, zc + ri), (x_tail, zc + ri)), ((x_end, zc - ri), (x_tail, zc - ri))]
    return {"shield": shield, "lining": lining, "cutterhead": cutter, "bulkhead": bulkhead}


def write_segments(path, parts, what):
    """The segments as fix wall/disc2d reads them: part x0 z0 x1 z1 [m]."""
    lines = [f"# part x0 z0 x1 z1 [m], drawn by meshes/make_meshes.py {what}"]
    for name, segs in parts.items():
        for (x0, z0), (x1, z1) in segs:
            lines.append("%s %.12e %.12e %.12e %.12e" % (name, x0, z0, x1, z1))
    path.write_text("\n".join(lines) + "\n")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    for name in ("box", "machine"):
        p = sub.add_parser(name)
        p.add_argument("--out", required=True, type=pathlib.Path)
        p.add_argument("--max-segment", type=float, default=0.01,
                       help="[m] longest element along a wall (2 triangles each)")
        p.add_argument("--half-thickness", type=float, default=0.004,
                       help="[m] half width of the wall strips across the slab (centres are on y = 0)")
    b = sub.choices["box"]
    b.add_argument("--width", type=float, required=True, help="[m]")
    b.add_argument("--height", type=float, required=True, help="[m] ground height")
    b.add_argument("--wall-height", type=float, default=1.0, help="side walls, in ground heights")
    m = sub.choices["machine"]
    m.add_argument("--diameter", type=float, default=0.3, help="[m] tunnel diameter")
    m.add_argument("--ground-height", type=float, default=2.0, help="[m]")
    m.add_argument("--depth-ratio", type=float, default=3.0, help="axis depth / diameter")
    m.add_argument("--embed", type=float, default=0.3, help="[m] initial cutterhead position")
    m.add_argument("--chamber-length", type=float, default=0.1, help="[m]")
    m.add_argument("--travel", type=float, default=3.1, help="[m] how far the machine may advance (the plates reach back to x = -travel)")
    m.add_argument("--shield-length", type=float, default=0.0,
                   help="[m] shield plates from the face back; behind them lining.stl (0: one pair of plates)")
    m.add_argument("--lining-inset", type=float, default=0.0,
                   help="[m] lining radius below the shield's (with --shield-length)")
    m.add_argument("--opening-ratio", type=float, default=0.53)
    m.add_argument("--openings", default="3",
                   help="number of slots in the cutterhead, or auto: the most slots, at least 1, whose width "
                        "is at least --min-slot x --d50")
    m.add_argument("--d50", type=float, default=0.0, help="[m] median disc diameter (for auto and slots.in)")
    m.add_argument("--dmax", type=float, default=0.0,
                   help="[m] largest disc diameter: a narrower slot is refused (0: not checked)")
    m.add_argument("--min-slot", type=float, default=6.0,
                   help="narrowest slot auto allows, in d50 (discs arch across narrower ones)")
    a = ap.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    if a.what == "box":
        meshes = box_segments(a.width, a.height, a.wall_height)
    else:
        a.n_openings, slot = choose_openings(a)
        meshes = machine_segments(a)
        write_slots(a.out / "slots.in", a.n_openings, slot, a)
    for name, segs in meshes.items():
        write_stl(a.out / f"{name}.stl", name, segs, a.half_thickness, a.max_segment)
    written = [str(a.out / f"{n}.stl") for n in meshes]
    if a.what == "machine":
        write_segments(a.out / "segments.txt", meshes, "machine at advance 0")
    else:  # the container; the plate is the ground deck's moving mesh
        write_segments(a.out / "segments.txt", {k: v for k, v in meshes.items() if k != "plate"}, "box")
    written.append(str(a.out / "segments.txt"))
    print(" ".join(written))


if __name__ == "__main__":
    main()
