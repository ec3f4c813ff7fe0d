#!/usr/bin/env python3
"""The study across realizations and resolution: gathers the reports of
post/study_report.py (one per study: a scene and a ground seed) and gives,
for each of the paper's conclusions, its quantity per friction as mean and
spread over the realizations of each scene, against the tunnel's diameter in
d50, and its verdict per scene: holds in every realization, in some, in none.

  resolution_report.py REPORT [REPORT ...] --out doc/results/resolution

REPORT is a study_report.py output folder (conclusions.csv,
conclusion_values.csv, study.csv) or a study folder holding one in report/.
Each conclusion keeps the rule study_report.py gave it; nothing is re-judged
here.  Studies of one scene must have different seeds (the same ground
twice is one realization), and every study must share the milestone and the
deck variables (else they are not one study): both are refused in one line.
The realizations of a scene share their cases; a scene may have run fewer
(a costly scene's first cases) and judges each conclusion on those.
--numerics NAME [NAME ...] names deck variables of the numerics (e.g.
dt_frac) that may differ from one scene to another, each scene's setting
measured against its chaos floor (doc/results/campaign.md); the realizations
of one scene still share all of theirs, and the scene table gives each
scene's.
Writes resolution.md, resolution.csv (mean, spread, min, max per scene,
conclusion and key), verdicts.csv (the class per scene, across the scenes,
the trend at the finest two) and one figure per group of conclusions
(surface, vertical, horizontal, forces).
"""
import argparse
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402

# figure groups by the conclusion id's letter (A1, the Attewell ratio, is a surface measure)
GROUPS = {"surface": ("S", "A"), "vertical": ("V",), "horizontal": ("H",), "forces": ("F",)}


def report_dir(path):
    path = pathlib.Path(path)
    for d in (path, path / "report"):
        if all((d / f).exists() for f in ("conclusions.csv", "conclusion_values.csv", "study.csv")):
            return d.resolve()
    sys.exit(f"resolution_report.py: {path} has no study report (conclusions.csv, conclusion_values.csv, "
             "study.csv of post/study_report.py)")


def load(path):
    d = report_dir(path)
    rows = epb_post.read_rows(d / "study.csv")
    if len(rows) != 1:
        sys.exit(f"resolution_report.py: {d / 'study.csv'} holds {len(rows)} rows, one asked "
                 "(post/study_report.py writes one)")
    study = rows[0]
    scene = study["scene"] if study["scene"] != "not recorded" else f"D {study['D_over_d50']} d50"
    return {"dir": d, "scene": scene, "seed": study["seed"], "D_over_d50": float(study["D_over_d50"]),
            "particles": int(study["particles"]), "slot_d50": study["slot_d50"], "milestone": study["milestone"],
            # reports written before the slot check: from the width
            "slot_passes": study.get("slot_passes") or slot_passes_of(study["slot_d50"]),
            "variables": study["variables"], "cases": study["cases"],
            # reports written before the excavation modes and the readings
            # at the paper's instants were recorded: rate, the readings of then
            "excavation": study.get("excavation", "rate"),
            "readings": (f"advances {study['advances']}, converged {study['converged']}" if "advances" in study
                         else "the readings before commit a61a346"),
            "conclusions": epb_post.read_rows(d / "conclusions.csv"),
            "values": epb_post.read_rows(d / "conclusion_values.csv")}


def slot_passes_of(slot_d50):
    """'yes' for slots of at least 6 d50 (the soil passes), 'no' narrower, from study.csv's width."""
    try:
        return "yes" if float(slot_d50) >= 6 - 1e-9 else "no"
    except ValueError:
        return "not recorded"


def physics(variables, numerics):
    """A report's deck variables (study.csv's text: NAME=VALUE words, or
    none) less those of the numerics that may differ between scenes."""
    kept = [w for w in variables.split() if w.split("=")[0] not in numerics and w != "none"]
    return " ".join(kept) or "none"


def check_one_study(reports, numerics=()):
    """Refuse a mix that is not one study: other milestones, deck variables
    (but the numerics' between scenes), excavation modes or readings, or one
    ground counted twice in a scene."""
    for key in ("milestone", "variables", "excavation", "readings"):
        seen = {physics(r[key], numerics) if key == "variables" else r[key] for r in reports}
        if len(seen) > 1:
            sys.exit(f"resolution_report.py: the reports differ in {key} ("
                     + "; ".join(f"{r['dir']}: '{r[key]}'" for r in reports) + "): report them apart"
                     + (" (or name the numerics' variables that may differ between scenes: --numerics NAME)"
                        if key == "variables" and not numerics else ""))
    resolution = {}
    for r in reports:
        first = resolution.setdefault(r["scene"], r)
        if first["D_over_d50"] != r["D_over_d50"]:
            sys.exit(f"resolution_report.py: scene {r['scene']} at D / d50 {first['D_over_d50']:g} ({first['dir']}) "
                     f"and {r['D_over_d50']:g} ({r['dir']}): one name, two resolutions")
        for key, what in (("variables", "deck variables"), ("cases", "cases")):
            if first[key] != r[key]:
                sys.exit(f"resolution_report.py: scene {r['scene']} with {what} '{first[key]}' ({first['dir']}) "
                         f"and '{r[key]}' ({r['dir']}): the realizations of a scene share them")
    seen = {}
    for r in reports:
        k = (r["scene"], r["seed"])
        if r["seed"] == "not recorded":
            sys.exit(f"resolution_report.py: {r['dir']}: the ground's seed is not recorded (ground_info.csv, "
                     "decks/ground): a realization cannot be named")
        if k in seen:
            sys.exit(f"resolution_report.py: scene {r['scene']} seed {r['seed']} twice ({seen[k]} and {r['dir']}): "
                     "the same ground is one realization")
        seen[k] = r["dir"]


def verdict_class(verdicts):
    """Across realizations: 'every' / 'some' / 'none', with the count, or 'not measured'."""
    judged = [v for v in verdicts if v != "not measured"]
    if not judged:
        return "not measured", 0, 0
    held = sum(v == "holds" for v in judged)
    word = "every" if held == len(judged) else ("none" if held == 0 else "some")
    return word, held, len(judged)


def class_label(cls):
    """A scene's verdict class as the tables print it: 'every (2/2)', or 'not measured'."""
    word, held, judged = cls
    return f"{word} ({held}/{judged})" if judged else word


def gather(reports):
    """{scene: {...}} sorted by D/d50: the realizations, per-id verdicts and per-(id, key) values."""
    scenes = {}
    for r in reports:
        s = scenes.setdefault(r["scene"], {"D_over_d50": r["D_over_d50"], "particles": [], "slot_d50": r["slot_d50"],
                                           "slot_passes": r["slot_passes"],
                                           "variables": r["variables"], "cases": r["cases"], "seeds": [], "verdicts": {}, "values": {}})
        s["particles"].append(r["particles"])
        s["seeds"].append(r["seed"])
        for c in r["conclusions"]:
            s["verdicts"].setdefault(c["id"], []).append(c["verdict"])
        for v in r["values"]:
            s["values"].setdefault((v["id"], v["key_kind"], v["key"]), []).append(float(v["value"]))
    return dict(sorted(scenes.items(), key=lambda kv: kv[1]["D_over_d50"]))


def statistics(values):
    a = np.array(values, dtype=float)
    ok = a[np.isfinite(a)]
    if not len(ok):
        return float("nan"), float("nan"), float("nan"), float("nan"), 0
    spread = float(np.std(ok, ddof=1)) if len(ok) > 1 else float("nan")
    return float(np.mean(ok)), spread, float(ok.min()), float(ok.max()), len(ok)


def trend(classes):
    """Where the verdict stands at the finest scenes: the last two judged scenes agree or not."""
    judged = [c for c in classes if c[0] != "not measured"]
    if not judged:
        return "not measured"
    if len(judged) < 2:
        return "one scene judged: no trend"
    a, b = judged[-2][0], judged[-1][0]
    return "same at the two finest scenes judged" if a == b else f"still moving ({a} -> {b})"


def across_scenes(classes, names):
    """The verdict over every scene judged: it holds on every ground of every
    scene, fails on every ground of every scene (a failure no realization's
    spread closes), flips between scenes, or is decided by the realization
    in the scenes that name 'some'."""
    judged = [(n, c[0]) for n, c in zip(names, classes) if c[0] != "not measured"]
    words = {w for _, w in judged}
    if not judged:
        return "not measured"
    if words == {"every"}:
        return "holds on every ground"
    if words == {"none"}:
        return "fails on every ground"
    if "some" in words:
        return "decided by the realization (" + ", ".join(n for n, w in judged if w == "some") + ")"
    return "flips (" + ", ".join(f"{n}: {w}" for n, w in judged) + ")"


def plot_groups(scenes, texts, out):
    plt = epb_post.pyplot()
    figures = []
    ids = list(texts)
    for name, letters in GROUPS.items():
        mine = [i for i in ids if i[0] in letters]
        if not mine:
            continue
        fig, axes = plt.subplots(1, len(mine), figsize=(3.4 * len(mine), 3.2), squeeze=False)
        for ax, cid in zip(axes[0], mine):
            keys = sorted({(k[1], k[2]) for s in scenes.values() for k in s["values"] if k[0] == cid},
                          key=lambda kk: -float(kk[1]))
            for kind, key in keys:
                xs, ms, es = [], [], []
                for s in scenes.values():
                    if (cid, kind, key) in s["values"]:
                        m, sd, _, _, _ = statistics(s["values"][(cid, kind, key)])
                        xs.append(s["D_over_d50"])
                        ms.append(m)
                        es.append(0.0 if not np.isfinite(sd) else sd)
                keep = np.isfinite(ms)
                if keep.any():
                    label = f"mu {key}" if kind == "friction" else f"{key} m"
                    ax.errorbar(np.array(xs)[keep], np.array(ms)[keep], yerr=np.array(es)[keep], marker="o",
                                capsize=3, label=label)
            ax.set_xscale("log")
            ax.set_xlabel("D / d50")
            ax.set_title(f"{cid}: {texts[cid]['quantity']}", fontsize=7)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=6)
            else:
                ax.text(0.5, 0.5, "not measured", transform=ax.transAxes, ha="center")
        fig.suptitle(f"{name}: mean over realizations, bars one standard deviation")
        fig.tight_layout()
        path = out / f"{name}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        figures.append((name, path.name))
    return figures


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("reports", nargs="+", type=pathlib.Path)
    ap.add_argument("--out", type=pathlib.Path, required=True)
    ap.add_argument("--numerics", nargs="+", default=[], metavar="NAME",
                    help="deck variables of the numerics that may differ between scenes (e.g. dt_frac)")
    a = ap.parse_args(argv)
    reports = [load(p) for p in a.reports]
    check_one_study(reports, set(a.numerics))
    scenes = gather(reports)
    # every conclusion any report has, in report order (a report leaves out a
    # row it had too few cases for)
    texts = {}
    for r in reports:
        for c in r["conclusions"]:
            texts.setdefault(c["id"], c)
    a.out.mkdir(parents=True, exist_ok=True)
    rows = []
    for name, s in scenes.items():
        for (cid, kind, key), vals in sorted(s["values"].items()):
            m, sd, lo, hi, n = statistics(vals)
            rows.append((name, f"{s['D_over_d50']:g}", len(s["seeds"]), cid, kind, key, m, sd, lo, hi, n))
    epb_post.write_csv(a.out / "resolution.csv", ["scene", "D_over_d50", "realizations", "id", "key_kind", "key",
                                                  "mean", "spread", "min", "max", "n"], rows)
    verdict_rows = []
    # the scenes whose slots jam (narrower than 6 d50) are listed apart: their
    # verdicts are the jammed face's, not counted across the paper's scenes
    passing = [n for n, s in scenes.items() if s["slot_passes"] != "no"]
    narrow = [n for n in scenes if n not in passing]
    for cid in texts:
        cl = [verdict_class(s["verdicts"].get(cid, [])) for s in scenes.values()]
        kept = [c for n, c in zip(scenes, cl) if n in passing]
        apart = [c for n, c in zip(scenes, cl) if n in narrow]
        verdict_rows.append((cid, texts[cid]["conclusion"], *map(class_label, cl),
                             across_scenes(kept, passing), trend(kept), across_scenes(apart, narrow)))
    epb_post.write_csv(a.out / "verdicts.csv",
                       ["id", "conclusion"] + list(scenes) + ["across", "trend", "across_narrow_slots"], verdict_rows)
    figures = plot_groups(scenes, texts, a.out)
    md = ["# The study across realizations and resolution", "",
          f"Milestone {reports[0]['milestone']} m; excavation {reports[0]['excavation']}; readings: "
          f"{reports[0]['readings']}; deck variables beside the defaults: "
          + (f"{physics(reports[0]['variables'], a.numerics)} in every scene, and per scene as the table "
             f"gives them (the numerics: {', '.join(a.numerics)})" if a.numerics else reports[0]["variables"])
          + ".  Written by `post/resolution_report.py` from the reports of `post/study_report.py`:", ""]
    md += ["| scene | D / d50 | slot [d50] | slots pass (>= 6 d50) | particles | realizations (ground seeds) | "
           "cases (mu_cond) | deck variables |",
           "|---|---|---|---|---|---|---|---|"]
    md += [f"| {n} | {s['D_over_d50']:g} | {s['slot_d50']} | {s['slot_passes']} | {', '.join(map(str, s['particles']))} | "
           f"{len(s['seeds'])} ({', '.join(s['seeds'])}) | {s['cases']} | {s['variables']} |"
           for n, s in scenes.items()]
    if len({s["cases"] for s in scenes.values()}) > 1:
        md += ["", "The scenes ran different cases: a scene judges each conclusion on the cases it ran "
               "(study_report.py's rules; a conclusion that needs a case it lacks is not measured there)."]
    md += ["", "Verdict per scene: the paper's conclusion holds in every realization, in some, or in none "
           "(held / judged); the rules are study_report.py's.  Across the scenes: it holds on every ground of "
           "every scene judged, fails on every ground (a failure the realizations' spread does not close), flips "
           "from one scene to another, or is decided by the realization where a scene says 'some'.  The across and "
           "finest-scene columns count only the scenes whose slots pass (at least 6 d50): "
           + (", ".join(passing) or "none") + "; a scene with narrower slots is listed apart (its face jams).", "",
           "| id | conclusion | " + " | ".join(scenes) + " | across the scenes | at the finest scenes | "
           "across the scenes of narrower slots (" + (", ".join(narrow) or "none") + ") |",
           "|---|---|" + "---|" * len(scenes) + "---|---|---|"]
    md += ["| " + " | ".join(row) + " |" for row in verdict_rows]
    md += ["", "Quantities: mean +/- standard deviation over realizations (one realization: no spread).", "",
           "| id | key | " + " | ".join(scenes) + " |", "|---|---|" + "---|" * len(scenes)]
    keys = sorted({(r[3], r[4], r[5]) for r in rows}, key=lambda k: (list(texts).index(k[0]), -float(k[2])))
    for cid, kind, key in keys:
        cells = []
        for s in scenes.values():
            v = s["values"].get((cid, kind, key))
            if v is None:
                cells.append("")
                continue
            m, sd, _, _, n = statistics(v)
            cells.append(f"{m:.3g}" + (f" +/- {sd:.2g}" if np.isfinite(sd) else "") + f" (n {n})")
        md.append(f"| {cid} | {'mu ' if kind == 'friction' else ''}{key}{' m' if kind != 'friction' else ''} | "
                  + " | ".join(cells) + " |")
    for name, f in figures:
        md += ["", f"## {name}", "", f"![{name}]({f})"]
    (a.out / "resolution.md").write_text("\n".join(md) + "\n")
    print(f"resolution report: {len(reports)} studies, {len(scenes)} scenes; wrote {a.out / 'resolution.md'}")


if __name__ == "__main__":
    main()
