#!/usr/bin/env python3
"""The measured cost of tunnel cases per metre of advance, from each case's
own log: the run time of its "Loop time" lines over the distance the face
travelled in those runs, in prototype metres (the paper's scale: the
scene's metres over lambda).  A case stopped early (a short leg of a long
case) gives the same rate as a finished one, so the cost of a scene can be
measured without driving it to the end.

  case_cost.py runs/small/tunnel_mu0.5 runs/small_seed2/tunnel_mu0* --to 3.4 --out doc/results/cost/small

The face's travel per step comes from the thermo rows (the column of fix
tunnel_advance: its face x, at every -var progress steps and each run's
end), the steps and seconds from the Loop time lines of the runs that
finished (a killed run has none, and its steps are not counted), over
every leg of the case: the logs post/run_demo.py keeps of its earlier legs
(log.tunnel_legN) and log.tunnel, the newest.  With --to, the hours from the face's first position in the log to
that prototype position are projected at the measured rate, and labelled
so.
"""
import argparse
import pathlib
import re
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402

# the fix's ID, from its setup line (a case's first leg) or its progress lines
FIX_ID = re.compile(r"^(?:fix )?tunnel_advance (\S+): (?:placed at face|step \d+ face)", re.M)
HEADER = ["case", "particles", "d_over_d50", "ranks", "steps", "seconds", "face_from_proto", "advance_proto",
          "hours_per_proto_metre", "to_proto", "hours_to_projected"]


def case_cost(case, to=None):
    """One case's row of HEADER from its scene.csv and log.tunnel (or
    log.tunnel.xz, as a log kept in doc/results is)."""
    scene, log = case / "scene.csv", case / "log.tunnel"
    if not log.exists() and log.with_suffix(".tunnel.xz").exists():
        log = log.with_suffix(".tunnel.xz")
    for f in (scene, log):
        if not f.exists():
            raise epb_post.BadInput(f"{case}: no {f.name} (a folder of decks/tunnel/in.tunnel asked)")
    sc = epb_post.read_scene(case)
    lam, d50 = sc["lambda"], sc["d50"]
    text = "".join(epb_post.read_log(f) for f in [*epb_post.leg_logs(case), log])
    runs = epb_post.loop_times(text)
    ranks = {n for _, n, _, _ in runs}
    if len(ranks) != 1:
        raise epb_post.BadInput(f"{case}: runs on {sorted(ranks) or 'no'} ranks in its logs (a Loop time line "
                                "per finished run; a killed run has none); give a case of finished runs on one "
                                "rank count")
    steps_faces = face_by_step(text, log)
    (s0, x0), (s1, x1) = steps_faces[0], steps_faces[-1]
    steps = sum(k for _, _, k, _ in runs)
    seconds = sum(t for t, _, _, _ in runs)
    if steps == 0:
        raise epb_post.BadInput(f"{case}: no timed steps in its logs (only runs of 0 steps finished: a case "
                                "stopped in its first leg has no cost yet)")
    # the face moves a fixed distance per step (fix tunnel_advance); the
    # travel is that of the runs timed, in prototype metres
    advance = steps * (x1 - x0) / (s1 - s0) / lam
    face_from = x0 / lam
    if to is not None and to <= face_from:
        raise epb_post.BadInput(f"{case}: --to {to:g} is not ahead of the face's start, {face_from:.3g} m")
    hours_per_metre = seconds / 3600.0 / advance
    hours_to = (to - face_from) * hours_per_metre if to is not None else float("nan")
    return [str(case), int(sc["particles"]), sc["diameter"] / d50, ranks.pop(), steps, seconds,
            face_from, advance, hours_per_metre, to if to is not None else float("nan"), hours_to]


def face_by_step(text, log):
    """(step, face x) at every thermo row of the log: the column of fix
    tunnel_advance (named by its ID, as the fix's own lines give it),
    printed to 8 digits where its progress lines give 4."""
    m = FIX_ID.search(text)
    if not m:
        raise epb_post.BadInput(f"{log}: no setup or progress line of fix tunnel_advance (not a tunnel case's "
                                "log, or one run with -var progress 0)")
    fix_id, head, rows = m.group(1), None, []
    for line in text.splitlines():
        cells = line.split()
        if cells[:1] == ["Step"]:
            if fix_id not in cells:
                # the run of no steps before the machine exists (the deck
                # raising the box top on a fresh start) prints the default
                # thermo columns: no face to read
                head = None
                continue
            head, col = cells, cells.index(fix_id)
        elif line.startswith("Loop time"):
            head = None
        elif head and len(cells) == len(head) and cells[0].isdigit():
            rows.append((int(cells[0]), float(cells[col])))
    if len(rows) < 2 or rows[-1][0] == rows[0][0]:
        raise epb_post.BadInput(f"{log}: {len(rows)} thermo row(s) of a run, two steps apart or more needed")
    return rows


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
        epb_post.write_csv(epb_post.out_file(a.out, ".csv"), HEADER, rows)
        epb_post.out_file(a.out, ".md").write_text(
            "Written by `post/case_cost.py`: run time from each case's Loop time lines, advance from its steps "
            "and the face's travel per step (fix tunnel_advance's progress lines), in prototype metres.\n\n"
            + table + "\n")
        print(f"wrote {epb_post.out_file(a.out, '.csv')} {epb_post.out_file(a.out, '.md')}")


if __name__ == "__main__":
    main()
