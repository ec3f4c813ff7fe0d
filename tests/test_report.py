#!/usr/bin/env python3
"""The study report on the tiny ground (fixture of test_ground.py), fast
subset: four conditioning cases (0.5, 0.3, 0.1, 0) driven from 0.3 to 1.2 m
with the observation points at x = 0.6 m (one D ahead of the launch, so
that their histories reach 2 D past them) and milestones 0.4, 0.5, 0.6 and
1.2, then post/study_report.py reading the fields at 0.5 m, the advance
series at 0.4-0.6 m and A and B converged at 1.2 m.  Checks that the
report lists every conclusion, that each measured row carries a finite value
for every case (or every milestone), that each verdict is one of holds /
does not hold / not measured, a "not measured" row says why, and that the
figures it names exist.  Then a case recorded as run with other deck
variables (post/run_demo.py's tunnel_vars.txt) must make the report refuse
the mix in one line.

  test_report.py --np N --ground DIR
  test_report.py realizations --np N --ground DIR   (post/resolution_report.py
      over two realizations: realizations())
"""
import math
import pathlib
import shutil
import subprocess
import sys

from epb_testlib import DECKS, POST, check, main_np, run, workdir

sys.path.insert(0, str(POST))
import epb_post  # noqa: E402

NP = main_np()
GROUND = pathlib.Path(sys.argv[sys.argv.index("--ground") + 1]).resolve()
OBS_X, MILESTONES = 0.6, [0.4, 0.5, 0.6, 1.2]
READINGS = ["--milestone", "0.5", "--advances", "0.4,0.5,0.6", "--converged", "1.2"]
EXPECTED_IDS = ["S1", "S2", "S3", "S4", "S5", "S6", "V1", "V2", "V3", "H1", "H2", "H3", "F1", "A1", "V4",
                "S7", "V5", "V6", "V7", "H4", "H5"]
# the reasons a row may give for no verdict on the tiny study: a friction
# whose ratio is undefined (A1), a change within the noise floor, no
# upheaval to erase (S5), a face still within 2 D of the launch (V5)
NO_VERDICT_REASONS = ("undefined", "noise floor", "no upheaval", "of the launch")


def tiny_study(study, ground):
    """The four cases on one ground, then its report (study/report)."""
    physics = {"speed": 0.4, "chamber_length": 0.25, "obs_x": OBS_X}
    for mu in (0.5, 0.3, 0.1, 0.0):
        out = study / f"tunnel_mu{mu:g}"
        out.mkdir()
        # the record post/run_demo.py keeps of the variables beside the defaults
        (out / "tunnel_vars.txt").write_text("".join(f"{k}={v}\n" for k, v in sorted(physics.items())))
        run(DECKS / "tunnel/in.tunnel",
            {"scene": "tiny", "ground": ground, "out": out, "mu_cond": mu, **physics, "milestones": MILESTONES,
             "last_milestone": MILESTONES[-1], "python": sys.executable, "progress": 100000},
            np=NP, cwd=out, timeout=900)
    p = subprocess.run([sys.executable, str(POST / "study_report.py"), str(study), *READINGS],
                       capture_output=True, text=True)
    check(p.returncode == 0, f"study_report.py exit status ({study.name})", 0, f"{p.returncode} {p.stderr[-300:]}")
    return study / "report"


def main():
    study = workdir("study")
    rep = tiny_study(study, GROUND)
    rows = epb_post.read_rows(rep / "conclusions.csv")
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
            # S4-S6 compare three advances of one friction; A1's rule reads
            # friction 0.3 and 0.1 (its ratio is undefined for a case where
            # nothing settles); V2 reads friction 0.5 alone
            want = {"S4": 3, "S5": 3, "S6": 3, "A1": 2, "V2": 1, "S7": 1}.get(r["id"], 4)
            numbers = [c.split()[0] for c in cells]
            finite = [n for n in numbers if _finite(n)]
            if len(finite) < want:
                bad.append(f"{r['id']}: {len(finite)} finite values of {want} ({r['values']})")
    measured = sum(r["verdict"] != "not measured" for r in rows)
    check(not bad, f"rows filled from data ({measured} measured of {len(rows)})", "no defects", "; ".join(bad) or 0)
    # every row is measured on the tiny study's runs, or says why no verdict
    # can be drawn from them (no case or milestone is missing there)
    unexplained = [f"{r['id']}: {r['note'][:80]}" for r in rows if r["verdict"] == "not measured"
                   and not any(w in r["note"] for w in NO_VERDICT_REASONS)]
    check(not unexplained, "rows not measured on the tiny study for another reason than noise or undefined",
          "none", "; ".join(unexplained) or "none")
    check(measured >= len(EXPECTED_IDS) // 2, "conclusions measurable on the tiny study",
          f">= {len(EXPECTED_IDS) // 2}", measured)
    unquoted = [r["id"] for r in rows if len(r["paper"]) < 40]
    check(not unquoted, "rows without the paper's sentence", "none", unquoted)
    table = epb_post.read_rows(rep / "cases.csv")
    got = sorted((r["friction"], r["milestone"]) for r in table)
    want_rows = sorted((f"{f:g}", f"{m:g}") for f in (0.5, 0.3, 0.1, 0.0) for m in MILESTONES)
    check(got == want_rows, "case table rows (friction, milestone)", len(want_rows), got)
    bad = [r for r in table if not (_finite(r["excavation_ratio"]) and _finite(r["volume_loss_percent"]))]
    check(not bad, "case table rows without a finite excavation ratio and volume loss", "none", bad[:2])
    text = (rep / "report.md").read_text()
    figures = [line.split("(")[-1].rstrip(")") for line in text.splitlines() if line.startswith("![")]
    missing = [f for f in figures if not (rep / f).exists()]
    check(len(figures) >= 10 and not missing, "figures named in report.md that exist", ">= 10, none missing",
          f"{len(figures)} named, missing {missing}")
    check("excavation.png" in figures, "the excavation ratio and volume loss figure in report.md", "named",
          "not named")
    bad_inputs(study)
    # cases that ran with different physics are not one study
    (study / "tunnel_mu0.5" / "tunnel_vars.txt").write_text("machine_friction_factor=0\n")
    (study / "tunnel_mu0" / "tunnel_vars.txt").write_text("machine_friction_factor=1\n")
    p = subprocess.run([sys.executable, str(POST / "study_report.py"), str(study), *READINGS,
                        "--out", str(study / "report_mixed")], capture_output=True, text=True)
    lines = p.stderr.strip().splitlines()
    check(p.returncode != 0 and len(lines) == 1 and "different deck variables" in p.stderr,
          "report of cases with different deck variables", "refused in one line",
          f"exit {p.returncode}, stderr {p.stderr.strip()[-200:]!r}")


def bad_inputs(study):
    """Inputs that would make the report silently wrong: a case folder with
    no history (it would drop out unseen), a milestone no case reached, a
    history with no row, a field dump cut short.  Each is refused in one
    line naming what is wrong, before the report folder is made; so is
    --cases naming a case the study has not run."""
    spoilt = [("a case without history.csv", lambda s: (s / "tunnel_mu0.1" / "history.csv").unlink(), [],
               "tunnel_mu0.1 has no history.csv"),
              ("--milestone 0.55, which no case reached", lambda s: None, ["--milestone", "0.55"],
               "--milestone 0.55"),
              ("a history.csv with its header only",
               lambda s: (s / "tunnel_mu0" / "history.csv").write_text(
                   (s / "tunnel_mu0" / "history.csv").read_text().splitlines()[0] + "\n"), [],
               "history.csv: no row"),
              ("a field dump cut short",
               lambda s: (s / "tunnel_mu0.3" / "field_0.5.dump").write_text(
                   (s / "tunnel_mu0.3" / "field_0.5.dump").read_text()[:5000]), [], "field_0.5.dump"),
              ("--cases naming a case not run", lambda s: None, ["--cases", "0.5,0.7"], "no tunnel_mu0.7")]
    for what, spoil, extra, named in spoilt:
        copy = workdir("study_spoilt")
        for case in study.glob("tunnel_mu*"):
            shutil.copytree(case, copy / case.name, ignore=shutil.ignore_patterns("vtk", "*.restart"))
        spoil(copy)
        args = dict(zip(READINGS[::2], READINGS[1::2]))
        args.update(dict(zip(extra[::2], extra[1::2])))
        p = subprocess.run([sys.executable, str(POST / "study_report.py"), str(copy), *sum(args.items(), ()),
                            "--out", str(copy / "report")], capture_output=True, text=True)
        lines = p.stderr.strip().splitlines()
        check(p.returncode != 0 and len(lines) == 1 and named in lines[0] and "study_report.py" in lines[0],
              f"report of a study with {what}", f"refused in one line naming '{named}'",
              f"exit {p.returncode}, stderr {p.stderr.strip()[-300:]!r}")
        check(not (copy / "report").exists(), f"report folder of the refused study ({what})", "not made",
              "made" if (copy / "report").exists() else "not made")


def realizations():
    """Two realizations of the tiny study (the fixture's ground, seed 1, and a
    ground of seed 2 made here as ./epb study lays it out: STUDY/ground), then
    post/resolution_report.py over both: each mean and spread must be those
    of the two reports' values, each verdict class must follow from the two
    verdicts, the two grounds must give different values (else the seed did
    not reach the ground), and one ground counted twice is refused."""
    one, two = workdir("study_seed1"), workdir("study_seed2")
    (one / "ground").symlink_to(GROUND)
    info = epb_post.read_rows(GROUND / "ground_info.csv")[0]
    run(DECKS / "ground/in.ground", {"scene": "tiny", "out": two / "ground", "layers": info["layers"], "seed": 2,
                                     "python": sys.executable}, np=NP, cwd=two, timeout=900)
    reps = [tiny_study(one, one / "ground"), tiny_study(two, two / "ground")]
    seeds = [epb_post.read_rows(r / "study.csv")[0]["seed"] for r in reps]
    check(seeds == ["1", "2"], "ground seeds the two reports name", "1, 2", ", ".join(seeds))
    out = workdir("resolution")
    p = subprocess.run([sys.executable, str(POST / "resolution_report.py"), *map(str, reps), "--out", str(out)],
                       capture_output=True, text=True)
    check(p.returncode == 0, "resolution_report.py exit status", 0, f"{p.returncode} {p.stderr[-300:]}")
    values = [{(v["id"], v["key"]): float(v["value"]) for v in epb_post.read_rows(r / "conclusion_values.csv")}
              for r in reps]
    rows = epb_post.read_rows(out / "resolution.csv")
    union = set(values[0]) | set(values[1])
    got = {(row["id"], row["key"]) for row in rows}
    check(got == union, "(conclusion, key) rows of resolution.csv", f"the {len(union)} of the two reports",
          f"{len(got)}, missing {sorted(union - got)[:3]}, extra {sorted(got - union)[:3]}")
    worst, differ = 0.0, 0
    for row in rows:
        pair = [v.get((row["id"], row["key"]), math.nan) for v in values]
        finite = [x for x in pair if math.isfinite(x)]
        if len(finite) == 2:
            differ += finite[0] != finite[1]
            want_mean, want_sd = sum(finite) / 2, abs(finite[0] - finite[1]) / math.sqrt(2)
            scale = max(abs(want_mean), abs(want_sd), 1e-12)
            worst = max(worst, abs(float(row["mean"]) - want_mean) / scale,
                        abs(float(row["spread"]) - want_sd) / scale)
    check(worst < 1e-9, "mean and spread over the two realizations against the reports' values",
          "relative error < 1e-9", f"{worst:.2e}")
    check(differ >= 5, "values that differ between the two grounds", ">= 5", differ)
    verdicts = [{c["id"]: c["verdict"] for c in epb_post.read_rows(r / "conclusions.csv")} for r in reps]
    wrong = []
    for row in epb_post.read_rows(out / "verdicts.csv"):
        judged = [v[row["id"]] for v in verdicts if v[row["id"]] != "not measured"]
        held = sum(j == "holds" for j in judged)
        want = ("not measured" if not judged else
                f"{'every' if held == len(judged) else 'none' if held == 0 else 'some'} ({held}/{len(judged)})")
        if row["tiny"] != want:
            wrong.append(f"{row['id']}: {row['tiny']} (want {want})")
    check(not wrong, "verdict classes from the two reports' verdicts", "all consistent", "; ".join(wrong) or "all")
    figures = [f for f in ("surface.png", "vertical.png", "horizontal.png", "forces.png") if not (out / f).exists()]
    check(not figures, "group figures written", "surface, vertical, horizontal, forces",
          f"missing {figures}" if figures else "all")
    p = subprocess.run([sys.executable, str(POST / "resolution_report.py"), str(reps[0]), str(reps[0]),
                        "--out", str(out / "twice")], capture_output=True, text=True)
    lines = p.stderr.strip().splitlines()
    check(p.returncode != 0 and len(lines) == 1 and "twice" in p.stderr, "one ground counted twice",
          "refused in one line", f"exit {p.returncode}, stderr {p.stderr.strip()[-200:]!r}")
    # the second report as a finer scene's run at another time step would
    # read (its study.csv's scene and deck variables relabelled): refused as
    # another study, taken with --numerics dt_frac, each scene's variables given
    finer = workdir("finer_scene") / "report"
    shutil.copytree(reps[1], finer)
    study = epb_post.read_rows(finer / "study.csv")
    study[0].update(scene="tiny_dt", variables=study[0]["variables"] + " dt_frac=0.2")
    epb_post.write_csv(finer / "study.csv", list(study[0]), [list(study[0].values())])
    both = [sys.executable, str(POST / "resolution_report.py"), str(reps[0]), str(finer)]
    p = subprocess.run([*both, "--out", str(out / "numerics_refused")], capture_output=True, text=True)
    lines = p.stderr.strip().splitlines()
    check(p.returncode != 0 and len(lines) == 1 and "differ in variables" in p.stderr and "--numerics" in p.stderr,
          "two scenes at other time steps, no --numerics", "refused in one line, naming --numerics",
          f"exit {p.returncode}, stderr {p.stderr.strip()[-200:]!r}")
    p = subprocess.run([*both, "--numerics", "dt_frac", "--out", str(out / "numerics")], capture_output=True, text=True)
    check(p.returncode == 0, "the same with --numerics dt_frac: exit status", 0, f"{p.returncode} {p.stderr[-300:]}")
    md = (out / "numerics" / "resolution.md").read_text() if p.returncode == 0 else ""
    row = next((ln for ln in md.splitlines() if ln.startswith("| tiny_dt |")), "")
    check(row.rstrip().endswith(f"| {study[0]['variables']} |"), "the scene table's row of the relabelled scene",
          f"its deck variables, {study[0]['variables']}", row or "no row")
    across_scenes(out / "numerics" / "verdicts.csv")
    fewer_cases(reps, out)


def across_scenes(verdicts):
    """The across-the-scenes columns of two scenes (tiny, tiny_dt): what each
    pair of verdict classes must give.  The tiny scene's slot (2.5 d50) is
    narrower than 6 d50: its verdicts are the jammed face's, so they go to
    the narrow slots' column, and the across column of the scenes whose
    slots pass has none to count."""
    wrong = []
    for r in epb_post.read_rows(verdicts):
        words = [r[s].split(" (")[0] for s in ("tiny", "tiny_dt") if r[s] != "not measured"]
        want = ("not measured" if not words else "holds on every ground" if set(words) == {"every"} else
                "fails on every ground" if set(words) == {"none"} else
                "decided by the realization" if "some" in words else "flips")
        if not r["across_narrow_slots"].startswith(want):
            wrong.append(f"{r['id']}: {r['across_narrow_slots']!r} (want {want!r})")
        if r["across"] != "not measured":
            wrong.append(f"{r['id']}: across the passing scenes {r['across']!r} (want 'not measured': none passes)")
    check(not wrong, "across-the-scenes verdicts from the two scenes' classes", "all consistent",
          "; ".join(wrong) or "all")


def fewer_cases(reps, out):
    """A costly scene that ran two cases (0.5 and 0): its report, of the
    second ground's cases 0.5 and 0 alone, relabelled as another scene.
    Beside the four-case scene it is taken, each conclusion that needs a
    case it lacks not measured there and every other verdict class its
    report's; two realizations of one scene with other cases are refused."""
    two = workdir("two_cases")
    (two / "ground").symlink_to(reps[1].parent / "ground")
    for mu in ("0.5", "0"):
        (two / f"tunnel_mu{mu}").symlink_to(reps[1].parent / f"tunnel_mu{mu}")
    p = subprocess.run([sys.executable, str(POST / "study_report.py"), str(two), *READINGS],
                       capture_output=True, text=True)
    check(p.returncode == 0, "study_report.py on cases 0.5 and 0: exit status", 0, f"{p.returncode} {p.stderr[-300:]}")
    study = epb_post.read_rows(two / "report" / "study.csv")
    check(study[0]["cases"] == "0.5 0", "the two-case report's cases", "0.5 0", study[0]["cases"])
    # the same two cases named by --cases in the four-case folder: the same report
    named = out / "two_named"
    p = subprocess.run([sys.executable, str(POST / "study_report.py"), str(reps[1].parent), *READINGS,
                        "--cases", "0.5,0", "--out", str(named)], capture_output=True, text=True)
    tables = ("study.csv", "cases.csv", "conclusions.csv", "conclusion_values.csv")
    differ = [t for t in tables if p.returncode or (named / t).read_bytes() != (two / "report" / t).read_bytes()]
    check(not differ, "--cases 0.5,0 in the four-case folder against a folder of those two cases",
          "the same tables, byte for byte", f"exit {p.returncode}, differ: {differ} {p.stderr[-200:]}")
    study[0].update(scene="tiny_two")
    epb_post.write_csv(two / "report" / "study.csv", list(study[0]), [list(study[0].values())])
    p = subprocess.run([sys.executable, str(POST / "resolution_report.py"), str(reps[0]), str(two),
                        "--out", str(out / "two_cases")], capture_output=True, text=True)
    check(p.returncode == 0, "a four-case and a two-case scene: exit status", 0, f"{p.returncode} {p.stderr[-300:]}")
    mine = {c["id"]: c["verdict"] for c in epb_post.read_rows(two / "report" / "conclusions.csv")}
    rows = epb_post.read_rows(out / "two_cases" / "verdicts.csv") if p.returncode == 0 else []
    wrong = [f"{r['id']}: {r['tiny_two']} (its report: {mine[r['id']]})" for r in rows
             if (r["tiny_two"] == "not measured") != (mine[r["id"]] == "not measured")
             or (mine[r["id"]] == "holds") != r["tiny_two"].startswith("every")]
    check(rows and mine.get("S4") == "not measured" and not wrong,
          "the two-case scene's verdicts (S4 needs friction 0.3: not measured)", "its report's, S4 not measured",
          "; ".join(wrong) or f"S4 {mine.get('S4')}, {len(rows)} rows")
    # relabelled as the first scene's third realization: one scene, two case lists
    study[0].update(scene="tiny", seed="3")
    epb_post.write_csv(two / "report" / "study.csv", list(study[0]), [list(study[0].values())])
    p = subprocess.run([sys.executable, str(POST / "resolution_report.py"), str(reps[0]), str(two),
                        "--out", str(out / "two_cases_mixed")], capture_output=True, text=True)
    lines = p.stderr.strip().splitlines()
    check(p.returncode != 0 and len(lines) == 1 and "share them" in p.stderr,
          "two realizations of one scene with other cases", "refused in one line",
          f"exit {p.returncode}, stderr {p.stderr.strip()[-200:]!r}")


def _finite(text):
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


if __name__ == "__main__":
    realizations() if "realizations" in sys.argv else main()
