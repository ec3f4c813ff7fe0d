#!/usr/bin/env python3
"""The tunnel step's speed: the default path against its references, side by
side in one invocation (a benchmark, not a test: it reports what the machine
it runs on did; run it alone on quiet cores).

Variants, each the tunnel deck on GROUND with the face driven --advance
(prototype m) from its launch:
  stock         -var contact stock: LIGGGHTS's pair gran, the container and
                the machine as meshes, nve/sphere (the reference path)
  baseline      another build's default path: --baseline-exe with that
                build's own decks (--baseline-decks), e.g. a checkout of an
                earlier commit
  machine_mesh  this build's default path with the machine as meshes
                (-var machine mesh): what the segment machine alone gains
  walls_planes  this build's default path with the container as plane walls
                (-var walls planes): what the segment container alone gains
  default       this build's default path
and the measuring stick (the plain loop of the same law with no machine,
--stick SOURCE, compiled here with g++ -O3 -march=native) on GROUND's discs
at rest for --stick-steps steps.

Rounds are interleaved (every variant once, then again); the median of the
rounds is reported, and each variant's ratio to the others' medians.
Particle-steps per second come from LIGGGHTS's own loop times (start-up
excluded); each row also gives the log's balance (Nlocal min and max over
ranks) and density (neighbours per atom), which say what a rate means.

  step_speed.py --exe build/liggghts-epb --ground runs/small/ground --scene small \\
      [--baseline-exe REF/build/liggghts-epb --baseline-decks REF/decks] [--variants stock,default] \\
      [--stick ../shared/reference/disc2d_measuring_stick.cpp] [--np 1] [--rounds 3] [--tunnel-var split=balanced]
      [--out runs/bench/step_speed]
"""
import argparse
import pathlib
import re
import statistics
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / "post"))
import epb_post  # noqa: E402

STICK = re.compile(r"(\d+) discs, (\d+) steps, dt \S+ s: ([0-9.]+) s, ([0-9.]+) M particle-steps/s, ([0-9.]+) contacts/disc")
VARIANTS = ("stock", "baseline", "machine_mesh", "walls_planes", "default")
EMBED = 0.3  # decks/tunnel/in.tunnel's launch face position (prototype m)


def tunnel_command(a, variant, np, out):
    exe, decks = (a.baseline_exe, a.baseline_decks) if variant == "baseline" else (a.exe, ROOT / "decks")
    extra = {"stock": {"contact": "stock"}, "machine_mesh": {"machine": "mesh"},
             "walls_planes": {"walls": "planes"}}.get(variant, {})
    variables = dict(scene=a.scene, ground=a.ground, out=out, milestones=f"{EMBED + a.advance:g}",
                     python=sys.executable, progress=100000, **a.tunnel_vars, **extra)
    cmd = epb_post.mpi_prefix(np) + [str(exe), "-echo", "none", "-in", str(decks / "tunnel/in.tunnel"),
                                       "-log", str(out / "log.tunnel"), "-var", "decks", str(decks)]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    return cmd


def measure_tunnel(a, variant, np):
    out = a.out / f"{variant}_np{np}"
    out.mkdir(parents=True, exist_ok=True)
    p = subprocess.run(tunnel_command(a, variant, np, out), cwd=out, capture_output=True, text=True, timeout=7200)
    text = p.stdout + p.stderr
    if p.returncode != 0:
        sys.exit(f"step_speed.py: the {variant} variant failed ({out}):\n{text[-1500:]}")
    m = epb_post.run_rate(text)
    m["nlocal"] = f"{m['nlocal_min']:g}..{m['nlocal_max']:g}"
    return m


def measure_stick(a):
    p = subprocess.run([str(a.stick_exe), str(a.ground / "ground.dump"), str(a.stick_steps), f"{a.g:.12g}"],
                       capture_output=True, text=True, timeout=7200)
    m = STICK.search(p.stdout)
    if p.returncode != 0 or not m:
        sys.exit(f"step_speed.py: the measuring stick failed:\n{p.stdout[-800:]}{p.stderr[-800:]}")
    return {"rate": float(m.group(4)), "seconds": float(m.group(3)), "particles": int(m.group(1)),
            "nlocal": m.group(1), "neighs": float(m.group(5))}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", type=pathlib.Path, required=True)
    ap.add_argument("--ground", type=pathlib.Path, required=True, help="folder of decks/ground/in.ground's output")
    ap.add_argument("--scene", default="small", help="the scene GROUND was made for")
    ap.add_argument("--variants", default="stock,baseline,machine_mesh,default")
    ap.add_argument("--baseline-exe", type=pathlib.Path)
    ap.add_argument("--baseline-decks", type=pathlib.Path)
    ap.add_argument("--stick", type=pathlib.Path, help="the measuring stick's source (C++); none: not run")
    ap.add_argument("--stick-steps", type=int, default=20000)
    ap.add_argument("--np", default="1", help="rank counts, comma separated (each variant runs on each)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--advance", type=float, default=0.04, help="tunnel advance [prototype m]")
    ap.add_argument("--tunnel-var", action="append", default=[], metavar="NAME=VALUE",
                    help="a deck variable for every variant (repeatable), e.g. split=balanced")
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "runs/bench/step_speed")
    a = ap.parse_args(argv)
    bad = [t for t in a.tunnel_var if "=" not in t]
    if bad:
        sys.exit(f"step_speed.py: --tunnel-var {bad[0]!r}: expected NAME=VALUE")
    a.tunnel_vars = dict(t.split("=", 1) for t in a.tunnel_var)
    a.exe, a.ground, a.out = a.exe.resolve(), a.ground.resolve(), a.out.resolve()
    variants = a.variants.split(",")
    ranks = [int(n) for n in a.np.split(",")]
    bad = [v for v in variants if v not in VARIANTS]
    if bad:
        sys.exit(f"step_speed.py: --variants: unknown variant {bad[0]!r} ({', '.join(VARIANTS)})")
    if "baseline" in variants and not (a.baseline_exe and a.baseline_decks):
        sys.exit("step_speed.py: the baseline variant needs --baseline-exe and --baseline-decks")
    if "baseline" in variants:
        a.baseline_exe, a.baseline_decks = a.baseline_exe.resolve(), a.baseline_decks.resolve()
    if not (a.ground / "ground.restart").exists():
        sys.exit(f"step_speed.py: --ground {a.ground} holds no ground.restart (decks/ground/in.ground)")
    a.out.mkdir(parents=True, exist_ok=True)
    if a.stick:
        a.stick_exe = a.out / "measuring_stick"
        subprocess.run(["g++", "-O3", "-march=native", "-o", str(a.stick_exe), str(a.stick)], check=True)
        a.g = epb_post.deck_defaults(a.exe, ["g"], {"scene": a.scene})["g"]
        variants.append("stick")

    runs = {}
    keys = [(v, 1) if v == "stick" else (v, n) for v in variants for n in ([1] if v == "stick" else ranks)]
    for r in range(a.rounds):
        for v, n in keys:
            m = measure_stick(a) if v == "stick" else measure_tunnel(a, v, n)
            runs.setdefault((v, n), []).append(m)
            print(f"round {r + 1}: {v}, {n} rank(s): {m['rate']:.2f} M particle-steps/s ({m['particles']} particles, "
                  f"Nlocal {m['nlocal']}, {m['neighs']:.2f} neighbours/atom)", flush=True)
    median = {k: statistics.median(m["rate"] for m in runs[k]) for k in keys}
    label = {k: k[0] if len(ranks) == 1 or k[0] == "stick" else f"{k[0]}_np{k[1]}" for k in keys}
    rows = []
    for k in keys:
        last = runs[k][-1]
        row = {"variant": k[0], "ranks": k[1], "particles": last["particles"],
               "Mps_median": round(median[k], 3), "rates": " ".join(f"{m['rate']:.2f}" for m in runs[k]),
               "nlocal": last["nlocal"], "neighbours_per_atom": round(last["neighs"], 3)}
        row.update({f"over_{label[w]}": round(median[k] / median[w], 3) for w in keys})
        rows.append(row)
    md = epb_post.write_table(a.out, "step_speed", rows)
    print("\n".join(md))
    print(f"step_speed.py: wrote {a.out / 'step_speed.csv'} and .md")


if __name__ == "__main__":
    main()
