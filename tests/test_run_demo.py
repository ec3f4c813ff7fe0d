#!/usr/bin/env python3
"""post/run_demo.py, the driver of `./epb demo` and `./epb study`, on the
tiny ground (fixture of test_ground.py), two cases side by side:

  1. a study to a face of 0.4 m: each case writes its progress (face,
     percent, ETA) to its console.txt, its wall time, and the plots exist;
     the force chains' VTK file (read by VTK) holds every contact;
  2. run again with a farther milestone (0.5 m), a truncated newer restart
     beside one case's (a stop while it was written): each finished case
     resumes from its end restart, the truncated file passed over, reaches
     0.5 m exactly, its history goes on without a gap or a step back,
     present + removed = initial at every row, and its wall time adds to
     the first run's;  post/case_cost.py reads the advance from the logs:
     from the placed face to 0.4 m, then, the first leg's log kept as
     log.tunnel_leg1, from the placed face to 0.5 m over both legs;
  3. run again unchanged: nothing is rerun (every case reported done);
  4. run with another --tunnel-var: refused in one line, the case untouched.

kill: one case with periodic restarts, killed with SIGKILL (run_demo.py,
mpirun and the engines alike) at a random moment after its first restart
(seeded: --seed S), packed by post/case_pack.py and unpacked in another
runs folder, then run_demo.py again there: it resumes from the newest
restart, and its history.csv, one header, and its last fields equal those
of the same case run straight through, byte for byte, on 1 rank and on 2
(the deck's chunks, decks/tunnel/advance.in, make the straight run cross the
set-ups a resumed run starts with).  The killed leg's wall time was
recorded while it ran and is counted in the case's, its log is kept as
log.tunnel_leg1, and post/case_cost.py reads both legs' logs.

  test_run_demo.py --np N --ground DIR
  test_run_demo.py kill --seed S --np N --ground DIR
"""
import os
import pathlib
import random
import re
import signal
import subprocess
import sys
import tarfile
import time

import numpy as np

from epb_testlib import EXE, POST, check, history, main_np, workdir

import epb_post  # noqa: E402  (epb_testlib puts post/ on the path)
import epb_vtk  # noqa: E402

NP = main_np()
GROUND = pathlib.Path(sys.argv[sys.argv.index("--ground") + 1]).resolve()
CASES = ("0.5", "0")
# the tiny scene's fast drive (as test_tunnel.py): lambda 1/8 of the prototype
FAST = ["--tunnel-var", "speed=0.4", "--tunnel-var", "chamber_length=0.25"]


def demo(runs, milestones, extra=(), expect_ok=True):
    cmd = [sys.executable, str(POST / "run_demo.py"), "--exe", EXE, "--scene", "tiny", "--runs", str(runs),
           "--cases", ",".join(CASES), "--milestones", milestones, "--np", str(NP), "--side-by-side", "2",
           "--progress", "2000", *FAST, *extra]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=1200)
    text = p.stdout + p.stderr
    if expect_ok:
        check(p.returncode == 0, f"run_demo.py --milestones {milestones} exit status", 0,
              p.returncode if p.returncode == 0 else f"{p.returncode}: {text[-400:]}")
    return p.returncode, text


def case_dir(runs, mu):
    return runs / "tiny" / f"tunnel_mu{mu}"


def check_cost(out, face_from, face_to):
    """post/case_cost.py on a case's logs: its legs began at face_from and
    ended at face_to (prototype m), so its advance is their difference."""
    p = subprocess.run([sys.executable, str(POST / "case_cost.py"), str(out), "--out", str(out / "cost")],
                       capture_output=True, text=True)
    check(p.returncode == 0, f"case_cost.py on {out.name} exit status", 0, f"{p.returncode}: {p.stderr[-300:]}")
    row = epb_post.read_csv(out / "cost.csv")
    got_from, advance = float(row["face_from_proto"][0]), float(row["advance_proto"][0])
    # the face moves a fixed distance per step; the leg's runs end on the milestone
    check(abs(got_from - face_from) <= 1e-3, f"{out.name}: case_cost's first face [m, prototype]",
          f"{face_from:.4f} +/- 0.001", f"{got_from:.4f}")
    check(abs(advance - (face_to - face_from)) <= 0.001 * (face_to - face_from),
          f"{out.name}: case_cost's advance [m, prototype]", f"{face_to - face_from:.5f} +/- 0.1 %", f"{advance:.5f}")
    return advance


def session_pids(sid):
    """The processes of the session sid (a command started in a session of
    its own: run_demo.py, its mpirun, the engines, which mpirun puts in
    process groups of their own), zombies left out."""
    pids = []
    for stat in pathlib.Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == sid and fields[0] != "Z":  # after the name: state, ppid, pgrp, session
            pids.append(int(stat.parent.name))
    return pids


def kill_session(sid, timeout=30):
    """SIGKILL to every process of the session sid, until none is left."""
    end = time.time() + timeout
    while time.time() < end:
        pids = session_pids(sid)
        if not pids:
            return
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        time.sleep(0.1)
    raise RuntimeError(f"processes of session {sid} still there after SIGKILL: {session_pids(sid)}")


def kill_and_resume():
    seed = int(sys.argv[sys.argv.index("--seed") + 1])
    rng = random.Random(seed)
    mu, every = "0.1", 3000
    args = [sys.executable, str(POST / "run_demo.py"), "--exe", EXE, "--scene", "tiny", "--cases", mu,
            "--milestones", "0.4,0.5", "--np", str(NP), "--restart-every", str(every), "--progress", "100000", *FAST]
    folders = {}
    for name in ("straight", "killed"):
        folders[name] = workdir(f"run_demo_{name}")
        (folders[name] / "tiny").mkdir()
        (folders[name] / "tiny" / "ground").symlink_to(GROUND)
    p = subprocess.run([*args, "--runs", str(folders["straight"])], capture_output=True, text=True, timeout=900)
    check(p.returncode == 0, "the straight run: exit status", 0, p.returncode if p.returncode == 0 else
          f"{p.returncode}: {(p.stdout + p.stderr)[-400:]}")
    straight = case_dir(folders["straight"], mu)
    rows = (straight / "history.csv").read_text().count("\n") - 1
    # the moment: a history row drawn between the first restart's and the
    # last but three (the run must not finish before the kill)
    first_rs = next(ln for ln in (straight / "log.tunnel").read_text().splitlines() if ln.startswith("tunnel: restart"))
    step_rs = int(first_rs.split(" at step ")[1].split(",")[0])
    lines = (straight / "history.csv").read_text().splitlines()
    at_step = lines[0].split(",").index("step")
    steps = [int(float(ln.split(",")[at_step])) for ln in lines[1:]]
    lo = next(i for i, s_ in enumerate(steps) if s_ > step_rs) + 1
    at = rng.randint(lo, rows - 3)
    print(f"seed {seed}: the kill comes when the history holds {at} of {rows} rows (first restart at step {step_rs})",
          flush=True)
    killed = case_dir(folders["killed"], mu)
    log = folders["killed"] / "first.txt"
    with open(log, "w") as f:
        first = subprocess.Popen([*args, "--runs", str(folders["killed"])], stdout=f, stderr=subprocess.STDOUT,
                                 start_new_session=True)
    end = time.time() + 600
    history_file = killed / "history.csv"
    while time.time() < end and first.poll() is None:
        n = history_file.read_text().count("\n") - 1 if history_file.exists() else 0
        if n >= at:
            break
        time.sleep(0.02)
    check(first.poll() is None, "the run to be killed: still running at the drawn moment", "running",
          f"ended with {first.returncode}: {log.read_text()[-300:]}")
    kill_session(first.pid)
    first.wait()
    n_killed = history_file.read_text().count("\n") - 1
    # the killed leg's wall time, recorded while it ran (from its start)
    wall_file = killed / "wall_time.txt"
    check(wall_file.exists(), "the killed case: wall_time.txt written while it ran", "present",
          "present" if wall_file.exists() else "absent")
    wall_killed = float(wall_file.read_text())
    check(not (killed / "tunnel_end.restart").exists(), "the killed case: unfinished (no tunnel_end.restart)",
          "unfinished", "finished" if (killed / "tunnel_end.restart").exists() else "unfinished")
    # the killed case carried to another runs folder as post/case_pack.py
    # packs it (the newest whole restart and every other file), resumed there
    moved_runs = workdir("run_demo_moved")
    (moved_runs / "tiny").mkdir()
    (moved_runs / "tiny" / "ground").symlink_to(GROUND)
    pack = moved_runs / "case.tar.xz"
    for cmd in (["pack", str(killed), str(pack), "--exe", EXE], ["unpack", str(pack), str(case_dir(moved_runs, mu))]):
        q = subprocess.run([sys.executable, str(POST / "case_pack.py"), *cmd], capture_output=True, text=True)
        check(q.returncode == 0, f"case_pack.py {cmd[0]}: exit status", 0, f"{q.returncode}: {q.stdout}{q.stderr}")
    with tarfile.open(pack) as tar:
        vtp = [n for n in tar.getnames() if n.endswith(".vtp")]
    check(not vtp, "VTK files in the pack (made again from its dumps)", "none", ", ".join(vtp) or "none")
    killed = case_dir(moved_runs, mu)
    history_file = killed / "history.csv"
    p = subprocess.run([*args, "--runs", str(moved_runs)], capture_output=True, text=True, timeout=900)
    text = p.stdout + p.stderr
    check(p.returncode == 0, "the resumed run (unpacked in another folder): exit status", 0,
          p.returncode if p.returncode == 0 else f"{p.returncode}: {text[-400:]}")
    resumed = re.search(r"resumes from (\S+)", text)
    check(resumed is not None, "the second run resumes from a periodic restart", "a 'resumes from' line",
          resumed.group(1) if resumed else text[-300:])
    cut = re.search(r"history_resume.py: (.*)", text)
    print(f"killed with {n_killed} history rows written; resumed from {resumed.group(1)}; "
          f"{cut.group(1) if cut else 'no history_resume line'}", flush=True)
    leg1 = killed / "log.tunnel_leg1"
    check(leg1.exists() and "tunnel_advance" in leg1.read_text(), "the killed leg's log kept as log.tunnel_leg1",
          "present, with the fix's lines", "present" if leg1.exists() else "absent")
    wall = float((killed / "wall_time.txt").read_text())
    check(wall >= wall_killed, "wall_time.txt after the resumed leg: the killed leg's time and this leg's",
          f">= {wall_killed:g} s", f"{wall:g} s")
    cost = subprocess.run([sys.executable, str(POST / "case_cost.py"), str(killed)], capture_output=True, text=True)
    check(cost.returncode == 0, "case_cost.py over both legs' logs: exit status", 0,
          f"{cost.returncode}: {cost.stdout}{cost.stderr}")
    a, b = (straight / "history.csv").read_text(), history_file.read_text()
    check(b.count("face_proto,") == 1, "header lines in the resumed history.csv", 1, b.count("face_proto,"))
    la, lb = a.splitlines(), b.splitlines()
    first_diff = next((i for i, (x, y) in enumerate(zip(la, lb)) if x != y), None)
    check(a == b, f"the resumed history.csv against the straight run's, row for row ({NP} rank(s))",
          f"identical, {len(la)} lines", "identical" if a == b else
          f"{len(lb)} lines, first difference at line {first_diff}: {lb[first_diff] if first_diff is not None else ''}")
    for name in ("field_0.5.dump", "contacts_0.5.dump"):
        same = (straight / name).read_bytes() == (killed / name).read_bytes()
        check(same, f"{name}, resumed against straight ({NP} rank(s))", "identical", "identical" if same else "differs")
    # the VTK files: written again at unpacking or by the resumed deck
    names = sorted(f.name for f in (straight / "vtk").iterdir())
    differ = [n for n in names if not (killed / "vtk" / n).exists()
              or (straight / "vtk" / n).read_bytes() != (killed / "vtk" / n).read_bytes()]
    check(len(names) >= 9 and not differ, f"vtk/ of the resumed case against the straight run's ({NP} rank(s))",
          f"the {len(names)} files identical", f"differ or missing: {', '.join(differ)}" if differ else len(names))


def main():
    if sys.argv[1] == "kill":
        return kill_and_resume()
    runs = workdir("run_demo")
    (runs / "tiny").mkdir()
    # the fixture's ground serves: run_demo.py skips a ground that exists
    (runs / "tiny" / "ground").symlink_to(GROUND)

    _, text = demo(runs, "0.4")
    check("ground exists" in text, "run_demo.py reuses the ground it finds", "'ground exists' in its output",
          "found" if "ground exists" in text else text[-300:])
    first_wall, placed_at = {}, {}
    for mu in CASES:
        out = case_dir(runs, mu)
        console = (out / "console.txt").read_text()
        progress = [ln for ln in console.splitlines() if ln.startswith("tunnel_advance") and "ETA" in ln]
        check(len(progress) >= 2, f"progress lines (face, %, ETA) in case {mu}'s console.txt", ">= 2", len(progress))
        first_wall[mu] = float((out / "wall_time.txt").read_text())
        check(first_wall[mu] > 0, f"case {mu} wall time [s]", "> 0", first_wall[mu])
        sc = epb_post.read_scene(out)
        placed = float(re.search(r"placed at face x = (\S+) m", (out / "log.tunnel").read_text()).group(1))
        placed_at[mu] = placed / sc["lambda"]
        check_cost(out, placed_at[mu], 0.4)
    plots = runs / "tiny" / "plots"
    for name in ("settlement_all.png", "points_vertical.png", "ground_profile.png"):
        check((plots / name).exists(), f"plot {name}", "written", "yes" if (plots / name).exists() else "missing")
    # the force chains as VTK lines, read back by VTK: one cell per contact
    # of the milestone's contacts dump, the same forces in prototype units
    # (model N / lambda, per m of slab)
    chains = epb_vtk.read_vtk(plots / "forces_mu0.5.vtp")
    c = epb_post.read_contacts(case_dir(runs, "0.5") / "contacts_0.4.dump")
    check(chains["cells"] == len(c["x1"]), "force chain cells in forces_mu0.5.vtp",
          f"{len(c['x1'])} (the contacts dump)", chains["cells"])
    f = np.hypot(c["fx"], c["fz"]) / epb_post.read_scene(case_dir(runs, "0.5"))["lambda"]
    err = float(np.max(np.abs(np.sort(chains["cell_data"]["force"]) - np.sort(f)))) / float(f.max())
    check(err <= 1e-12, "largest force difference, VTK against the dump / largest force", "<= 1e-12", f"{err:.2g}")

    # a stop while a periodic restart was written leaves the newest file
    # truncated: the resume passes over it to the newest that reads whole
    end = case_dir(runs, "0") / "tunnel_end.restart"
    partial = case_dir(runs, "0") / "tunnel_a.restart"
    partial.write_bytes(end.read_bytes()[: end.stat().st_size * 6 // 10])
    _, text = demo(runs, "0.4,0.5")
    check(f"{partial} does not read back whole" in text, "a truncated newest restart", "passed over, one line",
          "passed over" if f"{partial} does not read back whole" in text else text[-300:])
    for mu in CASES:
        out = case_dir(runs, mu)
        check(f"case mu_cond {mu} resumes from {out}/tunnel_end.restart" in text,
              f"case {mu} resumes from its end restart", "a 'resumes from .../tunnel_end.restart' line",
              "found" if f"mu_cond {mu} resumes" in text else text[-300:])
        rows = history(out)
        faces = [r["face_proto"] for r in rows]
        back = [(a, b) for a, b in zip(faces, faces[1:]) if b < a]
        check(not back, f"case {mu}: face positions of the history never step back", "none", back[:3])
        check(abs(faces[-1] - 0.5) <= 0.01, f"case {mu}: last history row's face [m, prototype]", "0.5 +/- 0.01",
              f"{faces[-1]:.4f}")
        # the history is written every N steps: no gap wider than two rows' advance
        steps = sorted(b - a for a, b in zip(faces, faces[1:]))
        widest, typical = steps[-1], steps[len(steps) // 2]
        check(widest <= 2.5 * typical, f"case {mu}: widest gap between history rows [m]",
              f"<= 2.5 x the median {typical:.4g}", f"{widest:.4g}")
        bad = [r["face_proto"] for r in rows if r["accounted"] != r["initial"]]
        check(not bad, f"case {mu}: present + removed = initial at every row", "every row",
              f"fails at {bad[:3]}" if bad else "every row")
        check((out / "field_0.5.dump").exists(), f"case {mu}: field dump at 0.5 m", "written", "see folder")
        wall = float((out / "wall_time.txt").read_text())
        check(wall > first_wall[mu], f"case {mu}: wall time after the resumed run [s]",
              f"> the first run's {first_wall[mu]:.0f}", f"{wall:.0f}")
        # both legs: the first's log kept as log.tunnel_leg1
        check_cost(out, placed_at[mu], 0.5)
        print(f"case {mu}: {len(rows)} history rows")

    _, text = demo(runs, "0.4,0.5")
    skipped = [mu for mu in CASES if f"case mu_cond {mu} done" in text]
    reran = text.count("in.tunnel")
    check(skipped == list(CASES) and reran == 0, "cases rerun when nothing is left to do",
          "none (every case 'done', no in.tunnel run)", f"done: {skipped}, in.tunnel runs: {reran}")

    before = (case_dir(runs, "0.5") / "history.csv").stat().st_mtime
    rc, text = demo(runs, "0.4,0.6", extra=["--tunnel-var", "lining=moving"], expect_ok=False)
    lines = [ln for ln in text.strip().splitlines() if ln.startswith("epb demo: case mu_cond") and "asked" in ln]
    check(rc != 0 and len(lines) >= 1, "a case resumed with other --tunnel-var", "exit != 0 with one refusal line",
          f"exit {rc}, {lines[:1] or text[-300:]}")
    after = (case_dir(runs, "0.5") / "history.csv").stat().st_mtime
    check(after == before, "the refused case's history", "untouched", "untouched" if after == before else "changed")

    # a folder that is not a tunnel case: one line naming it
    p = subprocess.run([sys.executable, str(POST / "case_cost.py"), str(runs / "tiny" / "plots")],
                       capture_output=True, text=True)
    err = p.stderr.strip().splitlines()
    check(p.returncode != 0 and len(err) == 1 and "plots: no scene.csv" in err[0], "case_cost.py on a plots folder",
          "exit != 0, one line naming the folder and scene.csv", f"exit {p.returncode}: {err}")
    refusals_before_running()


def refusals_before_running():
    """Lists a driver cannot use, and a pack that is not there or not a
    pack: one line naming the option or file, before any folder is made
    (a mistyped case must not cost a ground's run first)."""
    fresh = workdir("run_demo_refused")
    for option, value, named in (("--cases", "0.5,O", "'0.5,O'"), ("--milestones", "0.9,1.4x", "'0.9,1.4x'"),
                                 ("--milestones", "1.4,0.9", "increasing"), ("--cases", "0.5,0.50", "twice"),
                                 ("--cases", "0.5,-0.1", ">= 0"), ("--milestones", "0.9,5.0", "outside it")):
        p = subprocess.run([sys.executable, str(POST / "run_demo.py"), "--exe", EXE, "--scene", "tiny",
                            "--runs", str(fresh / "runs"), f"{option}={value}"], capture_output=True, text=True)
        # argparse's refusal: its usage, then one error line
        last = p.stderr.strip().splitlines()[-1:] or [""]
        check(p.returncode != 0 and last[0].startswith("run_demo.py: error: ") and option in last[0]
              and named in last[0] and not (fresh / "runs").exists(), f"run_demo.py {option} {value}",
              f"refused by an error line naming {option} and {named}, no runs folder made",
              f"exit {p.returncode}, {last}, runs folder {'made' if (fresh / 'runs').exists() else 'not made'}")
    (fresh / "junk.tar.xz").write_text("not a pack\n")
    (fresh / "payload").write_bytes(random.Random(1).randbytes(200000))
    with tarfile.open(fresh / "whole.tar.xz", "w:xz") as tar:
        tar.add(fresh / "payload", arcname="payload")
    (fresh / "cut.tar.xz").write_bytes((fresh / "whole.tar.xz").read_bytes()[:100000])
    for src, named in ((fresh / "missing.tar.xz", "no pack"), (fresh / "junk.tar.xz", "is not a pack"),
                       (fresh / "cut.tar.xz", "cut short")):
        p = subprocess.run([sys.executable, str(POST / "case_pack.py"), "unpack", str(src), str(fresh / "case")],
                           capture_output=True, text=True)
        err = p.stderr.strip().splitlines()
        check(p.returncode != 0 and len(err) == 1 and named in err[0] and not (fresh / "case").exists(),
              f"case_pack.py unpack {src.name}", f"refused in one line ('{named}'), no case folder made",
              f"exit {p.returncode}, {err}, case folder {'made' if (fresh / 'case').exists() else 'not made'}")


if __name__ == "__main__":
    main()
