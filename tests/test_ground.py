#!/usr/bin/env python3
"""Ground generation on the tiny scene (also the fixture the tunnel tests
read): layers deposit, are compacted by the plate to their under-compaction
targets and settle, nothing is lost, every particle stays in the container,
and the planar void ratio is the paper's 0.196 within what 2 300 discs allow.

  test_ground.py --np 2 --out DIR [--var NAME=VALUE ...] [--e-tol T]

--var passes deck variables (local_damping=0.7: generation with local
damping, doc/ground.md); --e-tol is the accepted distance of the mean planar
void ratio from 0.196 (default 0.012).  The deck must report that the final
settle ran without local damping.
"""
import pathlib
import re
import sys

from epb_testlib import DECKS, POST, check, main_np, run, thermo_blocks

sys.path.insert(0, str(POST))
import epb_post  # noqa: E402

NP = main_np()
OUT = pathlib.Path(sys.argv[sys.argv.index("--out") + 1]).resolve()
LAYERS = 2
DECK_VARS = dict(a.split("=", 1) for i, a in enumerate(sys.argv) if i > 0 and sys.argv[i - 1] == "--var")
E_TOL = float(sys.argv[sys.argv.index("--e-tol") + 1]) if "--e-tol" in sys.argv else 0.012


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    _, text = run(DECKS / "ground/in.ground", {"scene": "tiny", "out": OUT, "layers": LAYERS,
                                               "python": sys.executable, **DECK_VARS}, np=NP, cwd=OUT,
                  timeout=1200)
    steps = sum(int(n) for n in re.findall(r"^Loop time .* for (\d+) steps", text, re.M))
    print(f"total steps of the generation: {steps}", flush=True)
    damped = [l for l in text.splitlines() if l.startswith("ground: local damping")]
    check(len(damped) == 1 and damped[0].endswith("off for the final settle"),
          "the deck's report of local damping", "one line '... off for the final settle'", damped)
    blocks = thermo_blocks(text)
    final = blocks[-1]
    n = int(final["Atoms"][-1])
    p = epb_post.read_dump(OUT / "ground.dump")
    check(len(p["x"]) == n, "particles in ground.dump against the engine's count", n, len(p["x"]))
    check(final["ke_ratio"][-1] <= 1e-6, "kinetic energy / (N m50 g d50) at the end (settled)", "<= 1e-6",
          final["ke_ratio"][-1])
    # wall overlaps of a loaded contact are a small fraction of a radius
    tol = 0.05 * p["radius"]
    inside = ((p["x"] - p["radius"] > -tol) & (p["x"] + p["radius"] < 0.48 + tol) & (p["z"] - p["radius"] > -tol)).all()
    check(bool(inside), "every particle inside the 0.48 m container (overlap < 5 % of r)", True, bool(inside))
    _, _, e, e_all = epb_post.planar_void_ratio_bands(p, 5)
    plates = [l for l in text.splitlines() if l.startswith("ground: layer") and "plate at z" in l]
    check(len(plates) == LAYERS, "layers compacted by the plate (under-compaction method)", LAYERS, len(plates))
    # The paper's target is 0.196 +/- 0.005 (met by the small scene, doc/ground.md);
    # a 2 300-disc ground of 5 bands scatters by about +/-0.01.
    check(abs(e_all - 0.196) < E_TOL, "mean planar void ratio of the tiny ground", f"0.196 +/- {E_TOL:g}",
          round(e_all, 4))
    check(float(max(abs(e - e_all))) < 0.02, "largest band deviation from the mean (5 bands)", "< 0.02",
          round(float(max(abs(e - e_all))), 4))


if __name__ == "__main__":
    main()
