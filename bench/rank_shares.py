#!/usr/bin/env python3
"""How the ranks share a tunnel scene: particles and ghosts per rank for each
rank count and each split of the tunnel deck (-var split z|balanced), read
from the engine's own log (Nlocal, Nghost: ave max min) after a short drive.
A measure of the decomposition, not of speed: the ranks may outnumber the
cores (they are run oversubscribed, one after another), and the table says
nothing about time.

  rank_shares.py --ground runs/small/ground --scene small --ranks 2,4,16,64 --out doc/results/bench/ranks

Writes rank_shares_<scene>.csv and .md: per rank count and split, the grid,
Nlocal mean / max / min, max over mean (the slowest rank's load against a
fair share), and Nghost over Nlocal (the ghost copies each rank keeps and
exchanges, per particle it owns).
"""
import argparse
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "post"))
import epb_post  # noqa: E402

STAT = re.compile(r"^(Nlocal|Nghost):\s+([\d.e+-]+) ave ([\d.e+-]+) max ([\d.e+-]+) min")
GRID = re.compile(r"^\s*(\d+) by (\d+) by (\d+) MPI processor grid|^fix rank_split: (\d+) x (\d+) x (\d+) ranks")


def shares(log):
    """(grid text, {Nlocal: (ave, max, min), Nghost: ...}) of the first run in a log."""
    grid, stats = None, {}
    for line in log.read_text().splitlines():
        g = GRID.match(line)
        if g:
            grid = " x ".join(x for x in g.groups() if x)
        m = STAT.match(line)
        if m and m.group(1) not in stats:
            stats[m.group(1)] = tuple(float(m.group(k)) for k in (2, 3, 4))
        if len(stats) == 2:
            break
    if len(stats) < 2:
        sys.exit(f"rank_shares.py: no Nlocal/Nghost lines in {log}")
    return grid, stats


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=str(ROOT / "build/liggghts-epb"), type=epb_post.executable)
    ap.add_argument("--ground", type=pathlib.Path, required=True, help="a ground folder (decks/ground)")
    ap.add_argument("--scene", default="small")
    ap.add_argument("--ranks", default="2,4,16")
    ap.add_argument("--splits", default="z,balanced")
    ap.add_argument("--face", type=float, default=0.301, help="prototype face position the drive stops at [m]")
    ap.add_argument("--out", type=pathlib.Path, required=True)
    a = ap.parse_args(argv)
    rows = []
    for n in (int(r) for r in a.ranks.split(",")):
        for split in a.splits.split(","):
            run = (a.out / f"shares_{a.scene}_np{n}_{split}").resolve()
            run.mkdir(parents=True, exist_ok=True)
            v = {"scene": a.scene, "ground": a.ground.resolve(), "out": run, "split": split, "mu_cond": 0.5,
                 "milestones": f"{a.face:g}", "last_milestone": f"{a.face:g}", "python": sys.executable}
            cmd = epb_post.liggghts_command(a.exe, ROOT / "decks/tunnel/in.tunnel", v, run / "log.tunnel", n)
            p = subprocess.run(cmd, cwd=run, capture_output=True, text=True)
            if p.returncode != 0:
                sys.exit(f"rank_shares.py: {n} ranks, split {split}: exit {p.returncode}; see {run / 'log.tunnel'}")
            grid, st = shares(run / "log.tunnel")
            ave, hi, lo = st["Nlocal"]
            rows.append((n, split, grid, f"{ave:.1f}", int(hi), int(lo), f"{hi / ave:.3f}",
                         f"{st['Nghost'][0] / ave:.3f}"))
            print(f"rank_shares: {n} ranks, split {split}: grid {grid}, Nlocal {ave:.1f} ave {hi:.0f} max "
                  f"{lo:.0f} min, max/mean {hi / ave:.3f}, ghosts per particle {st['Nghost'][0] / ave:.3f}",
                  flush=True)
    head = ["ranks", "split", "grid", "nlocal_mean", "nlocal_max", "nlocal_min", "max_over_mean",
            "ghosts_per_particle"]
    epb_post.write_csv(a.out / f"rank_shares_{a.scene}.csv", head, rows)
    md = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)] + ["| " + " | ".join(map(str, r)) + " |"
                                                                       for r in rows]
    (a.out / f"rank_shares_{a.scene}.md").write_text("\n".join(md) + "\n")
    print(f"wrote {a.out / f'rank_shares_{a.scene}.csv'}/.md")


if __name__ == "__main__":
    main()
