#!/usr/bin/env python3
"""Post-processing of tunnel runs (decks/tunnel/in.tunnel): the paper's
figures as CSV + PNG, in prototype units (model lengths / lambda, as every
axis and column says).

  tunnel_results.py RUN_DIR [RUN_DIR ...] --out PLOTS [--milestone 1.4]

--milestone must be a milestone every run has (a field_<m>.dump); another is
refused in one line that lists the ones the runs have.  For each run
directory (one conditioning case, its mu_cond read from the folder name
...mu<value> or --labels) it writes:
  settlement_<label>.csv/.png   surface settlement against x/D at every milestone (Fig. 4b-d)
  settlement_all.csv/.png       all cases at --milestone (Fig. 4a)
  points_vertical.png, points_horizontal.png, points.csv   A, B, C against advance (Fig. 5, 6, 8)
  field_<label>.png             vertical and horizontal displacement fields at --milestone (Fig. 7, 9)
  forces_<label>.png            contact force chains around the cutterhead (Fig. 10)
  forces_<label>.vtp            every contact at --milestone as VTK lines, cell data force
                                (prototype units, as the case's vtk/forces_<m>.vtp; doc/vtk_outputs.md)

Sign conventions (stated on the plots): settlement = -u_z, positive where the
surface went down, and drawn downward (the settlement axis points down);
displacements u_z positive up, u_x positive in the advance direction (+x);
x / D is the distance from the face over the tunnel diameter, negative behind
the face (over the machine and the lined tunnel), positive ahead of it.
"""
import argparse
import functools
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402
import epb_vtk  # noqa: E402

XD_LABEL = "x / D: distance from the face / tunnel diameter,\nbehind (-) and ahead (+) of the face"
SETTLEMENT_LABEL = "surface settlement [mm, prototype]\n(positive = down, drawn downward)"
PERCENTILE = 99  # the field plots' colour limit: this percentile of |u|


def milestones(run):
    """[(advance [prototype m], field dump)] of a run, by advance."""
    return [(m, pathlib.Path(run) / f"field_{text}.dump") for m, text in epb_post.milestone_dumps(run)]


def contacts_of(field_dump):
    """The contacts dump written beside a field dump (field_X.dump: contacts_X.dump)."""
    return field_dump.with_name("contacts_" + field_dump.name[len("field_"):])


def face_of(sc, milestone):
    """The face position [model m] at a milestone [prototype m of advance]."""
    return milestone * sc["lambda"]


LAUNCH_D = 2.0  # diameters past the launch that the launch disturbs: the settlement there is not tunnelling


def tunnelling_from(sc, face):
    """x/D (from the face) where the settlement of tunnelling starts:
    LAUNCH_D past where the machine started (the machine placed in the
    ground and the container's left wall disturb the ground nearer it)."""
    return (sc["embed"] + LAUNCH_D * sc["diameter"] - face) / sc["diameter"]


def shade_launch(ax, starts):
    """Grey the surface nearer the launch than tunnelling_from, where the
    settlement is the launch's."""
    lo, hi = ax.get_xlim()
    for i, x in enumerate(sorted(starts)):
        ax.axvspan(lo, x, color="0.9", zorder=0, lw=0,
                   label=f"within {LAUNCH_D:g} D of the launch" if i == 0 else None)
    ax.set_xlim(lo, hi)


def surface_settlement(p, sc, face, bins_per_d=4):
    """Settlement (positive down, prototype mm) of the ground surface against
    x/D, from the particles that formed the surface: in each x-bin the
    particle whose initial top was highest."""
    x0 = p["x"] - p["v_ux"]
    z0 = p["z"] - p["v_uz"]
    top0 = z0 + p["radius"]
    D = sc["diameter"]
    width = D / bins_per_d
    lo, hi = x0.min() + 2 * width, x0.max() - 2 * width
    edges = np.arange(lo, hi, width)
    xs, settle = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        sel = (x0 >= a) & (x0 < b)
        if not sel.any():
            continue
        # the surface layer: initial tops within one d50 of the bin's highest
        t = top0[sel]
        layer = t > t.max() - sc["d50"]
        xs.append(0.5 * (a + b))
        settle.append(-np.mean(p["v_uz"][sel][layer]))
    xs = np.array(xs)
    return (xs - face) / D, np.array(settle) / sc["lambda"] * 1e3


def label_of(run, given):
    """The case's tag in file names and CSV rows (mu=0.1 -> settlement_mu0.1.png)."""
    if given:
        return given
    mu = epb_post.friction_of(run)
    return f"mu={mu}" if mu else run.name


def legend_of(run, given):
    """The case as a legend or title says it."""
    if given:
        return given
    mu = epb_post.friction_of(run)
    return f"conditioning friction {mu}" if mu else run.name


def check_milestone(runs, milestone):
    """Stops (one line, exit status 1) when a run has no field dump at milestone."""
    for run in runs:
        have = [m for m, _ in milestones(run)]
        if not any(abs(m - milestone) < 1e-9 for m in have):
            listed = ", ".join(f"{m:g}" for m in have) or "none"
            sys.exit(f"tunnel_results.py: {run} has no milestone {milestone:g} (it has {listed}): "
                     f"give --milestone one of them")


def main(argv=None, read_field=epb_post.read_dump, read_contacts=epb_post.read_contacts):
    """read_field, read_contacts: the dump readers (post/study_report.py
    passes the caching ones it measures with: each dump is parsed once)."""
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", type=pathlib.Path)
    ap.add_argument("--out", type=pathlib.Path, required=True)
    ap.add_argument("--milestone", type=float, default=1.4,
                    help="face position [prototype m] for Fig. 4a, 7, 9, 10: one every run has")
    ap.add_argument("--labels", nargs="*", default=None)
    a = ap.parse_args(argv)
    if a.labels and len(a.labels) != len(a.runs):
        ap.error(f"--labels gives {len(a.labels)} labels for {len(a.runs)} runs")
    runs = [r.resolve() for r in a.runs]
    labels = a.labels or [None] * len(runs)
    tags = [label_of(r, g).replace("=", "") for r, g in zip(runs, labels)]
    if len(set(tags)) < len(tags):
        ap.error(f"the runs' labels repeat ({' '.join(tags)}): their files would overwrite each other; "
                 "give --labels")
    for run in runs:
        epb_post.require_case(run)
    check_milestone(runs, a.milestone)
    # every file read before anything is written (and kept): one that cannot
    # be used stops the tool first
    read_field, read_contacts = functools.lru_cache(maxsize=None)(read_field), \
        functools.lru_cache(maxsize=None)(read_contacts)
    scenes = [epb_post.read_scene(r) for r in runs]
    histories = [epb_post.read_csv(r / "history.csv") for r in runs]
    for run in runs:
        for _, f in milestones(run):
            read_field(f)
            if contacts_of(f).exists():
                read_contacts(contacts_of(f))
    plt = epb_post.pyplot()
    a.out.mkdir(parents=True, exist_ok=True)
    fig_all, ax_all = plt.subplots(figsize=(7, 4))
    all_rows = []
    fig_v, axes_v = plt.subplots(1, 3, figsize=(13, 3.8))
    fig_h, axes_h = plt.subplots(1, 2, figsize=(9.5, 3.8))
    point_rows = []
    obs_x = []
    starts = set()
    for run, given, sc, h in zip(runs, labels, scenes, histories):
        lab, legend = label_of(run, given), legend_of(run, given)
        tag = lab.replace("=", "")
        fig, ax = plt.subplots(figsize=(7, 4))
        rows = []
        for ms, f in milestones(run):
            p = read_field(f)
            xd, s = surface_settlement(p, sc, face_of(sc, ms))
            ax.plot(xd, s, label=f"face at {ms:g} m")
            rows += [(ms, f"{x:.4f}", f"{v:.4f}") for x, v in zip(xd, s)]
            if abs(ms - a.milestone) < 1e-9:
                ax_all.plot(xd, s, label=legend)
                starts.add(round(tunnelling_from(sc, face_of(sc, ms)), 9))
                all_rows += [(lab, f"{x:.4f}", f"{v:.4f}") for x, v in zip(xd, s)]
                fields(p, sc, ms, a.out / f"field_{tag}.png", legend, plt, run)
                if contacts_of(f).exists():
                    forces(read_contacts(contacts_of(f)), sc, ms, a.out / f"forces_{tag}.png", legend, plt, run)
        settlement_axes(ax, f"Surface settlement at every milestone, {legend}", "face position (advance), prototype")
        fig.tight_layout()
        fig.savefig(a.out / f"settlement_{tag}.png", dpi=120)
        plt.close(fig)
        epb_post.write_csv(a.out / f"settlement_{tag}.csv", ["milestone_m", "x_over_d", "settlement_mm"], rows)
        face = h["face_proto"]
        conv = 1e3 / sc["lambda"]
        obs_x.append((sc["obs_x"] / sc["lambda"], float(face.max())))
        # C's circle is on the axis: once the cutterhead excavates one of its
        # discs it no longer measures the ground ("point C can no longer be
        # used"), and an emptied group's mean reads 0: its curve stops there
        # A's and B's stop where the excavation has taken all their discs
        whole = h["c_count"] == h["c_count"][0] if "c_count" in h else np.ones(len(face), bool)
        for axx, key in zip(list(axes_v) + list(axes_h), ("az", "bz", "cz", "bx", "cx")):
            kept = whole if key[0] == "c" else ~epb_post.point_emptied(h, key[0])
            axx.plot(face, np.where(kept, h[key] * conv, np.nan), label=legend)
        point_rows += [(lab, f"{f_:.5f}", *(f"{h[k][i] * conv:.5f}" for k in ("ax", "az", "bx", "bz", "cx", "cz")))
                       for i, f_ in enumerate(face)]
    shade_launch(ax_all, starts)
    settlement_axes(ax_all, f"Surface settlement with the face at {a.milestone:g} m (prototype)", "case")
    fig_all.tight_layout()
    fig_all.savefig(a.out / "settlement_all.png", dpi=120)
    epb_post.write_csv(a.out / "settlement_all.csv", ["case", "x_over_d", "settlement_mm"], all_rows)
    # the face passing the points' x, where a run got that far
    passed = sorted({x for x, f in obs_x if x <= f})
    point_axes(fig_v, axes_v, "ABC", "vertical", "u_z [mm, prototype]\n+ up", passed)
    point_axes(fig_h, axes_h, "BC", "horizontal", "u_x [mm, prototype]\n+ in the advance direction (+x)", passed)
    fig_v.savefig(a.out / "points_vertical.png", dpi=120)
    fig_h.savefig(a.out / "points_horizontal.png", dpi=120)
    epb_post.write_csv(a.out / "points.csv", ["case", "face_m", "ax_mm", "az_mm", "bx_mm", "bz_mm", "cx_mm", "cz_mm"],
                       point_rows)
    print(f"wrote plots and CSV in {a.out}")


def settlement_axes(ax, title, legend_title):
    """Labels of a settlement plot: settlement positive down, drawn downward
    (the axis is inverted), the face at x/D = 0."""
    ax.invert_yaxis()
    ax.axhline(0.0, color="0.6", lw=0.5)
    ax.axvline(0.0, color="k", lw=0.6)
    ax.annotate("face", (0.0, 1.0), xycoords=("data", "axes fraction"), xytext=(3, -12), textcoords="offset points",
                fontsize=7)
    ax.set_xlabel(XD_LABEL)
    ax.set_ylabel(SETTLEMENT_LABEL)
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, title=legend_title, title_fontsize=7)


def point_axes(fig, axes, names, direction, ylabel, passed):
    """The A, B, C histories: one panel a point, the face passing the
    points' x (passed: those x [prototype m] the face reached) marked."""
    for axx, name in zip(axes, names):
        axx.axhline(0.0, color="0.6", lw=0.5)
        for x in passed:
            axx.axvline(x, color="k", ls=":", lw=0.8)
        axx.set_title(f"point {name}: {direction} displacement"
                      + ("\n(until the cutterhead excavates one of its discs)" if name == "C" else ""), fontsize=10)
        axx.set_xlabel("face position (advance) [m, prototype]")
        axx.set_ylabel(ylabel)
        axx.legend(fontsize=7)
    where = f"; dotted: the face at the points' x ({', '.join(f'{x:g}' for x in passed)} m)" if passed else ""
    fig.suptitle(f"Observation points A, B, C: {direction} displacement against the face position{where}",
                 fontsize=10)
    fig.tight_layout()


def machine_outline(run, sc, ms):
    """{part: (n, 2, 2) segments (x, z) [prototype m]} of the machine at a
    milestone: the deck's STL strips (machine/*.stl) moved to the face, each
    strip's edge on one side of the slab."""
    out = {}
    for name, tris in epb_vtk.machine_parts(run, face_of(sc, ms) - sc["embed"]):
        # a strip's two triangles: (a, b, c), (a, c, d), a and b on y = -half
        first = tris[0::2]
        out[name] = np.stack([first[:, 0][:, [0, 2]], first[:, 1][:, [0, 2]]], axis=1) / sc["lambda"]
    return out


def draw_machine(axx, outline, x_min=0.0):
    """The machine outline on a plot: shield, cutterhead and bulkhead in
    black, the lining in grey (from x_min on: behind the launch it trails
    in the empty box)."""
    from matplotlib.collections import LineCollection
    style = {"shield": ("k", 1.6), "cutterhead": ("k", 2.2), "bulkhead": ("k", 1.2), "lining": ("0.35", 1.2)}
    for name, segs in outline.items():
        if name == "lining":
            segs = segs[np.max(segs[:, :, 0], axis=1) > x_min]
            segs[:, :, 0] = np.maximum(segs[:, :, 0], x_min)
        color, lw = style[name]
        axx.add_collection(LineCollection(segs, colors=color, linewidths=lw, zorder=5))
    axx.plot([], [], color="k", lw=1.6, label="machine: shield, cutterhead, bulkhead")
    if "lining" in outline:
        axx.plot([], [], color="0.35", lw=1.2, label="tunnel lining")


def disc_collection(axx, p, sc, values, cmap, lim):
    """The discs at their true size (prototype m), coloured by values."""
    from matplotlib.collections import EllipseCollection
    lam = sc["lambda"]
    d = 2 * p["radius"] / lam
    ec = EllipseCollection(d, d, np.zeros_like(d), units="xy", offsets=np.c_[p["x"], p["z"]] / lam,
                           offset_transform=axx.transData, cmap=cmap, linewidths=0)
    ec.set_array(values)
    ec.set_clim(-lim, lim)
    axx.add_collection(ec)
    return ec


def fields(p, sc, ms, path, legend, plt, run):
    """Vertical and horizontal displacement fields (Fig. 7, 9): the discs at
    their size, coloured by displacement [prototype mm] on a symmetric scale
    clipped at the PERCENTILE-th percentile of |u| (stated on the colour
    bar), with the machine and tunnel outline."""
    conv = 1e3 / sc["lambda"]
    lam = sc["lambda"]
    xmax = float(np.max(p["x"] + p["radius"])) / lam
    zmax = float(np.max(p["z"] + p["radius"])) / lam
    outline = machine_outline(run, sc, ms)
    fig, axes = plt.subplots(2, 1, figsize=(9, 9.2))
    for axx, key, name, sign in zip(axes, ("v_uz", "v_ux"), ("vertical u_z", "horizontal u_x"),
                                    ("+ up", "+ in the advance direction")):
        v = p[key] * conv
        lim = float(np.percentile(np.abs(v), PERCENTILE)) or 1.0
        ec = disc_collection(axx, p, sc, v, "RdBu_r", lim)
        bar = fig.colorbar(ec, ax=axx, extend="both", shrink=0.9)
        bar.set_label(f"{name} [mm, prototype], {sign}\nscale clipped at +/-{lim:.3g} mm "
                      f"({PERCENTILE}th percentile of |{name.split()[-1]}|)", fontsize=8)
        draw_machine(axx, outline)
        axx.axhline(sc["surface_z"] / lam, color="0.5", ls="--", lw=0.7, label="ground surface at the start (surface_z)")
        axx.set_xlim(0.0, xmax)
        axx.set_ylim(0.0, 1.08 * zmax)
        axx.set_aspect("equal")
        axx.set_xlabel("x [m, prototype] (advance along +x)")
        axx.set_ylabel("z [m, prototype]")
        axx.set_title(f"{name.split()[0].capitalize()} displacement, face at {ms:g} m, {legend}", fontsize=10)
        axx.legend(fontsize=7, loc="lower right", framealpha=0.9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def forces(c, sc, ms, out, legend, plt, run):
    """Contact force chains (c: epb_post.read_contacts) within 2 D of the
    cutter face, line width by force, with the machine outline; and every
    contact of the ground as VTK lines (same name, .vtp, prototype units
    like the case's vtk/ series, so ParaView overlays the two)."""
    from matplotlib.collections import LineCollection
    lam = sc["lambda"]
    x1, z1, x2, z2 = (c[k] / lam for k in ("x1", "z1", "x2", "z2"))
    if len(x1) == 0:
        return
    epb_vtk.write_force_chains(out.with_suffix(".vtp"), c, lam)
    f = np.hypot(c["fx"], c["fz"]) / lam
    face, zc, D = ms, sc["axis_z"] / lam, sc["diameter"] / lam
    sel = (np.abs(0.5 * (x1 + x2) - face) < 2 * D) & (np.abs(0.5 * (z1 + z2) - zc) < 2 * D)
    fig, axx = plt.subplots(figsize=(7, 7.2))
    fmax = f[sel].max() if sel.any() else 1.0
    segs = np.stack([np.c_[x1[sel], z1[sel]], np.c_[x2[sel], z2[sel]]], axis=1)
    axx.add_collection(LineCollection(segs, linewidths=0.2 + 3.0 * f[sel] / fmax, colors="0.15"))
    outline = machine_outline(run, sc, ms)
    for name, segs_m in outline.items():
        keep = np.any((np.abs(segs_m[:, :, 0] - face) < 2 * D) & (np.abs(segs_m[:, :, 1] - zc) < 2 * D), axis=1)
        color = "tab:red" if name != "lining" else "tab:orange"
        seg = segs_m[keep]
        if name == "lining":  # behind the launch (x < 0) it trails in the empty box
            seg = seg[np.max(seg[:, :, 0], axis=1) > 0.0]
            seg[:, :, 0] = np.maximum(seg[:, :, 0], 0.0)
        axx.add_collection(LineCollection(seg, colors=color, linewidths=2.0, zorder=5))
    axx.plot([], [], color="tab:red", lw=2, label="machine: shield, cutterhead, bulkhead")
    if "lining" in outline:
        axx.plot([], [], color="tab:orange", lw=2, label="tunnel lining")
    for share in (0.25, 1.0):
        axx.plot([], [], color="0.15", lw=0.2 + 3.0 * share, label=f"contact force {share * fmax:.3g} N/m")
    axx.set_xlim(max(face - 2 * D, 0.0), face + 2 * D)
    axx.set_ylim(zc - 2 * D, zc + 2 * D)
    axx.set_aspect("equal")
    axx.set_xlabel("x [m, prototype] (advance along +x)")
    axx.set_ylabel("z [m, prototype]")
    axx.set_title(f"Particle contact forces within 2 D of the face at {ms:g} m, {legend}\n"
                  f"line width by force; largest {fmax:.3g} N per m of slab (prototype: model N / lambda)",
                  fontsize=9)
    axx.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=2, frameon=False)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
