#!/usr/bin/env python3
"""The excavation laws moved behind one interface give the numbers they
gave before: the tiny tunnel drive under balance, rate, solid and pressure,
run by a baseline checkout (its decks and its build) and by this one, and
every history.csv column the two share compared cell by cell.

  excavation_laws_equal.py --base-root BASE --base-exe BASE/build/liggghts-epb \\
      --exe build/liggghts-epb --ground build/test_ground [--out DIR]

Prints per law the rows, the shared columns and the cells that differ (0
asked); exits 1 if any differ.  The baseline is made by `git archive REV |
tar -x -C BASE` and a build there (cmake -S BASE -B BASE/build).
"""
import argparse
import pathlib
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "post"))
import epb_post  # noqa: E402

LAWS = ("balance", "rate", "solid", "pressure")
CASE = {"scene": "tiny", "speed": 0.4, "chamber_length": 0.25, "openings": 1, "mu_cond": 0.1,
        "milestones": [0.45, 0.6], "last_milestone": 0.6, "progress": 100000, "chamber_pressure": 1e3,
        "pressure_gain": 0.5}


def drive(root, exe, ground, out, law):
    out.mkdir(parents=True, exist_ok=True)
    variables = dict(CASE, ground=ground, out=out, excavation=law, python=sys.executable)
    # each checkout with its own decks (epb_post.liggghts_command names this one's)
    cmd = [str(exe), "-echo", "none", "-in", str(root / "decks/tunnel/in.tunnel"), "-log", "none",
           "-var", "decks", str(root / "decks")]
    for k, v in variables.items():
        cmd += ["-var", k] + ([str(x) for x in v] if isinstance(v, list) else [str(v)])
    p = subprocess.run(cmd, cwd=out, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"excavation_laws_equal.py: {exe} under {law} exited {p.returncode}: "
                 + next((l for l in (p.stdout + p.stderr).splitlines() if l.startswith("ERROR")), "no ERROR line"))
    return epb_post.read_rows(out / "history.csv")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--base-root", type=pathlib.Path, required=True, help="the baseline checkout (its decks/)")
    ap.add_argument("--base-exe", type=pathlib.Path, required=True)
    ap.add_argument("--exe", type=pathlib.Path, required=True)
    ap.add_argument("--ground", type=pathlib.Path, required=True, help="a tiny ground (ground.restart)")
    ap.add_argument("--out", type=pathlib.Path, default=None, help="where the runs go (default: a temporary folder)")
    a = ap.parse_args(argv)
    work = a.out or pathlib.Path(tempfile.mkdtemp(prefix="laws_equal_"))
    differing = 0
    for law in LAWS:
        base = drive(a.base_root.resolve(), a.base_exe.resolve(), a.ground.resolve(), work / f"base_{law}", law)
        new = drive(ROOT, a.exe.resolve(), a.ground.resolve(), work / f"new_{law}", law)
        cols = [c for c in base[0] if c in new[0]]
        cells = sum(x[c] != y[c] for x, y in zip(base, new) for c in cols) + abs(len(base) - len(new)) * len(cols)
        differing += cells
        print(f"{law}: {len(base)} and {len(new)} rows, {len(cols)} shared columns, {cells} cells differ")
    sys.exit(1 if differing else 0)


if __name__ == "__main__":
    main()
