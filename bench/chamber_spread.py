#!/usr/bin/env python3
"""Spread of the chamber and face pressure over realizations, on 1 and 2 ranks.

The tiny scene's chamber holds about six discs: its mean bulkhead pressure is a
chaotic statistic.  This script drives the tests' short tunnel (tiny scene,
face 0.3 -> 0.6 m, rate mode) as N realizations that differ only in the
neighbour skin (+10 % each: the skin does not enter the contact law) on 1 and
on 2 ranks, and tabulates the mean chamber pressure and face pressure over the
second half of the drive.  If 1 and 2 ranks sample the same distribution, a
difference between one 1-rank and one 2-rank run is chaos, not a fault of the
parallel code.

    bench/chamber_spread.py --exe build/liggghts-epb --ground build/test_ground \
        --seeds 7 --out runs/chamber_spread --table doc/results/bench/chamber_spread
"""
import argparse
import pathlib
import statistics
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "post"))
sys.path.insert(0, str(ROOT / "bench"))
import epb_post  # noqa: E402
import error_vs_time  # noqa: E402

# the tests' drive (tests/test_tunnel.py CASE, one milestone): short, one opening, long chamber
CASE = {"scene": "tiny", "speed": 0.4, "chamber_length": 0.25, "openings": 1, "milestones": 0.6,
        "last_milestone": 0.6, "mu_cond": 0.1, "progress": 100000}


def second_half(out, lam_from=0.45):
    h = epb_post.read_csv(out / "history.csv")
    sc = epb_post.read_scene(out)
    late = h["face_proto"] > lam_from
    return float(h["chamber_pressure"][late].mean()), float(h["face_force"][late].mean() / sc["diameter"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--exe", type=epb_post.executable, default=str(ROOT / "build/liggghts-epb"))
    ap.add_argument("--ground", type=pathlib.Path, default=ROOT / "build/test_ground")
    ap.add_argument("--seeds", type=int, default=7, help="realizations per rank count")
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "runs/chamber_spread")
    ap.add_argument("--table", type=pathlib.Path, help="write TABLE.csv and TABLE.md")
    a = ap.parse_args(argv)
    if not (a.ground / "ground.restart").is_file():
        ap.error(f"--ground {a.ground}: no ground.restart (make one: ctest -R ground_tiny)")
    rows = []
    skin1 = epb_post.deck_defaults(a.exe, ["skin"], CASE)["skin"]
    for ranks in (1, 2):
        for seed in range(1, a.seeds + 1):
            skin = error_vs_time.realization_skin(skin1, seed)
            out = (a.out / f"np{ranks}_seed{seed}").resolve()
            v = dict(CASE, ground=a.ground.resolve(), skin=skin)
            wall, failed = error_vs_time.run(a.exe, "tunnel", v, out, ranks)
            if failed:
                sys.exit(f"chamber_spread: np {ranks} seed {seed} failed: {failed}")
            p_ch, p_face = second_half(out)
            rows.append((ranks, seed, skin, p_ch, p_face, wall))
            print(f"np {ranks} seed {seed}: chamber {p_ch:.4g} Pa, face {p_face:.4g} Pa ({wall:.0f} s)", flush=True)
    lines = ["| ranks | chamber pressure [Pa]: min / median / max | face pressure [Pa]: min / median / max |",
             "|---|---|---|"]
    for ranks in (1, 2):
        ch = [r[3] for r in rows if r[0] == ranks]
        fa = [r[4] for r in rows if r[0] == ranks]
        lines.append(f"| {ranks} | {min(ch):.3g} / {statistics.median(ch):.3g} / {max(ch):.3g} "
                     f"| {min(fa):.3g} / {statistics.median(fa):.3g} / {max(fa):.3g} |")
    print("\n".join(lines))
    if a.table:
        a.table.parent.mkdir(parents=True, exist_ok=True)
        epb_post.write_csv(epb_post.out_file(a.table, ".csv"),
                          ["ranks", "seed", "skin", "chamber_pressure", "face_pressure", "wall_s"], rows)
        head = (f"# Chamber and face pressure over {a.seeds} skin realizations, 1 and 2 ranks\n\n"
                "Tiny scene, the tests' drive (face 0.3 -> 0.6 m, rate mode), means over the second half; "
                "made by `bench/chamber_spread.py`.\n\n")
        epb_post.out_file(a.table, ".md").write_text(head + "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
