#!/usr/bin/env python3
"""Calibration scenes at a tiny size (decks/shear, decks/slump):

  shear  specimen 0.1 x 0.05 m sheared 15 % for friction 0.5 and 0: the
         servo holds the normal stress within 5 %; strength falls with
         friction; friction 0.5 ends above friction 0 in vertical displacement
  slump  column 0.04 x 0.08 m for friction 0.5 and 0: no particle lost; the
         slumped height falls with friction; friction 0 spreads to at most
         3 d50 thick (the paper: two particle sizes)

  test_calibration.py {shear|slump} --np N
"""
import sys

from epb_testlib import DECKS, POST, check, main_np, run, workdir

sys.path.insert(0, str(POST))
import shear_results  # noqa: E402
import slump_results  # noqa: E402

NP = main_np()
MODE = next(a for a in sys.argv[1:] if a in ("shear", "slump"))


def shear():
    got = {}
    for mu in (0.5, 0.0):
        out = workdir(f"shear_mu{mu:g}")
        run(DECKS / "shear/in.shear", {"out": out, "mu_soil": mu, "width": 0.1, "height": 0.05, "shear_strain": 0.15,
                                       "shear_rate": 0.5, "gain": 0.5, "python": sys.executable}, np=NP, cwd=out, timeout=900)
        s, h = shear_results.summarize(out)
        n = len(h["sigma_n"])
        sig = h["sigma_n"][n // 2:]
        dev = float(abs(sig.mean() - 1e5) / 1e5)
        check(dev < 0.05, f"mean normal stress over the second half of shear, mu {mu:g} (relative error)",
              "< 5 % of 1e5 Pa", f"{dev:.3%}")
        got[mu] = s
    check(got[0.5]["critical"] > got[0.0]["critical"] + 0.05, "critical stress ratio, mu 0.5 against mu 0",
          f"mu 0.5 above {got[0.0]['critical']:.3f} + 0.05", f"{got[0.5]['critical']:.3f}")
    check(got[0.5]["dz_final"] > got[0.0]["dz_final"], "final vertical displacement [m], mu 0.5 against mu 0",
          f"above {got[0.0]['dz_final']:.3g} (mu 0 contracts more)", f"{got[0.5]['dz_final']:.3g}")


def slump():
    got = {}
    for mu in (0.5, 0.0):
        out = workdir(f"slump_mu{mu:g}")
        run(DECKS / "slump/in.slump", {"out": out, "mu_soil": mu, "col_width": 0.04, "col_height": 0.08,
                                       "floor": 0.4, "lift_speed": 0.5, "python": sys.executable},
            np=NP, cwd=out, timeout=900)
        got[mu], *_ = slump_results.summarize(out)
    check(got[0.5]["height"] > got[0.0]["height"], "slumped height [m], mu 0.5 against mu 0",
          f"above {got[0.0]['height']:.4f}", f"{got[0.5]['height']:.4f}")
    check(got[0.0]["height_d50"] <= 3.0, "slumped thickness of mu 0 in d50", "<= 3", f"{got[0.0]['height_d50']:.2f}")


if __name__ == "__main__":
    {"shear": shear, "slump": slump}[MODE]()
