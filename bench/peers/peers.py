#!/usr/bin/env python3
"""Side-by-side throughput: the identical quasi-2D scene
in liggghts-epb, stock liggghts, LAMMPS (GRANULAR) and Yade: the same discs,
the same linear spring-dashpot contact with friction 0.5, the same time step
and skin, one rank/thread each; and liggghts-epb and LAMMPS on 1 and 2
ranks.  Reports particle-steps per second (from each code's own loop time,
start-up excluded) and the ratio to liggghts-epb on 1 rank, each code run in
turn, --rounds times, in one invocation (the median is reported).

  peers.py [--particles 20000] [--steps 5000] [--rounds 3] [--out runs/bench/peers]
  peers.py --scenes ground --ground-dump data/medium_ground/ground.dump --steps 2000 --rounds 2

Scenes (bench/peers/make_scene.py):
  settle  a lattice block of discs settling in its container
  slump   the block settled by liggghts-epb (--prep-steps), released on a
          floor four times wider: a slump whose walls vanish at once
  ground  a ground of the ground deck at rest (--ground-dump, --ground-g):
          the dense packing the tunnel runs on
Codes: liggghts-epb (LIGGGHTS's pair gran with the project's fix slab2d),
liggghts-epb fast (the project's fast path: pair gran/disc2d, fix
nve/disc2d, fix slab2d), stock liggghts, LAMMPS, Yade; --codes picks some
(e.g. "liggghts-epb:1,liggghts-epb fast:1,lammps:1").
Differences that remain between the codes, stated in the report: LAMMPS
damps with meff x gamma (gamma set equal for a pair of d50 discs); stock
liggghts integrates the sphere's rotational inertia (no fix slab2d).
A benchmark, not a test.  Codes that are not installed are reported as such.
"""
import argparse
import math
import os
import pathlib
import re
import shutil
import statistics
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(ROOT / "post"))
import epb_post  # noqa: E402
import make_scene  # noqa: E402

LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def scene_vars(run_dir):
    return {k: float(v) for k, v in (line.split() for line in (run_dir / "scene.txt").read_text().splitlines())}


def write_inputs(run_dir):
    """data.liggghts, data.lammps and scene.in from particles.txt and scene.txt."""
    sc = scene_vars(run_dir)
    parts = [tuple(map(float, line.split())) for line in (run_dir / "particles.txt").read_text().splitlines()]
    sc["gamma_n_rel"] = sc["gamma_n"] / (sc["m50"] / 2)
    sc["gamma_t_rel"] = sc["gamma_t"] / (sc["m50"] / 2)
    (run_dir / "scene.in").write_text("".join(f"variable {k} equal {v:.9g}\n" for k, v in sc.items()))
    n = len(parts)
    lig = [f"epb-dem bench/peers\n\n{n} atoms\n1 atom types\n\n0 {sc['width']:.9g} xlo xhi\n"
           f"{-sc['dmax']:.9g} {sc['dmax']:.9g} ylo yhi\n0 {sc['height']:.9g} zlo zhi\n\nAtoms\n"]
    lmp = [f"epb-dem bench/peers\n\n{n} atoms\n1 atom types\n\n0 {sc['width']:.9g} xlo xhi\n"
           f"0 {sc['height']:.9g} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms\n"]
    for i, (x, z, r, m) in enumerate(parts, 1):
        # the sphere whose density gives the disc's mass: both codes take
        # mass = 4/3 pi r^3 density, LAMMPS (2022) also in 2D (the total mass
        # in its thermo output, column total_mass_kg of the report, checks it)
        rho = m / (4.0 / 3.0 * math.pi * r ** 3)
        lig.append(f"{i} 1 {2 * r:.9g} {rho:.9g} {x:.9g} 0 {z:.9g}")
        lmp.append(f"{i} 1 {2 * r:.9g} {rho:.9g} {x:.9g} {z:.9g} 0")
    (run_dir / "data.liggghts").write_text("\n".join(lig) + "\n")
    (run_dir / "data.lammps").write_text("\n".join(lmp) + "\n")


def command(code, run_dir, steps, ranks, exes):
    d = str(run_dir)
    if code in ("liggghts-epb", "liggghts-epb fast", "liggghts"):
        constrain = "constrain_setforce.in" if code == "liggghts" else "constrain_slab2d.in"
        fast = code == "liggghts-epb fast"
        contact, integrator = ("contact_fast.in", "nve/disc2d") if fast else ("contact_stock.in", "nve/sphere")
        return epb_post.mpi_prefix(ranks) + [exes[code], "-echo", "none", "-in", str(HERE / "in.peer.liggghts"),
                                             "-log", f"{d}/log.{code.replace(' ', '_')}", "-var", "dir", d,
                                             "-var", "steps", str(steps), "-var", "constrain", str(HERE / constrain),
                                             "-var", "contact", str(HERE / contact), "-var", "integrator", integrator]
    if code == "lammps":
        return epb_post.mpi_prefix(ranks) + [exes[code], "-echo", "none", "-in", str(HERE / "in.peer.lammps"),
                                             "-log", f"{d}/log.lammps", "-var", "dir", d, "-var", "steps", str(steps)]
    return [exes[code], "-j1", "-n", "-x", str(HERE / "peer_yade.py"), d, str(steps)]


def run_code(code, run_dir, steps, ranks, exes):
    """(particle-steps per second from the code's loop time, final kinetic energy, total mass)."""
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run(command(code, run_dir, steps, ranks, exes), cwd=run_dir, capture_output=True, text=True,
                       env=env, timeout=3600)
    text = p.stdout + p.stderr
    if p.returncode != 0:
        sys.exit(f"peers.py: {code} on {ranks} rank(s) failed in {run_dir}:\n{text[-800:]}")
    if code == "yade":
        m = re.search(r"yade loop time ([0-9.eE+-]+) s for (\d+) steps with (\d+) particles; "
                      r"contact kn (\S+).*ke ([0-9.eE+-]+)", text)
        loop, nsteps, n, ke = float(m.group(1)), int(m.group(2)), int(m.group(3)), float(m.group(5))
        return n * nsteps / loop, ke, float("nan"), float(m.group(4))
    m = LOOP.findall(text)
    if not m:
        sys.exit(f"peers.py: no loop time in the {code} output:\n{text[-800:]}")
    loop, _, nsteps, n = m[0]
    # the last thermo line of the timed run: step atoms ke [mass]
    rows = re.findall(rf"^\s*{nsteps}\s+{n}\s+([0-9.eE+-]+)\s*([0-9.eE+-]*)\s*$", text, re.M)
    ke = float(rows[0][0]) if rows else float("nan")
    mass = float(rows[0][1]) if rows and rows[0][1] else float("nan")
    return int(n) * int(nsteps) / float(loop), ke, mass, float("nan")


def prepare(scene, a, exes):
    run_dir = a.out / scene
    if scene == "settle":
        make_scene.main(["--scene", "settle", "--particles", str(a.particles), "--out", str(run_dir)])
    elif scene == "ground":
        make_scene.main(["--scene", "ground", "--dump", str(a.ground_dump), "--g", str(a.ground_g),
                         "--out", str(run_dir)])
    else:
        # settle a block with liggghts-epb, then widen the floor
        prep = a.out / "slump_prep"
        make_scene.main(["--scene", "settle", "--particles", str(a.particles), "--out", str(prep)])
        write_inputs(prep)
        run_code("liggghts-epb", prep, a.prep_steps, 1, exes)
        snap = epb_post.read_dump(prep / "final.dump")
        run_dir.mkdir(parents=True, exist_ok=True)
        (run_dir / "particles.txt").write_text("".join(
            f"{x:.9g} {z:.9g} {r:.9g} {m:.9g}\n" for x, z, r, m in zip(snap["x"], snap["z"], snap["radius"], snap["mass"])))
        sc = scene_vars(prep)
        sc["width"] *= 4
        (run_dir / "scene.txt").write_text("".join(f"{k} {v:.9g}\n" for k, v in sc.items()))
    write_inputs(run_dir)
    return run_dir


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--particles", type=int, default=20000)
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--prep-steps", type=int, default=100000, help="liggghts-epb steps that settle the slump's block")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--scenes", default="settle,slump", help="settle, slump, ground (with --ground-dump)")
    ap.add_argument("--ground-dump", type=pathlib.Path, help="ground: a ground.dump of decks/ground/in.ground")
    ap.add_argument("--ground-g", type=float, default=196.2,
                    help="[m/s2] ground: its gravity (98.1 / lambda: the medium scene's 196.2)")
    ap.add_argument("--codes", default="",
                    help="comma-separated code:ranks to run (default: every installed code, 1 and 2 ranks)")
    ap.add_argument("--exe", default=str(ROOT / "build/liggghts-epb"), type=epb_post.executable)
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "runs/bench/peers")
    a = ap.parse_args(argv)
    a.out = a.out.resolve()
    exes = {"liggghts-epb": a.exe, "liggghts-epb fast": a.exe, "liggghts": shutil.which("liggghts"),
            "lammps": shutil.which("lmp"), "yade": shutil.which("yade")}
    missing = [c for c, e in exes.items() if not e or not pathlib.Path(e).exists()]
    if "liggghts-epb" in missing:
        sys.exit(f"peers.py: --exe '{a.exe}' not found (cmake --build build)")
    default = (("liggghts-epb", 1), ("liggghts-epb fast", 1), ("liggghts", 1), ("lammps", 1), ("yade", 1),
               ("liggghts-epb", 2), ("liggghts-epb fast", 2), ("lammps", 2))
    if a.codes:
        asked = [c.rsplit(":", 1) for c in a.codes.split(",")]
        bad = [c for c, _ in asked if c not in exes]
        if bad:
            sys.exit(f"peers.py: --codes names {', '.join(bad)}; the codes: {', '.join(exes)}")
        default = [(c, int(r)) for c, r in asked]
    runs = [(c, r) for c, r in default if c not in missing]
    if ("liggghts-epb", 1) not in runs:
        sys.exit("peers.py: the ratios are to liggghts-epb on 1 rank: --codes must hold liggghts-epb:1")
    rows, counts = [], {}
    for scene in a.scenes.split(","):
        run_dir = prepare(scene, a, exes)
        counts[scene] = int(scene_vars(run_dir)["n"])
        got = {k: [] for k in runs}
        for rnd in range(a.rounds):
            for code, ranks in runs:
                rate, ke, mass, kn = run_code(code, run_dir, a.steps, ranks, exes)
                got[(code, ranks)].append((rate, ke, mass, kn))
                print(f"peers: {scene} round {rnd + 1}: {code} x{ranks}: {rate / 1e6:.2f} M particle-steps/s, "
                      f"ke {ke:.4g} J", flush=True)
        ref = statistics.median(r[0] for r in got[("liggghts-epb", 1)])
        ke_ref = got[("liggghts-epb", 1)][0][1]
        for (code, ranks), vals in got.items():
            rate = statistics.median(v[0] for v in vals)
            rows.append((scene, code, ranks, f"{rate / 1e6:.3f}", f"{rate / ref:.3f}", f"{vals[0][1] / ke_ref:.3f}",
                         f"{vals[0][2]:.6g}", f"{vals[0][3]:.4g}"))
        rows += [(scene, c, 1, "not installed", "", "", "", "") for c in missing]
    head = ["scene", "code", "ranks", "M_particle_steps_per_s", "ratio_to_epb_1rank", "final_ke_over_epb",
            "total_mass_kg", "yade_contact_kn"]
    epb_post.write_csv(a.out / "peers.csv", head, rows)
    sizes = ", ".join(f"{scene} {n} discs" for scene, n in counts.items())
    md = [f"{sizes}; {a.steps} steps per run, median of {a.rounds} rounds, one invocation "
          f"(`bench/peers/peers.py`).", "",
          "| scene | code | ranks | M particle-steps/s | ratio to liggghts-epb x1 | final KE / liggghts-epb's |",
          "|---|---|---|---|---|---|"]
    md += [f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} | {r[4]} | {r[5]} |" for r in rows]
    (a.out / "peers.md").write_text("\n".join(md) + "\n")
    print("\n".join(md))
    print(f"wrote {a.out}/peers.csv, peers.md")


if __name__ == "__main__":
    main()
