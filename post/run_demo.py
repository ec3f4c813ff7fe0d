#!/usr/bin/env python3
"""The demo of `./epb demo`: ground, then one tunnel run per conditioning
case, then the plots, on a named scene.  Finished steps are skipped when
their outputs exist, so an interrupted demo resumes.

  run_demo.py --exe build/liggghts-epb --scene small [--cases 0.5,0]
"""
import argparse
import pathlib
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
PY = sys.executable


def liggghts(exe, deck, cwd, variables, np=1, log="log.lammps"):
    cmd = ([] if np <= 1 else ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np)])
    cmd += [exe, "-echo", "none", "-in", str(deck), "-log", log, "-var", "decks", str(ROOT / "decks")]
    for k, v in variables.items():
        cmd += ["-var", k] + ([str(x) for x in v] if isinstance(v, list) else [str(v)])
    print("epb demo:", " ".join(cmd), flush=True)
    t0 = time.time()
    p = subprocess.run(cmd, cwd=cwd)
    if p.returncode != 0:
        sys.exit(f"epb demo: {deck.name} failed (exit {p.returncode}); see {cwd / log}")
    return time.time() - t0


def ground(a, run_dir):
    out = run_dir / "ground"
    if (out / "ground.restart").exists():
        print(f"epb demo: ground exists: {out}/ground.restart (delete it to regenerate)")
        return out
    wall = liggghts(a.exe, ROOT / "decks/ground/in.ground", run_dir,
                    {"scene": a.scene, "out": out, "layers": a.layers, "python": PY}, np=a.np,
                    log="log.ground")
    print(f"epb demo: ground took {wall:.0f} s")
    return out


def tunnel(a, run_dir, ground_dir, mu):
    out = run_dir / f"tunnel_mu{mu:g}"
    last = a.milestones[-1]
    if (out / f"field_{last:g}.dump").exists() and (out / "tunnel_end.restart").exists():
        print(f"epb demo: case mu_cond {mu:g} done: {out}")
        return out
    out.mkdir(parents=True, exist_ok=True)
    variables = {"scene": a.scene, "ground": ground_dir, "out": out, "mu_cond": mu, "python": PY,
                 "milestones": [f"{m:g}" for m in a.milestones], "last_milestone": f"{last:g}",
                 "progress": a.progress}
    wall = liggghts(a.exe, ROOT / "decks/tunnel/in.tunnel", out, variables, np=a.np, log="log.tunnel")
    print(f"epb demo: case mu_cond {mu:g} took {wall:.0f} s")
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", required=True)
    ap.add_argument("--scene", default="small", choices=["tiny", "small", "paper"])
    ap.add_argument("--layers", type=int, default=0, help="ground layers (default: 15 paper, 5 otherwise)")
    ap.add_argument("--np", type=int, default=2, help="MPI ranks per run")
    ap.add_argument("--runs", type=pathlib.Path, default=ROOT / "runs")
    ap.add_argument("--cases", default="0.5,0", help="mu_cond values, comma separated (the paper: 0.5,0.3,0.1,0)")
    ap.add_argument("--milestones", default="0.6,0.9",
                    help="face positions [m, prototype]; the last is the stop (the paper: 0.9,1.4,1.9,3.4)")
    ap.add_argument("--progress", type=int, default=20000, help="steps between progress lines")
    a = ap.parse_args(argv)
    a.layers = a.layers or (15 if a.scene == "paper" else 5)
    run_dir = (a.runs / a.scene).resolve()
    run_dir.mkdir(parents=True, exist_ok=True)
    a.milestones = [float(m) for m in a.milestones.split(",")]
    t0 = time.time()
    g = ground(a, run_dir)
    subprocess.run([PY, str(ROOT / "post/ground_profile.py"), str(g / "ground.dump"),
                    "--out", str(run_dir / "plots/ground_profile")], check=True)
    runs = [tunnel(a, run_dir, g, float(mu)) for mu in a.cases.split(",")]
    subprocess.run([PY, str(ROOT / "post/tunnel_results.py"), *map(str, runs), "--out", str(run_dir / "plots"),
                    "--milestone", f"{a.milestones[-1]:g}"], check=True)
    print(f"epb demo: finished in {time.time() - t0:.0f} s; plots in {run_dir / 'plots'}:")
    for f in sorted((run_dir / "plots").glob("*.png")):
        print("  ", f)


if __name__ == "__main__":
    main()
