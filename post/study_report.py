#!/usr/bin/env python3
"""The study's report: every checkable conclusion of the paper (sections 3
and 4), the quantity that tests it, its value for each conditioning case,
and whether it holds at the scene size that was run.  Writes report.md,
conclusions.csv, conclusion_values.csv and study.csv (the values at full
precision and the scene, seed and particle count, which
post/resolution_report.py gathers across realizations and scenes) and the figures (tunnel_results.py, plus the averaged pure
rotation rate, doc/rotation_rate.md).

  study_report.py STUDY_DIR [--out DIR] [--milestone 1.4] [--title TEXT]

STUDY_DIR holds one folder per case, tunnel_mu<friction> (decks/tunnel);
optionally ground/ (decks/ground) and calibration/shear_mu*, slump_mu*.
Nothing is tuned per conclusion: a conclusion that does not hold is
reported with its numbers.  A row that cannot be measured from the runs
present (a milestone or case missing) says so.
"""
import argparse
import functools
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402
import tunnel_results  # noqa: E402

FRICTIONS = (0.5, 0.3, 0.1, 0.0)
BY_ADVANCE = {"S4": 0.3, "S5": 0.1, "S6": 0.0}  # rows whose values are by milestone, for one friction
# each dump parsed once: the report's measures and tunnel_results' figures share these
read_field = functools.lru_cache(maxsize=None)(epb_post.read_dump)
read_contacts = functools.lru_cache(maxsize=None)(epb_post.read_contacts)


def cases(study):
    """{friction: run dir} for the tunnel_mu<f> folders that finished (have history.csv)."""
    out = {}
    for d in sorted(study.glob("tunnel_mu*")):
        mu = epb_post.friction_of(d)
        if mu and (d / "history.csv").exists() and (d / "scene.csv").exists():
            out[float(mu)] = d.resolve()
    return dict(sorted(out.items(), reverse=True))


def recorded_variables(runs):
    """The --tunnel-var values the cases ran with, as report text (post/run_demo.py
    writes each case's tunnel_vars.txt).  Cases that ran with different physics
    are not one study: refused."""
    recorded = {f: " ".join((r / "tunnel_vars.txt").read_text().split())
                for f, r in runs.items() if (r / "tunnel_vars.txt").exists()}
    if len(set(recorded.values())) > 1:
        sys.exit("study_report.py: the cases ran with different deck variables ("
                 + "; ".join(f"mu {f:g}: '{v or 'none'}'" for f, v in recorded.items()) + "): report them apart")
    missing = [f"{f:g}" for f in runs if f not in recorded]
    if not recorded:
        return "not recorded (cases run before post/run_demo.py kept tunnel_vars.txt)"
    text = next(iter(recorded.values())) or "none"
    return text + (f" (not recorded for mu {', '.join(missing)})" if missing else "")


STUDY_COLUMNS = ["scene", "seed", "lambda", "particles", "D_over_d50", "slot_d50", "milestone", "cases",
                 "variables", "measured", "held"]


def ground_made(study):
    """Scene and seed of the study's ground (decks/ground writes ground_info.csv):
    the seed names the realization."""
    info = study / "ground" / "ground_info.csv"
    if not info.exists():
        return {"scene": "not recorded", "seed": "not recorded"}
    made = epb_post.read_csv(info)
    return {"scene": str(made["scene"][0]), "seed": str(int(made["seed"][0]))}


def slot_d50(sc):
    """Width of one cutterhead slot in d50 (the openings share opening_ratio x D)."""
    if "openings" not in sc:
        return "not recorded"
    return f"{sc['opening_ratio'] * sc['diameter'] / sc['openings'] / sc['d50']:.2f}"


def nearest_milestone(run, want):
    ms = tunnel_results.milestones(run)
    if not ms:
        return None, None
    m, f = min(ms, key=lambda t: abs(t[0] - want))
    return (m, f) if abs(m - want) < 1e-6 else (None, None)


def index_of(ids, wanted):
    """Positions of the particle ids wanted in a field dump's sorted ids."""
    k = np.minimum(np.searchsorted(ids, wanted), len(ids) - 1)
    if not np.array_equal(ids[k], wanted):
        raise ValueError("a contact names a particle the field dump lacks")
    return k


def pure_rotation_rate(p, c):
    """Per-particle averaged pure rotation rate (doc/rotation_rate.md): for a
    contact of discs i, j the radius-weighted average of their spin rates,
    (r_i w_i + r_j w_j) / (r_i + r_j) [rad/s, signed, about +y]: the rotation
    the pair has without its rolling part (zero for discs rolling over each
    other like meshing gears, the pair's spin when both turn as one body);
    each particle takes the mean over its particle contacts (c:
    epb_post.read_contacts, matched to the field dump p by particle id)."""
    i, j = (index_of(p["id"], c[k]) for k in ("id1", "id2"))
    r, w = p["radius"], p["omegay"]
    v = (r[i] * w[i] + r[j] * w[j]) / (r[i] + r[j])
    # each contact adds to i, then j, in dump order (the sums' order, to the last bit)
    ends = np.column_stack([i, j]).ravel()
    rate = np.zeros(len(r))
    np.add.at(rate, ends, np.repeat(v, 2))
    count = np.bincount(ends, minlength=len(r))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 0, rate / np.maximum(count, 1), np.nan)


class Case:
    """What the report needs of one run at one milestone, prototype units."""

    def __init__(self, run, milestone):
        self.run, self.sc = run, epb_post.read_scene(run)
        self.lam, self.D = self.sc["lambda"], self.sc["diameter"]
        self.hist = epb_post.read_csv(run / "history.csv")
        self.ms, self.field = nearest_milestone(run, milestone)
        self.p = read_field(self.field) if self.field else None
        if self.p is not None:
            self.face = tunnel_results.face_of(self.sc, self.ms)
            self.xd, self.s = tunnel_results.surface_settlement(self.p, self.sc, self.face)

    def ok(self):
        return self.p is not None

    def _window(self):
        """x/d from half a diameter past where the machine started (the start
        and the container's left wall disturb the ground there) to 3 D ahead."""
        lo = (self.sc["embed"] + 0.5 * self.D - self.face) / self.D
        return (self.xd >= lo) & (self.xd <= 3.0)

    def s_max(self):
        """Largest surface settlement within the window [mm]."""
        return float(self.s[self._window()].max())

    def x_of_s_max(self):
        w = self._window()
        return float(self.xd[w][int(np.argmax(self.s[w]))])

    def under_cutterhead(self):
        """Mean vertical displacement [mm, + up] of the soil within D/2 below
        the invert and D/2 of the face."""
        p = self.p
        invert = self.sc["axis_z"] - self.D / 2
        sel = (np.abs(p["x"] - self.face) <= self.D / 2) & (p["z"] < invert) & (p["z"] > invert - self.D / 2)
        return float(p["v_uz"][sel].mean() * 1e3 / self.lam) if sel.any() else float("nan")

    def s_at(self, xd):
        return float(np.interp(xd, self.xd, self.s))

    def above_cutterhead(self):
        """Surface vertical displacement over the machine head, |x/d| <= 0.5, + up [mm]."""
        sel = np.abs(self.xd) <= 0.5
        return float(-self.s[sel].mean())

    def max_upheaval(self):
        """Largest surface heave from one diameter behind to three ahead of the face, + up [mm]."""
        sel = (self.xd >= -1) & (self.xd <= 3)
        return float(max(0.0, (-self.s[sel]).max()))

    def point(self, key, face=None):
        """Displacement of an observation point [mm] when the face was at the
        milestone (or at `face`, prototype m; NaN if the history ends before)."""
        if face is None:  # the milestone: the last history row may lie just short of it
            face = self.ms
        elif face > self.hist["face_proto"].max() + 1e-9:
            return float("nan")
        return float(np.interp(face, self.hist["face_proto"], self.hist[key]) * 1e3 / self.lam)

    def lowest_before(self, key, count_key, lo, hi):
        """Lowest displacement of an observation point [mm] over the history
        rows with the face in [lo, hi] (prototype m) while its particle count
        is still the initial one; NaN if there are none."""
        h = self.hist
        sel = (h["face_proto"] >= lo) & (h["face_proto"] <= hi) & (h[count_key] == h[count_key][0])
        return float(h[key][sel].min() * 1e3 / self.lam) if sel.any() else float("nan")

    def max_ux_location(self):
        """(x - face)/D and (z - axis)/D of the largest horizontal displacement
        among the particles within 2 D of the face and the axis."""
        p, zc = self.p, self.sc["axis_z"]
        sel = (np.abs(p["x"] - self.face) < 2 * self.D) & (np.abs(p["z"] - zc) < 2 * self.D)
        k = np.flatnonzero(sel)[int(np.argmax(p["v_ux"][sel]))]
        return float((p["x"][k] - self.face) / self.D), float((p["z"][k] - zc) / self.D)

    def ux_influence_area(self, threshold_mm=1.0):
        """Area of the ground ahead of the face moved forward by more than
        threshold_mm, in units of D^2: the disc areas of those particles."""
        p = self.p
        ux = p["v_ux"] * 1e3 / self.lam
        sel = (p["x"] > self.face) & (ux > threshold_mm)
        return float(np.sum(np.pi * p["radius"][sel] ** 2) / self.D ** 2)

    def contacts(self):
        """The contacts at the milestone (epb_post.read_contacts), None if not dumped."""
        path = tunnel_results.contacts_of(self.field)
        return read_contacts(path) if path.exists() else None

    def contact_force_ahead_above(self):
        """Mean contact force [N per m of slab] in the zone above and ahead of
        the cutter face: face <= x <= face + D, z >= axis - D/2."""
        c = self.contacts()
        if c is None:
            return float("nan")
        xm, zm = 0.5 * (c["x1"] + c["x2"]), 0.5 * (c["z1"] + c["z2"])
        f = np.hypot(c["fx"], c["fz"])
        sel = (xm >= self.face) & (xm <= self.face + self.D) & (zm >= self.sc["axis_z"] - self.D / 2)
        return float(f[sel].mean()) if sel.any() else float("nan")

    def rotation_rate_zone(self):
        """Mean magnitude of the averaged pure rotation rate [rad/s] within
        one D of the face centre (the magnitude: the sign is the sense of
        rotation, which flips across the face, and would cancel in a mean;
        NaN where the contacts dump lacks the particle ids: a run of the deck
        before it wrote them)."""
        c = self.contacts()
        if c is None or "id1" not in c:
            return float("nan"), None
        apr = pure_rotation_rate(self.p, c)
        p = self.p
        sel = np.hypot(p["x"] - self.face, p["z"] - self.sc["axis_z"]) < self.D
        sel &= np.isfinite(apr)
        return (float(np.mean(np.abs(apr[sel]))) if sel.any() else float("nan")), apr


def monotone(values, increasing):
    """True when values (ordered from friction 0.5 to 0) change one way, ties allowed."""
    d = np.diff(values)
    return bool(np.all(d >= 0) if increasing else np.all(d <= 0))


def fmt(v, digits=3):
    return "n/a" if v is None or (isinstance(v, float) and not np.isfinite(v)) else f"{v:.{digits}g}"


def conclusions(at, by_ms):
    """Rows: (id, conclusion, quantity, {friction: value}, verdict, note)."""
    rows = []
    fr = [f for f in FRICTIONS if f in at and at[f].ok()]

    def row(cid, text, quantity, values, verdict, note=""):
        rows.append((cid, text, quantity, values, verdict, note))

    def need(fs, cid, text, quantity):
        missing = [f for f in fs if f not in at or not at[f].ok()]
        if missing:
            row(cid, text, quantity, {}, "not measured", f"case(s) {', '.join(f'{f:g}' for f in missing)} not run")
            return False
        return True

    t, q = "More conditioning, more surface settlement", "largest surface settlement [mm]"
    if len(fr) >= 2:
        v = {f: at[f].s_max() for f in fr}
        row("S1", t, q, v, "holds" if monotone([v[f] for f in fr], True) else "does not hold",
            "monotone increase from friction 0.5 to 0 asked")
    else:
        row("S1", t, q, {}, "not measured", "fewer than two cases")
    t, q = "Upheaval above the cutterhead for 0.5 turns to subsidence for 0", "surface displacement over |x/d| <= 0.5, + up [mm]"
    if need((0.5, 0.0), "S2", t, q):
        v = {f: at[f].above_cutterhead() for f in fr}
        row("S2", t, q, v, "holds" if v[0.5] > 0 > v[0.0] else "does not hold")
    t, q = "Distance from the largest settlement to the face shrinks with conditioning", "x/d of the largest settlement"
    if len(fr) >= 2:
        v = {f: at[f].x_of_s_max() for f in fr}
        dist = [abs(v[f]) for f in fr]
        edge = [f for f in fr if at[f].x_of_s_max() <= at[f].xd[at[f]._window()].min() + 1e-9]
        note = "|x/d| must fall from 0.5 to 0"
        if edge:
            note += ("; the largest settlement lies at the window's start (half a D past where the machine "
                     f"started) for friction {', '.join(f'{f:g}' for f in edge)}")
        row("S3", t, q, v, "holds" if monotone(dist, False) else "does not hold", note)
    # advance effects: milestones 0.9, 1.4, 1.9
    for cid, f, text, quantity, test in (
            ("S4", 0.3, "At friction 0.3 the advance adds upheaval", "largest heave near the face [mm] by advance",
             lambda vals: vals[-1] > vals[0]),
            ("S5", 0.1, "At friction 0.1 the advance erases the upheaval", "largest heave near the face [mm] by advance",
             lambda vals: vals[-1] <= vals[0] and vals[-1] < 0.5),
            ("S6", 0.0, "At friction 0 the settlement deepens and moves forward with the face",
             "largest settlement [mm] by advance (its x in the note)",
             None)):
        series = [(m, c) for m, c in sorted(by_ms.get(f, {}).items()) if c.ok()]
        if len(series) < 2:
            row(cid, text, quantity, {}, "not measured", f"needs friction {f:g} at two or more milestones")
            continue
        if cid == "S6":
            smax = [c.s_max() for _, c in series]
            xs = [c.face / c.lam + c.x_of_s_max() * c.D / c.lam for _, c in series]
            bin_proto = series[0][1].D / 4 / series[0][1].lam  # one settlement bin
            holds = smax[-1] > smax[0] and xs[-1] > xs[0] + bin_proto
            vals = dict(zip((m for m, _ in series), smax))
            where = "; its x: " + ", ".join(f"{m:g} m: {x:.3g} m" for (m, _), x in zip(series, xs))
        else:
            up = [c.max_upheaval() for _, c in series]
            holds = test(up)
            vals, where = dict(zip((m for m, _ in series), up)), ""
        row(cid, text, quantity, vals, "holds" if holds else "does not hold",
            f"friction {f:g}, values by advance [m]" + ("; moving forward means by more than one D/4 bin"
                                                        if cid == "S6" else "") + where)
    # points A, B, C
    t, q = "Point A goes from upheaval (0.5) to subsidence (0)", "vertical displacement of A [mm], + up"
    if need((0.5, 0.0), "V1", t, q):
        v = {f: at[f].point("az") for f in fr}
        row("V1", t, q, v, "holds" if v[0.5] > 0 > v[0.0] else "does not hold", "when the face is at the milestone")
    t, q = "Point B behaves like A, with more upheaval", "vertical displacement of B [mm] (A in note)"
    if need((0.5,), "V2", t, q):
        v = {f: at[f].point("bz") for f in fr}
        a5 = at[0.5].point("az")
        row("V2", t, q, v, "holds" if v[0.5] > a5 else "does not hold", f"A at friction 0.5: {a5:.3g} mm")
    t, q = "Point C (axis) subsides strongly within one diameter of the face", "vertical displacement of C [mm]"
    c0 = at.get(0.0)
    if c0 is not None and c0.ok():
        # from the history (Fig. 6), whatever the report's milestone: C's
        # lowest displacement while the face is within one diameter short of
        # it and none of its particles has been excavated yet (the cutterhead
        # then eats C's measurement circle, on the axis)
        lo, hi = (c0.sc["obs_x"] - c0.D) / c0.lam, c0.sc["obs_x"] / c0.lam
        v = {f: at[f].lowest_before("cz", "c_count", lo, hi) for f in fr}
        if not np.isfinite(v[0.0]):
            reach = c0.hist["face_proto"].max()
            row("V3", t, q, {}, "not measured", f"the drive ends at face {reach:.2f} m; C - 1 D is at {lo:.2f} m")
        else:
            row("V3", t, q, v, "holds" if v[0.0] < 0 else "does not hold",
                f"lowest while the face is at {lo:.2f}-{hi:.2f} m (one D short of C) and C is whole (history)")
    else:
        row("V3", t, q, {}, "not measured", "friction 0 not run")
    t, q = "Horizontal displacement at B is positive for 0.5 and negative for 0", "horizontal displacement of B [mm]"
    if need((0.5, 0.0), "H1", t, q):
        v = {f: at[f].point("bx") for f in fr}
        row("H1", t, q, v, "holds" if v[0.5] > 0 > v[0.0] else "does not hold")
    t, q = "The largest horizontal displacement is at the centre of the cutter face", "(z - axis)/D of the largest u_x"
    if fr:
        loc = {f: at[f].max_ux_location() for f in fr}
        v = {f: loc[f][1] for f in fr}
        ok = all(abs(loc[f][1]) <= 0.25 and abs(loc[f][0]) <= 0.5 for f in fr)
        row("H2", t, q, v, "holds" if ok else "does not hold",
            "within D/4 of the axis and D/2 of the face asked; (x-face)/D: "
            + ", ".join(f"{f:g}: {loc[f][0]:.2f}" for f in fr))
    t, q = "The horizontal influence area shrinks with conditioning", "area ahead of the face with u_x > 1 mm [D^2]"
    if len(fr) >= 2:
        v = {f: at[f].ux_influence_area() for f in fr}
        row("H3", t, q, v, "holds" if monotone([v[f] for f in fr], False) else "does not hold")
    t, q = "Contact forces above and ahead of the face fall with conditioning", "mean contact force there [N/m]"
    if len(fr) >= 2:
        v = {f: at[f].contact_force_ahead_above() for f in fr}
        vals = [v[f] for f in fr]
        row("F1", t, q, v, "holds" if np.all(np.isfinite(vals)) and monotone(vals, False) else "does not hold")
    t, q = "Settlement above the face is about half the largest (Attewell and Woodman) for friction 0.1-0.3", \
        "settlement at x/d = 0 / largest settlement"
    if need((0.3, 0.1), "A1", t, q):
        v = {f: (at[f].s_at(0.0) / at[f].s_max() if at[f].s_max() > 0 else float("nan")) for f in fr}
        ok = all(0.3 <= v[f] <= 0.7 for f in (0.3, 0.1))
        none = [f"{f:g}" for f in fr if not at[f].s_max() > 0]
        # the rule reads friction 0.3 and 0.1: where either has no settlement
        # the ratio is undefined, and no verdict can be drawn from it
        undefined = [f"{f:g}" for f in (0.3, 0.1) if not at[f].s_max() > 0]
        verdict = "not measured" if undefined else ("holds" if ok else "does not hold")
        row("A1", t, q, v, verdict, "0.3..0.7 asked for friction 0.3 and 0.1"
            + (f"; n/a where nothing settles (friction {', '.join(none)})" if none else "")
            + (f"; undefined for friction {', '.join(undefined)}, so not judged" if undefined else ""))
    t, q = "Soil under the cutterhead settles less with conditioning", \
        "vertical displacement within D/2 below the invert, |x - face| <= D/2 [mm, + up]"
    if len(fr) >= 2:
        v = {f: at[f].under_cutterhead() for f in fr}
        vals = [-v[f] for f in fr]
        row("V4", t, q, v, "holds" if np.all(np.isfinite(vals)) and monotone(vals, False) else "does not hold",
            "settlement (-u_z) must fall from 0.5 to 0")
    return rows


def rotation_plot(at, out, plt):
    fig, axes = plt.subplots(1, len(at), figsize=(3.2 * len(at), 3.2), squeeze=False)
    means = {}
    for axx, (f, c) in zip(axes[0], at.items()):
        if not c.ok():
            continue
        mean, apr = c.rotation_rate_zone()
        means[f] = mean
        if apr is None:
            continue
        p, lam = c.p, c.lam
        sel = np.isfinite(apr)
        lim = float(np.percentile(np.abs(apr[sel]), 98)) or 1.0
        sct = axx.scatter(p["x"][sel] / lam, p["z"][sel] / lam, c=apr[sel], s=2, cmap="coolwarm",
                          vmin=-lim, vmax=lim)
        axx.set_xlim((c.face - 2 * c.D) / lam, (c.face + 2 * c.D) / lam)
        axx.set_ylim((c.sc["axis_z"] - 2 * c.D) / lam, c.sc["surface_z"] / lam)
        axx.set_aspect("equal")
        axx.set_title(f"friction {f:g}: mean |APR| {mean:.3g} rad/s", fontsize=8)
        fig.colorbar(sct, ax=axx, shrink=0.7)
    fig.suptitle("averaged pure rotation rate [rad/s, + about +y] around the cutterhead")
    fig.tight_layout()
    fig.savefig(out / "rotation_rate.png", dpi=120)
    plt.close(fig)
    return means


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study", type=pathlib.Path)
    ap.add_argument("--out", type=pathlib.Path, default=None, help="default STUDY/report")
    ap.add_argument("--milestone", type=float, default=1.4, help="prototype face position of Fig. 4a, 7, 9, 10")
    ap.add_argument("--title", default="")
    ap.add_argument("--wall-times", default="", help="text for the report's wall-time line")
    a = ap.parse_args(argv)
    out = (a.out or a.study / "report").resolve()
    out.mkdir(parents=True, exist_ok=True)
    runs = cases(a.study)
    if not runs:
        sys.exit(f"study_report.py: no finished tunnel_mu<friction> runs in {a.study}")
    variables = recorded_variables(runs)
    at = {f: Case(r, a.milestone) for f, r in runs.items()}
    by_ms = {}
    for f, r in runs.items():
        by_ms[f] = {m: Case(r, m) for m, _ in tunnel_results.milestones(r)}
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    tunnel_results.main([str(r) for r in runs.values()] + ["--out", str(out), "--milestone", f"{a.milestone:g}"],
                        read_field=read_field, read_contacts=read_contacts)
    apr = rotation_plot(at, out, plt)
    rows = conclusions(at, by_ms)
    epb_post.write_csv(out / "conclusions.csv", ["id", "conclusion", "quantity", "values", "verdict", "note"],
                       [(i, t, q, "; ".join(f"{k:g}: {fmt(v) if not isinstance(v, str) else v}" for k, v in vals.items()),
                         verdict, note) for i, t, q, vals, verdict, note in rows])
    # full precision, one value a row, for the reports across realizations
    # and scenes (post/resolution_report.py)
    epb_post.write_csv(out / "conclusion_values.csv", ["id", "key_kind", "key", "value", "verdict"],
                       [(i, "advance_m" if i in BY_ADVANCE else "friction", f"{k:g}", repr(float(v)), verdict)
                        for i, t, q, vals, verdict, note in rows for k, v in vals.items()
                        if not isinstance(v, str)])
    held = sum(r[4] == "holds" for r in rows)
    measured = sum(r[4] != "not measured" for r in rows)
    sc = next(iter(at.values())).sc
    made = ground_made(a.study)
    epb_post.write_csv(out / "study.csv", STUDY_COLUMNS,
                       [(made["scene"], made["seed"], f"{sc['lambda']:g}", int(sc["particles"]),
                         f"{sc['diameter'] / sc['d50']:.2f}", slot_d50(sc), f"{a.milestone:g}",
                         " ".join(f"{f:g}" for f in runs), variables, measured, held)])
    md = [f"# {a.title or 'EPB soil-conditioning study'}", "",
          f"Cases (interparticle friction in the conditioning zone): {', '.join(f'{f:g}' for f in runs)}. "
          f"Scene: lambda {sc['lambda']:g} (N g on a 1/N model of the paper's 4 x 2 m ground), "
          f"{int(sc['particles'])} particles, tunnel diameter {sc['diameter'] / sc['lambda']:g} m prototype "
          f"= {sc['diameter'] / sc['d50']:.1f} d50, cutterhead slots {slot_d50(sc)} d50 wide; ground seed "
          f"{made['seed']}.  Figures at advance {a.milestone:g} m unless noted.",
          "", f"{held} of {measured} measured conclusions hold at this scene size "
          f"({len(rows) - measured} not measurable from the runs present).", ""]
    md += [f"Deck variables beside the defaults (every case): {variables}.", ""]
    if a.wall_times:
        md += [f"Wall times: {a.wall_times}", ""]
    md += ["| id | conclusion (paper) | quantity | " + " | ".join(f"mu {f:g}" for f in FRICTIONS) + " | verdict | note |",
           "|---|---|---|" + "---|" * len(FRICTIONS) + "---|---|"]
    for i, t, q, vals, verdict, note in rows:
        if vals and i in BY_ADVANCE:
            # values by advance, in the column of the friction they belong to
            cells = ["; ".join(f"{k:g} m: {fmt(v)}" for k, v in vals.items()) if f == BY_ADVANCE[i] else ""
                     for f in FRICTIONS]
        else:
            cells = [fmt(vals.get(f)) if f in vals else "" for f in FRICTIONS]
        md.append(f"| {i} | {t} | {q} | " + " | ".join(cells) + f" | **{verdict}** | {note} |")
    md += ["", "Averaged pure rotation rate, mean magnitude within one diameter of the face centre (doc/rotation_rate.md): "
           + ", ".join(f"friction {f:g}: {fmt(v)} rad/s" for f, v in apr.items()), ""]
    figs = [("settlement_all.png", f"Surface settlement against x/d at advance {a.milestone:g} m (Fig. 4a)")]
    figs += [(f"settlement_mu{f:g}.png", f"Surface settlement at every milestone, friction {f:g} (Fig. 4b-d)") for f in runs]
    figs += [("points_vertical.png", "Vertical displacement of A, B, C against advance (Fig. 5, 6)"),
             ("points_horizontal.png", "Horizontal displacement of B, C against advance (Fig. 8)")]
    figs += [(f"field_mu{f:g}.png", f"Displacement fields, friction {f:g} (Fig. 7, 9)") for f in runs]
    figs += [(f"forces_mu{f:g}.png", f"Contact forces around the cutterhead, friction {f:g} (Fig. 10)") for f in runs]
    figs += [("rotation_rate.png", "Averaged pure rotation rate around the cutterhead")]
    for name, caption in figs:
        if (out / name).exists():
            md += [f"## {caption}", "", f"![{caption}]({name})", ""]
    (out / "report.md").write_text("\n".join(md) + "\n")
    print(f"study report: {held} of {measured} measured conclusions hold; wrote {out / 'report.md'}")


if __name__ == "__main__":
    main()
