#!/usr/bin/env python3
"""The calibration of the paper's section 2.1, one command: simple shear and
slump tests for friction 0.5, 0.3, 0.1 and 0, then their plots (Fig. 1, 2).
Finished runs are skipped.

  run_calibration.py --exe build/liggghts-epb [--out runs/calibration] [--np 1] [--side-by-side 2]
  run_calibration.py --exe build/liggghts-epb --out runs/calibration_pfc --var model=pfc   # the PFC-like model
  run_calibration.py --exe build/liggghts-epb --out runs/slump_paper --tests slump \
      --slump-width 0.2 --slump-height 0.4 --slump-floor 3.0 --side-by-side 2   # the paper-like column

With --side-by-side K, K runs go at once (each on --np ranks), each writing its
screen output to its own console.txt.
"""
import argparse
import concurrent.futures
import pathlib
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from run_demo import PY, ROOT, liggghts  # noqa: E402
import epb_post  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", required=True, type=epb_post.executable)
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "runs/calibration")
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--side-by-side", type=int, default=1, help="runs at once (each on --np ranks)")
    ap.add_argument("--frictions", default="0.5,0.3,0.1,0")
    ap.add_argument("--slump-width", type=float, default=0.08, help="[m] column width")
    ap.add_argument("--slump-height", type=float, default=0.16, help="[m] column height")
    ap.add_argument("--slump-floor", type=float, default=1.5, help="[m] half length of the slump's floor")
    ap.add_argument("--tests", default="shear,slump", help="which tests: shear, slump or both")
    ap.add_argument("--var", action="append", default=[],
                    help="NAME=VALUE: a deck variable for every run (e.g. model=pfc); repeat for more")
    a = ap.parse_args(argv)
    try:
        common = epb_post.deck_variables(a.var)
    except ValueError as e:
        ap.error(f"--var {e}")
    if a.np < 1 or a.side_by_side < 1:
        ap.error(f"--np {a.np} --side-by-side {a.side_by_side}: both must be >= 1")
    tests = a.tests.split(",")
    if set(tests) - {"shear", "slump"}:
        ap.error(f"--tests {a.tests}: give shear, slump or shear,slump")
    out = a.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    jobs, shear_runs, slump_runs = [], [], []
    for mu in a.frictions.split(","):
        for kind, deck, extra, runs in (
                ("shear", "decks/shear/in.shear", {}, shear_runs),
                ("slump", "decks/slump/in.slump", {"col_width": a.slump_width, "col_height": a.slump_height,
                                                   "floor": a.slump_floor}, slump_runs)):
            if kind not in tests:
                continue
            run = out / f"{kind}_mu{mu}"
            done = run / ("shear.csv" if kind == "shear" else "slump.dump")
            if not done.exists():
                jobs.append((kind, mu, deck, dict(extra, **common, out=run, mu_soil=mu, python=PY), run))
            runs.append(run)

    def one(job):
        kind, mu, deck, variables, run = job
        run.mkdir(parents=True, exist_ok=True)
        wall = liggghts(a.exe, ROOT / deck, run, variables, np=a.np, log=f"log.{kind}",
                        console=run / "console.txt" if a.side_by_side > 1 else None)
        print(f"calibration: {kind} mu {mu} took {wall:.0f} s", flush=True)

    with concurrent.futures.ThreadPoolExecutor(max_workers=a.side_by_side) as pool:
        list(pool.map(one, jobs))
    for kind, runs in (("shear", shear_runs), ("slump", slump_runs)):
        if runs:
            subprocess.run([PY, str(ROOT / f"post/{kind}_results.py"), *map(str, runs), "--out", str(out / "plots")],
                           check=True)


if __name__ == "__main__":
    main()
