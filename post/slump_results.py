#!/usr/bin/env python3
"""Slump test results (decks/slump/in.slump), in the form of the paper's Fig. 2:
final surface profile per particle friction, slumped height and run-out.
The test has no scene scaling: lengths are the column's own metres, x from
the column's centre line, z up from the floor.

  slump_results.py runs/slump_mu0.5 runs/slump_mu0.3 ... --out PLOTS
"""
import argparse
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402


def profile(p, bin_width):
    """Surface height (top of the highest particle) per x-bin."""
    x, top = p["x"], p["z"] + p["radius"]
    edges = np.arange(x.min() - bin_width, x.max() + 2 * bin_width, bin_width)
    idx = np.digitize(x, edges)
    xs, hs = [], []
    for k in np.unique(idx):
        xs.append(0.5 * (edges[k - 1] + edges[k]))
        hs.append(top[idx == k].max())
    return np.array(xs), np.array(hs)


def summarize(run):
    p = epb_post.read_dump(run / "slump.dump")
    d50 = epb_post.grading(p["radius"])["d50"]
    xs, hs = profile(p, 2 * d50)
    height = float(hs.max())
    runout = float((p["x"] + p["radius"]).max() - (p["x"] - p["radius"]).min())
    return {"height": height, "height_d50": height / d50, "runout": runout, "n": len(p["x"])}, xs, hs, p


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", type=pathlib.Path)
    ap.add_argument("--out", type=pathlib.Path, required=True)
    a = ap.parse_args(argv)
    plt = epb_post.pyplot()
    a.out.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(len(a.runs) + 1, 1, figsize=(8, 1.8 * (len(a.runs) + 1)))
    rows = []
    results = [summarize(run) for run in a.runs]
    # the heaps at true aspect, over a window of 5 of the highest heap's
    # heights either side of the centre: the whole floor (the paper-like
    # column's is 6 m) would draw them as a line
    top = max(s["height"] for s, *_ in results)
    half = 5 * top
    for k, (run, (s, xs, hs, p)) in enumerate(zip(a.runs, results)):
        mu = epb_post.friction_of(run) or run.name
        rows.append((mu, f"{s['height']:.5f}", f"{s['height_d50']:.2f}", f"{s['runout']:.4f}", s["n"]))
        axes[0].plot(xs, hs, label=f"particle friction {mu}")
        ax = axes[k + 1]
        # the discs at their size
        from matplotlib.collections import EllipseCollection
        d = 2 * p["radius"]
        ax.add_collection(EllipseCollection(d, d, np.zeros_like(d), units="xy", offsets=np.c_[p["x"], p["z"]],
                                            offset_transform=ax.transData, facecolors="tab:brown", linewidths=0))
        ax.set_xlim(-half, half)
        ax.set_ylim(0, 1.1 * top)
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]", fontsize=8)
        ax.set_ylabel("z [m]", fontsize=8)
        ax.set_title(f"particle friction {mu}: slumped height {s['height'] * 1e3:.0f} mm ({s['height_d50']:.1f} d50), "
                     f"|x| < {half:.2g} m shown", fontsize=8)
        print(f"mu {mu}: height {s['height']:.4f} m = {s['height_d50']:.2f} d50, run-out {s['runout']:.3f} m, "
              f"{s['n']} particles")
    axes[0].set_ylabel("surface height z [m]")
    axes[0].set_xlabel("x from the column's centre line [m] (whole floor)")
    axes[0].set_title("Slump test: final surface (highest disc top per 2 d50 bin), one curve per particle friction",
                      fontsize=9)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.out / "slump.png", dpi=120)
    epb_post.write_csv(a.out / "slump.csv", ["mu", "height_m", "height_over_d50", "runout_m", "particles"], rows)
    print(f"wrote {a.out / 'slump.png'} {a.out / 'slump.csv'}")


if __name__ == "__main__":
    main()
