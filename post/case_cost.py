#!/usr/bin/env python3
"""The measured cost of tunnel cases per metre of advance, from each case's
own log: the run time of its "Loop time" lines over the distance the face
travelled in those runs, in prototype metres (the paper's scale: the
scene's metres over lambda).  A case stopped early (a short leg of a long
case) gives the same rate as a finished one, so the cost of a scene can be
measured without driving it to the end.

  case_cost.py runs/small/tunnel_mu0.5 runs/small_seed2/tunnel_mu0* --to 3.4 --out doc/results/cost/small

The face's travel per step comes from the progress lines of fix
tunnel_advance (`tunnel_advance ID: step S face X m of ...`, every
-var progress steps), the steps from the Loop time lines; a resumed case's
log.tunnel holds its last leg only, and the rate is that leg's.  With --to,
the hours from the face's first position in the log to that prototype
position are projected at the measured rate, and labelled so.
"""
import argparse
import pathlib
import re
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402

PROGRESS = re.compile(r"^tunnel_advance \S+: step (\d+) face (\S+) m of", re.M)
HEADER = ["case", "particles", "d_over_d50", "ranks", "steps", "seconds", "face_from_proto", "advance_proto",
          "hours_per_proto_metre", "to_proto", "hours_to_projected"]


def case_cost(case, to=None):
    """One case's row of HEADER from its scene.csv and log.tunnel."""
    scene, log = case / "scene.csv", case / "log.tunnel"
    for f in (scene, log):
        if not f.exists():
            sys.exit(f"case_cost: {case}: no {f.name} (a folder of decks/tunnel/in.tunnel asked)")
    sc = epb_post.read_scene(case)
    lam, d50 = sc["lambda"], sc["d50"]
    text = epb_post.read_log(log)
    runs = epb_post.loop_times(text)
    progress = [(int(s), float(x)) for s, x in PROGRESS.findall(text)]
    if len(progress) < 2:
        sys.exit(f"case_cost: {log}: {len(progress)} progress line(s) of fix tunnel_advance, two or more needed "
                 "(run the case with a smaller -var progress)")
    ranks = {n for _, n, _, _ in runs}
    if len(ranks) != 1:
        sys.exit(f"case_cost: {log}: runs on {sorted(ranks)} ranks in one log; give one rank count per case")
    (s0, x0), (s1, x1) = progress[0], progress[-1]
    per_step = (x1 - x0) / (s1 - s0)
    steps = sum(k for _, _, k, _ in runs)
    seconds = sum(t for t, _, _, _ in runs)
    advance = steps * per_step / lam
    # the face where the log's runs began: the first progress line, less the
    # travel of the steps before it in the log's first run
    face_from = (x0 - (s0 - first_run_start(text, s0)) * per_step) / lam
    hours_per_metre = seconds / 3600.0 / advance
    hours_to = (to - face_from) * hours_per_metre if to is not None else float("nan")
    return [str(case), int(sc["particles"]), sc["diameter"] / d50, ranks.pop(), steps, seconds,
            face_from, advance, hours_per_metre, to if to is not None else float("nan"), hours_to]


def first_run_start(text, first_progress):
    """The step at which the log's first run began: the first row of its first
    thermo table (without a thermo table, the first progress line's step)."""
    m = re.search(r"^\s*Step\s.*\n\s*(\d+)\s", text, re.M)
    return int(m.group(1)) if m else first_progress


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cases", nargs="+", type=pathlib.Path, help="tunnel case folders (scene.csv, log.tunnel)")
    ap.add_argument("--to", type=float, help="project the hours from the log's first face position to this "
                    "prototype position [m], e.g. 3.4 (the study's last milestone)")
    ap.add_argument("--out", type=pathlib.Path, help="write OUT.csv and OUT.md")
    a = ap.parse_args(argv)
    rows = [case_cost(c, a.to) for c in a.cases]
    lines = ["| case | particles | D / d50 | ranks | steps | run time [s] | face from [m] | advance [m] | "
             "hours per metre | hours to --to (projected) |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r[0]} | {r[1]} | {r[2]:.2f} | {r[3]} | {r[4]} | {r[5]:.0f} | {r[6]:.3f} | {r[7]:.3f} | "
                     f"{r[8]:.3g} | " + (f"{r[10]:.3g} (to {r[9]:g} m)" if a.to is not None else "") + " |")
    table = "\n".join(lines)
    print(table)
    if a.out:
        a.out.parent.mkdir(parents=True, exist_ok=True)
        epb_post.write_csv(a.out.with_suffix(".csv"), HEADER, rows)
        a.out.with_suffix(".md").write_text(
            "Written by `post/case_cost.py`: run time from each case's Loop time lines, advance from its steps "
            "and the face's travel per step (fix tunnel_advance's progress lines), in prototype metres.\n\n"
            + table + "\n")
        print(f"wrote {a.out.with_suffix('.csv')} {a.out.with_suffix('.md')}")


if __name__ == "__main__":
    main()
