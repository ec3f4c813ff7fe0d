#!/usr/bin/env python3
"""The study report on the tiny ground (fixture of test_ground.py), fast
subset: four conditioning cases (0.5, 0.3, 0.1, 0) driven from 0.3 to 0.5 m
with milestones 0.4 and 0.5, then post/study_report.py.  Checks that the
report lists every conclusion, that each measured row carries a finite value
for every case (or every milestone), that each verdict is one of holds /
does not hold / not measured, a "not measured" row says why, and that the
figures it names exist.  Then a case recorded as run with other deck
variables (post/run_demo.py's tunnel_vars.txt) must make the report refuse
the mix in one line.

  test_report.py --np N --ground DIR
"""
import csv
import math
import pathlib
import subprocess
import sys

from epb_testlib import DECKS, POST, check, main_np, run, workdir

NP = main_np()
GROUND = pathlib.Path(sys.argv[sys.argv.index("--ground") + 1]).resolve()
EXPECTED_IDS = ["S1", "S2", "S3", "S4", "S5", "S6", "V1", "V2", "V3", "H1", "H2", "H3", "F1", "A1", "V4"]


def main():
    study = workdir("study")
    for mu in (0.5, 0.3, 0.1, 0.0):
        out = study / f"tunnel_mu{mu:g}"
        out.mkdir()
        run(DECKS / "tunnel/in.tunnel",
            {"scene": "tiny", "ground": GROUND, "out": out, "mu_cond": mu, "speed": 0.4, "chamber_length": 0.25,
             "milestones": [0.4, 0.5], "last_milestone": 0.5, "python": sys.executable, "progress": 100000},
            np=NP, cwd=out, timeout=900)
    p = subprocess.run([sys.executable, str(POST / "study_report.py"), str(study), "--milestone", "0.5"],
                       capture_output=True, text=True)
    check(p.returncode == 0, "study_report.py exit status", 0, f"{p.returncode} {p.stderr[-300:]}")
    rep = study / "report"
    with open(rep / "conclusions.csv") as f:
        rows = list(csv.DictReader(f))
    ids = [r["id"] for r in rows]
    check(ids == EXPECTED_IDS, "conclusion rows in the report", " ".join(EXPECTED_IDS), " ".join(ids))
    bad = []
    for r in rows:
        verdict = r["verdict"]
        if verdict not in ("holds", "does not hold", "not measured"):
            bad.append(f"{r['id']}: verdict '{verdict}'")
        elif verdict == "not measured":
            if not r["note"]:
                bad.append(f"{r['id']}: not measured without a reason")
        else:
            cells = [c.split(":", 1)[1].strip() for c in r["values"].split(";") if ":" in c]
            # S4-S6 compare two frictions; A1's rule reads friction 0.3 and 0.1
            # (its ratio is undefined for a case where nothing settles)
            want = 4 if r["id"] not in ("S4", "S5", "S6", "A1") else 2
            numbers = [c.split()[0] for c in cells]
            finite = [n for n in numbers if _finite(n)]
            if len(finite) < want:
                bad.append(f"{r['id']}: {len(finite)} finite values of {want} ({r['values']})")
    measured = sum(r["verdict"] != "not measured" for r in rows)
    check(not bad, f"rows filled from data ({measured} measured of {len(rows)})", "no defects", "; ".join(bad) or 0)
    check(measured >= 12, "conclusions measurable on the tiny study", ">= 12", measured)
    text = (rep / "report.md").read_text()
    figures = [line.split("(")[-1].rstrip(")") for line in text.splitlines() if line.startswith("![")]
    missing = [f for f in figures if not (rep / f).exists()]
    check(len(figures) >= 10 and not missing, "figures named in report.md that exist", ">= 10, none missing",
          f"{len(figures)} named, missing {missing}")
    # cases that ran with different physics are not one study
    (study / "tunnel_mu0.5" / "tunnel_vars.txt").write_text("machine_friction_factor=0\n")
    (study / "tunnel_mu0" / "tunnel_vars.txt").write_text("machine_friction_factor=1\n")
    p = subprocess.run([sys.executable, str(POST / "study_report.py"), str(study), "--milestone", "0.5",
                        "--out", str(study / "report_mixed")], capture_output=True, text=True)
    lines = p.stderr.strip().splitlines()
    check(p.returncode != 0 and len(lines) == 1 and "different deck variables" in p.stderr,
          "report of cases with different deck variables", "refused in one line",
          f"exit {p.returncode}, stderr {p.stderr.strip()[-200:]!r}")


def _finite(text):
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


if __name__ == "__main__":
    main()
