#!/usr/bin/env python3
"""The tunnelling scene on the tiny ground (fixture of test_ground.py):

  invariants  machine advances exactly the set distance; exact particle
              bookkeeping (present + removed = initial) at every history row;
              balance holds the chamber within one disc of its
              fill at every removal, rate and solid remove their targets
              within one disc, the excavation ratio above 1.1 with rate; no
              particle centre inside the lining behind the bulkhead; the
              particles' VTK file, read by VTK, equals the text dump
              (prototype metres); the .pvd collections list every
              milestone's files
  ranks       1 and 2 ranks: particle counts within 3 at every row, exact
              bookkeeping on both, displacement histories within 0.1 d50
  split       the same for 2 and 4 ranks split by fix rank_split (-var split
              balanced), and their particle shares near equal
  epb         the default excavation, epb: the ground's stress measured
              before the machine is placed (sigma_v0 against the overburden,
              K0, the target in scene.csv and history.csv); the chamber
              pressure reaches its target and stays within a stated band of
              it; a lower support ratio removes more; exact bookkeeping
  restart     stopping at 0.45 m with a restart file and resuming to 0.6 m
              gives the run that went straight through (chamber pressure
              included; the default excavation, epb, whose servo state is
              in the restart file)
  restart_pressure  the same in chamber_delete's pressure mode
  pressure    chamber_delete's pressure mode, asked for the face pressure,
              removes less than rate mode; asked for a thousandth of it, it
              removes more and holds a lower chamber pressure
  extend      a case finished at 0.45 m and driven on to 0.6 m keeps its
              tunnel lined back to the launch (no soil inside the lining)
  refusals    milestones beyond last_milestone or out of order, a point
              outside the ground, a refused mesh script, a ground of another
              scene (by its ground_info.csv; without one, by its width):
              one-line errors
  lining      with machine friction, a moving lining drags the soil over it
              forward; a still one (lining still) leaves that soil behind

  test_tunnel.py {invariants|epb|ranks|split|restart|restart_pressure|pressure|extend|lining|refusals} --np N --ground DIR
"""
import math
import pathlib
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np

from epb_testlib import DECKS, POST, check, deck_defaults, history, main_np, run, thermo_blocks, workdir

sys.path.insert(0, str(POST))
import epb_post  # noqa: E402
import epb_vtk  # noqa: E402

NP = main_np()
GROUND = pathlib.Path(sys.argv[sys.argv.index("--ground") + 1]).resolve()
MODE = sys.argv[1]
# a short, fast drive on the tiny scene: face from 0.3 to 0.6 m (prototype)
CASE = {"scene": "tiny", "ground": GROUND, "speed": 0.4, "chamber_length": 0.25, "openings": 1,
        "milestones": [0.45, 0.6], "last_milestone": 0.6, "mu_cond": 0.1, "python": sys.executable,
        "progress": 100000}


def drive(np=NP, **extra):
    out = workdir("tunnel")
    variables = dict(CASE, out=out, **extra)
    _, text = run(DECKS / "tunnel/in.tunnel", variables, np=np, cwd=out, timeout=900)
    return out, text


def invariants():
    """Excavation balance holds the chamber at its fill; rate and solid
    remove their prescribed areas; the bookkeeping and the geometry hold in
    every mode."""
    # history rows every 0.0002 m of prototype advance: more often than the
    # 50-step removals (0.00038 m here), so every removal's chamber area is read
    out, text = drive(history_dx=0.0002, excavation="balance")
    s = epb_post.read_scene(out)
    check(s["excavation"] == "balance", "the excavation asked for, in scene.csv", "balance", s["excavation"])
    final = thermo_blocks(text)[-1]
    face = final["tbm"][-1]
    target = 0.6 * s["lambda"]
    check(abs(face - target) <= 1e-12, "final face position [m]", f"{target:.9g} exactly", f"{face:.12g}")
    rows = bookkeeping(out, "balance")
    amax = math.pi * (0.009 / 2) ** 2
    fills = [float(l.split()[-4]) for l in text.splitlines() if "balance mode holds the chamber's fill" in l]
    check(len(fills) == 1, "lines reporting the chamber's fill", 1, len(fills))
    worst = max(abs(r["chamber_area"] - fills[0]) for r in rows)
    check(worst <= amax, f"largest |chamber area - fill {fills[0]:.4g}| after a removal [m2]",
          f"<= one 9 mm disc {amax:.3g}", f"{worst:.3g}")
    worst = max(abs(r["removed_area"] - r["target_area"]) for r in rows)
    check(worst <= amax, "largest |removed - imported| area over the drive [m2]", f"<= one 9 mm disc {amax:.3g}",
          f"{worst:.3g}")
    removed = rows[-1]["initial"] - rows[-1]["particles"]
    check(removed > 0 and rows[-1]["removed_area"] > 0, "particles excavated", "> 0", removed)
    check_excavation_ratio(rows, s)
    p = epb_post.read_dump(out / "field_0.6.dump")
    r_t = s["diameter"] / 2
    inside = (p["x"] < face - s["chamber"]) & (abs(p["z"] - s["axis_z"]) < r_t)
    check(int(inside.sum()) == 0, "particle centres inside the lining behind the bulkhead", 0, int(inside.sum()))
    cond = (p["type"] == 2)
    check(int(cond.sum()) > 0, "particles of the conditioned type in the zone", "> 0", int(cond.sum()))
    # zone membership is refreshed every 50 steps: allow that much advance
    slack = 50 * 2.3e-6 * 0.4
    zone_x = p["x"][cond]
    outside = int(((zone_x < face - s["chamber"] - slack) | (zone_x > face + s["cap_depth"] + slack)).sum())
    check(outside == 0, "conditioned particles outside bulkhead..cap tip", 0, outside)
    vtk_matches_dump(out, "0.6")
    pvd_lists_milestones(out, CASE["milestones"])
    # chamber_delete and region_friction check every 50 steps; a check that
    # removes nothing forces no neighbour build (each did, at every check)
    runs = [(int(s_), int(b)) for s_, b in re.findall(r"for (\d+) steps with \d+ atoms.*?\n(?:.*\n)*?Neighbor list builds = (\d+)", text)]
    steps = sum(s_ for s_, _ in runs)
    builds = sum(b for _, b in runs)
    check(steps > 0 and builds <= 0.5 * steps / 50, f"neighbour builds over the drive's {steps} steps ({NP} rank(s))",
          f"<= half the {steps // 50} checks", builds)
    # the prescribed rates: gross (speed x D) and solid ((1 - n) speed x D)
    for mode, per_metre, ratio_range in (("rate", s["diameter"], (1.1, 10.0)),
                                         ("solid", (1 - s["porosity"]) * s["diameter"], (0.0, 1.1))):
        out, _ = drive(excavation=mode)
        rows = bookkeeping(out, mode)
        worst = max(abs(r["removed_area"] - r["target_area"]) for r in rows)
        check(worst <= amax, f"largest |removed - target| area, mode {mode} [m2]", f"<= one 9 mm disc {amax:.3g}",
              f"{worst:.3g}")
        travel = rows[-1]["face_proto"] * s["lambda"] - s["embed"]
        d_travel = rows[-1]["target_area"] / per_metre
        check(abs(d_travel - travel) < 1e-9, f"target area / its area per metre against distance travelled [m], "
              f"mode {mode}", f"{travel:.9g}", f"{d_travel:.9g}")
        ratio = check_excavation_ratio(rows, s)
        lo, hi = ratio_range
        check(lo < ratio < hi, f"excavation ratio at the end, mode {mode}", f"in ({lo:g}, {hi:g})", f"{ratio:.4g}")


def epb():
    """The default excavation, epb, on the tiny scene, frictionless
    conditioning (the soil that passes its 2.5 d50 slot best).

    The ground's stress is measured before the machine is placed: sigma_v0
    must be the overburden, (1 - n) rho g times the axis depth, within 15 %
    (the band's discs carry the weight above them; n the band's planar
    porosity), K0 = sigma_h0 / sigma_v0 within (0.3, 2), and the target the
    ground's sigma_h0 times the support ratio, in scene.csv and in every
    history row.  The tiny chamber holds a few discs, so its pressure is a
    few contacts' (mostly 0, now and then several times its mean): the band
    is wide.  At support ratio 0.25 the chamber pressure, averaged over the
    last half of the drive, must lie within 0.5 to 2 times its target, and
    the removal must start only once the chamber has filled (its solid
    fraction at the first removal above the launch's).  A support ratio of
    0.25 must remove more than 1 (the servo acts in the right direction).
    Bookkeeping exact in both."""
    runs = {}
    for ratio in (1.0, 0.25):
        out, text = drive(mu_cond=0, support_ratio=ratio, history_dx=0.0005)
        s = epb_post.read_scene(out)
        s["_run"] = str(out)
        check(s["excavation"] == "epb", "the tunnel deck's default excavation (scene.csv)", "epb", s["excavation"])
        rows = bookkeeping(out, f"epb, support ratio {ratio:g}")
        runs[ratio] = (s, rows)
    s, rows = runs[1.0]
    rho, g = deck_defaults("rho", "g", scene="tiny")
    depth = s["surface_z"] - s["axis_z"]
    overburden = (1 - s["porosity"]) * float(rho) * float(g) * depth
    check(abs(s["sigma_v0"] / overburden - 1) <= 0.15, "sigma_v0 at the axis before the machine [Pa]",
          f"the overburden (1 - n) rho g z = {overburden:.4g} within 15 %", f"{s['sigma_v0']:.4g}")
    check(0.3 < s["K0"] < 2.0, "K0 = sigma_h0 / sigma_v0 of the tiny ground", "in (0.3, 2)", f"{s['K0']:.3g}")
    check(abs(s["K0"] - s["sigma_h0"] / s["sigma_v0"]) <= 1e-9 * s["K0"], "K0 in scene.csv",
          f"sigma_h0 / sigma_v0 = {s['sigma_h0'] / s['sigma_v0']:.9g}", f"{s['K0']:.9g}")
    for ratio, (sc, rr) in runs.items():
        want = ratio * sc["sigma_h0"]
        check(abs(sc["p_target"] - want) <= 1e-9 * want, f"p_target in scene.csv, support ratio {ratio:g} [Pa]",
              f"{want:.9g}", f"{sc['p_target']:.9g}")
        worst = max(abs(r["target_pressure"] - want) for r in rr)
        check(worst <= 1e-6 * want, f"largest |history target_pressure - p_target|, support ratio {ratio:g} [Pa]",
              "<= 1e-6 x target", f"{worst:.3g}")
    s, rows = runs[0.25]
    target = s["p_target"]
    late = [r["chamber_pressure"] for r in rows if r["face_proto"] > 0.45]
    mean = sum(late) / len(late)
    check(0.5 * target <= mean <= 2.0 * target, "mean chamber pressure over the last half, support ratio 0.25 [Pa]",
          f"within 0.5-2 x the target {target:.4g}", f"{mean:.4g} ({mean / target:.2f} x)")
    first = next(k for k, r in enumerate(rows) if r["removed_area"] > 0)
    check(rows[first]["chamber_solid"] > rows[0]["chamber_solid"],
          "chamber solid fraction at the first removal, against the launch's", f"> {rows[0]['chamber_solid']:.3f}",
          f"{rows[first]['chamber_solid']:.3f}")
    low, high = runs[0.25][1][-1]["removed_area"], runs[1.0][1][-1]["removed_area"]
    check(low > high, "area removed [m2], support ratio 0.25 against 1", f"> {high:.4g}", f"{low:.4g}")
    control_table(runs[0.25][0], rows)


def control_table(sc, rows):
    """post/chamber_control.py on the support-ratio-0.25 case: its windows'
    pressure over target is the history rows' mean in each window, and its
    cumulative excavation ratio is history.csv's at the end."""
    out = pathlib.Path(sc["_run"])
    table = workdir("control")
    p = subprocess.run([sys.executable, str(POST / "chamber_control.py"), str(out), "--window", "0.05", "--from-d",
                        "0.5", "--out", str(table)], capture_output=True, text=True)
    check(p.returncode == 0, "post/chamber_control.py exit status", 0, f"{p.returncode} {p.stderr[-300:]}")
    windows = epb_post.read_rows(table / "windows.csv")
    lo, hi = float(windows[0]["face_from_proto"]), float(windows[0]["face_to_proto"])
    sel = [r["chamber_pressure"] / r["target_pressure"] for r in rows if lo <= r["face_proto"] <= hi]
    want = sum(sel) / len(sel)
    got = float(windows[0]["pressure_over_target"])
    check(abs(got - want) <= 1e-3 * want, f"chamber_control's first window p / target ({lo:g}-{hi:g} m)",
          f"{want:.4g} (history.csv's rows)", f"{got:.4g}")
    case = epb_post.read_rows(table / "cases.csv")[0]
    want = rows[-1]["excavation_ratio"]
    got = float(case["excavation_ratio_cumulative"])
    check(abs(got - want) <= 1e-3 * want, "chamber_control's cumulative excavation ratio", f"{want:.4g}",
          f"{got:.4g}")


def bookkeeping(out, what):
    rows = history(out)
    bad = [r for r in rows if r["accounted"] != r["initial"]]
    check(not bad, f"rows where present + removed != initial (of {len(rows)}), {what}", 0, len(bad))
    return rows


def check_excavation_ratio(rows, s):
    """history.csv's excavation ratio is the removed area over the solid
    area the face swept, (1 - n) D x travel, n the deck's porosity."""
    last = rows[-1]
    travel = last["face_proto"] * s["lambda"] - s["embed"]
    want = last["removed_area"] / ((1 - s["porosity"]) * s["diameter"] * travel)
    check(abs(last["excavation_ratio"] - want) <= 1e-6 * want, "excavation ratio in history.csv at the end",
          f"removed / ((1 - n) D travel) = {want:.9g}", f"{last['excavation_ratio']:.9g}")
    return last["excavation_ratio"]


def pvd_lists_milestones(out, milestones):
    """vtk/particles.pvd, vtk/machine.pvd and vtk/forces.pvd list one file
    per milestone, at the face position as time, and VTK reads every file
    they list (tests/test_post_outputs.py opens them in ParaView)."""
    for stem in ("particles", "machine", "forces"):
        sets = ET.parse(out / f"vtk/{stem}.pvd").getroot().findall("./Collection/DataSet")
        times = [float(d.get("timestep")) for d in sets]
        check(times == [float(m) for m in milestones], f"times in vtk/{stem}.pvd", milestones, times)
        for d in sets:
            n = len(epb_vtk.read_vtk(out / "vtk" / d.get("file"))["points"])
            check(n > 0, f"points VTK reads from {d.get('file')} (listed in {stem}.pvd)", "> 0", n)


def compare(a, b, what, tol):
    """Exact comparison: same particle counts, chamber pressures and
    displacement histories."""
    ra, rb = history(a), history(b)
    check(len(ra) == len(rb), f"history rows ({what})", len(ra), len(rb))
    counts = sum(1 for x, y in zip(ra, rb) if x["particles"] != y["particles"])
    check(counts == 0, f"rows whose particle counts differ ({what})", 0, counts)
    first = next((x["face_proto"] for x, y in zip(ra, rb) if x["chamber_pressure"] != y["chamber_pressure"]), None)
    check(first is None, f"first face position [m] whose chamber pressure differs ({what})", "none",
          first)
    first = next((x["face_proto"] for x, y in zip(ra, rb) if x["chamber_area"] != y["chamber_area"]), None)
    check(first is None, f"first face position [m] whose chamber area differs ({what})", "none", first)
    first = next((x["face_proto"] for x, y in zip(ra, rb) if x["face_support"] != y["face_support"]), None)
    check(first is None, f"first face position [m] whose face support differs ({what})", "none", first)
    worst = max(abs(x[k] - y[k]) for x, y in zip(ra, rb) for k in ("ax", "az", "bx", "bz", "cx", "cz"))
    check(worst <= tol, f"largest difference of the A/B/C displacement histories [m] ({what})", f"<= {tol:g}",
          f"{worst:.3g}")


def compare_statistics(a, b, what, d50):
    """1 and 2 ranks sum contact forces in different orders; the round-off
    differences grow in a granular flow (seen from the first rows at 1e-16),
    so the runs agree in statistics, not digit for digit."""
    ra, rb = history(a), history(b)
    check(len(ra) == len(rb), f"history rows ({what})", len(ra), len(rb))
    dn = max(abs(x["particles"] - y["particles"]) for x, y in zip(ra, rb))
    check(dn <= 3, f"largest difference in particles present at a row ({what})", "<= 3", dn)
    for r in (ra[-1], rb[-1]):
        check(r["accounted"] == r["initial"], f"bookkeeping at the end ({what})", r["initial"], r["accounted"])
    for k in ("bz", "cx", "cz"):
        rms = (sum((x[k] - y[k]) ** 2 for x, y in zip(ra, rb)) / len(ra)) ** 0.5
        check(rms <= 0.1 * d50, f"RMS difference of history {k} [m] ({what})", f"<= 0.1 d50 = {0.1 * d50:.2g}",
              f"{rms:.3g}")


def pressure():
    """Pressure mode acts in the right direction.  The targets are set from the
    face pressure of a rate-mode run (cutterhead force over D x thickness),
    not from its chamber pressure: the tiny scene's chamber holds about six
    discs, and its mean pressure is a chaotic statistic (6.2e2 to 8.7e3 Pa over
    seven realizations that differ only in the neighbour skin, on 1 rank and
    on 2 alike; bench/chamber_spread.py), while the face pressure stays
    within 2.1e5 to 3.5e5 Pa.  Asked for the face pressure, the servo must hold
    soil back (remove less than rate mode); asked for a thousandth of it, it
    must remove more than that, and the chamber's mean pressure (over the
    second half of the drive) must be lower; bookkeeping stays exact."""
    rate_run, _ = drive(excavation="rate")
    s = epb_post.read_scene(rate_run)
    r = [x for x in history(rate_run) if x["face_proto"] > 0.45]
    p_face = sum(x["face_force"] for x in r) / len(r) / s["diameter"]  # per metre of slab (thickness 1)
    check(p_face > 0, "mean face pressure in rate mode [Pa]", "> 0", f"{p_face:.4g}")
    a_rate = history(rate_run)[-1]["removed_area"]
    got = {}
    for name, target in (("high", p_face), ("low", 1e-3 * p_face)):
        servo, _ = drive(excavation="pressure", chamber_pressure=target, pressure_gain=2)
        rows = history(servo)
        bad = [x for x in rows if x["accounted"] != x["initial"]]
        check(not bad, f"rows where present + removed != initial (pressure mode, target {target:.3g} Pa)", 0,
              len(bad))
        late = [x["chamber_pressure"] for x in rows if x["face_proto"] > 0.45]
        got[name] = (rows[-1]["removed_area"], sum(late) / len(late))
    check(got["high"][0] < a_rate, "area removed [m2], target = the face pressure, against rate mode",
          f"< {a_rate:.4g}", f"{got['high'][0]:.4g}")
    check(got["low"][0] > got["high"][0], "area removed [m2], target 1e-3 x against 1 x the face pressure",
          f"> {got['high'][0]:.4g}", f"{got['low'][0]:.4g}")
    check(got["low"][1] < got["high"][1], "mean chamber pressure [Pa], target 1e-3 x against 1 x the face pressure",
          f"< {got['high'][1]:.4g}", f"{got['low'][1]:.4g}")


# The rank tests drive with the prescribed (rate) excavation, whose removed
# count follows the advance to a particle: they compare what the ranks
# change, the force sums' order.  In balance mode the removal follows the
# chamber's inflow, which a round-off difference in the flow moves by a few
# discs more; balance's own invariants are checked on 2 ranks (invariants,
# restart).
PRESCRIBED_EXCAVATION = {"excavation": "rate"}


def ranks():
    one, _ = drive(np=1, **PRESCRIBED_EXCAVATION)
    two, _ = drive(np=2, **PRESCRIBED_EXCAVATION)
    compare_statistics(one, two, "1 against 2 ranks", epb_post.read_scene(one)["d50"])


def split():
    """fix rank_split (-var split balanced): on 2 ranks the tiny ground is cut
    along x (its shorter cell perimeter) into halves of equal counts, on 4
    into a 2 x 2 grid of near-equal counts (a product of x and z quantiles,
    not exact per cell); each run matches the 1-rank run in statistics, with
    exact bookkeeping, as the z split does (ranks)."""
    one, _ = drive(np=1, **PRESCRIBED_EXCAVATION)
    d50 = epb_post.read_scene(one)["d50"]
    for n, grid, spread in ((2, (2, 1, 1), 0.02), (4, (2, 1, 2), 0.10)):
        out, text = drive(np=n, split="balanced", **PRESCRIBED_EXCAVATION)
        lines = [l for l in text.splitlines() if l.startswith("fix rank_split:")]
        check(len(lines) == 1, f"rank_split report lines on {n} ranks", 1, len(lines))
        words = lines[0].split()
        got = tuple(int(words[i]) for i in (2, 4, 6))
        lo, hi, mean = float(words[-5]), float(words[-3]), float(words[-1])
        check(got == grid, f"grid on {n} ranks", " x ".join(map(str, grid)), " x ".join(map(str, got)))
        check((hi - lo) <= spread * mean, f"particles per rank after the split on {n} ranks, max - min",
              f"<= {spread:g} x mean {mean:.1f}", f"{hi - lo:.0f} (min {lo:.0f}, max {hi:.0f})")
        compare_statistics(one, out, f"1 rank against {n} ranks split balanced", d50)


def restart(**servo):
    straight, _ = drive(**servo)
    # same machine (same target, so the same meshes), stopped at 0.45 m
    part, _ = drive(milestones=[0.45], **servo)
    shutil.copy(part / "tunnel_end.restart", part / "mid.restart")
    # the machine's target comes from the deck; resume to the end
    _, text = run(DECKS / "tunnel/in.tunnel",
                  dict(CASE, out=part, resume=1, restart_file=part / "mid.restart", milestones="0.6", **servo),
                  np=NP, cwd=part, timeout=900)
    if NP == 1:
        compare(straight, part, "straight against stopped and resumed", 0.0)
    else:
        # on several ranks the restart deals the particles out in another
        # order, so the force sums round differently (1e-9 m seen at 0.6 m)
        # and the flow's chaos may grow that: same statistics, as for ranks
        compare_statistics(straight, part, "straight against stopped and resumed", epb_post.read_scene(straight)["d50"])


def machine_points(path):
    """The node x and z [prototype m] of a machine_<m>.vtp (post/write_pvd.py),
    read by VTK itself."""
    pts = epb_vtk.read_vtk(path)["points"]
    return pts[:, 0], pts[:, 2]


def vtk_matches_dump(out, milestone):
    """The particles' VTK file, read by VTK (as pyvista and ParaView read it),
    holds the same discs, positions and displacements as the text dump, in
    prototype metres (model / lambda)."""
    v = epb_vtk.read_vtk(out / f"vtk/particles_{milestone}.vtp")
    p = epb_post.read_dump(out / f"field_{milestone}.dump")
    lam = epb_post.read_scene(out)["lambda"]
    check(len(v["points"]) == len(p["id"]), f"discs in particles_{milestone}.vtp (read by VTK)",
          f"{len(p['id'])} as the dump", len(v["points"]))
    order = np.argsort(v["point_data"]["id"])
    same = np.array_equal(v["point_data"]["id"][order], p["id"])
    check(same, "disc ids in the VTK file", "the dump's", "same" if same else "differ")
    # written from the dump's numbers in double precision
    u = v["point_data"]["displacement"][order]
    worst = max(float(np.max(np.abs(v["points"][order, 0] - p["x"] / lam))),
                float(np.max(np.abs(v["points"][order, 2] - p["z"] / lam))),
                float(np.max(np.abs(u[:, 0] - p["v_ux"] / lam))),
                float(np.max(np.abs(u[:, 2] - p["v_uz"] / lam))))
    check(worst <= 1e-12, "largest |VTK - dump / lambda| over x, z, ux, uz [prototype m]", "<= 1e-12",
          f"{worst:.2g}")


def extend():
    """A finished case driven on to a farther target (post/run_demo.py does
    this) keeps its tunnel lined back to the launch: the meshes of a resumed
    run come from the restart file as first drawn, so the lining must have
    been drawn long enough.  Drawn for the first target alone, its rear entered
    the ground at face 0.6 m and the soil ran into the open tunnel."""
    short, _ = drive(milestones=[0.45], last_milestone=0.45)
    shutil.copy(short / "tunnel_end.restart", short / "end.restart")
    # its history as a deck before the columns after the step wrote it: the
    # resumed run goes on under the deck's header, the older rows given -1
    # in the new columns (decks/tunnel/history_resume.py)
    lines = (short / "history.csv").read_text().splitlines()
    new = lines[0].split(",")
    cut_at = new.index("step") + 1
    (short / "history.csv").write_text("\n".join(",".join(l.split(",")[:cut_at]) for l in lines) + "\n")
    _, text = run(DECKS / "tunnel/in.tunnel",
                  dict(CASE, out=short, resume=1, restart_file=short / "end.restart", milestones="0.6"),
                  np=NP, cwd=short, timeout=900)
    rows = history(short)
    head = (short / "history.csv").read_text().splitlines()[0].split(",")
    check(head == new, "history.csv's header after resuming an older deck's history", "the deck's", head[-4:])
    old = [r for r in rows if r["face_proto"] <= 0.45 + 1e-9]
    check(old and all(r["target_pressure"] == -1 and r["chamber_solid"] == -1 for r in old),
          "the older rows' new columns after the resume", f"-1 in all {len(old)}", "-1" if old else "no rows")
    steps = [r["step"] for r in rows]
    ok = steps == sorted(set(steps))
    check(ok, "history steps after the resume", "increasing, none twice", "so" if ok else "not")
    s = epb_post.read_scene(short)
    face = thermo_blocks(text)[-1]["tbm"][-1]
    check(abs(face - 0.6 * s["lambda"]) <= 1e-12, "face after the extension [m]", f"{0.6 * s['lambda']:.9g}",
          f"{face:.12g}")
    x, _ = machine_points(short / "vtk/machine_0.6.vtp")
    check(min(x) <= 0.0, "rear end of the lining at face 0.6 m [m] (the launch is x = 0)", "<= 0", f"{min(x):.4g}")
    # the first run stopped the machine at 0.45 m: its VTK file, kept by the
    # extension's post/write_pvd.py, says so
    v = epb_vtk.read_vtk(short / "vtk/machine_0.45.vtp")["cell_data"]["velocity"]
    check(float(abs(v).max()) == 0.0, "largest machine speed in vtk/machine_0.45.vtp after the extension [m/s]",
          "0 (stopped there by the first run)", f"{float(abs(v).max()):g}")
    p = epb_post.read_dump(short / "field_0.6.dump")
    inside = (p["x"] < face - s["chamber"]) & (abs(p["z"] - s["axis_z"]) < s["diameter"] / 2)
    check(int(inside.sum()) == 0, "particle centres inside the lining behind the bulkhead", 0, int(inside.sum()))
    rows = history(short)
    check(rows[-1]["accounted"] == rows[-1]["initial"], "present + removed at the end", rows[-1]["initial"],
          rows[-1]["accounted"])


def lining():
    """The lining behind the shield's tail, with the machine's friction (the
    default machine_friction_factor 1): moving, it carries the soil resting
    on it forward; still (fix tunnel_advance keeps its node velocity zero),
    that soil stays.  Measured: the discs within a quarter d50 of the
    lining's crown and invert at face 0.5 m, their mean x displacement while
    the face goes on to 0.6 m, over that advance.  (A snapshot of their
    velocity is too noisy; their displacement since the start mixes in the
    time they rode on the shield before its tail passed them.)"""
    carried = {}
    for motion in ("moving", "still"):
        # the prescribed excavation: with balance at friction 0.5 the face
        # pushes the soil it cannot admit forward, over the lining too, and
        # the lining's own drag is what this compares
        out, _ = drive(lining=motion, shield_length=0.3, mu_cond=0.5, milestones=[0.5, 0.6], last_milestone=0.6,
                       **PRESCRIBED_EXCAVATION)
        s = epb_post.read_scene(out)
        p, q = (epb_post.read_dump(out / f"field_{m}.dump") for m in ("0.5", "0.6"))
        tail = (0.5 - 0.3) * s["lambda"]
        gap = abs(p["z"] - s["axis_z"]) - p["radius"] - s["diameter"] / 2
        on = (p["x"] > 0.0) & (p["x"] < tail) & (abs(gap) < 0.25 * s["d50"])
        x_later = dict(zip(q["id"], q["x"]))
        dx = [x_later[i] - x for i, x in zip(p["id"][on], p["x"][on]) if i in x_later]
        check(len(dx) >= 3, f"discs on the {motion} lining at face 0.5 m (still present at 0.6 m)", ">= 3", len(dx))
        carried[motion] = sum(dx) / len(dx) / (0.1 * s["lambda"])
        print(f"lining {motion}: {len(dx)} discs on it, their x displacement over the advance {carried[motion]:.3f}")
    check(carried["moving"] > 0.1, "x displacement of the soil on a moving lining / advance", "> 0.1 (carried)",
          f"{carried['moving']:.3f}")
    check(abs(carried["still"]) < 0.25 * carried["moving"], "the same on a still lining",
          f"|.| < a quarter of the moving lining's ({0.25 * carried['moving']:.3f})", f"{carried['still']:.3f}")

def refusals():
    """Deck inputs that would run and write wrong files stop at once, with one
    line naming the deck, the input and the value (or the failed step)."""
    cases = [({"milestones": [0.45, 0.7]}, "deck tunnel: 'milestones' must be <= 0.6, got '0.7'", None),
             ({"milestones": [0.6, 0.45]}, "deck tunnel: 'milestones' must be > 0.6, got '0.45'", None),
             ({"obs_x": 100}, "deck tunnel: 'point_A(obs_x=100,obs_a_depth=0.1)_particles_in_circle' must be >= 1, "
              "got '0'", None),
             ({"depth_ratio": 10}, "deck tunnel: shell step 'meshes/make_meshes.py machine' failed: it made no ",
              "puts the invert below the base"),
             ({"excavation": "bogus"},
              "deck tunnel: 'excavation' must be epb|balance|solid|rate|pressure, got 'bogus'", None),
             ({"removal_factor": 0.8}, "deck tunnel: 'removal_factor' must be >= 1, got '0.8': it scales a "
              "prescribed rate; excavation epb removes", None),
             ({"removal_factor": 0.8, "excavation": "balance"}, "deck tunnel: 'removal_factor' must be >= 1, got "
              "'0.8': it scales a prescribed rate; excavation balance deletes", None),
             # a slot narrower than the largest disc (no disc could pass it)
             ({"openings": 40}, "deck tunnel: shell step 'meshes/make_meshes.py machine' failed: it made no ",
              "narrower than the largest disc"),
             ({"openings": "two"}, "deck tunnel: shell step 'meshes/make_meshes.py machine' failed: it made no ",
              "--openings must be a whole number >= 1 or auto, got 'two'"),
             ({"support_ratio": 0}, "deck tunnel: 'support_ratio' must be > 0, got '0'", None),
             ({"obs_r": 0.2}, "deck tunnel: 'point_A_circle_top_z(obs_a_depth=0.1,obs_r=0.2)' must be < ", None)]
    for extra, want, before in cases:
        out = workdir("tunnel_refused")
        refused(out, extra, want, before)
    # an interpreter without numpy (a bare venv, as a pyenv or conda python
    # first on PATH may be): the VTK writer fails, and the run stops on it
    # instead of ending rc 0 with an empty vtk/
    bare = workdir("python_without_numpy")
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(bare / "venv")], check=True)
    out = workdir("tunnel_refused")
    rc, text = run(DECKS / "tunnel/in.tunnel", dict(CASE, out=out, python=bare / "venv/bin/python", milestones=[0.45]),
                   np=NP, cwd=out, timeout=120, expect_ok=False)
    errors = [l for l in text.splitlines() if l.startswith("ERROR")]
    want = "ERROR: deck tunnel: shell step 'post/write_pvd.py (needs numpy and VTK in -var python)' failed"
    check(rc != 0 and errors and errors[0].startswith(want), "the tunnel deck with a python without numpy",
          f"'{want}...'", errors[0] if errors else f"rc {rc}, no ERROR line")
    check("numpy" in text, "the VTK writer's own refusal in the output", "a line naming numpy",
          "there" if "numpy" in text else "none")
    ground_of_another_scene()
    old_restart_refused()


def refused(out, extra, want, before, exact=False):
    """The tunnel deck with extra stops at its first ERROR line, want (with
    exact, the whole line but its source location), and writes no fields."""
    rc, text = run(DECKS / "tunnel/in.tunnel", dict(CASE, out=out, **extra), np=NP, cwd=out, timeout=120,
                   expect_ok=False)
    lines = text.splitlines()
    errors = [k for k, l in enumerate(lines) if l.startswith("ERROR")]
    got = lines[errors[0]] if errors else f"(no ERROR line; rc {rc})"
    if exact:
        got = re.sub(r" \([^()]*:\d+\)$", "", got)
        check(rc != 0 and got == "ERROR: " + want and len(errors) == 1, f"the one error with {extra}",
              f"'ERROR: {want}'", got if len(errors) == 1 else f"{len(errors)} ERROR lines")
    else:
        check(rc != 0 and got.startswith("ERROR: " + want), f"first error with {extra}", f"'ERROR: {want}...'",
              got)
    if before:
        # (the script writes it to stderr)
        said = any(before in l for l in lines)
        check(said, f"the script's own refusal in the output ({extra})", f"a line with '{before}'",
              "there" if said else "none")
    dumps = sorted(p.name for p in out.glob("field_*.dump"))
    check(not dumps, f"field dumps written ({extra})", "none", dumps)


def ground_of_another_scene():
    """A ground made for another scene is refused before anything is built,
    naming both scenes and the ground (its ground_info.csv); a ground folder
    without ground_info.csv (older grounds) is checked by its width alone:
    refused for another scene, run for its own."""
    out = workdir("tunnel_other_scene")
    want = (f"deck tunnel: 'scene' must be tiny, got 'small': the ground {GROUND} was made for scene tiny (its "
            "ground_info.csv): run with -var scene tiny, or make a ground for this scene")
    refused(out, {"scene": "small"}, want, None, exact=True)
    meshes = sorted(p.name for p in out.glob("machine/*.stl"))
    check(not meshes, "machine meshes drawn for a ground of another scene", "none", meshes)
    bare = workdir("ground_without_info")
    shutil.copy(GROUND / "ground.restart", bare / "ground.restart")
    want = ("deck tunnel: 'width' must be <= 0.48000000048, got '1': the ground's box (its restart) ends at another "
            "x: a ground made for another scene or width")
    refused(workdir("tunnel_other_width"), {"scene": "small", "ground": bare}, want, None, exact=True)
    out, _ = drive(ground=bare, milestones=[0.45], last_milestone=0.45)
    check((out / "field_0.45.dump").exists(), "a tiny run on the tiny ground without ground_info.csv",
          "field_0.45.dump written", "written" if (out / "field_0.45.dump").exists() else "none")


def old_restart_refused():
    """A restart whose chamber_delete record is of the older version (no
    version field: it starts with the target area, >= 0) is refused in one
    line, not read as the servo's state.  The record follows the fix's style
    name in the file: its size (int), then its values, the version first."""
    first = workdir("tunnel_versioned")
    run(DECKS / "tunnel/in.tunnel", dict(CASE, out=first, milestones=[0.45]), np=NP, cwd=first)
    data = bytearray((first / "tunnel_end.restart").read_bytes())
    at = data.find(b"chamber_delete\0") + len(b"chamber_delete\0") + 4
    version = np.frombuffer(bytes(data[at:at + 8]), dtype=np.float64)[0]
    # version 5: the face support's sum and mean, the law's state (epb's servo)
    check(version == -5.0, "chamber_delete's restart record version in the file", -5.0, version)
    data[at:at + 8] = np.float64(0.001).tobytes()  # what a version-1 record starts with: the target area
    (first / "old.restart").write_bytes(bytes(data))
    out = workdir("tunnel_old_restart")
    shutil.copy(first / "resume.in", out / "resume.in")
    rc, text = run(DECKS / "tunnel/in.tunnel", dict(CASE, out=out, resume=1, restart_file=first / "old.restart",
                                                    milestones=[0.6]), np=NP, cwd=out, timeout=120, expect_ok=False)
    errors = [l for l in text.splitlines() if l.startswith("ERROR")]
    want = "restart record is of an older version"
    check(rc != 0 and errors and want in errors[0], "resuming from a restart with a version-1 chamber_delete record",
          f"one ERROR line with '{want}'", errors[0] if errors else f"rc {rc}, no ERROR line")
    # a case resumed with other container walls than it started with (its
    # resume.in records them) is refused in one line
    started = re.search(r"variable walls_started string (\S+)", (first / "resume.in").read_text())
    other = "planes" if started and started.group(1) != "planes" else "mesh"
    out = workdir("tunnel_other_walls")
    shutil.copy(first / "resume.in", out / "resume.in")
    rc, text = run(DECKS / "tunnel/in.tunnel", dict(CASE, out=out, resume=1, restart_file=first / "tunnel_end.restart",
                                                    milestones=[0.6], walls=other), np=NP, cwd=out, timeout=120,
                   expect_ok=False)
    errors = [l for l in text.splitlines() if l.startswith("ERROR")]
    want = f"deck tunnel: 'walls' must be {started.group(1) if started else '?'}, got '{other}'"
    check(rc != 0 and errors and errors[0].startswith("ERROR: " + want),
          "resuming with other container walls than the case started with", f"'ERROR: {want}...'",
          errors[0] if errors else f"rc {rc}, no ERROR line")


if __name__ == "__main__":
    {"invariants": invariants, "epb": epb, "ranks": ranks, "split": split, "restart": restart, "pressure": pressure, "extend": extend,
     "lining": lining, "refusals": refusals,
     # the chamber pressure servo resumed 216 steps into a 500-step removal
     # interval (its running mean is in the restart file); a target and gain
     # that keep the servo off its clamps (the tiny chamber's pressure is
     # mostly 0, now and then 2e4 to 4e4 Pa), so a changed mean changes removal
     "restart_pressure": lambda: restart(excavation="pressure", chamber_pressure=1e3, pressure_gain=0.5,
                                         every=500)}[MODE]()
