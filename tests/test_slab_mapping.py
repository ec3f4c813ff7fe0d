#!/usr/bin/env python3
"""The quasi-2D slab reproduces the 2D disc model (doc/slab_mapping.md):
1. a head-on elastic collision of two d50 discs lasts pi*sqrt(m_eff/kn) for
   disc masses (rho pi r^2 t), within 2 %;
2. a column of discs settled in a frictionless container loads the base with
   the weight of its discs, within 1 %;
3. out-of-plane motion stays exactly zero.

split (test_slab_mapping.py split): two touching discs, one spinning and
sliding on the other (tests/decks/spin_split.in), on both contact paths:
1. 12 steps made as runs of 1, 2, 3 and 6 steps give the straight run's
   spins and velocity at every step, to the last digit: the disc inertia
   acts on the first half step of every run as on the others;
2. a centre 0.1 mm off the plane, within ytol, gives the run with the
   centre on the plane, to the last digit: it is moved onto the plane
   before the first force, where the disc kernel and the stock pair would
   see different slabs.

  test_slab_mapping.py [split] --np N"""
import math
import sys

from epb_testlib import (ROOT, check, close, deck_defaults, main_np, make_box, make_packing, run, thermo_blocks,
                         workdir)

NP = main_np()
RHO, KN, T = deck_defaults("rho", "kn", "thickness")


def collision():
    d, speed = 0.0076, 0.5
    _, text = run(ROOT / "tests/decks/collision.in",
                  {"diameter": d, "speed": speed, "steps": 2500, "dt_frac": 0.005}, np=NP)
    b = thermo_blocks(text)[-1]
    dt = b["dt_now"][0]
    steps_in_contact = sum(1 for o in b["overlap"] if o > 0.0)
    m_disc = RHO * math.pi * (d / 2) ** 2 * T
    close("total mass of the two particles [kg] (2 discs)", b["slab"][0], 2 * m_disc, 1e-9)
    t_expected = math.pi * math.sqrt((m_disc / 2) / KN)
    close("contact duration [s]", steps_in_contact * dt, t_expected, 0.02)
    # elastic and frictionless: the rebound speed equals the approach speed
    close("rebound speed [m/s]", -b["v1"][-1], speed, 0.01)


def column():
    wd = workdir("column")
    make_box(wd, 0.1, 0.5)
    make_packing(wd / "col.data", x0=0, x1=0.1, z0=0, z1=0.5, count=80, seed=3,
                 box="0 0.1 -0.0092 0.0092 0 0.5")
    _, text = run(ROOT / "tests/decks/column.in",
                  {"data": wd / "col.data", "meshdir": wd, "steps": 120000, "g": 98.1,
                   "damping": 0.5}, np=NP, cwd=wd)
    b = thermo_blocks(text)[-1]
    weight = b["weight"][-1]
    base = abs(b["base[3]"][-1])
    check(b["Atoms"][-1] == 80, "particles in the column", 80, b["Atoms"][-1])
    check(b["ke"][-1] < 1e-6 * weight * 0.5, "kinetic energy settled [J]", "< 1e-6 of weight x 0.5 m",
          b["ke"][-1])
    for col in ("ylo", "yhi", "oophi[1]", "oophi[2]", "oophi[3]", "ooplo[1]", "ooplo[2]", "ooplo[3]"):
        worst = max(abs(v) for v in b[col])
        check(worst == 0.0, f"out-of-plane {col} (y, |vy|, |omega_x|, |omega_z|)", "exactly 0", worst)
    close("base force per unit thickness [N/m] against disc weight", base / T, weight / T, 0.01)


def spin_rows(contact, **variables):
    """Every thermo row after step 0 of tests/decks/spin_split.in, as
    {step: (spin 1, spin 2, vx 1)} in the engine's %.17g text."""
    _, text = run(ROOT / "tests/decks/spin_split.in", dict(variables, contact=contact), np=NP)
    rows = {}
    for line in text.splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[0].isdigit() and int(parts[0]) > 0:
            rows[int(parts[0])] = tuple(parts[1:])
    return rows


def split():
    steps = 12
    for contact in ("fast", "stock"):
        straight = spin_rows(contact, pieces=1, piece=steps)
        check(sorted(straight) == list(range(1, steps + 1)), f"thermo rows of the straight run ({contact})",
              f"steps 1..{steps}", sorted(straight))
        spun = float(straight[steps][0])
        check(spun < 49.0, f"spin of the sliding disc after {steps} steps [rad/s] ({contact})",
              "< 49 (friction slows it from 50)", spun)
        for piece in (1, 2, 3, 6):
            pieces = spin_rows(contact, pieces=steps // piece, piece=piece)
            differ = [k for k in straight if pieces.get(k) != straight[k]]
            first = f"from step {differ[0]}: {pieces.get(differ[0])} against {straight[differ[0]]}" if differ else "none"
            check(not differ, f"steps whose spins or velocity differ, runs of {piece} step(s) against one run of "
                  f"{steps} ({contact} path, {NP} rank(s))", "none (every digit the same)", first)
        on_plane = spin_rows(contact, pieces=1, piece=3, ytol=2e-4)
        off_plane = spin_rows(contact, pieces=1, piece=3, ytol=2e-4, y1=1e-4)
        check(off_plane == on_plane, f"spins and velocity, a centre 0.1 mm off the plane within ytol against one on it "
              f"({contact} path, {NP} rank(s))", f"identical ({on_plane[3]} at step 3)", off_plane.get(3))


if __name__ == "__main__":
    if "split" in sys.argv[1:]:
        split()
    else:
        collision()
        column()
