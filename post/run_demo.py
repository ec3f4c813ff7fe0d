#!/usr/bin/env python3
"""The demo of `./epb demo` and the study of `./epb study`: ground, then one
tunnel run per conditioning case, then the plots (and, with --report, the
report that checks the paper's conclusions, post/study_report.py; with
--calibration, the shear and slump tests first), on a named scene.
Finished steps are skipped when their outputs exist; an interrupted tunnel
case resumes from its last restart file (written every --restart-every
steps), so the command can simply be run again.  Each case prints its
progress (face position, percent, ETA) from fix tunnel_advance.

  run_demo.py --exe build/liggghts-epb --scene small [--cases 0.5,0]
  run_demo.py --exe build/liggghts-epb --cases 0.5,0.3,0.1,0 --milestones 0.9,1.4,1.9 --report --calibration
  run_demo.py --exe build/liggghts-epb --runs runs/frictionless --tunnel-var machine_friction_factor=0
  run_demo.py --exe build/liggghts-epb --scene medium --seed 2 ...   (a second realization: runs/medium_seed2)

The report covers the cases named by --cases alone (study_report.py
--cases), so a runs folder where other cases are under way can be reported.

--tunnel-var NAME=VALUE (repeatable) passes a variable to every tunnel case
(decks/tunnel/in.tunnel and decks/common/material.in list them); the report
names the variables it was run with (read from each case's tunnel_vars.txt).  Each case keeps them in its
tunnel_vars.txt and refuses to be reused or resumed with others: give a
study with other variables its own --runs folder.
"""
import argparse
import concurrent.futures
import pathlib
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
PY = sys.executable
sys.path.insert(0, str(ROOT / "post"))
import epb_post  # noqa: E402


# the named scenes: one deck file each
SCENES = sorted(f.stem.removeprefix("scene_") for f in (ROOT / "decks/common").glob("scene_*.in"))
# seconds between two records of a running case's wall time (wall_time.txt)
TICK_S = 30


GROUND_WIDTH = 4.0  # [m, prototype] the paper's ground, every scene's (decks/common/scene.in)


def study_name(scene, seed):
    """The study folder of one realization: seed 1 keeps the plain scene name."""
    return scene if seed == 1 else f"{scene}_seed{seed}"


def liggghts(exe, deck, cwd, variables, np=1, log="log.lammps", console=None, on_tick=None):
    """Run a deck; with console (a path) its screen output is appended there,
    as for runs side by side, whose lines would otherwise mix.  on_tick, if
    given, is called with the seconds run so far at the start and every
    TICK_S while the run goes on (a killed run's time is then not lost)."""
    cmd = epb_post.liggghts_command(exe, deck, variables, log, np)
    # the engine opens its log before the deck makes its out folder
    (pathlib.Path(cwd) / log).parent.mkdir(parents=True, exist_ok=True)
    print("epb demo:", " ".join(cmd), flush=True)
    t0 = time.time()
    out = open(console, "a") if console else None
    try:
        p = subprocess.Popen(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT if out else None)
        try:
            while True:
                if on_tick:
                    on_tick(time.time() - t0)
                try:
                    returncode = p.wait(timeout=TICK_S)
                    break
                except subprocess.TimeoutExpired:
                    pass
        except BaseException:
            # as subprocess.run does: no engine left running without its driver
            p.kill()
            p.wait()
            raise
    finally:
        if out:
            out.close()
    if returncode != 0:
        sys.exit(f"epb demo: {deck.name} failed (exit {returncode}); see {cwd / log}")
    return time.time() - t0


def ground(a, run_dir):
    out = run_dir / "ground"
    info = out / "ground_info.csv"
    if info.exists():
        made = epb_post.read_csv(info)
        if int(made["seed"][0]) != a.seed or made["scene"][0] != a.scene:
            sys.exit(f"epb demo: the ground in {out} is scene {made['scene'][0]} seed {int(made['seed'][0])}, "
                     f"asked scene {a.scene} seed {a.seed}: use another --runs")
    if (out / "ground.restart").exists():
        print(f"epb demo: ground exists: {out}/ground.restart (delete it to regenerate)")
        return out
    wall = liggghts(a.exe, ROOT / "decks/ground/in.ground", run_dir,
                    {"scene": a.scene, "out": out, "python": PY, "seed": a.seed,
                     **({"layers": a.layers} if a.layers else {})},
                    np=a.np * a.side_by_side, log=out / "log.ground")  # one job: all the cores the cases share
    print(f"epb demo: ground took {wall:.0f} s")
    return out


def reads_whole(exe, restart):
    """Whether the engine reads every atom of a restart file back.  A stop
    while the deck wrote a periodic restart leaves it truncated, and the
    engine then refuses it ('Did not assign all atoms correctly')."""
    p = subprocess.run([exe, "-log", "none", "-screen", "none"], input=f"atom_style sphere\nread_restart {restart}\n",
                       text=True, capture_output=True)
    return p.returncode == 0


def newest_whole_restart(exe, out, label):
    """The newest of a case's restart files that reads back whole (None if
    there is none): the periodic pair tunnel_[ab] and the end state; label
    names the case in the message about a file passed over."""
    restarts = sorted([*out.glob("tunnel_[ab].restart"), *out.glob("tunnel_end.restart")],
                      key=lambda f: f.stat().st_mtime, reverse=True)
    for restart in restarts:
        if reads_whole(exe, restart):
            return restart
        print(f"epb demo: {label}: {restart} does not read back whole (a stop while it was written); "
              "passed over")
    return None


def tunnel(a, run_dir, ground_dir, mu):
    out = run_dir / f"tunnel_mu{mu:g}"
    last = a.milestones[-1]
    # the --tunnel-var values a case was started with: a case found finished
    # or interrupted must not be reused or resumed under other physics
    record, wanted = out / "tunnel_vars.txt", "".join(f"{k}={v}\n" for k, v in sorted(a.tunnel_var.items()))
    if record.exists() and record.read_text() != wanted:
        sys.exit(f"epb demo: case mu_cond {mu:g} in {out} was run with --tunnel-var "
                 f"'{' '.join(record.read_text().split())}', asked '{' '.join(wanted.split())}': use another --runs")
    if (out / f"field_{last:g}.dump").exists() and (out / "tunnel_end.restart").exists():
        print(f"epb demo: case mu_cond {mu:g} done: {out}")
        return out
    out.mkdir(parents=True, exist_ok=True)
    record.write_text(wanted)
    variables = {"scene": a.scene, "ground": ground_dir, "out": out, "mu_cond": mu, "python": PY,
                 "milestones": [f"{m:g}" for m in a.milestones], "last_milestone": f"{last:g}",
                 "progress": a.progress, "restart_every": a.restart_every, **a.tunnel_var}
    # an interrupted case resumes from its newest periodic restart; a case that
    # finished at an earlier last milestone goes on from its end state
    restart = newest_whole_restart(a.exe, out, f"case mu_cond {mu:g}")
    earlier = 0
    if restart and (out / "resume.in").exists():
        # the deck continues the advance from the restart's face position,
        # passing over the milestones behind it (their fields were written
        # before the restart) and writing again the fields of one at it; it
        # keeps history.csv's rows up to the restart's step
        print(f"epb demo: case mu_cond {mu:g} resumes from {restart}")
        variables.update(resume=1, restart_file=restart)
        if (out / "wall_time.txt").exists():
            earlier = float((out / "wall_time.txt").read_text().split()[0])
        # the earlier legs' logs are kept, numbered, for the case's cost
        if (out / "log.tunnel").exists():
            (out / "log.tunnel").rename(out / f"log.tunnel_leg{len(epb_post.leg_logs(out)) + 1}")
    console = out / "console.txt" if a.side_by_side > 1 else None
    if console:
        print(f"epb demo: case mu_cond {mu:g} running; progress: tail -f {console}", flush=True)
    # the case's wall time over all its runs (a resumed run adds to it),
    # kept current while it runs
    def record(wall):
        (out / "wall_time.txt").write_text(f"{earlier + wall:.0f}\n")

    wall = liggghts(a.exe, ROOT / "decks/tunnel/in.tunnel", out, variables, np=a.np, log="log.tunnel",
                    console=console, on_tick=record)
    print(f"epb demo: case mu_cond {mu:g} took {wall:.0f} s" + (f" ({earlier + wall:.0f} s in all)" if earlier else ""))
    record(wall)
    return out


def calibration(a, run_dir):
    """Shear and slump tests for the four frictions (post/run_calibration.py)."""
    out = run_dir / "calibration"
    if (out / "plots/shear.csv").exists() and (out / "plots/slump.csv").exists():
        print(f"epb demo: calibration done: {out}")
        return out
    # small runs: one rank each, as many at once as the study has cores
    subprocess.run([PY, str(ROOT / "post/run_calibration.py"), "--exe", a.exe, "--out", str(out),
                    "--side-by-side", str(a.np * a.side_by_side)], check=True)
    return out


def numbers(ap, option, text):
    """A comma-separated list of numbers of option; anything else stops the
    driver before it runs or makes a folder."""
    try:
        return [float(x) for x in text.split(",")]
    except ValueError:
        ap.error(f"{option} {text!r} is not a comma-separated list of numbers")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", required=True, type=epb_post.executable)
    ap.add_argument("--scene", default="small", choices=SCENES, help="decks/common/scene_<name>.in")
    ap.add_argument("--seed", type=int, default=1,
                    help="the ground's seed: one realization; seed 1 runs in RUNS/SCENE, seed N in RUNS/SCENE_seedN")
    ap.add_argument("--layers", type=int, default=0, help="ground layers (default: the scene's own)")
    ap.add_argument("--np", type=int, default=2, help="MPI ranks per run")
    ap.add_argument("--side-by-side", type=int, default=1,
                    help="tunnel cases run at once (each on --np ranks; 2 cases x 1 rank fills 2 cores)")
    ap.add_argument("--runs", type=pathlib.Path, default=ROOT / "runs")
    ap.add_argument("--cases", default="0.5,0", help="mu_cond values, comma separated (the paper: 0.5,0.3,0.1,0)")
    ap.add_argument("--milestones", default="0.6,0.9",
                    help="face positions [m, prototype]; the last is the stop (the paper: 0.9,1.4,1.9,3.4)")
    ap.add_argument("--progress", type=int, default=20000, help="steps between progress lines")
    ap.add_argument("--restart-every", type=int, default=100000, help="steps between restart files of a case")
    ap.add_argument("--report", action="store_true", help="write the conclusions report (post/study_report.py)")
    ap.add_argument("--no-plots", action="store_true",
                    help="run the cases only, no ground profile and no plots (a cluster's case jobs: the report "
                         "job draws them once)")
    ap.add_argument("--calibration", action="store_true", help="run the shear and slump tests first")
    ap.add_argument("--tunnel-var", action="append", default=[], metavar="NAME=VALUE",
                    help="a deck variable for every tunnel case (repeatable), e.g. machine_friction_factor=0")
    a = ap.parse_args(argv)
    try:
        a.tunnel_var = epb_post.deck_variables(a.tunnel_var)
    except ValueError as e:
        ap.error(f"--tunnel-var {e}")
    reserved = {"scene", "ground", "out", "mu_cond", "milestones", "last_milestone", "resume", "restart_file"}
    if reserved & set(a.tunnel_var):
        ap.error(f"--tunnel-var {', '.join(sorted(reserved & set(a.tunnel_var)))}: set by run_demo.py itself "
                 "(with --runs, --scene, --cases, --milestones)")
    if a.no_plots and a.report:
        ap.error("--no-plots and --report: the report needs the plots")
    if a.np < 1 or a.side_by_side < 1:
        ap.error(f"--np {a.np} --side-by-side {a.side_by_side}: both must be >= 1")
    if a.seed < 1 or a.layers < 0:
        ap.error(f"--seed {a.seed} --layers {a.layers}: the seed must be >= 1 and the layers >= 0 (0: the scene's)")
    a.milestones, cases = numbers(ap, "--milestones", a.milestones), numbers(ap, "--cases", a.cases)
    if any(b <= m for m, b in zip(a.milestones, a.milestones[1:])):
        ap.error(f"--milestones {','.join(f'{m:g}' for m in a.milestones)}: give them in increasing order")
    # refused here, before the ground (hours at the paper's scale) or a case folder is made
    if any(mu < 0 for mu in cases):
        ap.error(f"--cases {','.join(f'{mu:g}' for mu in cases)}: a friction must be >= 0")
    if any(m > GROUND_WIDTH for m in a.milestones):
        ap.error(f"--milestones {','.join(f'{m:g}' for m in a.milestones)}: a face beyond the ground's "
                 f"{GROUND_WIDTH:g} m (prototype) is outside it")
    if len({f"{mu:g}" for mu in cases}) < len(cases):
        ap.error(f"--cases {','.join(f'{mu:g}' for mu in cases)}: a case given twice (both would run in one folder)")
    run_dir = (a.runs / study_name(a.scene, a.seed)).resolve()
    run_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.time()
    if a.calibration:
        calibration(a, run_dir)
    g = ground(a, run_dir)
    if not a.no_plots:
        subprocess.run([PY, str(ROOT / "post/ground_profile.py"), str(g / "ground.dump"),
                        "--out", str(run_dir / "plots/ground_profile")], check=True)
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.side_by_side) as pool:
        runs = list(pool.map(lambda mu: tunnel(a, run_dir, g, mu), cases))
    if a.no_plots:
        print(f"epb demo: finished in {time.time() - t0:.0f} s (no plots: --no-plots)")
        return
    subprocess.run([PY, str(ROOT / "post/tunnel_results.py"), *map(str, runs), "--out", str(run_dir / "plots"),
                    "--milestone", f"{a.milestones[-1]:g}"], check=True)
    if a.report:
        walls = ", ".join(f"mu {mu}: {(r / 'wall_time.txt').read_text().strip()} s" for mu, r in
                          zip(a.cases.split(","), runs) if (r / "wall_time.txt").exists())
        mid = min(a.milestones, key=lambda m: abs(m - 1.4))
        # the cases named here alone: other cases of the runs folder may be under way
        subprocess.run([PY, str(ROOT / "post/study_report.py"), str(run_dir), "--out", str(run_dir / "report"),
                        "--milestone", f"{mid:g}", "--cases", ",".join(f"{mu:g}" for mu in cases),
                        "--title", f"EPB soil-conditioning study, scene {a.scene}, seed {a.seed}",
                        "--wall-times", f"tunnel cases on {a.np} ranks, {a.side_by_side} at once: {walls}"],
                       check=True)
    print(f"epb demo: finished in {time.time() - t0:.0f} s; plots in {run_dir / 'plots'}:")
    for f in sorted((run_dir / "plots").glob("*.png")):
        print("  ", f)


if __name__ == "__main__":
    main()
