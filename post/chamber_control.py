#!/usr/bin/env python3
"""How well a tunnel case's face was held: the chamber pressure against its
target and the excavation ratio, window by window along the drive, from
each case's history.csv (decks/tunnel/in.tunnel; the target is that of
excavation epb, or of pressure).

  chamber_control.py runs/medium/tunnel_mu0.5 runs/medium/tunnel_mu0 [--window 0.1] [--from-d 1]
                     [--band 0.15] [--out doc/results/epb/medium]

For each window of --window prototype metres of advance, from --from-d
diameters past the launch (the chamber fills first; the launch is not the
drive): the mean chamber pressure over the target, the mean face support
over the target (the machine's push on the ground ahead), the excavation
ratio over the window (solid removed over the solid the face swept in it,
(1 - n) D x its advance) and the chamber's mean solid fraction.  The
summary line per case: the windows whose pressure lies within +/- --band of
the target, the excavation ratio over the whole span from --from-d, and the
cumulative one at the end (history.csv's, the fill phase included).
Writes CSV and markdown with --out; prints the summary.
"""
import argparse
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402

WINDOW_HEADER = ["case", "face_from_proto", "face_to_proto", "pressure_over_target", "support_over_target",
                 "excavation_ratio", "chamber_solid"]
CASE_HEADER = ["case", "friction", "target_kpa", "windows", "within_band", "pressure_over_target_min",
               "pressure_over_target_max", "excavation_ratio_span", "excavation_ratio_cumulative", "face_proto"]


def windows(case, width, from_d):
    """(rows of WINDOW_HEADER, the summary of CASE_HEADER but the band count)."""
    epb_post.require_case(case)
    sc = epb_post.read_scene(case)
    h = epb_post.read_csv(case / "history.csv")
    if "target_pressure" not in h:
        raise epb_post.BadInput(f"{case}: history.csv has no target_pressure (a case run before excavation epb)")
    target = h["target_pressure"]
    if not (target > 0).all():
        raise epb_post.BadInput(f"{case}: the excavation '{sc['excavation']}' holds no chamber pressure "
                                "(target_pressure -1): excavation epb or pressure asked")
    lam, D, n = sc["lambda"], sc["diameter"], sc["porosity"]
    start = (sc["embed"] + from_d * D) / lam
    face = h["face_proto"]
    # (the last history row may lie up to one history_dx short of a milestone)
    slack = 0.06 * width
    if face.max() + slack < start + width:
        raise epb_post.BadInput(f"{case}: the drive ends at {face.max():.4g} m, short of one --window {width:g} m "
                                f"past --from-d {from_d:g} D ({start:.4g} m)")
    solid_per_m = (1 - n) * D * lam  # model m2 per prototype metre
    out, lo = [], start
    while lo + width <= face.max() + slack:
        hi = lo + width
        sel = (face >= lo) & (face <= hi)
        removed = np.interp(hi, face, h["removed_area"]) - np.interp(lo, face, h["removed_area"])
        out.append((str(case), f"{lo:.4g}", f"{hi:.4g}", float(np.mean(h["chamber_pressure"][sel] / target[sel])),
                    float(np.mean(h["face_support"][sel] / target[sel])), float(removed / (solid_per_m * width)),
                    float(np.mean(h["chamber_solid"][sel]))))
        lo = hi
    span = (np.interp(lo, face, h["removed_area"]) - np.interp(start, face, h["removed_area"])) / (
        solid_per_m * (lo - start))
    summary = (str(case), f"{sc['mu_cond']:g}" if "mu_cond" in sc else epb_post.friction_of(case),
               f"{target[-1] / 1e3:.4g}", len(out), None, min(r[3] for r in out), max(r[3] for r in out),
               float(span), float(h["excavation_ratio"][-1]), f"{face.max():.4g}")
    return out, summary


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cases", nargs="+", type=pathlib.Path, help="tunnel case folders (history.csv, scene.csv)")
    ap.add_argument("--window", type=float, default=0.1, help="prototype metres of advance per window")
    ap.add_argument("--from-d", type=float, default=1.0, help="diameters past the launch where the windows start")
    ap.add_argument("--band", type=float, default=0.15, help="relative band about the target")
    ap.add_argument("--out", type=pathlib.Path, default=None, help="folder for windows.csv, cases.csv, control.md")
    a = ap.parse_args(argv)
    for flag, v in (("--window", a.window), ("--band", a.band)):
        if not v > 0:
            sys.exit(f"chamber_control.py: {flag} {v:g} must be > 0")
    if a.from_d < 0:
        sys.exit(f"chamber_control.py: --from-d {a.from_d:g} must be >= 0")
    rows, cases = [], []
    for c in a.cases:  # every case read before anything is written
        w, s = windows(c, a.window, a.from_d)
        within = sum(abs(r[3] - 1) <= a.band for r in w)
        rows += w
        cases.append(s[:4] + (within,) + s[5:])
    fmt = [lambda v: v if isinstance(v, str) else f"{v:.4g}"]
    for s in cases:
        print(f"{s[0]}: target {s[2]} kPa; pressure within +/-{a.band:g} of it in {s[4]} of {s[3]} windows of "
              f"{a.window:g} m (p / target {s[5]:.3f}-{s[6]:.3f}); excavation ratio {s[7]:.3f} from {a.from_d:g} D "
              f"past the launch, {s[8]:.3f} cumulative, face {s[9]} m")
    if a.out:
        a.out.mkdir(parents=True, exist_ok=True)
        epb_post.write_csv(a.out / "windows.csv", WINDOW_HEADER, [[fmt[0](v) for v in r] for r in rows])
        epb_post.write_csv(a.out / "cases.csv", CASE_HEADER, [[fmt[0](v) for v in r] for r in cases])
        md = ["# Chamber pressure against its target, window by window", "",
              f"`post/chamber_control.py {' '.join(str(c) for c in a.cases)} --window {a.window:g} --from-d "
              f"{a.from_d:g} --band {a.band:g}`", "",
              "| case | friction | target [kPa] | windows within +/- " + f"{a.band:g}" + " | p / target, range "
              "| excavation ratio from " + f"{a.from_d:g} D" + " | cumulative | face [m] |", "|---|---|---|---|---|---|---|---|"]
        md += [f"| {s[0]} | {s[1]} | {s[2]} | {s[4]} of {s[3]} | {s[5]:.3f}-{s[6]:.3f} | {s[7]:.3f} | {s[8]:.3f} | "
               f"{s[9]} |" for s in cases]
        md += ["", "| case | face [m] | p / target | face support / target | excavation ratio | chamber solid "
               "fraction |", "|---|---|---|---|---|---|"]
        md += [f"| {r[0]} | {r[1]}-{r[2]} | {r[3]:.3f} | {r[4]:.3f} | {r[5]:.3f} | {r[6]:.3f} |" for r in rows]
        (a.out / "control.md").write_text("\n".join(md) + "\n")


if __name__ == "__main__":
    main()
