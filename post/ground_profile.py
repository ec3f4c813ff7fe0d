#!/usr/bin/env python3
"""Planar void ratio profile of a generated ground (10 horizontal bands),
with its grading: CSV + PNG.

  ground_profile.py runs/ground/ground.dump --out runs/ground/profile
"""
import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dump", type=pathlib.Path, help="ground.dump written by decks/ground/in.ground")
    ap.add_argument("--bands", type=int, default=10)
    ap.add_argument("--out", type=pathlib.Path, required=True, help="output prefix")
    ap.add_argument("--label", default="", help="legend label")
    a = ap.parse_args(argv)
    p = epb_post.read_dump(a.dump)
    lo, hi, e, e_all = epb_post.planar_void_ratio_bands(p, a.bands)
    g = epb_post.grading(p["radius"])
    a.out.parent.mkdir(parents=True, exist_ok=True)
    epb_post.write_csv(a.out.with_suffix(".csv"), ["z_bottom", "z_top", "planar_void_ratio"],
                       [(f"{x:.6g}", f"{y:.6g}", f"{v:.6g}") for x, y, v in zip(lo, hi, e)])
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(4, 5))
    ax.step(list(e) + [e[-1]], list(lo) + [hi[-1]], where="post", label=a.label or a.dump.parent.name)
    ax.axvline(0.196, color="k", ls="--", lw=0.8, label="target 0.196")
    ax.set_xlabel("planar void ratio")
    ax.set_ylabel("height z [m]")
    ax.legend()
    fig.tight_layout()
    fig.savefig(a.out.with_suffix(".png"), dpi=120)
    spread = float(max(abs(e - e_all)))
    print(f"particles {len(p['x'])}  mean planar void ratio {e_all:.4f}  band spread +/-{spread:.4f}  "
          f"d50 {g['d50'] * 1e3:.2f} mm  Cu {g['Cu']:.3f}")
    print(f"wrote {a.out.with_suffix('.csv')} {a.out.with_suffix('.png')}")


if __name__ == "__main__":
    main()
