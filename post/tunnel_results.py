#!/usr/bin/env python3
"""Post-processing of tunnel runs (decks/tunnel/in.tunnel): the paper's
figures as CSV + PNG, in prototype units (lengths / lambda).

  tunnel_results.py RUN_DIR [RUN_DIR ...] --out PLOTS [--milestone 1.4]

For each run directory (one conditioning case, its mu_cond read from the
folder name ...mu<value> or --labels) it writes:
  settlement_<label>.csv/.png   surface settlement against x/d at every milestone (Fig. 4b-d)
  settlement_all.csv/.png       all cases at --milestone (Fig. 4a)
  points_vertical.png, points_horizontal.png, points.csv   A, B, C against advance (Fig. 5, 6, 8)
  field_<label>.png             vertical and horizontal displacement fields at --milestone (Fig. 7, 9)
  forces_<label>.png            contact force chains around the cutterhead (Fig. 10)
  forces_<label>.vtp            every contact at --milestone as VTK lines, cell data force
                                (ParaView / pyvista; model units, as the decks' particles_*.vtk)
"""
import argparse
import pathlib
import re
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402
import epb_vtk  # noqa: E402


def milestones(run):
    """[(advance [prototype m], field dump)] of a run, by advance."""
    out = []
    for f in run.glob("field_*.dump"):
        m = re.match(r"field_(.+)\.dump", f.name)
        out.append((float(m.group(1)), f))
    return sorted(out)


def contacts_of(field_dump):
    """The contacts dump written beside a field dump (field_X.dump: contacts_X.dump)."""
    return field_dump.with_name("contacts_" + field_dump.name[len("field_"):])


def face_of(sc, milestone):
    """The face position [model m] at a milestone [prototype m of advance]."""
    return milestone * sc["lambda"]


def surface_settlement(p, sc, face, bins_per_d=4):
    """Settlement (positive down, prototype mm) of the ground surface against
    x/d, from the particles that formed the surface: in each x-bin the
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
    if given:
        return given
    mu = epb_post.friction_of(run)
    return f"mu={mu}" if mu else run.name


def main(argv=None, read_field=epb_post.read_dump, read_contacts=epb_post.read_contacts):
    """read_field, read_contacts: the dump readers (post/study_report.py
    passes the caching ones it measures with: each dump is parsed once)."""
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", type=pathlib.Path)
    ap.add_argument("--out", type=pathlib.Path, required=True)
    ap.add_argument("--milestone", type=float, default=1.4, help="prototype face position for Fig. 4a, 7, 9, 10")
    ap.add_argument("--labels", nargs="*", default=None)
    a = ap.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    a.out.mkdir(parents=True, exist_ok=True)
    labels = a.labels or [None] * len(a.runs)
    fig_all, ax_all = plt.subplots(figsize=(6, 3.5))
    all_rows = []
    fig_v, axes_v = plt.subplots(1, 3, figsize=(11, 3.2))
    fig_h, axes_h = plt.subplots(1, 2, figsize=(8, 3.2))
    point_rows = []
    for run, lab in zip(a.runs, labels):
        run = run.resolve()
        sc = epb_post.read_scene(run)
        lab = label_of(run, lab)
        fig, ax = plt.subplots(figsize=(6, 3.5))
        rows = []
        for ms, f in milestones(run):
            p = read_field(f)
            xd, s = surface_settlement(p, sc, face_of(sc, ms))
            ax.plot(xd, s, label=f"advance {ms:g} m")
            rows += [(ms, f"{x:.4f}", f"{v:.4f}") for x, v in zip(xd, s)]
            if abs(ms - a.milestone) < 1e-9:
                ax_all.plot(xd, s, label=lab)
                all_rows += [(lab, f"{x:.4f}", f"{v:.4f}") for x, v in zip(xd, s)]
                fields(p, sc, ms, a.out / f"field_{lab.replace('=', '')}.png", lab, plt)
                if contacts_of(f).exists():
                    forces(read_contacts(contacts_of(f)), sc, ms, a.out / f"forces_{lab.replace('=', '')}.png", lab, plt)
        settlement_axes(ax, "x/d (distance to the cutter face / diameter)", f"surface settlement, {lab}")
        fig.tight_layout()
        fig.savefig(a.out / f"settlement_{lab.replace('=', '')}.png", dpi=120)
        plt.close(fig)
        epb_post.write_csv(a.out / f"settlement_{lab.replace('=', '')}.csv", ["milestone_m", "x_over_d", "settlement_mm"], rows)
        h = epb_post.read_csv(run / "history.csv")
        face = h["face_proto"]
        conv = 1e3 / sc["lambda"]
        for axx, key, name in zip(axes_v, ("az", "bz", "cz"), "ABC"):
            axx.plot(face, h[key] * conv, label=lab)
            axx.set_title(f"point {name}: vertical")
        for axx, key, name in zip(axes_h, ("bx", "cx"), "BC"):
            axx.plot(face, h[key] * conv, label=lab)
            axx.set_title(f"point {name}: horizontal")
        point_rows += [(lab, f"{f_:.5f}", *(f"{h[k][i] * conv:.5f}" for k in ("ax", "az", "bx", "bz", "cx", "cz")))
                       for i, f_ in enumerate(face)]
    settlement_axes(ax_all, "x/d", f"surface settlement at advance {a.milestone:g} m")
    fig_all.tight_layout()
    fig_all.savefig(a.out / "settlement_all.png", dpi=120)
    epb_post.write_csv(a.out / "settlement_all.csv", ["case", "x_over_d", "settlement_mm"], all_rows)
    for fig, axes in ((fig_v, axes_v), (fig_h, axes_h)):
        for axx in axes:
            axx.set_xlabel("face position [m, prototype]")
            axx.set_ylabel("displacement [mm, prototype]")
            axx.legend(fontsize=7)
        fig.tight_layout()
    fig_v.savefig(a.out / "points_vertical.png", dpi=120)
    fig_h.savefig(a.out / "points_horizontal.png", dpi=120)
    epb_post.write_csv(a.out / "points.csv", ["case", "face_m", "ax_mm", "az_mm", "bx_mm", "bz_mm", "cx_mm", "cz_mm"],
                       point_rows)
    print(f"wrote plots and CSV in {a.out}")


def settlement_axes(ax, xlabel, title):
    """Labels of a settlement plot: settlement down (positive down), the face at x/d = 0."""
    ax.invert_yaxis()
    ax.axvline(0.0, color="k", lw=0.6)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("surface settlement [mm, prototype]")
    ax.set_title(title)
    ax.legend(fontsize=7)


def fields(p, sc, ms, path, lab, plt):
    """Vertical and horizontal displacement fields (Fig. 7, 9), particles
    coloured by displacement, prototype mm."""
    conv = 1e3 / sc["lambda"]
    fig, axes = plt.subplots(2, 1, figsize=(7, 6))
    for axx, key, name in zip(axes, ("v_uz", "v_ux"), ("vertical", "horizontal")):
        v = p[key] * conv
        lim = np.percentile(np.abs(v), 98) or 1.0
        sct = axx.scatter(p["x"] / sc["lambda"], p["z"] / sc["lambda"], c=v, s=2, cmap="RdBu_r", vmin=-lim, vmax=lim)
        fig.colorbar(sct, ax=axx, label=f"{name} displacement [mm]")
        axx.set_aspect("equal")
        axx.set_title(f"{name} displacement at advance {ms:g} m, {lab}")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def forces(c, sc, ms, out, lab, plt):
    """Contact force chains (c: epb_post.read_contacts) within 2 D of the
    cutter face, line width by force; and every contact of the ground as VTK
    lines (same name, .vtp, model units like the particles' VTK, so ParaView
    overlays the two)."""
    x1, z1, x2, z2, fx, fz = (c[k] for k in ("x1", "z1", "x2", "z2", "fx", "fz"))
    if len(x1) == 0:
        return
    epb_vtk.write_force_chains(out.with_suffix(".vtp"), c, sc["lambda"])
    f = np.hypot(fx, fz)
    face, zc, D = face_of(sc, ms), sc["axis_z"], sc["diameter"]
    sel = (np.abs(0.5 * (x1 + x2) - face) < 2 * D) & (np.abs(0.5 * (z1 + z2) - zc) < 2 * D)
    fig, axx = plt.subplots(figsize=(5, 5))
    fmax = f[sel].max() if sel.any() else 1.0
    from matplotlib.collections import LineCollection
    segs = np.stack([np.c_[x1[sel], z1[sel]], np.c_[x2[sel], z2[sel]]], axis=1) / sc["lambda"]
    axx.add_collection(LineCollection(segs, linewidths=0.2 + 3.0 * f[sel] / fmax, colors="k"))
    axx.autoscale()
    axx.set_aspect("equal")
    axx.set_title(f"contact forces at advance {ms:g} m, {lab}\n(max {fmax:.3g} N per m thickness)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
