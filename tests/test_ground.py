#!/usr/bin/env python3
"""Ground generation on the tiny scene (also the fixture the tunnel tests
read): layers deposit, are compacted by the plate to their under-compaction
targets and settle, nothing is lost, every particle stays in the container,
and the planar void ratio is the paper's 0.196 within what 2 300 discs allow.

  test_ground.py --np 2 --out DIR [--var NAME=VALUE ...] [--e-tol T]
  test_ground.py legs --np N
  test_ground.py plate_stress --np 1
  test_ground.py scenes --np 1

--var passes deck variables (local_damping=0.7: generation with local
damping, doc/ground.md); --e-tol is the accepted distance of the mean planar
void ratio from 0.196 (default 0.012).  The deck must report that the final
settle ran without local damping.

legs: the same tiny ground made straight and in two legs (stop after layer
1, resume from its restart; then resumed after the last layer, which runs
the final settle alone, and once more with local damping in that settle,
-var final_damping 0.7, which must give the same ground within 0.0005 in
void ratio): on 1 rank ground.dump and ground.data are
identical byte for byte, and post/ground_log.py reads the same layer table
(discs, steps, plate stress, void ratio) from the legs' logs as from the
straight run's, also when a leg stopped inside a layer; on several ranks (the restart deals particles out
in another order, and round-off grows) the same disc count and mean planar
void ratio within 0.005.
plate_stress: a plate that needs more than plate_stress_max x the base's
stress stops the deck with one line naming the plate stress and the remedy,
before the plate lifts and before any ground is written.
scenes: every named scene reads its first layer.
"""
import filecmp
import shutil
import pathlib
import re
import subprocess
import sys

from epb_testlib import DECKS, POST, check, main_np, run, thermo_blocks, workdir

sys.path.insert(0, str(POST))
import epb_post  # noqa: E402

NP = main_np()
MODE = next((a for a in sys.argv[1:] if a in ("legs", "plate_stress", "scenes")), "ground")
OUT = pathlib.Path(sys.argv[sys.argv.index("--out") + 1]).resolve() if "--out" in sys.argv else None
LAYERS = 2
DECK_VARS = dict(a.split("=", 1) for i, a in enumerate(sys.argv) if i > 0 and sys.argv[i - 1] == "--var")
E_TOL = float(sys.argv[sys.argv.index("--e-tol") + 1]) if "--e-tol" in sys.argv else 0.012


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    _, text = run(DECKS / "ground/in.ground", {"scene": "tiny", "out": OUT, "layers": LAYERS,
                                               "python": sys.executable, **DECK_VARS}, np=NP, cwd=OUT,
                  timeout=1200)
    steps = sum(k for _, _, k, _ in epb_post.loop_times(text))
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


def legs():
    base = {"scene": "tiny", "layers": LAYERS, "python": sys.executable}
    straight = workdir("ground_straight")
    _, straight_text = run(DECKS / "ground/in.ground", dict(base, out=straight), np=NP, cwd=straight, timeout=1200)
    out = workdir("ground_legs")
    _, text = run(DECKS / "ground/in.ground", dict(base, out=out, stop_layer=1), np=NP, cwd=out, timeout=1200)
    leg_texts = [text]
    stopped = [l for l in text.splitlines() if l.startswith("ground: leg stopped after layer 1/2")]
    check(len(stopped) == 1 and not (out / "ground.dump").exists(), "the first leg: stopped after layer 1, no ground",
          "one 'leg stopped' line, no ground.dump", f"{len(stopped)} line(s), ground.dump "
          f"{'written' if (out / 'ground.dump').exists() else 'absent'}")
    check((out / "layer_1.restart").is_file(), "the first leg's restart", "layer_1.restart", sorted(
        p.name for p in out.iterdir()))
    _, text = run(DECKS / "ground/in.ground", dict(base, out=out, resume_layer=1), np=NP, cwd=out, timeout=1200)
    leg_texts.append(text)
    layer_tables(straight_text, leg_texts, out)
    left = sorted(p.name for p in out.iterdir() if "restart" in p.name and p.name != "ground.restart")
    check(left == [f"layer_{LAYERS}.restart"], "layer restarts left (each written whole, then renamed)",
          f"layer_{LAYERS}.restart", left)
    # a job cut short during the final settle resumes after the last layer:
    # only that settle runs, to the same particles
    last = workdir("ground_last")
    shutil.copy(out / f"layer_{LAYERS}.restart", last / f"layer_{LAYERS}.restart")
    _, text = run(DECKS / "ground/in.ground", dict(base, out=last, resume_layer=LAYERS), np=NP, cwd=last,
                  timeout=1200)
    made = [l for l in text.splitlines() if l.startswith("ground: layer ")]
    n_last, n_legs = (len(epb_post.read_dump(d / "ground.dump")["x"]) for d in (last, out))
    check(not made and n_last == n_legs, "resumed after the last layer: no layer made, the same discs",
          f"no 'ground: layer' line, {n_legs} discs", f"{len(made)} line(s), {n_last} discs")
    final_damping(last, base)
    if NP == 1:
        for name in ("ground.dump", "ground.data"):
            same = filecmp.cmp(out / name, straight / name, shallow=False)
            check(same, f"{name} of the ground made in two legs against the straight run", "identical",
                  "identical" if same else "different")
        return
    # on several ranks the restart deals the particles out in another order,
    # so the force sums round differently and the packing's chaos grows that
    # into another realization: the same ground statistically
    grounds = [epb_post.read_dump(d / "ground.dump") for d in (straight, out)]
    check(len(grounds[0]["x"]) == len(grounds[1]["x"]), "discs, two legs against straight", len(grounds[0]["x"]),
          len(grounds[1]["x"]))
    (_, _, _, e_straight), (_, _, _, e_legs) = (epb_post.planar_void_ratio_bands(p, 5) for p in grounds)
    check(abs(e_legs - e_straight) <= 0.005, "mean planar void ratio, two legs against straight",
          f"{e_straight:.4f} +/- 0.005 (the seeds' scatter of a tiny ground)", f"{e_legs:.4f}")


def final_damping(reference, base):
    """The final settle with local damping 0.7 first (-var final_damping),
    from the same state after the last layer as reference's (undamped):
    settled, the same discs, and the same ground within a tenth of the
    seeds' scatter of the mean planar void ratio (0.005, the legs' tolerance
    below; measured on the small scene, 3 seeds: 1.6e-4, bench/README.md)."""
    out = workdir("ground_final_damped")
    shutil.copy(reference / f"layer_{LAYERS}.restart", out / f"layer_{LAYERS}.restart")
    _, text = run(DECKS / "ground/in.ground", dict(base, out=out, resume_layer=LAYERS, final_damping=0.7), np=NP,
                  cwd=out, timeout=1200)
    said = [l for l in text.splitlines() if l.startswith("ground: final settle with local damping 0.7")]
    info = epb_post.read_csv(out / "ground_info.csv")
    ke_tol = 1e-6  # the deck's default, as main() checks
    check(len(said) == 1 and info["ke_ratio"][0] <= ke_tol and info["final_damping"][0] == 0.7,
          "final settle with local damping 0.7: said, settled, recorded",
          f"one line, ke ratio <= {ke_tol:g}, final_damping 0.7 in ground_info.csv",
          f"{len(said)} line(s), ke ratio {info['ke_ratio'][0]:.3g}, final_damping {info['final_damping'][0]:g}")
    grounds = [epb_post.read_dump(d / "ground.dump") for d in (reference, out)]
    (_, _, _, e_ref), (_, _, _, e_damped) = (epb_post.planar_void_ratio_bands(p, 5) for p in grounds)
    check(len(grounds[0]["x"]) == len(grounds[1]["x"]) and abs(e_damped - e_ref) <= 0.0005,
          "final settle damped against undamped, from the same state: discs, mean planar void ratio",
          f"{len(grounds[0]['x'])}, {e_ref:.5f} +/- 0.0005", f"{len(grounds[1]['x'])}, {e_damped:.5f}")


def ground_log(logs, out_prefix, expect_ok=True):
    """post/ground_log.py on logs; returns (rc, output, table rows)."""
    p = subprocess.run([sys.executable, str(POST / "ground_log.py"), *map(str, logs), "--out", str(out_prefix)],
                       capture_output=True, text=True)
    if expect_ok:
        check(p.returncode == 0, f"ground_log.py on {len(logs)} log(s): exit status", 0,
              p.returncode if p.returncode == 0 else f"{p.returncode}: {p.stderr.strip()[-300:]}")
    rows = epb_post.read_rows(epb_post.out_file(out_prefix, ".csv")) if p.returncode == 0 else []
    return p.returncode, p.stdout + p.stderr, rows


def layer_tables(straight_text, leg_texts, out):
    """post/ground_log.py reads the same layers from the straight run's log
    as from the two legs' logs; a leg stopped inside a layer is passed over
    for the next leg's; a layer finished in two logs is refused."""
    logs = out / "logs"
    logs.mkdir()
    straight, leg1, leg2, cut = (logs / n for n in ("straight.log", "leg1.log", "leg2.log", "cut.log"))
    straight.write_text(straight_text)
    leg1.write_text(leg_texts[0])
    leg2.write_text(leg_texts[1])
    # the straight run as if stopped inside layer 2: the resumed leg makes it
    cut.write_text(straight_text[: straight_text.index(f"ground: layer 2/{LAYERS} written")])
    keys = ("layer", "discs") if NP > 1 else ("layer", "discs", "steps", "plate_stress_Pa", "void_ratio_under_plate")
    _, _, want = ground_log([straight], logs / "straight")
    check([r["layer"] for r in want] == [*map(str, range(1, LAYERS + 1)), "final"],
          "layers in the straight run's table", f"1..{LAYERS} and final", [r["layer"] for r in want])
    for name, pair in (("two legs", [leg1, leg2]), ("a leg stopped inside layer 2, then resumed", [cut, leg2])):
        _, _, got = ground_log(pair, logs / pair[0].stem)
        differ = [(w["layer"], k, w[k], g[k]) for w, g in zip(want, got) for k in keys if w[k] != g[k]]
        check(len(got) == len(want) and not differ, f"ground_log.py rows, {name} against straight ({', '.join(keys)})",
              "the same", differ[:3] or f"{len(got)} rows against {len(want)}")
    rc, text, _ = ground_log([straight, leg2], logs / "twice", expect_ok=False)
    check(rc != 0 and "layer 2 was finished in two logs" in text, "ground_log.py given layer 2 finished twice",
          "exit != 0, one line naming the layer and both logs", f"exit {rc}: {text.strip()[-200:]}")


def plate_stress():
    out = workdir("ground_plate_stress")
    rc, text = run(DECKS / "ground/in.ground", {"scene": "tiny", "out": out, "layers": 1, "settle_max": 1,
                                                "plate_stress_max": 0.01, "python": sys.executable},
                   np=NP, cwd=out, expect_ok=False)
    errors = [l for l in text.splitlines() if l.startswith("ERROR")]
    want = "ERROR: deck ground: 'plate_stress' must be <= "
    check(rc != 0 and len(errors) >= 1 and errors[0].startswith(want) and "use fewer layers" in errors[0],
          "a plate stress above plate_stress_max", f"rc != 0 and '{want}... use fewer layers ...'",
          f"rc {rc}: {errors[0] if errors else '(no ERROR line)'}")
    check(not (out / "ground.restart").exists(), "no ground written after the refusal", "no ground.restart",
          "ground.restart written" if (out / "ground.restart").exists() else "none")


def scenes():
    """Every named scene (decks/common/scene_*.in) reads its first layer: the
    deck makes the box, make_packing.py fills the layer and read_data takes
    it.  The medium scene's box (1.31666... m) once came back from the
    packing rounded up past the deck's own box, and read_data refused it."""
    for scene in sorted(f.stem.removeprefix("scene_") for f in (DECKS / "common").glob("scene_*.in")):
        out = workdir(f"scene_{scene}")
        _, text = run(DECKS / "ground/in.ground", {"scene": scene, "out": out, "compact": 0, "settle_max": 1,
                                                   "stop_layer": 1, "python": sys.executable}, np=NP, cwd=out)
        made = re.search(r"^(\d+) particles, ids", text, re.M)
        read = re.search(r"^ground: layer 1/\d+: (\d+) particles", text, re.M)
        check(made and read and made.group(1) == read.group(1), f"scene {scene}: first layer read",
              f"the {made.group(1) if made else '?'} discs the packing made", read.group(1) if read else "none")


if __name__ == "__main__":
    {"ground": main, "legs": legs, "plate_stress": plate_stress, "scenes": scenes}[MODE]()
