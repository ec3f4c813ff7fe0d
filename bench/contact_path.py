#!/usr/bin/env python3
"""The fast contact path against the stock one, side by side in one
invocation (a benchmark, not a test: it reports what the machine it runs on did).

Scenes, each on the stock path (-var contact stock: LIGGGHTS's pair gran and
mesh container walls) and the fast path (the decks' default: pair
gran/disc2d, plane container walls):
  tunnel  the tunnel deck on GROUND, the machine driven --advance (prototype
          m) from its launch position
  hold    GROUND at rest under gravity in a plane-walled container
          (bench/decks/in.hold), --hold-steps steps
  tiled   --copies side-by-side copies of GROUND at rest (bench/tile_ground.py),
          a large dense scene (about 150 000 discs from the small ground)
Rounds are interleaved (round 1: every scene, rank count and path; then
round 2 ...), the median of the rounds is reported.  Particle-steps per
second come from LIGGGHTS's own loop times (start-up excluded); each row also
reports the log's balance (Nlocal min and max over ranks) and density
(neighbours per atom), which say what a rate means.

  contact_path.py --exe build/liggghts-epb --ground runs/small/ground --scene small
                  [--scenes tunnel,hold,tiled] [--np 1,2] [--rounds 2] [--out runs/bench/contact_path]
"""
import argparse
import pathlib
import statistics
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / "post"))
import epb_post  # noqa: E402

PATHS = ("stock", "fast")


def command(a, scene, path, np, out):
    both = {"scene": a.scene, "contact": path}
    if scene == "tunnel":
        embed = 0.3  # decks/tunnel/in.tunnel's launch face position (prototype m)
        return epb_post.liggghts_command(a.exe, ROOT / "decks/tunnel/in.tunnel",
                                         dict(both, ground=a.ground, out=out, milestones=f"{embed + a.advance:g}",
                                              python=sys.executable, progress=100000), out / "log.tunnel", np)
    data, width = a.data[scene]
    steps = a.hold_steps if scene == "hold" else a.tiled_steps
    return epb_post.liggghts_command(a.exe, HERE / "decks/in.hold", dict(both, data=data, width=width, steps=steps),
                                     out / "log.liggghts", np)


def measure(a, scene, path, np):
    out = a.out / f"{scene}_{path}_np{np}"
    out.mkdir(parents=True, exist_ok=True)
    p = subprocess.run(command(a, scene, path, np, out), cwd=out, capture_output=True, text=True, timeout=7200)
    text = p.stdout + p.stderr
    if p.returncode != 0:
        sys.exit(f"contact_path.py: {scene} on the {path} path, {np} rank(s), failed ({out}):\n{text[-1500:]}")
    return epb_post.run_rate(text)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", type=pathlib.Path, required=True)
    ap.add_argument("--ground", type=pathlib.Path, required=True, help="folder of decks/ground/in.ground's output")
    ap.add_argument("--scene", default="small", help="the scene GROUND was made for")
    ap.add_argument("--scenes", default="tunnel,hold,tiled")
    ap.add_argument("--np", default="1,2")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--advance", type=float, default=0.02, help="tunnel advance [prototype m]")
    ap.add_argument("--hold-steps", type=int, default=5000)
    ap.add_argument("--tiled-steps", type=int, default=300)
    ap.add_argument("--copies", type=int, default=36)
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "runs/bench/contact_path")
    a = ap.parse_args(argv)
    a.exe, a.ground, a.out = a.exe.resolve(), a.ground.resolve(), a.out.resolve()
    scenes = a.scenes.split(",")
    ranks = [int(n) for n in a.np.split(",")]
    bad = [s for s in scenes if s not in ("tunnel", "hold", "tiled")]
    if bad:
        sys.exit(f"contact_path.py: --scenes: unknown scene {bad[0]!r} (tunnel, hold, tiled)")
    if not (a.ground / "ground.restart").exists():
        sys.exit(f"contact_path.py: --ground {a.ground} holds no ground.restart (decks/ground/in.ground)")
    a.out.mkdir(parents=True, exist_ok=True)
    a.data = {}
    for scene, copies in (("hold", 1), ("tiled", a.copies)):
        if scene in scenes:
            data = a.out / f"{scene}.data"
            width = subprocess.run([sys.executable, str(HERE / "tile_ground.py"), str(a.ground), "--copies",
                                    str(copies), "--out", str(data)], check=True, capture_output=True,
                                   text=True).stdout.strip()
            a.data[scene] = (data, width)

    runs = {}
    for r in range(a.rounds):
        for scene in scenes:
            for np in ranks:
                for path in PATHS:
                    m = measure(a, scene, path, np)
                    runs.setdefault((scene, np, path), []).append(m)
                    print(f"round {r + 1}: {scene}, {np} rank(s), {path}: {m['rate']:.2f} M particle-steps/s "
                          f"({m['particles']} particles, Nlocal {m['nlocal_min']:g}..{m['nlocal_max']:g}, "
                          f"{m['neighs']:.2f} neighbours/atom)", flush=True)

    rows = []
    for scene in scenes:
        one = {p: statistics.median(m["rate"] for m in runs[(scene, ranks[0], p)]) for p in PATHS}
        for np in ranks:
            rate = {p: statistics.median(m["rate"] for m in runs[(scene, np, p)]) for p in PATHS}
            last = runs[(scene, np, "fast")][-1]
            rows.append({"scene": scene, "ranks": np, "particles": last["particles"],
                         "stock_Mps": round(rate["stock"], 3), "fast_Mps": round(rate["fast"], 3),
                         "fast_over_stock": round(rate["fast"] / rate["stock"], 3),
                         "fast_speedup_over_1_rank": round(rate["fast"] / one["fast"], 3),
                         "stock_speedup_over_1_rank": round(rate["stock"] / one["stock"], 3),
                         "nlocal_min": last["nlocal_min"], "nlocal_max": last["nlocal_max"],
                         "neighbours_per_atom": last["neighs"],
                         "rates_stock": " ".join(f"{m['rate']:.2f}" for m in runs[(scene, np, "stock")]),
                         "rates_fast": " ".join(f"{m['rate']:.2f}" for m in runs[(scene, np, "fast")])})
    md = epb_post.write_table(a.out, "contact_path", rows)
    print("\n".join(md))
    print(f"contact_path.py: wrote {a.out / 'contact_path.csv'} and .md")


if __name__ == "__main__":
    main()
