#!/usr/bin/env python3
"""Numerical stability on stiff cases, on the real engine:

  energy  a closed elastic system (tests/decks/elastic_gas.in: no friction, no
          damping, no walls, no gravity) at kn x1, x10 and x100 of Table 1:
          the kinetic energy's linear trend over ~40 collisions per particle
          stays within 0.5 % of its mean, no NaN; a time step above the
          guard's limit is refused with a one-line error
  stiff   the slump (tiny column) and the tunnel (tiny ground, face 0.3 ->
          0.35 m) at kn x10, x100, x1000, the shear test (tiny specimen,
          short) at x10, x100,
          each stage cut to the same simulated time at every stiffness: dt
          follows from kn
          (decks/common/slab.in), nothing explodes: largest particle speed
          bounded by the free-fall speed of the column, final overlaps small,
          no particle lost, no NaN; the slumped height within 2 d50 of the x1
          run, the shear servo still holds the normal stress

  test_stability.py {energy|stiff} --np N [--ground DIR]
"""
import math
import pathlib
import sys

import numpy as np

from epb_testlib import (DECKS, POST, ROOT, check, deck_defaults, history, main_np, make_packing, run, servo_spread,
                         thermo_blocks, workdir)

sys.path.insert(0, str(POST))
import epb_post  # noqa: E402
import shear_results  # noqa: E402
import slump_results  # noqa: E402

NP = main_np()
MODE = next(a for a in sys.argv[1:] if a in ("energy", "stiff"))
KN, KT, G = deck_defaults("kn", "kt", "g")  # the slump's g: decks/common/slab.in's


def finite_table(blocks, what):
    vals = np.array([v for b in blocks for c in b.values() for v in c], dtype=float)
    check(bool(np.isfinite(vals).all()), f"every thermo value finite ({what})", "no NaN/inf",
          f"{int((~np.isfinite(vals)).sum())} non-finite")


def energy():
    out = workdir("energy")
    data = out / "gas.data"
    # 250 discs in 0.2 x 0.2 m: a solid fraction of about 0.3, a dilute gas
    make_packing(data, x0=0, x1=0.2, z0=0, z1=0.2, box="0 0.2 -0.01 0.01 0 0.2", count=250, seed=3)
    for factor in (1, 10, 100):
        steps = int(200000 * math.sqrt(factor))  # the same 0.44 s of simulated time at every stiffness
        _, text = run(ROOT / "tests/decks/elastic_gas.in",
                      {"data": data, "steps": steps, "kn": KN * factor, "kt": KT * factor}, np=NP, cwd=out)
        blocks = thermo_blocks(text)
        finite_table(blocks, f"kn x{factor}")
        b = blocks[-1]
        t, e = np.array(b["Step"]), np.array(b["e_kin"])
        slope = np.polyfit(t, e, 1)[0]
        drift = float(slope * (t[-1] - t[0]) / e.mean())
        check(abs(drift) < 5e-3, f"kinetic energy trend over the run / mean, elastic gas, kn x{factor}",
              "within +/-0.5 %", f"{drift:+.3%}")
        n = len(e) // 10
        ends = float(e[-n:].mean() / e[:n].mean() - 1.0)
        check(abs(ends) < 1e-2, f"mean kinetic energy, last tenth against first tenth, kn x{factor}",
              "within +/-1 % (contacts store part of it at any moment)", f"{ends:+.3%}")
    # a time step the guard must refuse: dt_frac 0.5 gives dt/sqrt(m_min/kn) = 0.5 > fmax 0.3
    rc, text = run(ROOT / "tests/decks/elastic_gas.in", {"data": data, "steps": 10, "dt_frac": 0.5},
                   np=NP, cwd=out, expect_ok=False)
    line = next((l for l in text.splitlines() if "ERROR" in l), "")
    check(rc != 0 and "timestep_guard" in line, "dt_frac 0.5 refused by fix timestep_guard",
          "non-zero exit, ERROR naming timestep_guard", f"rc {rc}: {line.strip()}")


def max_overlap(p):
    """Largest overlap between two discs, over the smaller radius."""
    x, z, r = p["x"], p["z"], p["radius"]
    dx = x[:, None] - x[None, :]
    dz = z[:, None] - z[None, :]
    gap = np.sqrt(dx * dx + dz * dz) - (r[:, None] + r[None, :])
    np.fill_diagonal(gap, np.inf)
    return float(max(0.0, -gap.min()) / r.min())


def stiff():
    heights = {}
    for factor in (1, 10, 100, 1000):
        out = workdir(f"slump_kn{factor}")
        _, text = run(DECKS / "slump/in.slump",
                      {"out": out, "mu_soil": 0.5, "col_width": 0.04, "col_height": 0.08, "floor": 0.4,
                       "lift_speed": 0.5, "kn": KN * factor, "kt": KT * factor, "python": sys.executable,
                       # the same 0.2 s at most per settling stage at every stiffness (steps grow as sqrt(kn))
                       "settle_max": 10},
                      np=NP, cwd=out, timeout=1200)
        blocks = thermo_blocks(text)
        finite_table(blocks, f"slump kn x{factor}")
        n0, n1 = blocks[0]["Atoms"][0], blocks[-1]["Atoms"][-1]
        check(n0 == n1, f"particles at the end of the slump, kn x{factor}", f"{n0:g} (none lost)", f"{n1:g}")
        vmax = max(v for b in blocks if "vmax" in b for v in b["vmax"])
        bound = 2.0 * math.sqrt(2.0 * G * 0.16) + 0.5  # free fall from the wall height, plus the wall speed
        check(vmax < bound, f"largest particle speed in the slump, kn x{factor} [m/s]", f"< {bound:.2f}",
              f"{vmax:.3f}")
        p = epb_post.read_dump(out / "slump.dump")
        ov = max_overlap(p)
        check(ov < 0.01, f"largest final overlap / smallest radius, slump kn x{factor}", "< 1 %", f"{ov:.2e}")
        s, *_ = slump_results.summarize(out)
        heights[factor] = s["height_d50"]
    for factor in (10, 100, 1000):
        check(abs(heights[factor] - heights[1]) <= 2.0, f"slumped height, kn x{factor} against x1 [d50]",
              f"{heights[1]:.2f} +/- 2", f"{heights[factor]:.2f}")
    # shear at x1000 is not run: a servo that stays stable on a stiffer
    # specimen must slow down as 1/sqrt(kn) (deck in.shear), so consolidating
    # the specimen costs kn x the steps (x1000: 1000x the x1 consolidation)
    # and so must the shear: the specimen dilates at a rate proportional to
    # the shear rate, and a platen slowed as 1/sqrt(kn) that is sheared at
    # the x1 rate trails the dilation (kn x100 at 0.5 m/s: a steady 19 %
    # above the set stress, std 4 %; at 0.05 m/s 1.9 %, std 0.3 %)
    for factor in (10, 100):
        out = workdir(f"shear_kn{factor}")
        _, text = run(DECKS / "shear/in.shear",
                      {"out": out, "mu_soil": 0.5, "width": 0.1, "height": 0.05, "shear_strain": 0.03,
                       "shear_rate": 0.5 / math.sqrt(factor), "gain": 0.5, "kn": KN * factor, "kt": KT * factor,
                       "settle_max": 40, "python": sys.executable}, np=NP, cwd=out, timeout=1200)
        blocks = thermo_blocks(text)
        finite_table(blocks, f"shear kn x{factor}")
        n0, n1 = blocks[0]["Atoms"][0], blocks[-1]["Atoms"][-1]
        check(n0 == n1, f"particles at the end of the shear test, kn x{factor}", f"{n0:g} (none lost)", f"{n1:g}")
        vmax = max(v for b in blocks if "vmax" in b for v in b["vmax"])
        # while consolidating, the servo drives the platen at up to gain x (relative stress error <= 1)
        # = 0.5 m/s into the loose specimen (no gravity): a disc struck by it leaves at up to twice that
        check(vmax < 4 * 0.5, f"largest particle speed in the shear test, kn x{factor} [m/s]",
              "< 2.0 (4 x the platen's largest speed)", f"{vmax:.3f}")
        _, h = shear_results.summarize(out)
        sig = h["sigma_n"][len(h["sigma_n"]) // 2:]
        dev = float(abs(sig.mean() - 1e5) / 1e5)
        check(dev < 0.1, f"mean normal stress over the second half, shear kn x{factor} (relative error)",
              "< 10 % of 1e5 Pa", f"{dev:.3%}")


    if "--ground" in sys.argv:
        ground = pathlib.Path(sys.argv[sys.argv.index("--ground") + 1]).resolve()
        tunnel_stiff(ground)
        tunnel_stiff_epb(ground)


def tunnel_stiff(ground):
    """The tunnel on the tiny ground (made at Table 1's kn) driven at kn x10,
    x100, x1000: the ground releases the energy its overlaps hold in the
    stiffer springs while the machine advances; bounded speeds, exact
    bookkeeping, no NaN, or (where discs are thrown out of the box) a stop
    that names the lost particles."""
    for factor in (10, 100, 1000):
        out = workdir(f"tunnel_kn{factor}")
        rc, text = run(DECKS / "tunnel/in.tunnel",
                       {"scene": "tiny", "ground": ground, "out": out, "speed": 0.4, "chamber_length": 0.25,
                        "milestones": 0.35, "last_milestone": 0.35, "mu_cond": 0.1, "kn": KN * factor,
                        "kt": KT * factor, "python": sys.executable, "progress": 10000000}, np=NP, cwd=out,
                       timeout=1200, expect_ok=False)
        if rc != 0:
            # the released energy may throw discs out of the box: that must stop
            # the run, naming the loss (fix chamber_delete), never pass silently
            line = next((l.strip() for l in text.splitlines() if l.startswith("ERROR")), "(no ERROR line)")
            check("left the simulation box" in line, f"tunnel kn x{factor} stopped: the error names the lost particles",
                  "ERROR: fix chamber_delete ...: N particle(s) left the simulation box", line)
            continue
        blocks = thermo_blocks(text)
        finite_table(blocks, f"tunnel kn x{factor}")
        h = epb_post.read_csv(out / "history.csv")
        bad = int((h["accounted"] != h["initial"]).sum())
        check(bad == 0, f"history rows where present + removed != initial, tunnel kn x{factor} (of {len(h['initial'])})",
              0, bad)
        vmax = max(v for b in blocks if "vmax" in b for v in b["vmax"])
        # The ground was settled with 1/factor of these springs: its contacts
        # keep their overlaps delta = F / kn, which now store factor x the
        # energy, released as speed (physics, not instability).  Bound: a disc
        # at the base (contact force F = sigma_v d50 t, sigma_v the geostatic
        # stress there) with four such contacts, 1/2 (factor kn) delta^2 each,
        # all turned into its kinetic energy; plus 10x the advance rate.  A
        # numerical blow-up grows without bound (NaN or km/s).
        sc = epb_post.read_scene(out)
        g, rho, t = deck_defaults("g", "rho", "thickness", scene="tiny")
        force = rho / 1.196 * g * sc["surface_z"] * sc["d50"] * t
        m50 = rho * math.pi * (sc["d50"] / 2) ** 2 * t
        energy = 4 * 0.5 * factor * KN * (force / KN) ** 2
        bound = math.sqrt(2 * energy / m50) + 10 * 0.4
        check(vmax < bound, f"largest particle speed, tunnel kn x{factor} on a ground settled at x1 [m/s]",
              f"< {bound:.2f} (its stored elastic energy released, plus 10x the advance rate)", f"{vmax:.3f}")


def tunnel_stiff_epb(ground):
    """The epb servo where the numerics are hard: the tiny drive with
    frictionless conditioning at kn x1, x10, x100, the target the x1 run's
    support ratio 0.25 of sigma_h0 given to all three (a ground settled at
    x1 read through stiffer springs shows a stress it does not carry).  The
    chamber's pressure, from the first removal on, must average within
    0.6-1.5 x its target, every quarter of the drive within 0.4-2.5 x, and
    its RMS relative deviation over the second half be at most 3 x the first
    half's: the tiny chamber's pressure is a few contacts' (spikes of several
    times the mean), so a stable servo's spread stays of the same order; an
    unstable one grows without bound.  Each run's figures are printed."""
    target = None
    for factor in (1, 10, 100):
        out = workdir(f"tunnel_epb_kn{factor}")
        extra = {"support_ratio": 0.25} if target is None else {"epb_pressure": target}
        run(DECKS / "tunnel/in.tunnel",
            {"scene": "tiny", "ground": ground, "out": out, "speed": 0.4, "chamber_length": 0.25, "milestones": 0.6,
             "last_milestone": 0.6, "mu_cond": 0, "kn": KN * factor, "kt": KT * factor, "history_dx": 0.0005,
             "python": sys.executable, "progress": 10000000, **extra}, np=NP, cwd=out, timeout=1200)
        if target is None:
            target = epb_post.read_scene(out)["p_target"]
        rows = history(out)
        bad = sum(r["accounted"] != r["initial"] for r in rows)
        check(bad == 0, f"history rows where present + removed != initial, epb kn x{factor}", 0, bad)
        spread = servo_spread(rows)
        check(spread is not None, f"removal under epb, kn x{factor}", "begun (the chamber reached its target)",
              "begun" if spread else "never")
        mean, first, second = spread
        begun = [r["chamber_pressure"] / r["target_pressure"] for r in rows if r["removed_area"] > 0]
        q = len(begun) // 4
        quarters = [sum(begun[k * q:(k + 1) * q]) / q for k in range(4)]
        print(f"epb kn x{factor}: target {target:.4g} Pa, mean p / target {mean:.3f}, quarters "
              + ", ".join(f"{x:.2f}" for x in quarters) + f", RMS relative deviation {first:.2f} then {second:.2f}")
        check(0.6 <= mean <= 1.5, f"mean chamber pressure / target from the first removal, kn x{factor}", "0.6-1.5",
              f"{mean:.3f}")
        check(all(0.4 <= x <= 2.5 for x in quarters), f"chamber pressure / target by quarter, kn x{factor}",
              "each within 0.4-2.5", ", ".join(f"{x:.2f}" for x in quarters))
        check(second <= 3 * first, f"RMS deviation of the chamber pressure, second half against first, kn x{factor}",
              f"<= 3 x {first:.2f}", f"{second:.2f}")


if __name__ == "__main__":
    {"energy": energy, "stiff": stiff}[MODE]()
