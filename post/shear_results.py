#!/usr/bin/env python3
"""Simple shear results (decks/shear/in.shear), in the form of the paper's
Fig. 1: (a) grading, (b) stress ratio and (c) vertical displacement against
shear displacement, one curve per particle friction (the frictions the
tunnel cases give the conditioned soil).  The element test has no scene
scaling: its lengths are the specimen's own (mm); vertical displacement is
positive for dilation (the top platen rising).

  shear_results.py runs/shear_mu0.5 runs/shear_mu0.3 ... --out PLOTS
"""
import argparse
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402


def specimen_void_ratio(run):
    """Planar void ratio between the platen centre lines before shearing: the
    platens are straight rows (equal z), half of each platen disc lies inside."""
    p = epb_post.read_dump(run / "specimen.dump")
    z, r, x = p["z"], p["radius"], p["x"]
    bottom = np.abs(z - z.min()) < 1e-9
    top = np.abs(z - z.max()) < 1e-9
    width = float(np.max(x) - np.min(x)) * len(x[bottom]) / max(len(x[bottom]) - 1, 1)
    area = width * (z.max() - z.min())
    solid = np.sum(np.pi * r[~bottom & ~top] ** 2) + 0.5 * np.sum(np.pi * r[bottom | top] ** 2)
    return float((area - solid) / solid)


def summarize(run, tail=0.3):
    """Peak and critical-state stress ratio (mean over the last `tail` of the
    shear), and the final vertical displacement (positive: dilation)."""
    h = epb_post.read_csv(run / "shear.csv")
    n = len(h["stress_ratio"])
    last = h["stress_ratio"][int((1 - tail) * n):]
    return {"peak": float(h["stress_ratio"].max()), "critical": float(last.mean()),
            "critical_sd": float(last.std()), "dz_final": float(h["vertical_displacement"][-1]),
            "dz_min": float(h["vertical_displacement"].min()), "e0": specimen_void_ratio(run)}, h


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", type=pathlib.Path)
    ap.add_argument("--out", type=pathlib.Path, required=True)
    a = ap.parse_args(argv)
    plt = epb_post.pyplot()
    a.out.mkdir(parents=True, exist_ok=True)
    fig, (ga, sa, va) = plt.subplots(1, 3, figsize=(12, 3.5))
    rows = []
    for run in a.runs:
        mu = epb_post.friction_of(run) or run.name
        s, h = summarize(run)
        sa.plot(h["shear_displacement"] * 1e3, h["stress_ratio"], label=f"particle friction {mu}")
        va.plot(h["shear_displacement"] * 1e3, h["vertical_displacement"] * 1e3, label=f"particle friction {mu}")
        rows.append((mu, f"{s['e0']:.4f}", f"{s['peak']:.4f}", f"{s['critical']:.4f}", f"{s['critical_sd']:.4f}",
                     f"{s['dz_final'] * 1e3:.4f}"))
        print(f"mu {mu}: initial planar void ratio {s['e0']:.3f}, peak {s['peak']:.3f}, critical state {s['critical']:.3f} +/- {s['critical_sd']:.3f}, "
              f"final vertical displacement {s['dz_final'] * 1e3:+.3f} mm")
    p = epb_post.read_dump(a.runs[0] / "specimen.dump")
    d = np.sort(2 * p["radius"])
    passing = np.cumsum(d * d) / np.sum(d * d)
    g = epb_post.grading(p["radius"])
    ga.plot(d * 1e3, passing * 100)
    ga.set_xlabel("particle size [mm]")
    ga.set_ylabel("percent passing (by mass)")
    ga.set_title(f"(a) grading: d50 {g['d50'] * 1e3:.2f} mm, Cu {g['Cu']:.2f}")
    sa.axhline(0.31, color="k", ls="--", lw=0.7, label="paper, friction 0.5: 0.31")
    sa.set_xlabel("shear displacement of the top platen [mm]")
    sa.set_ylabel("stress ratio tau / sigma [-]")
    sa.set_title("(b) stress ratio")
    va.set_xlabel("shear displacement of the top platen [mm]")
    va.set_ylabel("vertical displacement [mm]\n(+ dilation: the top platen rises)")
    va.set_title("(c) vertical displacement")
    fig.suptitle("Simple shear at constant normal stress, one curve per particle friction", fontsize=10)
    for axx in (sa, va):
        axx.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.out / "shear.png", dpi=120)
    epb_post.write_csv(a.out / "shear.csv", ["mu", "initial_planar_void_ratio", "peak_ratio", "critical_ratio", "critical_sd", "final_dz_mm"], rows)
    print(f"wrote {a.out / 'shear.png'} {a.out / 'shear.csv'}")


if __name__ == "__main__":
    main()
