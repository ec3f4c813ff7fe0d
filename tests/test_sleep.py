#!/usr/bin/env python3
"""fix far_field_sleep (doc/fix_far_field_sleep.md), the sleeping far field.

block   a bed of 600 discs settled in a box (tests/decks/sleep_block.in).
        The fix is given the lower part of the bed only, so the awake upper
        part rests on sleepers:
        - at least 95 % of the lower part falls asleep, and the sleepers do
          not move at all while asleep;
        - the awake discs above them stay where they were (a sleeper pushes
          on awake discs with its full stiffness): their mean height moves
          by less than 0.01 d50;
        then the discs at the middle of the base are deleted: the discs above
        the hole, asleep or not, must fall as they do without the fix (the
        same deck with sleep 0): a drop of more than 1 d50, within 25 % of
        the drop without the fix.
tunnel  the tiny tunnel drive (0.3 -> 0.6 m) with -var sleep on:
        - bookkeeping exact at every history row (present + removed =
          initial: sleeping loses no particle);
        - some particles asleep at some row (else the test could not fail),
          and at every row with sleepers, none nearer the machine than
          sleep_distance (the sleeper_gap column);
        - the per-atom flag in the field dump and the VTK file;
        and a field that never sleeps (still 1e-300 m) gives the same
        history, field and contact dumps as sleep off, byte for byte.
restart (1 rank) the drive stopped at 0.45 m and resumed from its restart
        file gives the straight run's history, byte for byte.
events  four discs at rest on a floor, all asleep (tests/decks/sleep_events.in),
        then between runs:
        - a disc deleted and one created in its place starts awake with its
          own window: 3 asleep at the next window boundary, 4 at the one
          after (a stale row would put it to sleep at the first);
        - the fix defined again with the same ID starts with none asleep;
        - read back from a restart with the fix on a group without one
          sleeper (tests/decks/sleep_resume.in): that disc is awake, and
          thrown upward it rises v t - g t^2 / 2 within 0.5 %.

  test_sleep.py {block|tunnel|restart|events} --np N [--ground DIR]
"""
import filecmp
import pathlib
import re
import shutil
import sys

import numpy as np

from epb_testlib import DECKS, ROOT, check, epb_post, history, main_np, make_packing, run, thermo_blocks, workdir

import epb_vtk  # noqa: E402 (post/, on the path through epb_testlib)

NP = main_np()
MODES = ("block", "tunnel", "restart", "events")
MODE = next((a for a in sys.argv[1:] if a in MODES), None)
D50 = 0.0076


def block_run(sleep):
    out = workdir(f"sleep_block_{sleep}")
    make_packing(out / "bed.data", x0=0, x1=0.3, z0=0, z1=0.25, count=600, seed=5,
                 box="0 0.3 -0.0092 0.0092 0 0.3")
    _, text = run(ROOT / "tests/decks/sleep_block.in",
                  {"data": out / "bed.data", "width": 0.3, "hole_x0": 0.12, "hole_x1": 0.18, "hole_z1": 0.03,
                   "split_z": 0.09, "sleep": sleep}, np=NP, cwd=out)
    blocks = thermo_blocks(text)
    groups = {name: int(float(n)) for n, name in re.findall(r"(\d+) atoms in group (\w+)", text)}
    return blocks[-2], blocks[-1], groups


def block():
    hold, after, groups = block_run(1)
    _, ref_after, _ = block_run(0)
    n_low = groups["low"]
    check(hold["asleep"][-1] >= 0.95 * n_low, "discs of the fix group asleep after the hold", f">= 95 % of {n_low}",
          hold["asleep"][-1])
    rows = [i for i, n in enumerate(hold["asleep"]) if n == hold["asleep"][-1]]
    moved = max(abs(hold["zlow"][i] - hold["zlow"][rows[0]]) for i in rows)
    check(moved == 0.0, "mean height of the sleepers while all of them sleep [m]", "unchanged (0)", moved)
    top_drift = abs(hold["ztop"][-1] - hold["ztop"][0])
    check(top_drift < 0.01 * D50, "mean height of the awake discs resting on sleepers, change over the hold [m]",
          f"< {0.01 * D50:g} (0.01 d50)", f"{top_drift:.3g}")
    drop = after["zabove"][0] - after["zabove"][-1]
    ref_drop = ref_after["zabove"][0] - ref_after["zabove"][-1]
    check(ref_drop > D50, "drop of the discs above the hole without the fix [m]", f"> {D50} (1 d50)", f"{ref_drop:.4g}")
    check(abs(drop - ref_drop) <= 0.25 * ref_drop, "drop of the discs above the hole with the fix [m]",
          f"{ref_drop:.4g} within 25 %", f"{drop:.4g}")
    check(after["woken"][-1] > 0, "sleepers woken after the support was removed", "> 0", after["woken"][-1])


GROUND = pathlib.Path(sys.argv[sys.argv.index("--ground") + 1]).resolve() if "--ground" in sys.argv else None
CASE = {"scene": "tiny", "ground": GROUND, "speed": 0.4, "chamber_length": 0.25, "openings": 1,
        "milestones": [0.45, 0.6], "last_milestone": 0.6, "mu_cond": 0.1, "python": sys.executable,
        "progress": 100000, "sleep": "on"}
DISTANCE = 0.3  # decks/tunnel/in.tunnel's sleep_distance [prototype m], set here explicitly


def drive(name, **extra):
    out = workdir(name)
    run(DECKS / "tunnel/in.tunnel", dict(CASE, out=out, sleep_distance=DISTANCE, **extra), np=NP, cwd=out)
    return out


def tunnel():
    out = drive("sleep_tunnel")
    rows = history(out)
    bad = [r["face_proto"] for r in rows if r["accounted"] != r["initial"]]
    check(not bad, "rows where present + removed != initial (sleeping field)", "none", bad[:5])
    most = max(r["asleep"] for r in rows)
    check(most > 0.1 * rows[0]["initial"], "most particles asleep at a history row", f"> 10 % of {rows[0]['initial']:g}",
          most)
    near = [(r["face_proto"], r["sleeper_gap_proto"]) for r in rows
            if r["asleep"] > 0 and r["sleeper_gap_proto"] < DISTANCE]
    check(not near, f"rows with a sleeper nearer the machine than {DISTANCE} m (prototype)", "none", near[:5])
    # the sleepers of the field dump at face 0.6 m, from the machine: the
    # tunnel's strip back from the face plus the cap (scene.csv)
    sc = epb_post.read_scene(out)
    front = 0.6 * sc["lambda"] + sc["cap_depth"]
    p = epb_post.read_dump(out / "field_0.6.dump")
    asleep = p["v_asleep_atom"] == 1.0
    dx = np.clip(p["x"] - front, 0.0, None)
    dz = np.clip(np.abs(p["z"] - sc["axis_z"]) - sc["diameter"] / 2, 0.0, None)
    gap = np.hypot(dx, dz)[asleep] / sc["lambda"]
    check(asleep.sum() > 0, "sleepers flagged in field_0.6.dump", "> 0", int(asleep.sum()))
    check(gap.min() >= DISTANCE, "nearest flagged sleeper to the machine in field_0.6.dump [prototype m]",
          f">= {DISTANCE}", f"{gap.min():.4g}")
    flags = set(np.unique(p["v_asleep_atom"]).tolist())
    check(flags <= {0.0, 1.0}, "values of the per-atom flag", "0 or 1", sorted(flags))
    # the discs of the observation circles never sleep (the deck records
    # their mean displacement): those inside a circle in the ground as read
    ground = {i: (x, z) for i, _, _, x, z in epb_post.read_data_atoms(GROUND / "ground.data")}
    circles = [(sc["obs_x"], sc[f"obs_{k}_z"]) for k in "abc"]
    watched = {i for i, (x, z) in ground.items() if any(np.hypot(x - cx, z - cz) < sc["obs_r"] for cx, cz in circles)}
    asleep_ids = set(p["id"][asleep].astype(int).tolist())
    check(watched and not watched & asleep_ids, f"discs of the observation circles asleep at 0.6 m (of {len(watched)})",
          "none", sorted(watched & asleep_ids)[:5])
    vtk = epb_vtk.read_vtk(out / "vtk/particles_0.6.vtp")["point_data"]
    in_vtk = int((vtk["asleep"] == 1).sum()) if "asleep" in vtk else None
    check(in_vtk == int(asleep.sum()), "sleepers in vtk/particles_0.6.vtp (array asleep, read by VTK)",
          int(asleep.sum()), in_vtk)

    off = drive("sleep_off", sleep="off")
    never = drive("sleep_never", sleep_still=1e-300)
    check(max(r["asleep"] for r in history(never)) == 0, "particles asleep with still 1e-300 m", 0,
          max(r["asleep"] for r in history(never)))
    for name in ("history.csv", "field_0.6.dump", "contacts_0.6.dump"):
        # the never-sleeping field's sleeper_gap is -1 as with sleep off
        same = filecmp.cmp(off / name, never / name, shallow=False)
        check(same, f"{name}: sleep on but never asleep against sleep off ({NP} rank(s))", "identical",
              "identical" if same else "different")


def restart():
    straight = drive("sleep_straight")
    part = drive("sleep_part", milestones=[0.45])
    shutil.copy(part / "tunnel_end.restart", part / "mid.restart")
    run(DECKS / "tunnel/in.tunnel", dict(CASE, out=part, sleep_distance=DISTANCE, resume=1,
                                         restart_file=part / "mid.restart", milestones=[0.6]), np=NP, cwd=part)
    a, b = history(straight), history(part)
    check(len(a) == len(b), "history rows, straight against stopped and resumed", len(a), len(b))
    differ = [x["face_proto"] for x, y in zip(a, b) if x != y]
    check(not differ, "history rows that differ, straight against stopped and resumed (sleep on)", "none",
          differ[:5])
    check(max(r["asleep"] for r in b) > 0, "particles asleep in the resumed drive", "> 0", max(r["asleep"] for r in b))


def asleep_at(blocks, step):
    """The sleepers counted at `step`, in the last run whose rows hold it."""
    rows = [b["asleep"][b["Step"].index(step)] for b in blocks if step in b["Step"]]
    return rows[-1] if rows else None


def events():
    out = workdir("sleep_events")
    _, text = run(ROOT / "tests/decks/sleep_events.in", {"case": "new"}, np=NP, cwd=out)
    b = thermo_blocks(text)
    check(asleep_at(b, 200) == 4, "discs asleep at step 200 (before any change)", 4, asleep_at(b, 200))
    got = (asleep_at(b, 300), asleep_at(b, 400))
    check(got == (3, 4), f"discs asleep at steps 300 and 400, a disc created at step 250 in a deleted one's "
          f"place ({NP} rank(s))", "(3, 4): awake, its window from its creation", got)

    _, text = run(ROOT / "tests/decks/sleep_events.in", {"case": "redefine"}, np=NP, cwd=out)
    b = thermo_blocks(text)
    got = (asleep_at(b, 200), b[1]["asleep"][0], asleep_at(b, 350), asleep_at(b, 450))
    check(got == (4, 0, 0, 4), f"discs asleep at step 200, at the set-up after the fix is defined again with its ID "
          f"(step 250), at 350 and 450 ({NP} rank(s))", "(4, 0, 0, 4)", got)

    restart = out / "events.restart"
    run(ROOT / "tests/decks/sleep_events.in", {"case": "leave", "restart_file": restart}, np=NP, cwd=out)
    v_up = 0.05
    _, text = run(ROOT / "tests/decks/sleep_resume.in", {"restart_file": restart, "v_up": v_up}, np=NP, cwd=out)
    r = thermo_blocks(text)[-1]
    check(r["asleep"][0] == 3, f"sleepers at the set-up, the restart's four with one outside the fix group ({NP} "
          f"rank(s))", 3, r["asleep"][0])
    t = (r["Step"][-1] - r["Step"][0]) * r["dt_now"][0]
    rise, want = r["z_last"][-1] - r["z_last"][0], v_up * t - 0.5 * 9.81 * t * t
    check(abs(rise - want) <= 0.005 * want, f"rise of the disc outside the fix group, thrown at {v_up} m/s [m]",
          f"{want:.6g} (v t - g t^2 / 2) within 0.5 %", f"{rise:.6g}")


if __name__ == "__main__":
    if MODE is None:
        sys.exit(f"test_sleep.py: give a mode, one of {'|'.join(MODES)}")
    {"block": block, "tunnel": tunnel, "restart": restart, "events": events}[MODE]()
