#!/usr/bin/env python3
"""Extreme cases: each runs with its physical outcome
checked, or is refused with a one-line error naming the deck or fix, the
argument and the value.

  slump   on a tiny column: friction 0 and 1 (friction 1 stands at least as
          high as friction 0, which spreads to <= 3 d50); gravity 100 g gives
          the 1 g height within 2 d50 (a slump of stiff grains has no
          length scale from g); gravity 0 refused; a single disc comes to
          rest on the floor at z = r; a narrow grading (7.5-7.7 mm) and a wide
          one (3-12 mm) run on the deck's time step; a 1-12 mm grading on the
          6 mm disc's time step is refused by fix timestep_guard
  tunnel  on the tiny ground: advance at 10x the paper's rate; an over-full
          chamber (nothing removed); removal asked
          for 5x what the face sweeps (the chamber runs dry: removal is
          supply-limited, every particle counted); a conditioning cap far
          deeper than the box (it fills the face's height
          ahead, nothing above or below); a stalled machine (speed 0) refused by the
          deck; a target beyond the box refused by fix tunnel_advance;
          the machine placed into the soil without clearing its footprint
          (clear no: particles overlap the walls at start) stays bounded

  test_extreme.py {slump|tunnel} --np N [--ground DIR]
"""
import math
import pathlib
import sys

import numpy as np

from epb_testlib import DECKS, POST, check, history, main_np, run, servo_spread, thermo_blocks, workdir

sys.path.insert(0, str(POST))
import epb_post  # noqa: E402
import slump_results  # noqa: E402

NP = main_np()
MODE = next(a for a in sys.argv[1:] if a in ("slump", "tunnel"))
COLUMN = {"col_width": 0.04, "col_height": 0.08, "floor": 0.4, "lift_speed": 0.5, "settle_max": 20,
          "python": sys.executable}


def deck_case(deck, defaults, name, expect_ok, extra):
    """One run of `deck` with the scene's defaults and this case's changes."""
    out = workdir(f"{pathlib.Path(deck).parent.name}_{name}")
    rc, text = run(DECKS / deck, dict(defaults, out=out, **extra), np=NP, cwd=out, timeout=900,
                   expect_ok=expect_ok)
    return out, rc, text


def slump_run(name, expect_ok=True, **extra):
    return deck_case("slump/in.slump", COLUMN, name, expect_ok, extra)


def first_error(text):
    return next((l.strip() for l in text.splitlines() if l.startswith("ERROR")), "(no ERROR line)")


def refused(what, rc, text, words):
    line = first_error(text)
    check(rc != 0 and all(w in line for w in words), what, "non-zero exit, ERROR with " + " / ".join(words),
          f"rc {rc}: {line}")


def slump():
    h = {}
    for name, extra in (("mu0", {"mu_soil": 0.0}), ("mu1", {"mu_soil": 1.0}), ("g1", {"mu_soil": 0.5}),
                        ("g100", {"mu_soil": 0.5, "g": 981.0})):
        out, _, text = slump_run(name, **extra)
        blocks = thermo_blocks(text)
        check(blocks[0]["Atoms"][0] == blocks[-1]["Atoms"][-1], f"particles kept, slump {name}",
              f"{blocks[0]['Atoms'][0]:g}", f"{blocks[-1]['Atoms'][-1]:g}")
        h[name], *_ = slump_results.summarize(out)
    check(h["mu0"]["height_d50"] <= 3.0, "slumped thickness, friction 0 [d50]", "<= 3", f"{h['mu0']['height_d50']:.2f}")
    check(h["mu1"]["height_d50"] >= h["mu0"]["height_d50"], "slumped height, friction 1 against 0 [d50]",
          f">= {h['mu0']['height_d50']:.2f}", f"{h['mu1']['height_d50']:.2f}")
    check(abs(h["g100"]["height_d50"] - h["g1"]["height_d50"]) <= 2.0, "slumped height at 100 g against 1 g [d50]",
          f"{h['g1']['height_d50']:.2f} +/- 2", f"{h['g100']['height_d50']:.2f}")
    _, rc, text = slump_run("g0", expect_ok=False, g=0)
    refused("gravity 0 in the slump deck refused", rc, text, ["deck slump", "'g'", "got '0'"])
    # one disc: a column just wide and tall enough for one 9 mm disc and the
    # packing's wall clearance (pitch/8 a side)
    out, _, _ = slump_run("single", col_width=0.012, col_height=0.0095, e_target=10.0)
    p = epb_post.read_dump(out / "slump.dump")
    check(len(p["x"]) == 1, "particles in the single-disc slump", 1, len(p["x"]))
    sag = float(p["radius"][0] - p["z"][0])
    # overlap under its own weight: m g / kn = rho pi r^2 t g / kn, about 5e-9 m
    check(0.0 <= sag < 1e-6, "single disc at rest: r - z (its overlap with the floor) [m]", "0 .. 1e-6",
          f"{sag:.3g}")
    narrow = "0.0075:0,0.0077:1"
    out, _, _ = slump_run("narrow", grading=narrow, dmin=0.0075, dmax=0.0077, d50=0.0076)
    s, *_ = slump_results.summarize(out)
    check(s["height_d50"] > 0, "narrow grading (7.5-7.7 mm) slumps to a finite height [d50]", "> 0",
          f"{s['height_d50']:.2f}")
    # the packing grid's pitch is the largest disc: loose columns keep the
    # many small discs of wide gradings within the grid's capacity.
    # 3-12 mm on the deck's 6 mm time step: dt / sqrt(m_min / kn) = 0.2 for the
    # 3 mm disc, inside the guard's 0.3: it runs
    out, _, text = slump_run("wide", grading="0.003:0,0.0076:0.5,0.012:1", dmax=0.012, e_target=2.0)
    blocks = thermo_blocks(text)
    check(blocks[0]["Atoms"][0] == blocks[-1]["Atoms"][-1], "particles kept, wide grading (3-12 mm)",
          f"{blocks[0]['Atoms'][0]:g}", f"{blocks[-1]['Atoms'][-1]:g}")
    s, *_ = slump_results.summarize(out)
    check(s["height_d50"] > 0, "wide grading (3-12 mm) slumps to a finite height [d50]", "> 0",
          f"{s['height_d50']:.2f}")
    # 1-12 mm on the 6 mm step: 0.6 for the 1 mm disc, beyond the guard's 0.3: refused
    _, rc, text = slump_run("wider", expect_ok=False, grading="0.001:0,0.0076:0.5,0.012:1", dmax=0.012,
                            e_target=8.0)
    refused("1-12 mm grading on the 6 mm disc's time step", rc, text, ["timestep_guard", "exceeds"])


GROUND = pathlib.Path(sys.argv[sys.argv.index("--ground") + 1]).resolve() if "--ground" in sys.argv else None
DRIVE = {"scene": "tiny", "ground": GROUND, "speed": 0.4, "chamber_length": 0.25, "openings": 1,
         "milestones": [0.4], "last_milestone": 0.4, "mu_cond": 0.1, "python": sys.executable,
         "progress": 100000}


def drive(name, expect_ok=True, **extra):
    return deck_case("tunnel/in.tunnel", DRIVE, name, expect_ok, extra)


def bookkeeping(out, name):
    rows = history(out)
    bad = [r for r in rows if r["accounted"] != r["initial"]]
    check(not bad, f"rows where present + removed != initial, {name} (of {len(rows)})", 0, len(bad))
    return rows


def tunnel():
    speed = 1.0  # 10x the paper's 0.1 m/s
    # under the default excavation, epb: frictionless conditioning and a
    # quarter of sigma_h0, which the tiny chamber reaches (at friction 0.1
    # and the full sigma_h0 its 2.5 d50 slot keeps the chamber short of it,
    # so nothing would be removed)
    out, _, text = drive("fast", speed=speed, mu_cond=0, support_ratio=0.25)
    rows = bookkeeping(out, "advance 1 m/s")
    vmax = max(v for b in thermo_blocks(text) if "vmax" in b for v in b["vmax"])
    check(vmax < 10 * speed, "largest particle speed at 1 m/s advance [m/s]", f"< {10 * speed:g}", f"{vmax:.3f}")
    check(rows[-1]["removed_area"] > 0, "area excavated at 1 m/s [m2]", "> 0", f"{rows[-1]['removed_area']:.3g}")
    # the default excavation, epb, at 10x the advance rate: the chamber
    # pressure about its target, stated; a servo gone unstable would grow
    # without bound (the tiny chamber's few contacts make it spiky)
    spread = servo_spread(rows)
    check(spread is not None, "removal under epb at 1 m/s", "begun", "begun" if spread else "never")
    print(f"epb at 1 m/s: mean p / target {spread[0]:.3f}, RMS relative deviation {spread[1]:.2f} then "
          f"{spread[2]:.2f}")
    check(spread[2] <= 3 * spread[1], "RMS deviation of the chamber pressure at 1 m/s, second half against first",
          f"<= 3 x {spread[1]:.2f}", f"{spread[2]:.2f}")

    out, _, _ = drive("overdraw", excavation="rate", removal_factor=5)
    rows = bookkeeping(out, "removal 5x the swept rate")
    last = rows[-1]
    amax = math.pi * 0.009 ** 2 / 4
    # the target runs 5x ahead of supply: removal is what entered (plus the
    # chamber's initial fill), far below the target, and never more
    check(last["removed_area"] < 0.6 * last["target_area"], "removed against target area, 5x overdraw [m2]",
          f"< 0.6 x {last['target_area']:.3g} (supply-limited)", f"{last['removed_area']:.3g}")
    imported = last["target_area"] / 5
    check(last["removed_area"] <= 3 * imported + 50 * amax, "removed area against the area the face swept [m2]",
          f"<= 3 x {imported:.3g} + the chamber's fill", f"{last['removed_area']:.3g}")

    # over-full chamber: nothing is removed (removal_factor 0); the chamber
    # packs, the face pushes harder, nothing is lost or blows up
    out, _, text = drive("overfull", excavation="rate", removal_factor=0)
    rows = bookkeeping(out, "no removal (over-full chamber)")
    check(rows[-1]["removed_area"] == 0.0, "area removed with removal_factor 0 [m2]", 0, rows[-1]["removed_area"])
    vmax = max(v for b in thermo_blocks(text) if "vmax" in b for v in b["vmax"])
    check(vmax < 10.0, "largest particle speed, over-full chamber [m/s]", "< 10", f"{vmax:.3f}")

    out, _, text = drive("huge_cap", cap_depth=100)
    p = epb_post.read_dump(out / "field_0.4.dump")
    sc = epb_post.read_scene(out)
    face = thermo_blocks(text)[-1]["tbm"][-1]
    # the cap never reaches beyond the face's height (fix region_friction): a cap
    # deeper than the box conditions the whole band |z - axis| < D/2 ahead
    band = (p["x"] > face + sc["d50"]) & (np.abs(p["z"] - sc["axis_z"]) < sc["diameter"] / 2 - sc["d50"])
    share = float(np.mean(p["type"][band] == 2)) if band.any() else 0.0
    check(share > 0.9, "share of the soil ahead of the face, within the face's height, conditioned; "
          "cap depth 100 m (beyond the box)", "> 0.9", f"{share:.3f} of {int(band.sum())}")
    outside = (p["x"] > face + sc["d50"]) & (np.abs(p["z"] - sc["axis_z"]) > sc["diameter"] / 2 + sc["d50"])
    check(int((p["type"][outside] == 2).sum()) == 0, "conditioned particles above or below the face's height", 0,
          int((p["type"][outside] == 2).sum()))

    # particles touching (overlapping) the machine at start: clear no keeps them
    # and the walls push them out over the first steps.  How hard depends on
    # the deepest overlap the ground happens to have with the plates (a disc
    # centred near a plate takes kn x its radius): on one tiny ground the
    # fastest disc reached 1.7 m/s, on another (another rank split of the
    # same deck) 34 m/s, and that disc flew out of the box.  Either outcome is
    # sound if it is stated: the run ends with exact bookkeeping and speeds
    # that decay, or the deck stops on the lost disc in one ERROR line; what
    # may not happen is a crash, a silent loss or a run that goes on wrong.
    out, rc, text = drive("noclear", expect_ok=False, clear="no")
    if rc == 0:
        bookkeeping(out, "machine placed into the soil (clear no)")
        vmax = [v for b in thermo_blocks(text) if "vmax" in b for v in b["vmax"]]
        check(vmax[-1] < 10.0, "last largest particle speed with the machine placed into the soil [m/s]", "< 10",
              f"{vmax[-1]:.3f}")
    else:
        refused("machine placed into the soil (clear no), a disc flung out of the box: the run stops on it", rc,
                text, ["fix chamber_delete", "left the simulation box", "lost, not excavated"])

    _, rc, text = drive("stall", expect_ok=False, speed=0)
    refused("stalled machine (speed 0) in the tunnel deck refused", rc, text, ["deck tunnel", "'speed'", "got '0'"])
    _, rc, text = drive("beyond", expect_ok=False, milestones=[9.0], last_milestone=9.0)
    # the deck refuses a target its lining (drawn to the box's left edge)
    # cannot follow, before fix tunnel_advance's own box check
    refused("machine target beyond the box refused", rc, text, ["deck tunnel", "'last_milestone'", "got '9.0'"])


if __name__ == "__main__":
    {"slump": slump, "tunnel": tunnel}[MODE]()
