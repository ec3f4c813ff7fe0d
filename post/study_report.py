#!/usr/bin/env python3
"""The study's report: every checkable conclusion of the paper (sections 3
and 4), the quantity that tests it, its value for each conditioning case,
and whether it holds at the scene size that was run.  Writes report.md,
conclusions.csv, conclusion_values.csv and study.csv (the values at full
precision and the scene, seed and particle count, which
post/resolution_report.py gathers across realizations and scenes) and the figures (tunnel_results.py, plus the averaged pure
rotation rate, doc/rotation_rate.md, and the excavation ratio and volume loss).

  study_report.py STUDY_DIR [--out DIR] [--milestone 1.4] [--advances 0.9,1.4,1.9]
                  [--converged 3.4] [--cases 0.5,0] [--title TEXT]

Each rule reads the paper's sentence at the paper's instant (printed beside
it in the report): the fields at --milestone (Figs. 4a, 7, 9, 10), the
advance series at --advances (Figs. 4b-d), the A and B histories once they
have converged, with the face at --converged (Figs. 5, 6a, 8a: the drive to
3.4 m), and C's history up to the face's arrival (Figs. 6b, 8b).  The
defaults are the paper's; a shorter study names its own instants.

STUDY_DIR holds one folder per case, tunnel_mu<friction> (decks/tunnel);
optionally ground/ (decks/ground) and calibration/shear_mu*, slump_mu*.
--cases names the frictions reported (post/run_demo.py passes its own), so
a folder where other cases are under way reports the named ones alone.
Nothing is tuned per conclusion: a conclusion that does not hold is
reported with its numbers.  A row that cannot be measured from the runs
present (a milestone or case missing) says so.
"""
import argparse
import functools
import math
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402
import tunnel_results  # noqa: E402

FRICTIONS = (0.5, 0.3, 0.1, 0.0)
BY_ADVANCE = {"S4": 0.3, "S5": 0.1, "S6": 0.0}  # rows whose values are by milestone, for one friction
TIE_M = 1e-9  # [m] two positions closer than this are one (bin centres differ by round-off)
# A displacement difference counts only beyond the noise floor: at least this
# many d50 (prototype), or the realizations' spread where --noise-mm gives it.
NOISE_D50 = 0.1
# "generally decrease": the rank correlation of the quantity with the
# friction (0.5 to 0) at least this
RANK_CORRELATION = 0.8
# "slight": the settlement above the cutterhead at friction 0.5 at most this
# share of the largest surface settlement at friction 0
SLIGHT = 0.25
# the widest trough the Attewell-Woodman fit tries, in axis depths
TROUGH_MAX = 3.0

# The sentence of the paper each rule reads (sections 3 and 4).
PAPER = {
    "S1": "more conditioned the soils in the conditioning zone are, more surface settlement occurs (4, Fig. 4a)",
    "S2": "the deformation of soils above the cutterhead goes from upheaval to subsidence with the increase of "
          "soil conditioning (4); in the case without soil conditioning the surface settlement above the "
          "cutterhead is slight (3.1)",
    "S3": "the distance between the biggest surface settlement and the final cutter face is decreasing with the "
          "increase of soil conditioning (4)",
    "S4": "for soils a little conditioned (mu = 0.3), the tunnel advance changes the subsidence slightly, but "
          "increases the upheaval significantly (3.1, Fig. 4b)",
    "S5": "more conditioned soils (mu = 0.1) can erase the upheaval during tunnel advancing and change the maximum "
          "subsidence slightly (3.1, Fig. 4c)",
    "S6": "for soils very conditioned (mu = 0), the surface settlement deepens and moves forwards with the "
          "cutterhead advance (3.1, Fig. 4d)",
    "V1": "from upheaval with mu = 0.5 to subsidence with mu = 0 ... the vertical displacement develops rapidly "
          "before the cutterhead arrives at A, and then changes slowly to converge with the tunnel advance "
          "(3.2, Fig. 5)",
    "V2": "the evolution of vertical displacement at point B is similar to that at point A, but with more "
          "upheaval (3.2, Fig. 6a)",
    "V3": "for the following advance towards point C, a large subsidence occurs rapidly in all cases (3.2, Fig. 6b)",
    "H1": "from positive with mu = 0.5 to negative with mu = 0. The horizontal displacement develops rapidly "
          "before the cutterhead approaches B, and then becomes almost stable (3.3, Fig. 8a)",
    "H2": "the biggest horizontal displacement occurs at the center point of cutter face (4, Fig. 9)",
    "H3": "the influence area due to the tunneling on the horizontal displacement of soils becomes smaller with "
          "the increase of soil conditioning (4, Fig. 9)",
    "F1": "the contact forces above and in front of the cutter face of the tunnel generally decrease with "
          "increasing soil conditioning (3.4, Fig. 10)",
    "A1": "the average amplitude of the surface settlement above the cutterhead is about half of maximum "
          "settlement ... corresponds to DEM modeling in this study with the mu value between 0.1 and 0.3 (3.1)",
    "V4": "the settlement of soils under the cutterhead decreases with the increase of soil conditioning (4, Fig. 7)",
    "S7": "it is worth pointing out that in the case without soil conditioning (mu = 0.5) the surface settlement "
          "above the cutterhead is slight (3.1)",
    "V5": "from mu = 0.5 to 0 ... the settlement of soils over the tunneling increases (3.2, Fig. 7 (1))",
    "V6": "the biggest subsidence occurs in the area close to the cutter face (3.2, Fig. 7 (3))",
    "V7": "above all, a suitable soil conditioning between mu = 0.3 and 0.1 can reduce the vertical ground "
          "displacement during longitudinal tunneling (3.2)",
    "H4": "above all, soil conditioning can generally reduce the horizontal displacement of ground during "
          "longitudinal tunneling (3.3)",
    "H5": "for the following advancing towards point C, a large horizontal displacement occurs rapidly in all "
          "cases (3.3, Fig. 8b)",
}
# each dump parsed once: the report's measures and tunnel_results' figures share these
read_field = functools.lru_cache(maxsize=None)(epb_post.read_dump)
read_contacts = functools.lru_cache(maxsize=None)(epb_post.read_contacts)


def cases(study, wanted=None):
    """{friction: run dir} of the study's tunnel_mu<f> folders, or of those
    of the frictions wanted (--cases: the others, a case still running
    among them, are left out).  A folder reported without its history.csv
    or scene.csv (a case not started, or stopped before its first output)
    would drop out of the report unseen: refused."""
    found = {}
    for d in sorted(study.glob("tunnel_mu*")):
        mu = epb_post.friction_of(d)
        if mu and d.is_dir():
            found[float(mu)] = d
    if wanted is not None:
        missing = [f"{f:g}" for f in wanted if f not in found]
        if missing:
            sys.exit(f"study_report.py: --cases {','.join(f'{f:g}' for f in wanted)}: no tunnel_mu{missing[0]} in "
                     f"{study} (it has: {', '.join(f'{f:g}' for f in sorted(found, reverse=True)) or 'none'})")
        found = {f: found[f] for f in wanted}
    for d in found.values():
        epb_post.require_case(d)
    return {f: found[f].resolve() for f in sorted(found, reverse=True)}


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
                 "variables", "measured", "held", "excavation", "advances", "converged", "slot_passes"]
CASE_COLUMNS = ["friction", "milestone", "excavation_ratio", "volume_loss_percent", "largest_settlement_mm",
                "chamber_pressure_over_target", "trough_width_over_depth"]


def excavation_of(at):
    """The cases' excavation mode (scene.csv); cases of other modes are not
    one study.  A scene.csv without it predates the modes: rate."""
    modes = {str(c.sc.get("excavation", "rate")) for c in at.values()}
    if len(modes) > 1:
        sys.exit(f"study_report.py: the cases ran with different excavation modes ({', '.join(sorted(modes))}): "
                 "report them apart")
    return modes.pop()


def case_table(by_ms):
    """Per case and milestone: the excavation ratio (solid removed over the
    solid the face swept), the volume loss, the largest settlement, the mean
    chamber pressure over its target and the trough width i / z0."""
    out = []
    for f, cases_ in by_ms.items():
        for m, c in sorted(cases_.items()):
            if c.ok():
                out.append((f"{f:g}", f"{m:g}", f"{c.excavation_ratio():.4g}", f"{c.volume_loss():.4g}",
                            f"{c.s_max():.4g}", fmt(c.chamber_pressure_ratio(), 4), trough_text(c.trough_width())))
    return out


def trough_text(k):
    """The case table's trough width: i / z0, or no trough where the fit ran to its widest."""
    return f"> {TROUGH_MAX:g} (no trough)" if k == float("inf") else fmt(k, 3)


def slot_passes(sc):
    """'yes' where the cutterhead's slots are at least 6 d50 wide (the soil
    can pass them), 'no' where narrower (discs arch across them: the
    verdicts are the jammed face's, not the paper's), 'not recorded'."""
    if "slot_passes" in sc:
        return "yes" if sc["slot_passes"] >= 1 else "no"
    if "openings" not in sc:
        return "not recorded"
    return "yes" if sc["opening_ratio"] * sc["diameter"] / sc["openings"] / sc["d50"] >= 6 - 1e-9 else "no"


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
        self.run, self.sc, self.want = run, epb_post.read_scene(run), milestone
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
        """x/d from where tunnelling's settlement starts (two diameters past
        the launch: tunnel_results.tunnelling_from) to 3 D ahead."""
        return (self.xd >= tunnel_results.tunnelling_from(self.sc, self.face)) & (self.xd <= 3.0)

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

    def noise_mm(self):
        """The noise floor of a displacement [mm, prototype]: NOISE_D50 d50."""
        return NOISE_D50 * self.sc["d50"] / self.lam * 1e3

    def above_cutterhead(self):
        """Surface vertical displacement over the machine head, |x/d| <= 0.5, + up [mm]."""
        sel = np.abs(self.xd) <= 0.5
        return float(-self.s[sel].mean())

    def soil(self):
        """The soil discs: not in the chamber or the tunnel, not touching the machine."""
        return ~self.touching_machine()

    def field_above_cutterhead(self):
        """Mean vertical displacement [mm, + up] of the soil between the crown
        and the surface within D/2 of the face (Fig. 7's soil above the
        cutterhead)."""
        p = self.p
        crown = self.sc["axis_z"] + self.D / 2
        sel = (np.abs(p["x"] - self.face) <= self.D / 2) & (p["z"] > crown) & self.soil()
        return float(p["v_uz"][sel].mean() * 1e3 / self.lam) if sel.any() else float("nan")

    def over_tunnel(self):
        """The soil between the crown and the surface over the driven length,
        from S1's window start (two diameters past the launch) to the face."""
        p = self.p
        x0 = self.sc["embed"] + tunnel_results.LAUNCH_D * self.D
        crown = self.sc["axis_z"] + self.D / 2
        return (p["x"] >= x0) & (p["x"] <= self.face) & (p["z"] > crown) & self.soil()

    def settlement_over_tunnel(self):
        """Mean vertical displacement [mm, + up] of the soil over the tunnel (over_tunnel)."""
        sel = self.over_tunnel()
        return float(self.p["v_uz"][sel].mean() * 1e3 / self.lam) if sel.any() else float("nan")

    def ground_window(self):
        """The soil within 3 D of the face ahead and the driven length behind
        (from S1's window start), surface to 1 D below the invert."""
        p = self.p
        x0 = self.sc["embed"] + tunnel_results.LAUNCH_D * self.D
        low = self.sc["axis_z"] - 1.5 * self.D
        return (p["x"] >= x0) & (p["x"] <= self.face + 3 * self.D) & (p["z"] > low) & self.soil()

    def mean_abs(self, key):
        """Mean |displacement| [mm] of the soil in ground_window, key v_ux or v_uz."""
        sel = self.ground_window()
        return float(np.abs(self.p[key][sel]).mean() * 1e3 / self.lam) if sel.any() else float("nan")

    def largest_subsidence_x(self):
        """(x - face)/D of the soil disc with the largest subsidence in ground_window."""
        p, sel = self.p, self.ground_window()
        k = np.flatnonzero(sel)[int(np.argmin(p["v_uz"][sel]))]
        return float((p["x"][k] - self.face) / self.D)

    def trough_width(self):
        """The longitudinal trough (Attewell and Woodman): the surface
        settlement over S1's window fitted by least squares to S(x) = S_max
        Phi(-(x - face)/i), whose value at the face is half the largest;
        returns i over the axis depth z0 (NaN where nothing settles; inf
        where the best fit is at the grid's widest, TROUGH_MAX: no trough,
        a collapse's plateau).  For each i of a fine grid S_max is the
        linear least-squares value."""
        w = self._window()
        x = self.xd[w] * self.D  # model m from the face
        s = self.s[w]
        if not (s.max() > 0):
            return float("nan")
        z0 = self.sc["surface_z"] - self.sc["axis_z"]
        best = (np.inf, float("nan"))
        grid = np.linspace(0.02, TROUGH_MAX, 991)
        for i in grid * z0:
            phi = 0.5 * np.array([math.erfc(v) for v in x / (i * math.sqrt(2))])
            amp = float(np.dot(s, phi) / np.dot(phi, phi))
            err = float(np.sum((s - amp * phi) ** 2))
            if err < best[0]:
                best = (err, i / z0)
        return float("inf") if best[1] >= grid[-1] - 1e-12 else best[1]

    def chamber_pressure_ratio(self):
        """Mean chamber pressure over its target, history rows from 1 D past
        the launch to the milestone (NaN where the law holds no pressure)."""
        h = self.hist
        if "target_pressure" not in h:
            return float("nan")
        lo = (self.sc["embed"] + self.D) / self.lam
        sel = (h["face_proto"] >= lo) & (h["face_proto"] <= self.ms + 1e-9) & (h["target_pressure"] > 0)
        return float(np.mean(h["chamber_pressure"][sel] / h["target_pressure"][sel])) if sel.any() else float("nan")

    def max_upheaval(self):
        """Largest surface heave from one diameter behind to three ahead of the face, + up [mm]."""
        sel = (self.xd >= -1) & (self.xd <= 3)
        return float(max(0.0, (-self.s[sel]).max()))

    def point(self, key, face=None):
        """Displacement of an observation point [mm] when the face was at the
        milestone (or at `face`, prototype m; NaN if the history ends before)."""
        if face is None:  # the milestone: the last history row may lie just short of it
            face = self.ms
        elif not self.reaches(face):
            return float("nan")
        h = self.hist
        value = np.where(epb_post.point_emptied(h, key[0]), np.nan, h[key])
        return float(np.interp(face, h["face_proto"], value) * 1e3 / self.lam)

    def emptied_by(self, key, face):
        """Whether the excavation had taken every disc of the point's circle
        by the face position [prototype m]."""
        h = self.hist
        gone = epb_post.point_emptied(h, key[0]) & (h["face_proto"] <= face + 1e-9)
        return bool(gone.any())

    def history_of(self, key, lo, hi, count_key=None, points=None):
        """An observation point's displacement [mm] over the history rows with
        the face in [lo, hi] (prototype m), while its particle count is the
        initial one if count_key is given, and while none of points (default:
        key's own, 'a', 'b' or 'c') is emptied; empty if there are none."""
        h = self.hist
        sel = (h["face_proto"] >= lo) & (h["face_proto"] <= hi)
        if count_key:
            sel &= h[count_key] == h[count_key][0]
        for name in points or key[0]:
            sel &= ~epb_post.point_emptied(h, name)
        return h[key][sel] * 1e3 / self.lam

    def reaches(self, face):
        """Whether the drive reached the face position [prototype m]: its
        history, or a milestone there (the last history row may lie up to
        one row's advance short of the final milestone, and is read there)."""
        at_milestone = any(m >= face - 1e-6 for m, _ in tunnel_results.milestones(self.run))
        return at_milestone or self.hist["face_proto"].max() >= face - 1e-9

    def change(self, key, lo, hi):
        """|displacement at face hi - at face lo| of an observation point [mm]."""
        return abs(self.point(key, hi) - self.point(key, lo))

    def obs_x(self):
        return self.sc["obs_x"] / self.lam

    def d_proto(self):
        return self.D / self.lam

    def volume_loss(self):
        """Surface settlement trough area (settlement integrated along x over
        the ground, heave negative) over D x the advance, in per cent: the
        share of the excavated face area the ground surface lost."""
        x = self.xd * self.D / self.lam
        advance = self.ms - self.sc["embed"] / self.lam
        area = float(np.trapz(self.s * 1e-3, x))
        return 100.0 * area / (self.D / self.lam * advance) if advance > 0 else float("nan")

    def excavation_ratio(self):
        """history.csv's excavation ratio when the face was at the milestone."""
        if "excavation_ratio" not in self.hist:
            return float("nan")
        return float(np.interp(self.ms, self.hist["face_proto"], self.hist["excavation_ratio"]))

    def touching_machine(self):
        """Particles in the chamber or the tunnel, or touching the machine: the
        cutterhead (x = face), the shield and the lining (|z - axis| = D/2
        behind it), within a tenth of d50 (the dump's print precision)."""
        p, zc = self.p, self.sc["axis_z"]
        reach = p["radius"] + 0.1 * self.sc["d50"]
        return (p["x"] <= self.face + reach) & (np.abs(p["z"] - zc) <= self.D / 2 + reach)

    def max_ux_location(self):
        """(x - face)/D and (z - axis)/D of the largest horizontal displacement
        among the soil discs within 2 D of the face and the axis, outside the
        chamber and not touching the machine (discs pushed by the cutterhead
        or riding the shield move with it)."""
        p, zc = self.p, self.sc["axis_z"]
        sel = (np.abs(p["x"] - self.face) < 2 * self.D) & (np.abs(p["z"] - zc) < 2 * self.D)
        sel &= ~self.touching_machine()
        k = np.flatnonzero(sel)[int(np.argmax(p["v_ux"][sel]))]
        return float((p["x"][k] - self.face) / self.D), float((p["z"][k] - zc) / self.D)

    def ux_influence_area(self, threshold_mm=1.0):
        """Area of the ground ahead of the face moved along x by more than
        threshold_mm, either way, in units of D^2: the disc areas of those
        particles (a face that draws soil in moves it backwards)."""
        p = self.p
        ux = p["v_ux"] * 1e3 / self.lam
        sel = (p["x"] > self.face) & (np.abs(ux) > threshold_mm)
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


def monotone(values, increasing, tie=0.0):
    """True when values (ordered from friction 0.5 to 0) change one way, ties
    (differences within tie) allowed."""
    d = np.diff(values)
    return bool(np.all(d >= -tie) if increasing else np.all(d <= tie))


def trend(values, increasing, floor):
    """The verdict of "changes one way from friction 0.5 to 0" beyond a
    noise floor: no step against it by more than floor, and the whole change
    (last - first) larger than floor; a whole change within the floor is no
    verdict ('not measured').  Returns (verdict, note)."""
    vals = np.asarray(values, dtype=float)
    if not np.all(np.isfinite(vals)):
        return "not measured", "a value is not finite"
    whole = (vals[-1] - vals[0]) * (1 if increasing else -1)
    if abs(vals[-1] - vals[0]) <= floor:
        return "not measured", f"the whole change {vals[-1] - vals[0]:.3g} is within the noise floor {floor:.3g}: no verdict"
    ok = whole > floor and monotone(vals, increasing, floor)
    return ("holds" if ok else "does not hold"), f"noise floor {floor:.3g}"


def rank_correlation(x, y):
    """Spearman's rank correlation of y with x (no ties in x; ties in y ranked by order)."""
    rx = np.argsort(np.argsort(x)).astype(float)
    ry = np.argsort(np.argsort(y, kind="stable"), kind="stable").astype(float)
    if np.std(rx) == 0 or np.std(ry) == 0:
        return float("nan")
    return float(np.corrcoef(rx, ry)[0, 1])


def fmt(v, digits=3):
    return "n/a" if v is None or (isinstance(v, float) and not np.isfinite(v)) else f"{v:.{digits}g}"


def approach_to_c(at, fr, key, change):
    """Point C over the last D before the face reaches it (Figs. 6b, 8b):
    per friction, change(value at the face 1 D before C, the history from
    there to where the cutterhead reaches C's discs) [mm], and the largest
    |value| before; with that span's faces (lo, hi) and the frictions whose
    drive ends short of hi.  The cutterhead touches C's discs once it is
    within a disc radius of the circle: C measures soil the machine has not
    touched up to hi."""
    c0 = at[0.0]
    D, xo = c0.d_proto(), c0.obs_x()
    hi = xo - (c0.sc["obs_r"] + c0.p["radius"].max()) / c0.lam
    short = [f for f in fr if not at[f].reaches(hi)]
    values, before = {}, {}
    if not short:
        for f in fr:
            start = at[f].point(key, xo - D)
            last = at[f].history_of(key, xo - D, hi, "c_count")
            earlier = at[f].history_of(key, 0.0, xo - D)
            values[f] = float(change(start, last)) if last.size else float("nan")
            before[f] = float(np.abs(earlier).max()) if earlier.size else 0.0
    return values, before, xo - D, hi, short


def need_cases(at, fs, not_measured):
    """Whether the cases of the frictions fs reached the report's milestone;
    if not, not_measured(why) is called and False returned."""
    absent = [f"{f:g}" for f in fs if f not in at]
    short = [f"{f:g}" for f in fs if f in at and not at[f].ok()]
    if absent or short:
        notes = ([f"case(s) {', '.join(absent)} not run"] if absent else []) + \
            ([f"case(s) {', '.join(short)} short of {at[float(short[0])].want:g} m"] if short else [])
        not_measured("; ".join(notes))
        return False
    return True


def conclusions(at, by_ms, advances=(0.9, 1.4, 1.9), converged=3.4, noise_mm=0.0):
    """Rows: (id, conclusion, quantity, {friction: value}, verdict, note).
    at: {friction: Case at the report's milestone}; by_ms: {friction:
    {milestone: Case}}; advances: the milestones of Figs. 4b-d; converged:
    the face position [prototype m] at which the A and B histories are read
    as converged; noise_mm: the realizations' spread of a displacement
    [mm], where known (the floor is at least NOISE_D50 d50)."""
    rows = []
    fr = [f for f in FRICTIONS if f in at and at[f].ok()]
    floor = max([noise_mm] + [at[f].noise_mm() for f in fr])

    def row(cid, text, quantity, values, verdict, note=""):
        rows.append((cid, text, quantity, values, verdict, note))

    def need(fs, cid, text, quantity):
        return need_cases(at, fs, lambda why: row(cid, text, quantity, {}, "not measured", why))

    window = f"window from {tunnel_results.LAUNCH_D:g} D past the launch (the launch disturbance is not tunnelling) to 3 D ahead"
    t, q = "More conditioning, more surface settlement", "largest surface settlement [mm]"
    if len(fr) >= 2:
        v = {f: at[f].s_max() for f in fr}
        verdict, why = trend([v[f] for f in fr], True, floor)
        row("S1", t, q, v, verdict, f"monotone increase from friction 0.5 to 0 asked; {why} mm; {window}")
    else:
        row("S1", t, q, {}, "not measured", "fewer than two cases")
    t, q = "Upheaval above the cutterhead for 0.5 turns to subsidence for 0", \
        "mean vertical displacement of the soil from the crown to the surface within D/2 of the face, + up [mm]"
    if need((0.5, 0.0), "S2", t, q):
        v = {f: at[f].field_above_cutterhead() for f in fr}
        row("S2", t, q, v, "holds" if v[0.5] > floor and v[0.0] < -floor else "does not hold",
            f"above +{floor:.3g} mm at 0.5 and below -{floor:.3g} mm at 0 asked (the noise floor; Fig. 7's field)")
    t, q = "Distance from the largest settlement to the face shrinks with conditioning", "x/d of the largest settlement"
    if len(fr) >= 2:
        v = {f: at[f].x_of_s_max() for f in fr}
        dist = [abs(v[f]) for f in fr]
        edge = [f for f in fr if at[f].x_of_s_max() <= at[f].xd[at[f]._window()].min() + 1e-9]
        note = f"|x/d| must fall from 0.5 to 0, ties within {TIE_M:g} m; {window}"
        if edge:
            note += f"; the largest settlement lies at the window's start for friction {', '.join(f'{f:g}' for f in edge)}"
        # the noise floor as a distance: NOISE_D50 d50 over D (prototype)
        tie = max(TIE_M, NOISE_D50 * at[fr[0]].sc["d50"]) / at[fr[0]].D
        verdict, why = trend(dist, False, tie)
        row("S3", t, q, v, verdict, note + f"; {why} (in x/d)")
    # advance effects: the milestones of Figs. 4b-d
    for cid, f, text, quantity in (
            ("S4", 0.3, "At friction 0.3 the advance adds upheaval", "largest heave near the face [mm] by advance"),
            ("S5", 0.1, "At friction 0.1 the advance erases the upheaval", "largest heave near the face [mm] by advance"),
            ("S6", 0.0, "At friction 0 the settlement deepens and moves forward with the face",
             "largest settlement [mm] by advance (its x in the note)")):
        have = {m: c for m, c in by_ms.get(f, {}).items() if c.ok()}
        series = [(m, have[m]) for m in sorted(have) if any(abs(m - a) < 1e-6 for a in advances)]
        if len(series) < len(advances):
            row(cid, text, quantity, {}, "not measured",
                f"needs friction {f:g} at the advances {', '.join(f'{a:g}' for a in advances)} m")
            continue
        if cid == "S6":
            smax = [c.s_max() for _, c in series]
            xs = [c.face / c.lam + c.x_of_s_max() * c.D / c.lam for _, c in series]
            moved, asked = xs[-1] - xs[0], 0.5 * (series[-1][0] - series[0][0])
            holds = smax[-1] > smax[0] and moved >= asked
            vals = dict(zip((m for m, _ in series), smax))
            where = ("; its x: " + ", ".join(f"{m:g} m: {x:.3g} m" for (m, _), x in zip(series, xs))
                     + f"; deeper and at least half the face's advance forward ({asked:.3g} m) asked")
        else:
            up = [c.max_upheaval() for _, c in series]
            if cid == "S5" and up[0] <= floor:
                row(cid, text, quantity, dict(zip((m for m, _ in series), up)), "not measured",
                    f"friction {f:g}: no upheaval at {series[0][0]:g} m to erase (at most the noise floor "
                    f"{floor:.3g} mm)")
                continue
            holds = up[-1] > up[0] + floor if cid == "S4" else (up[-1] <= up[0] and up[-1] < 0.5)
            vals, where = dict(zip((m for m, _ in series), up)), (
                "; more at the last than at the first asked" if cid == "S4"
                else "; at the last no more than at the first and below 0.5 mm asked")
        row(cid, text, quantity, vals, "holds" if holds else "does not hold",
            f"friction {f:g}, values by advance [m]" + where)

    # points A, B: their histories once converged (Figs. 5, 6a, 8a)
    def converged_sign(cid, t, q, key):
        if not need((0.5, 0.0), cid, t, q):
            return
        short = [f for f in fr if not at[f].reaches(converged)]
        c5 = at[0.5]
        lo = c5.obs_x() + 2 * c5.d_proto()
        if converged < lo - 1e-9:
            row(cid, t, q, {}, "not measured", f"--converged {converged:g} m is short of 2 D past the point ({lo:.3g} m)")
            return
        if short:
            row(cid, t, q, {}, "not measured",
                f"the drive ends before the face reaches {converged:g} m for friction {', '.join(f'{f:g}' for f in short)}")
            return
        # a point whose discs the excavation took measures nothing after
        gone = [f for f in fr if at[f].emptied_by(key, converged)]
        point_name = "A" if key == "az" else "B"
        gone_note = (f"; {point_name}'s discs all excavated by {converged:g} m for friction "
                     + ", ".join(f"{f:g}" for f in gone)) if gone else ""
        if 0.5 in gone or 0.0 in gone:
            row(cid, t, q, {}, "not measured", gone_note.lstrip("; "))
            return
        v = {f: at[f].point(key, converged) for f in fr}
        D, xo = c5.d_proto(), c5.obs_x()
        kept = [f for f in fr if f not in gone]
        late = {f: at[f].change(key, converged - D, converged) for f in kept}
        early = {f: at[f].change(key, xo - D, xo) for f in kept}
        settled = [f for f in kept if late[f] < early[f]]
        ok = v[0.5] > 0 > v[0.0] and len(settled) == len(kept)
        row(cid, t, q, v, "holds" if ok else "does not hold",
            f"with the face at {converged:g} m; > 0 at 0.5 and < 0 at 0, and in every case the change over the "
            f"last D of the drive smaller than over the D before the face reaches the point: "
            + ", ".join(f"{f:g}: {late[f]:.3g} vs {early[f]:.3g} mm" for f in kept) + gone_note)

    converged_sign("V1", "Point A goes from upheaval (0.5) to subsidence (0), and converges",
                   "vertical displacement of A once converged [mm], + up", "az")
    t, q = "Point B behaves like A, with more upheaval", "lowest B - A at friction 0.5 after the face passes them [mm]"
    if need((0.5,), "V2", t, q):
        c5 = at[0.5]
        xo = c5.obs_x()
        if not c5.reaches(converged):
            row("V2", t, q, {}, "not measured", f"the drive at friction 0.5 ends before {converged:g} m")
        else:
            # the rows where both A and B still measure discs, so the two series pair up
            diff = c5.history_of("bz", xo, converged, points="ab") - c5.history_of("az", xo, converged, points="ab")
            if not diff.size:
                row("V2", t, q, {}, "not measured",
                    f"A or B emptied by the excavation before the face reached {xo:g} m")
            else:
                row("V2", t, q, {0.5: float(diff.min())}, "holds" if diff.min() > 0 else "does not hold",
                    f"B above A at every history row with the face from {xo:g} to {converged:g} m asked")
    t, q = "Point C (axis) subsides rapidly over the last D before the face, in all cases", \
        "C's fall over the last D before the face reaches it [mm] (the largest |C| before in the note)"
    if need(FRICTIONS, "V3", t, q):
        fall, before, lo, hi, short = approach_to_c(at, fr, "cz", lambda start, last: start - last.min())
        if short:
            row("V3", t, q, {}, "not measured",
                f"the drive ends before the face reaches {hi:.3g} m for friction {', '.join(f'{f:g}' for f in short)}")
        else:
            ok = all(np.isfinite(fall[f]) and fall[f] > before[f] for f in fr)
            row("V3", t, q, fall, "holds" if ok else "does not hold",
                f"face {lo:.3g}-{hi:.3g} m (to where the cutterhead reaches C's discs, C whole); the fall larger "
                "than the largest |C| before, in every case: " + ", ".join(f"{f:g}: {before[f]:.3g} mm" for f in fr))
    converged_sign("H1", "Horizontal displacement at B is positive for 0.5 and negative for 0, and becomes stable",
                   "horizontal displacement of B once converged [mm]", "bx")
    t, q = "The largest horizontal displacement is at the centre of the cutter face", "(z - axis)/D of the largest u_x"
    if fr:
        loc = {f: at[f].max_ux_location() for f in fr}
        v = {f: loc[f][1] for f in fr}
        ok = all(abs(loc[f][1]) <= 0.25 and abs(loc[f][0]) <= 0.5 for f in fr)
        row("H2", t, q, v, "holds" if ok else "does not hold",
            "soil discs outside the chamber and not touching the machine; within D/4 of the axis and D/2 of the "
            "face asked; (x-face)/D: " + ", ".join(f"{f:g}: {loc[f][0]:.2f}" for f in fr))
    t, q = "The horizontal influence area shrinks with conditioning", "area ahead of the face with |u_x| > 1 mm [D^2]"
    if len(fr) >= 2:
        v = {f: at[f].ux_influence_area() for f in fr}
        row("H3", t, q, v, "holds" if monotone([v[f] for f in fr], False) else "does not hold",
            "both directions counted (a face that draws soil in moves it backwards)")
    t, q = "Contact forces above and ahead of the face fall with conditioning", "mean contact force there [N/m]"
    if len(fr) >= 2:
        v = {f: at[f].contact_force_ahead_above() for f in fr}
        vals = [v[f] for f in fr]
        rho = rank_correlation(fr, vals) if np.all(np.isfinite(vals)) else float("nan")
        row("F1", t, q, v, "holds" if rho >= RANK_CORRELATION else "does not hold",
            f"'generally': the rank correlation with the friction at least {RANK_CORRELATION:g} asked, "
            f"got {rho:.2f}")
    t, q = "Settlement above the face is about half the largest (Attewell and Woodman) between friction 0.3 and 0.1", \
        "settlement at x/d = 0 / largest settlement"
    if need((0.3, 0.1), "A1", t, q):
        v = {f: (at[f].s_at(0.0) / at[f].s_max() if at[f].s_max() > 0 else float("nan")) for f in fr}
        none = [f"{f:g}" for f in fr if not at[f].s_max() > 0]
        # the rule reads friction 0.3 and 0.1: where either has no settlement
        # the ratio is undefined, and no verdict can be drawn from it
        undefined = [f"{f:g}" for f in (0.3, 0.1) if not at[f].s_max() > 0]
        ok = (v[0.3] - 0.5) * (v[0.1] - 0.5) <= 0 and v[0.3] > 0 and v[0.1] > 0
        verdict = "not measured" if undefined else ("holds" if ok else "does not hold")
        row("A1", t, q, v, verdict, "the ratios of friction 0.3 and 0.1 on either side of 0.5, both positive, asked"
            + (f"; n/a where nothing settles (friction {', '.join(none)})" if none else "")
            + (f"; undefined for friction {', '.join(undefined)}, so not judged" if undefined else ""))
    t, q = "Soil under the cutterhead settles less with conditioning", \
        "vertical displacement within D/2 below the invert, |x - face| <= D/2 [mm, + up]"
    if len(fr) >= 2:
        v = {f: at[f].under_cutterhead() for f in fr}
        verdict, why = trend([-v[f] for f in fr], False, floor)
        row("V4", t, q, v, verdict, f"settlement (-u_z) must fall from 0.5 to 0; {why} mm")
    rows += new_readings(at, fr, floor)
    return rows


def new_readings(at, fr, floor):
    """The rules of the paper's statements that had none (S7, V5-V7, H4, H5)."""
    rows = []

    def row(cid, text, quantity, values, verdict, note=""):
        rows.append((cid, text, quantity, values, verdict, note))

    def need(fs, cid, text, quantity):
        return need_cases(at, fs, lambda why: row(cid, text, quantity, {}, "not measured", why))

    t, q = "Without conditioning the surface settlement above the cutterhead is slight", \
        "|surface displacement over |x/d| <= 0.5| at 0.5 over the largest settlement at 0"
    if need((0.5, 0.0), "S7", t, q):
        ref = at[0.0].s_max()
        v = {0.5: abs(at[0.5].above_cutterhead()) / ref if ref > floor else float("nan")}
        if not ref > floor:
            row("S7", t, q, v, "not measured", f"friction 0 settles no more than the noise floor {floor:.3g} mm")
        else:
            row("S7", t, q, v, "holds" if v[0.5] <= SLIGHT else "does not hold",
                f"'slight': at most {SLIGHT:g} of friction 0's largest settlement ({ref:.3g} mm) asked")
    t, q = "The settlement of the soil over the tunnelling increases with conditioning", \
        "mean vertical displacement of the soil over the driven tunnel, crown to surface [mm, + up]"
    x0 = (at[fr[0]].sc["embed"] / at[fr[0]].lam + tunnel_results.LAUNCH_D * at[fr[0]].d_proto()) if fr else 0.0
    if len(fr) >= 2 and at[fr[0]].ms <= x0 + 1e-9:
        row("V5", t, q, {}, "not measured", f"the face at {at[fr[0]].ms:g} m is within {tunnel_results.LAUNCH_D:g} D "
            f"of the launch ({x0:.3g} m): no driven length to read")
    elif len(fr) >= 2:
        v = {f: at[f].settlement_over_tunnel() for f in fr}
        verdict, why = trend([-v[f] for f in fr], True, floor)
        row("V5", t, q, v, verdict, f"settlement (-u_z) must grow from 0.5 to 0; {why} mm; from "
            f"{tunnel_results.LAUNCH_D:g} D past the launch to the face")
    t, q = "The biggest subsidence is close to the cutter face", "(x - face)/D of the soil disc that subsided most"
    if fr:
        v = {f: at[f].largest_subsidence_x() for f in fr}
        row("V6", t, q, v, "holds" if all(abs(v[f]) <= 1.0 for f in fr) else "does not hold",
            "within 1 D of the face in every case asked; the soil from 2 D past the launch to 3 D ahead, surface to "
            "1 D below the invert, not touching the machine")
    t, q = "A conditioning between 0.3 and 0.1 reduces the vertical displacement", \
        "mean |u_z| of the soil from 2 D past the launch to 3 D ahead [mm]"
    if need((0.5, 0.3, 0.1, 0.0), "V7", t, q):
        v = {f: at[f].mean_abs("v_uz") for f in fr}
        best = min(v[0.3], v[0.1])
        ok = best < v[0.5] - floor and best < v[0.0] - floor
        row("V7", t, q, v, "holds" if ok else "does not hold",
            f"friction 0.3 or 0.1 below both 0.5 and 0 by more than the noise floor {floor:.3g} mm asked")
    t, q = "Conditioning generally reduces the horizontal displacement", \
        "mean |u_x| of the soil from 2 D past the launch to 3 D ahead [mm]"
    if len(fr) >= 2:
        v = {f: at[f].mean_abs("v_ux") for f in fr}
        vals = [v[f] for f in fr]
        rho = rank_correlation(fr, vals) if np.all(np.isfinite(vals)) else float("nan")
        small = abs(vals[-1] - vals[0]) <= floor
        row("H4", t, q, v, "not measured" if small else ("holds" if rho >= RANK_CORRELATION else "does not hold"),
            f"'generally': the rank correlation with the friction at least {RANK_CORRELATION:g} asked, got "
            f"{rho:.2f}" + (f"; the whole change within the noise floor {floor:.3g} mm: no verdict" if small else ""))
    t, q = "Point C (axis) moves rapidly along x over the last D before the face, in all cases", \
        "|change of C's u_x| over the last D before the face reaches it [mm] (the largest |C_x| before in the note)"
    if need(FRICTIONS, "H5", t, q):
        jump, before, lo, hi, short = approach_to_c(at, fr, "cx", lambda start, last: np.abs(last - start).max())
        if short:
            row("H5", t, q, {}, "not measured",
                f"the drive ends before the face reaches {hi:.3g} m for friction {', '.join(f'{f:g}' for f in short)}")
        else:
            ok = all(np.isfinite(jump[f]) and jump[f] > before[f] for f in fr)
            row("H5", t, q, jump, "holds" if ok else "does not hold",
                f"face {lo:.3g}-{hi:.3g} m (C whole); the change larger than the largest |C_x| before, in every "
                "case: " + ", ".join(f"{f:g}: {before[f]:.3g} mm" for f in fr))
    return rows


def rotation_plot(at, out, plt):
    if not at:
        return {}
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


def excavation_plot(by_ms, out, plt):
    """The excavation ratio against the face (history.csv) and the volume
    loss at each milestone, one curve per case: what the chamber took
    against what the face cut, and what the surface lost."""
    fig, (ax_r, ax_v) = plt.subplots(1, 2, figsize=(9, 3.4))
    for f, cases_ in by_ms.items():
        done = [c for _, c in sorted(cases_.items()) if c.ok()]
        if not done:
            continue
        h = done[0].hist
        if "excavation_ratio" in h:
            ax_r.plot(h["face_proto"], h["excavation_ratio"], lw=1, label=f"friction {f:g}")
        ax_v.plot([c.ms for c in done], [c.volume_loss() for c in done], "o-", label=f"friction {f:g}")
    ax_r.axhline(1.0, color="0.5", lw=0.8, ls="--")
    ax_r.set(xlabel="face position [m, prototype]", ylabel="excavation ratio",
             title="solid removed / solid the face swept")
    ax_v.axhline(0.0, color="0.5", lw=0.8, ls="--")
    ax_v.set(xlabel="face position [m, prototype]", ylabel="volume loss [%]",
             title="surface trough / (D x advance)")
    for ax in (ax_r, ax_v):
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "excavation.png", dpi=120)
    plt.close(fig)


def number_list(flag, text):
    """A comma-separated option's numbers; another text is refused in one line."""
    try:
        return tuple(float(x) for x in text.split(","))
    except ValueError:
        sys.exit(f"study_report.py: {flag} {text!r} is not a comma-separated list of numbers")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study", type=pathlib.Path)
    ap.add_argument("--out", type=pathlib.Path, default=None, help="default STUDY/report")
    ap.add_argument("--milestone", type=float, default=1.4, help="prototype face position of Fig. 4a, 7, 9, 10")
    ap.add_argument("--advances", default="0.9,1.4,1.9",
                    help="prototype face positions of Figs. 4b-d (S4-S6), comma-separated")
    ap.add_argument("--converged", type=float, default=3.4,
                    help="prototype face position at which the A and B histories are read as converged (V1, V2, H1)")
    ap.add_argument("--title", default="")
    ap.add_argument("--wall-times", default="", help="text for the report's wall-time line")
    ap.add_argument("--noise-mm", type=float, default=0.0,
                    help="the realizations' spread of a displacement [mm, prototype]: a difference counts only "
                         "beyond it (and beyond 0.1 d50 in any case)")
    ap.add_argument("--cases", default=None,
                    help="frictions of the cases to report, comma-separated (default: every tunnel_mu folder)")
    a = ap.parse_args(argv)
    advances = number_list("--advances", a.advances)
    wanted = None if a.cases is None else number_list("--cases", a.cases)
    if not a.study.is_dir():
        sys.exit(f"study_report.py: study folder {a.study} does not exist")
    runs = cases(a.study, wanted)
    if not runs:
        sys.exit(f"study_report.py: no tunnel_mu<friction> runs in {a.study}")
    variables = recorded_variables(runs)
    at = {f: Case(r, a.milestone) for f, r in runs.items()}
    if not any(c.ok() for c in at.values()):
        have = "; ".join(f"mu {f:g}: " + (", ".join(f"{m:g}" for m, _ in tunnel_results.milestones(r)) or "none")
                         for f, r in runs.items())
        sys.exit(f"study_report.py: --milestone {a.milestone:g}: no case has a field there ({have})")
    excavation = excavation_of(at)
    by_ms = {}
    for f, r in runs.items():
        by_ms[f] = {m: Case(r, m) for m, _ in tunnel_results.milestones(r)}
    for c in at.values():  # read (and cached) before anything is written: a dump cut short stops the report first
        if c.ok():
            c.contacts()
    out = (a.out or a.study / "report").resolve()
    out.mkdir(parents=True, exist_ok=True)
    plt = epb_post.pyplot()
    # the figures of the cases that reached the milestone (tunnel_results.py
    # refuses one that did not); the rows say which are not measured
    reached = [str(runs[f]) for f, c in at.items() if c.ok()]
    if reached:
        tunnel_results.main(reached + ["--out", str(out), "--milestone", f"{a.milestone:g}"],
                            read_field=read_field, read_contacts=read_contacts)
    apr = rotation_plot({f: c for f, c in at.items() if c.ok()}, out, plt)
    excavation_plot(by_ms, out, plt)
    if a.noise_mm < 0 or not math.isfinite(a.noise_mm):
        sys.exit(f"study_report.py: --noise-mm {a.noise_mm:g} must be a finite number >= 0")
    rows = conclusions(at, by_ms, advances, a.converged, a.noise_mm)
    epb_post.write_csv(out / "conclusions.csv", ["id", "conclusion", "quantity", "values", "verdict", "note", "paper"],
                       [(i, t, q, "; ".join(f"{k:g}: {fmt(v) if not isinstance(v, str) else v}" for k, v in vals.items()),
                         verdict, note, PAPER[i]) for i, t, q, vals, verdict, note in rows])
    case_rows = case_table(by_ms)
    epb_post.write_csv(out / "cases.csv", CASE_COLUMNS, case_rows)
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
                         " ".join(f"{f:g}" for f in runs), variables, measured, held, excavation,
                         " ".join(f"{x:g}" for x in advances), f"{a.converged:g}", slot_passes(sc))])
    md = [f"# {a.title or 'EPB soil-conditioning study'}", "",
          f"Cases (interparticle friction in the conditioning zone): {', '.join(f'{f:g}' for f in runs)}. "
          f"Scene: lambda {sc['lambda']:g} (N g on a 1/N model of the paper's 4 x 2 m ground), "
          f"{int(sc['particles'])} particles, tunnel diameter {sc['diameter'] / sc['lambda']:g} m prototype "
          f"= {sc['diameter'] / sc['d50']:.1f} d50, cutterhead slots {slot_d50(sc)} d50 wide; ground seed "
          f"{made['seed']}.  Figures at advance {a.milestone:g} m unless noted.",
          "", f"{held} of {measured} measured conclusions hold at this scene size "
          f"({len(rows) - measured} not measurable from the runs present or within the noise floor).", ""]
    if slot_passes(sc) == "no":
        md += [f"**The cutterhead's slots are {slot_d50(sc)} d50 wide, narrower than 6 d50: discs arch across them, "
               "so these verdicts are the jammed face's, listed apart from the paper's scale "
               "(post/resolution_report.py).**", ""]
    md += [f"Deck variables beside the defaults (every case): {variables}.  Excavation: {excavation} "
           f"(fix chamber_delete; doc/fix_chamber_delete.md).", ""]
    md += ["Readings: the fields at advance " + f"{a.milestone:g} m; the advance series (S4-S6) at "
           + ", ".join(f"{x:g}" for x in advances) + f" m; A and B once converged, with the face at {a.converged:g} m; "
           "C up to the cutterhead's arrival.  Each rule is printed with the paper's sentence it reads.", ""]
    md += ["| friction | advance [m] | excavation ratio | volume loss [%] | largest settlement in S1's window [mm] "
           "| chamber pressure / target | trough width i / z0 |",
           "|---|---|---|---|---|---|---|"]
    md += ["| " + " | ".join(r) + " |" for r in case_rows]
    md += ["", "Excavation ratio: the solid area removed over the solid area of the undisturbed ground the face "
           "swept, (1 - n) D x advance.  Volume loss: the surface settlement trough (settlement integrated "
           "along x, heave negative) over D x advance.  Largest settlement: over S1's window, from "
           f"{tunnel_results.LAUNCH_D:g} D past the launch (the launch disturbs the ground nearer it: that is not tunnelling) to "
           "3 D ahead of the face; the settlement figures show the whole surface.  Chamber pressure / target: "
           "the mean over the history rows from 1 D past the launch (excavation epb; n/a in the laws that hold no "
           "pressure).  Trough width: the surface settlement over S1's window fitted to Attewell and Woodman's "
           "cumulative Gaussian, S_max Phi(-(x - face) / i), i over the axis depth z0 (sands: 0.25-0.45, "
           f"O'Reilly and New 1982).  A displacement difference counts beyond the noise floor, "
           f"{NOISE_D50:g} d50 or --noise-mm ({a.noise_mm:g} mm).", ""]
    if a.wall_times:
        md += [f"Wall times: {a.wall_times}", ""]
    md += ["| id | conclusion | the paper's sentence | quantity | " + " | ".join(f"mu {f:g}" for f in FRICTIONS)
           + " | verdict | rule and note |",
           "|---|---|---|---|" + "---|" * len(FRICTIONS) + "---|---|"]
    for i, t, q, vals, verdict, note in rows:
        if vals and i in BY_ADVANCE:
            # values by advance, in the column of the friction they belong to
            cells = ["; ".join(f"{k:g} m: {fmt(v)}" for k, v in vals.items()) if f == BY_ADVANCE[i] else ""
                     for f in FRICTIONS]
        else:
            cells = [fmt(vals.get(f)) if f in vals else "" for f in FRICTIONS]
        md.append(f"| {i} | {t} | \"{PAPER[i]}\" | {q} | " + " | ".join(cells) + f" | **{verdict}** | {note} |")
    md += ["", "Averaged pure rotation rate, mean magnitude within one diameter of the face centre (doc/rotation_rate.md): "
           + ", ".join(f"friction {f:g}: {fmt(v)} rad/s" for f, v in apr.items()), ""]
    figs = [("settlement_all.png", f"Surface settlement against x/d at advance {a.milestone:g} m (Fig. 4a)")]
    figs += [(f"settlement_mu{f:g}.png", f"Surface settlement at every milestone, friction {f:g} (Fig. 4b-d)") for f in runs]
    figs += [("points_vertical.png", "Vertical displacement of A, B, C against advance (Fig. 5, 6)"),
             ("points_horizontal.png", "Horizontal displacement of B, C against advance (Fig. 8)")]
    figs += [(f"field_mu{f:g}.png", f"Displacement fields, friction {f:g} (Fig. 7, 9)") for f in runs]
    figs += [(f"forces_mu{f:g}.png", f"Contact forces around the cutterhead, friction {f:g} (Fig. 10)") for f in runs]
    figs += [("rotation_rate.png", "Averaged pure rotation rate around the cutterhead")]
    figs += [("excavation.png", "Excavation ratio against advance and volume loss at each milestone")]
    for name, caption in figs:
        if (out / name).exists():
            md += [f"## {caption}", "", f"![{caption}]({name})", ""]
    (out / "report.md").write_text("\n".join(md) + "\n")
    print(f"study report: {held} of {measured} measured conclusions hold; wrote {out / 'report.md'}")


if __name__ == "__main__":
    main()
