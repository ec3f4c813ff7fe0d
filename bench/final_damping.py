#!/usr/bin/env python3
"""What local damping in the finished ground's first settle (decks/ground
-var final_damping) changes, against what it saves: from the same state
after the last layer, the final settle is run once per value, and each
ground is compared with the first value's (the reference, 0: contact
damping alone).  A benchmark, not a test: run it on a quiet machine.

  final_damping.py --scene small --layers 5 --seeds 1,2,3 --values 0,0.7 --out runs/bench_final
  final_damping.py ... --layer-restarts 'runs/bench/ground_seed{seed}/layer_5.restart'

Without --layer-restarts each seed's ground is first made up to its last
layer (-var stop_layer), which is most of the time.  Per value, the table
gives the final settle's steps and wall time, the mean planar void ratio's
and the bands' (10) largest difference from the reference, and the largest
disc displacement from the reference in d50, each the largest over the
seeds; the floor beside them is the reference's scatter over the seeds
(the standard deviation of the mean void ratio between realizations).
"""
import argparse
import pathlib
import shutil
import subprocess
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "post"))
import epb_post  # noqa: E402


def run_ground(a, out, variables):
    out.mkdir(parents=True, exist_ok=True)
    v = {"scene": a.scene, "layers": a.layers, "out": out, "python": sys.executable, **variables}
    log = epb_post.deck_log("in.ground", out)
    cmd = epb_post.liggghts_command(a.exe, ROOT / "decks/ground/in.ground", v, log, a.np)
    t0 = time.time()
    p = subprocess.run(cmd, cwd=out, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"final_damping.py: the ground deck failed in {out} (exit {p.returncode}); see {log}")
    return time.time() - t0, p.stdout


def layer_restart(a, seed):
    """The restart after the last layer of seed's ground: given, or made."""
    if a.layer_restarts:
        path = pathlib.Path(a.layer_restarts.format(seed=seed))
        if not path.is_file():
            sys.exit(f"final_damping.py: --layer-restarts: no file '{path}' for seed {seed}")
        return path
    out = a.out / f"layers_seed{seed}"
    path = out / f"layer_{a.layers}.restart"
    if not path.is_file():
        run_ground(a, out, {"seed": seed, "stop_layer": a.layers})
    return path


def positions(p):
    order = np.argsort(p["id"])
    return np.column_stack([p["x"][order], p["z"][order]])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=str(ROOT / "build/liggghts-epb"), type=epb_post.executable)
    ap.add_argument("--scene", default="small")
    ap.add_argument("--layers", type=int, required=True, help="the ground's layer count")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--values", default="0,0.7", help="final_damping values; the first is the reference")
    ap.add_argument("--layer-restarts", help="path of each seed's restart after its last layer, with {seed}")
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--out", type=pathlib.Path, required=True)
    a = ap.parse_args(argv)
    a.out = a.out.resolve()
    seeds = [int(s) for s in a.seeds.split(",")]
    values = [float(v) for v in a.values.split(",")]
    results = {}  # (seed, value) -> dict
    for seed in seeds:
        restart = layer_restart(a, seed)
        for value in values:
            out = a.out / f"final_seed{seed}_fd{value:g}"
            shutil.rmtree(out, ignore_errors=True)
            out.mkdir(parents=True)
            shutil.copy(restart, out / restart.name)
            wall, text = run_ground(a, out, {"seed": seed, "resume_layer": a.layers, "final_damping": value})
            p = epb_post.read_dump(out / "ground.dump")
            info = epb_post.read_csv(out / "ground_info.csv")
            results[seed, value] = {"wall": wall, "steps": sum(k for _, _, k, _ in epb_post.loop_times(text)), "dump": p,
                                    "ke_ratio": float(info["ke_ratio"][0]),
                                    "bands": epb_post.planar_void_ratio_bands(p, 10)}
            print(f"final_damping.py: seed {seed}, final_damping {value:g}: {results[seed, value]['steps']} steps, "
                  f"{wall:.1f} s, ke ratio {results[seed, value]['ke_ratio']:.2g}", flush=True)
    ref = values[0]
    floor = float(np.std([results[s, ref]["bands"][3] for s in seeds], ddof=1)) if len(seeds) > 1 else float("nan")
    rows = []
    for value in values:
        diffs = []
        for s in seeds:
            r, b = results[s, ref], results[s, value]
            d50 = epb_post.grading(r["dump"]["radius"])["d50"]
            moved = float(np.abs(positions(b["dump"]) - positions(r["dump"])).max()) / d50
            diffs.append((abs(b["bands"][3] - r["bands"][3]), float(np.abs(b["bands"][2] - r["bands"][2]).max()),
                          moved))
        rows.append([f"{value:g}", f"{np.mean([results[s, value]['steps'] for s in seeds]):.0f}",
                     f"{np.mean([results[s, value]['wall'] for s in seeds]):.1f}",
                     f"{max(results[s, value]['ke_ratio'] for s in seeds):.2g}",
                     f"{max(d[0] for d in diffs):.2g}", f"{max(d[1] for d in diffs):.2g}",
                     f"{max(d[2] for d in diffs):.3g}", f"{floor:.2g}"])
    head = ["final_damping", "steps_mean", "wall_s_mean", "ke_ratio_max", "mean_void_ratio_diff_max",
            "band_void_ratio_diff_max", "displacement_max_d50", "seeds_void_ratio_sd"]
    epb_post.write_csv(a.out / "final_damping.csv", head, rows)
    md = [f"Final settle of the {a.scene} ground ({a.layers} layers), seeds {a.seeds}, {a.np} rank(s); "
          f"reference final_damping {ref:g} (bench/final_damping.py)", "",
          "| " + " | ".join(head) + " |", "|" + "---|" * len(head)] + ["| " + " | ".join(r) + " |" for r in rows]
    (a.out / "final_damping.md").write_text("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
