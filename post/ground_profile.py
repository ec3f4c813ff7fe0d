#!/usr/bin/env python3
"""Planar void ratio profile of generated grounds (10 horizontal bands), with
the grading: CSV + PNG.  Several dumps (for example with and without
under-compaction) are drawn on one plot.  Heights are prototype metres
(model metres / lambda, the scene's lambda read from ground_info.csv beside
each dump, decks/ground/in.ground; --lambda for a dump without one).

  ground_profile.py runs/ground/ground.dump --out runs/ground/profile
  ground_profile.py ucm/ground.dump plain/ground.dump --labels UCM,deposition --out cmp
"""
import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402


def scene_lambda(dump, given):
    """The lambda of a ground dump's scene: given, or ground_info.csv's."""
    if given is not None:
        return given
    info = pathlib.Path(dump).parent / "ground_info.csv"
    if not info.is_file():
        sys.exit(f"ground_profile.py: no {info} to read the scene's lambda from: give --lambda")
    return float(epb_post.read_csv(info)["lambda"][0])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dumps", type=pathlib.Path, nargs="+", help="ground.dump files written by decks/ground/in.ground")
    ap.add_argument("--bands", type=int, default=10)
    ap.add_argument("--out", type=pathlib.Path, required=True, help="output prefix")
    ap.add_argument("--labels", default="", help="comma-separated legend labels, one per dump")
    ap.add_argument("--target", type=float, default=0.196, help="target planar void ratio drawn as a line")
    ap.add_argument("--lambda", dest="lam", type=float, default=None,
                    help="the scene's length scale (model m / prototype m; default: ground_info.csv beside the dump)")
    a = ap.parse_args(argv)
    labels = a.labels.split(",") if a.labels else [d.parent.name for d in a.dumps]
    if len(labels) != len(a.dumps):
        sys.exit(f"ground_profile.py: --labels gives {len(labels)} labels for {len(a.dumps)} dumps")
    plt = epb_post.pyplot()
    fig, ax = plt.subplots(figsize=(5, 5.5))
    rows = []
    for dump, label in zip(a.dumps, labels):
        p = epb_post.read_dump(dump)
        lam = scene_lambda(dump, a.lam)
        lo, hi, e, e_all = epb_post.planar_void_ratio_bands(p, a.bands)
        lo, hi = lo / lam, hi / lam
        g = epb_post.grading(p["radius"])
        rows += [(label, f"{x:.6g}", f"{y:.6g}", f"{v:.6g}") for x, y, v in zip(lo, hi, e)]
        # each band's value over its height (a step against z)
        ax.step(list(e) + [e[-1]], list(lo) + [hi[-1]], where="post", label=f"{label} (mean {e_all:.3f})")
        spread = float(max(abs(e - e_all)))
        print(f"{label}: particles {len(p['x'])}  mean planar void ratio {e_all:.4f}  band spread +/-{spread:.4f}  "
              f"d50 {g['d50'] * 1e3:.2f} mm  Cu {g['Cu']:.3f}")
    a.out.parent.mkdir(parents=True, exist_ok=True)
    epb_post.write_csv(epb_post.out_file(a.out, ".csv"), ["ground", "z_bottom_proto_m", "z_top_proto_m", "planar_void_ratio"],
                       rows)
    ax.axvline(a.target, color="k", ls="--", lw=0.8, label=f"target {a.target:g}")
    ax.set_xlabel("planar void ratio e = (A - A_solid) / A_solid [-]")
    ax.set_ylabel("height above the base z [m, prototype]")
    ax.set_title(f"Planar void ratio in {a.bands} horizontal bands\n(side-wall and surface layers left out)",
                 fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(epb_post.out_file(a.out, ".png"), dpi=120)
    print(f"wrote {epb_post.out_file(a.out, '.csv')} {epb_post.out_file(a.out, '.png')}")


if __name__ == "__main__":
    main()
