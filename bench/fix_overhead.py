#!/usr/bin/env python3
"""What the project's tunnel fixes cost per step: runs the
tunnel deck on a ground and compares the time spent inside fix
tunnel_advance, chamber_delete and region_friction (their own-time vector
elements, the slowest rank) with the total loop time of the runs, and prints
LIGGGHTS's own breakdown (Pair, Neigh, Comm, Output, Other: 3.8 counts the fixes in Other).

  fix_overhead.py --exe build/liggghts-epb --ground build/test_ground --scene tiny [--np 1] [--out DIR]
"""
import argparse
import pathlib
import re
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "post"))
import epb_post  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=str(ROOT / "build/liggghts-epb"), type=epb_post.executable)
    ap.add_argument("--ground", type=pathlib.Path, required=True)
    ap.add_argument("--scene", default="tiny")
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--to", type=float, default=0.6, help="face position to drive to [m, prototype]")
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "runs/bench/fix_overhead")
    a = ap.parse_args(argv)
    out = a.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    cmd = epb_post.liggghts_command(a.exe, ROOT / "decks/tunnel/in.tunnel",
                                    {"scene": a.scene, "ground": a.ground.resolve(), "out": out,
                                     "milestones": f"{a.to:g}", "last_milestone": f"{a.to:g}",
                                     "python": sys.executable, "progress": 0}, out / "log.tunnel", a.np)
    t0 = time.time()
    p = subprocess.run(cmd, cwd=out, capture_output=True, text=True)
    wall = time.time() - t0
    text = p.stdout + p.stderr
    if p.returncode != 0:
        sys.exit(f"fix_overhead.py: tunnel run failed:\n{text[-800:]}")
    loop = sum(float(m) for m in re.findall(r"Loop time of ([0-9.eE+-]+) on", text))
    steps = sum(int(m) for m in re.findall(r"Loop time of [0-9.eE+-]+ on \d+ procs for (\d+) steps", text))
    m = re.search(r"tunnel: time in fixes .*?: ([0-9.eE+-]+) s", text)
    if not m:
        sys.exit("fix_overhead.py: the deck did not print the fixes' own time (decks/tunnel/in.tunnel)")
    fixes = float(m.group(1))
    parts = {}
    # LIGGGHTS 3.8 prints no Modify line: the fixes (integration, mesh walls, these) are in Other
    for name in ("Pair", "Neigh", "Comm", "Outpt", "Other"):
        vals = [float(x) for x in re.findall(rf"^{name}\s+time \(%\) = ([0-9.eE+-]+)", text, re.M)]
        parts[name] = sum(vals)
    rows = [("loop time (all runs) [s]", f"{loop:.2f}"), ("steps", steps),
            ("project tunnel fixes' own time [s]", f"{fixes:.3f}"),
            ("project fixes / loop time", f"{100 * fixes / loop:.2f} %")]
    rows += [(f"LIGGGHTS {k} time [s]", f"{v:.2f} ({100 * v / loop:.1f} %)") for k, v in parts.items()]
    epb_post.write_csv(out / "fix_overhead.csv", ["quantity", "value"], rows)
    print(f"fix overhead, scene {a.scene}, {a.np} rank(s), face 0.3 -> {a.to:g} m, wall {wall:.1f} s:")
    for k, v in rows:
        print(f"  {k}: {v}")


if __name__ == "__main__":
    main()
