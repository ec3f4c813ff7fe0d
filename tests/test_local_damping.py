#!/usr/bin/env python3
"""fix local_damping (doc/fix_local_damping.md) on single discs, without
contact damping (tests/decks/damped_discs.in, one run):
1. a disc on a frictionless floor under gravity, released at rest from
   1.5 m g / kn overlap, is a linear oscillator about the equilibrium overlap
   m g / kn.  With F = -k u, the damped force is -k (1 + alpha) u while the
   disc moves away from equilibrium and -k (1 - alpha) u while it returns,
   so energy over a half period gives
       |u_next| / |u| = sqrt((1 - alpha) / (1 + alpha)),
       half period = pi/2 (1/w- + 1/w+),  w+- = sqrt(k (1 +- alpha) / m);
   checked for alpha 0 (the control: no decay), 0.1, 0.3, 0.7 within 1 %;
2. a disc at rest at the equilibrium overlap stays there: the force stays
   round-off and the position does not move (alpha 0.7);
3. free flight: gravity is damped like any force (PFC damps the whole
   unbalanced force): falling, vz(t) = -v0 - g (1 - alpha) t; rising,
   vz(t) = v0 - g (1 + alpha) t; vx (no force) unchanged;
4. torque: a disc sliding with no spin on a floor of friction mu (Coulomb,
   force and torque constant while it slides): the spin-up is (1 - alpha)
   and the slow-down (1 + alpha) times those of the undamped disc;
5. out-of-plane components stay exactly zero.
On 2 ranks each rank holds one disc of every case (the two discs of a case
must agree exactly)."""
import math
import re

from epb_testlib import ROOT, check, close, deck_defaults, main_np, run, thermo_blocks

NP = main_np()
RHO, KN, T, D50 = deck_defaults("rho", "kn", "thickness", "d50")
G = 98.1  # tests/decks/damped_discs.in's g
ALPHAS = {"0": 0.0, "1": 0.1, "3": 0.3, "7": 0.7}
STEPS = 4000


def extrema(t, u):
    """Times and values of the local extrema of a sampled curve, the first
    sample included (released at rest), each refined by a parabola."""
    out = [(t[0], u[0])]
    for i in range(1, len(u) - 1):
        a, b, c = u[i - 1], u[i], u[i + 1]
        if (b - a) * (c - b) < 0:
            den = a - 2 * b + c
            s = 0.5 * (a - c) / den if den else 0.0
            out.append((t[i] + s * (t[1] - t[0]), b - 0.25 * (a - c) * s))
    return out


def main():
    _, text = run(ROOT / "tests/decks/damped_discs.in", {"steps": STEPS}, np=NP)
    if NP == 2:
        grid = re.search(r"(\d+) by (\d+) by (\d+) MPI processor grid", text)
        check(grid is not None and grid.groups() == ("2", "1", "1"), "processor grid", "2 by 1 by 1",
              grid.groups() if grid else None)
        nlocal = re.search(r"Nlocal:\s+\S+ ave (\S+) max (\S+) min", text)
        check(float(nlocal.group(2)) == 9, "discs on the rank holding fewest", "9 of 18", nlocal.group(2))
    b = thermo_blocks(text)[-1]
    t = b["t"]
    r = D50 / 2
    m = RHO * math.pi * r * r * T
    d_eq = m * G / KN
    w = math.sqrt(KN / m)

    for key, alpha in ALPHAS.items():
        hi, lo = b[f"ov{key}"], b[f"ovlo{key}"]
        check(hi == lo, f"alpha {alpha}: the two discs' overlaps (one per rank on 2)", "identical",
              max(abs(x - y) for x, y in zip(hi, lo)))
        ext = extrema(t, [o - d_eq for o in hi])
        check(len(ext) >= 6, f"alpha {alpha}: extrema of the oscillation in {STEPS} steps", ">= 6", len(ext))
        ratio = math.sqrt((1 - alpha) / (1 + alpha))
        half = 0.5 * math.pi * (1 / (w * math.sqrt(1 - alpha)) + 1 / (w * math.sqrt(1 + alpha)))
        for j in range(1, len(ext)):
            (t0, u0), (t1, u1) = ext[j - 1], ext[j]
            check(u0 * u1 < 0, f"alpha {alpha}: extrema {j - 1} and {j} lie either side of equilibrium [m]",
                  "opposite signs", (u0, u1))
            close(f"alpha {alpha}: amplitude ratio over half period {j}", abs(u1 / u0), ratio, 0.01)
            close(f"alpha {alpha}: half period {j} [s]", t1 - t0, half, 0.01)
        check(min(hi) > 0, f"alpha {alpha}: the disc stays in contact (smallest overlap > 0) [m]", "> 0",
              min(hi))

    # 2. at rest at equilibrium
    check(max(b["rest[2]"]) < 1e-9 * m * G, "at rest: largest |fz| over the run [N]", "< 1e-9 m g",
          max(b["rest[2]"]))
    drift = max(abs(o - d_eq) for o in b["rest[1]"])
    check(drift < 1e-6 * d_eq, "at rest: largest move off the equilibrium overlap [m]", "< 1e-6 m g / kn",
          drift)

    # 3. free flight, alpha 0.3 (the closed form of velocity Verlet: exact up to round-off)
    a3, v0 = 0.3, 0.5
    tn = t[-1]
    for name, want in (("fall[2]", -v0 - G * (1 - a3) * tn), ("rise", v0 - G * (1 + a3) * tn)):
        got = b[name][-1]
        check(abs(got - want) < 1e-9 * G * tn, f"free flight {name}: vz after {STEPS} steps [m/s]",
              f"{want:.12g} (+/- 1e-9 g t)", f"{got:.12g}")
    check(all(v == 0.5 * v0 for v in b["fall[1]"]), "free flight: vx with no force [m/s]", "0.25 throughout",
          sorted(set(b["fall[1]"]))[:3])

    # 4. torque and friction force damped alike, between steps 1000 and the end
    i = 1000
    spin0 = b["s0[2]"][-1] - b["s0[2]"][i]
    spin3 = b["s3[2]"][-1] - b["s3[2]"][i]
    slow0 = b["s0[1]"][i] - b["s0[1]"][-1]
    slow3 = b["s3[1]"][i] - b["s3[1]"][-1]
    check(b["s3[1]"][-1] - r * b["s3[2]"][-1] > 0 and b["s0[1]"][-1] - r * b["s0[2]"][-1] > 0,
          "sliding discs still slip at the end (vx - r omega_y > 0)", True, True)
    for what, got, want in (("spin-up (torque)", spin3 / spin0, 1 - a3),
                            ("slow-down (friction force)", slow3 / slow0, 1 + a3)):
        check(abs(got - want) < 1e-6, f"sliding, steps {i}-{STEPS}: {what}, damped / undamped",
              f"{want:g} +/- 1e-6", f"{got:.9f}")

    # 5. out of plane
    check(max(b["oop"]) == 0.0, "out-of-plane |y|+|vy|+|fy|+|omega_x|+|omega_z|+|tq_x|+|tq_z|, all discs",
          "exactly 0", max(b["oop"]))


if __name__ == "__main__":
    main()
