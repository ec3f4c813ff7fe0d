#!/usr/bin/env python3
"""Error against run time: runs a scene at a ladder of settings of
one lever and reports, per setting, the wall time and the error against the
reference run (the first setting of the ladder, the finest), as CSV,
Markdown and a PNG (error against wall time).  A benchmark, not a test: the
machine's load moves the wall times; rerun the whole ladder in one go to
compare.

  error_vs_time.py --scene shear --lever dt_frac --out doc/results/bench
  error_vs_time.py --scene tunnel --ground build/test_ground --lever rate --out runs/bench
  error_vs_time.py --scene tunnel --lever size_scale --values 1,1.5,2 --out runs/bench

Scenes and their error metrics:
  shear   critical-state and peak stress ratio (tiny specimen 0.1 x 0.05 m,
          mu 0.5, 15 % shear strain; the peak over rows where the servo held
          sigma within 20 %), and the share of rows it did not
  slump   slumped height in d50 (column 0.04 x 0.08 m, mu 0.5)
  ground  mean planar void ratio and band spread (10 bands; scene
          --tunnel-scene, --ground-layers layers)
  tunnel  the surface settlement profile at --milestone (prototype m of
          advance, default 1.4, Fig. 4a): its RMS and largest difference from
          the reference profile, both over the reference's largest |settlement|;
          and the vertical displacement histories of A, B, C: RMS difference over
          the reference's largest |displacement|.  Runs on a ground made once
          (--ground, e.g. build/test_ground from ctest, scene --tunnel-scene).
Shear and slump run --seeds packings per setting (default 3): at a few hundred
discs one run's critical stress ratio scatters by more than a time-step change
moves it, so a setting's value is the mean over seeds and the table gives the
reference's scatter (standard error).  The tunnel runs on one ground; its
--seeds realizations differ only in the neighbour skin (+10 % per
realization: the same physics, another round-off order, which the chaos of
the flow amplifies to a different settlement profile).  Its curves are the
means over the realizations and the table gives the reference's own
standard error (the floor below which no setting can be told apart).
Levers (the value multiplies the default, except dt_frac and ranks):
  dt_frac  time step as a fraction of sqrt(m_min / kn)       0.05 (ref) 0.1 0.2 0.3
  rho      density (mass) scaling: dt grows as sqrt(rho); in the tunnel
           gravity is divided by the same factor, so stresses stay  1 (ref) 10 100
  kn       contact stiffness scaling (kn and kt): dt as 1/sqrt(kn)  1 (ref) 0.1 0.01
  rate     shear rate, lift speed (slump) or advance speed (tunnel) 1 (ref) 2 4 8
  skin     neighbour skin (default 1.5 mm)                       1 (ref) 2 4
  size_scale  particle diameters x size_scale at a fixed model (the
           N g lever: fewer, relatively larger particles; absolute value,
           the scene's own is 1.0 for tiny, 1.5 for small) 1 (ref) 1.5 2
           The tunnel makes one ground per setting first (cached in
           OUT/ground_size_scale_X; its wall time is reported apart), and
           its errors are in prototype units (x/d, mm / lambda), so grounds
           of different particle counts compare.
  ranks    MPI ranks (mpirun -np)                                 1 (ref) 2
  local_damping  (ground) alpha of fix local_damping while the layers are
           made (absolute)                                  0 (ref) 0.1 0.3 0.7
           With --fast-set the settings after the reference also get
           other deck variables: the reference can be today's deck and the
           others a quick generation (finer settle check, faster plate,
           plane walls); a value may repeat the reference's (0,0,0.1: the
           second 0 is the quick generation without damping), and the
           table's fast_set column says which rows had it.  The ground's
           table adds its total steps.
  ke_tol_layer  (ground) the at-rest test of the settles between a layer's
           stages, in N m50 g d50 (absolute; the finished ground settles
           to ke_tol 1e-6 on every setting)          1e-6 (ref) 1e-5 1e-4
  plate_damping  (ground) alpha of fix local_damping while the plate
           compacts and holds each layer (absolute)        0 (ref) 0.3 0.7
  sleep_force, sleep_distance, sleep_still  (tunnel) the sleeping far field
           (fix far_field_sleep, -var sleep on) with one of its settings at
           the value (absolute), the others at the deck's defaults; 0 is
           sleep off, the reference.  The table adds the mean share of
           particles asleep over the drive's history rows.
           sleep_force [weights]          0 (ref) 4 2 1
           sleep_distance [prototype m]   0 (ref) 0.6 0.3 0.15
           sleep_still [d50]              0 (ref) 0.08 0.02 0.005
The inertial number I = strain rate x d50 x sqrt(rho / p) is printed per
setting: strain rate = shear rate (shear), advance speed / diameter (tunnel,
p = the geostatic stress at the axis); not defined for the slump.
"""
import argparse
import math
import os
import pathlib
import re
import subprocess
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "post"))
import epb_post  # noqa: E402
import shear_results  # noqa: E402
import slump_results  # noqa: E402
import tunnel_results  # noqa: E402

LADDERS = {"dt_frac": [0.05, 0.1, 0.2, 0.3], "rho": [1, 10, 100], "kn": [1, 0.1, 0.01], "rate": [1, 2, 4, 8],
           "skin": [1, 2, 4], "ranks": [1, 2], "size_scale": [1.0, 1.5, 2.0],
           "local_damping": [0, 0.1, 0.3, 0.7], "ke_tol_layer": [1e-6, 1e-5, 1e-4],
           "plate_damping": [0, 0.3, 0.7],
           "sleep_force": [0, 4, 2, 1], "sleep_distance": [0, 0.6, 0.3, 0.15], "sleep_still": [0, 0.08, 0.02, 0.005]}
# the levers a scene's deck has (size_scale only where the metric is in the
# prototype's units: the shear and slump specimens are sized in metres and
# read in d50, so larger discs there change the specimen, not its resolution;
# the ground's rate and masses are not levers)
APPLIES = {"shear": {"dt_frac", "rho", "kn", "rate", "skin", "ranks"},
           "slump": {"dt_frac", "rho", "kn", "rate", "skin", "ranks"},
           "ground": {"dt_frac", "skin", "ranks", "size_scale", "local_damping", "ke_tol_layer",
                      "plate_damping"},
           "tunnel": set(LADDERS)}
BASE = {"shear": {"mu_soil": 0.5, "width": 0.1, "height": 0.05, "shear_strain": 0.15, "shear_rate": 0.5,
                  "gain": 0.5, "sigma": 1e5},
        "slump": {"mu_soil": 0.5, "col_width": 0.04, "col_height": 0.08, "floor": 0.4, "lift_speed": 0.5},
        "tunnel": {"mu_cond": 0.5, "speed": 0.1, "progress": 0}, "ground": {}}
DECK = {"shear": "decks/shear/in.shear", "slump": "decks/slump/in.slump", "tunnel": "decks/tunnel/in.tunnel",
        "ground": "decks/ground/in.ground"}
RATE_KEY = {"shear": "shear_rate", "slump": "lift_speed", "tunnel": "speed"}
# the deck defaults the levers scale, as the scene's deck sees them (epb_post.deck_defaults)
SCALED = ["rho", "kn", "kt", "skin", "g"]


def scene_variables(a):
    """The deck variables of every run of the ladder (the lever's aside)."""
    v = dict(BASE[a.scene], **a.set)
    if a.scene == "tunnel":
        v.update(scene=a.tunnel_scene, ground=str(a.ground), milestones=f"{a.milestone:g}",
                 last_milestone=f"{a.milestone:g}")
    if a.scene == "ground":
        v.update(scene=a.tunnel_scene, layers=a.ground_layers)
    return v


def variables(a, value):
    v, base = scene_variables(a), a.defaults
    if a.lever == "dt_frac":
        v["dt_frac"] = value
    elif a.lever == "rho":
        v["rho"] = base["rho"] * value
        if a.scene == "tunnel":  # mass scaling at constant weight: N times the mass under g / N
            v["g"] = base["g"] / value
    elif a.lever == "kn":
        v["kn"], v["kt"] = base["kn"] * value, base["kt"] * value
    elif a.lever == "rate":
        v[RATE_KEY[a.scene]] = BASE[a.scene][RATE_KEY[a.scene]] * value
    elif a.lever == "skin":
        v["skin"] = base["skin"] * value
    elif a.lever == "size_scale":
        v["size_scale"] = value
    elif a.lever in ("local_damping", "ke_tol_layer", "plate_damping"):
        v[a.lever] = value
    elif a.lever.startswith("sleep_") and value > 0:
        v.update({"sleep": "on", a.lever: value})
    return v


def run(exe, scene, v, out, np_):
    out.mkdir(parents=True, exist_ok=True)
    cmd = epb_post.liggghts_command(exe, ROOT / DECK[scene], dict(v, out=out, python=sys.executable),
                                    epb_post.deck_log(DECK[scene], out), np_)
    t0 = time.time()
    p = subprocess.run(cmd, cwd=out, capture_output=True, text=True)
    wall = time.time() - t0
    if p.returncode == 0:
        return wall, None
    # a setting the scene does not survive is a result of the ladder (the
    # table says how it stopped), not the end of the ladder
    errors = [line for line in (p.stdout + p.stderr).splitlines() if line.startswith("ERROR")]
    return wall, (errors[-1] if errors else f"exit {p.returncode}")


def particles(out, scene):
    """Particles of the run's last timed loop (its log's "Loop time ... with N atoms")."""
    loops = re.findall(r"Loop time of .* with (\d+) atoms", epb_post.deck_log(DECK[scene], out).read_text())
    return int(loops[-1]) if loops else 0


def total_steps(out, scene):
    """Steps of every timed loop of a run (its log's "Loop time ... for N steps")."""
    text = epb_post.deck_log(DECK[scene], out).read_text()
    return sum(int(n) for n in re.findall(r"Loop time of .* for (\d+) steps", text))


def asleep_share(out):
    """Mean share of the particles asleep over a tunnel run's history rows
    (0 with sleep off)."""
    rows = epb_post.read_csv(out / "history.csv")
    return float(np.mean(np.asarray(rows["asleep"], float) / np.asarray(rows["particles"], float)))


def measure(a, out, v):
    """(scalar metrics, curves for the profile errors, inertial number,
    particles) of one run."""
    scene, milestone = a.scene, a.milestone
    if scene == "shear":
        s, h = shear_results.summarize(out)
        # rate d50 sqrt(rho / sigma), as the deck prints it
        inertial = float(re.search(r"inertial number (\S+)", epb_post.deck_log(DECK[scene], out).read_text()).group(1))
        # rows where the servo held sigma within 20 %: a platen that loses
        # contact for a moment makes tau / sigma spike (found at dt_frac 0.2-0.3)
        held = abs(h["sigma_n"] - v["sigma"]) < 0.2 * v["sigma"]
        peak = float(h["stress_ratio"][held].max()) if held.any() else float("nan")
        return ({"critical": s["critical"], "peak": peak, "rows_off_sigma": float(1.0 - held.mean())}, {}, inertial,
                particles(out, scene))
    if scene == "slump":
        s, *_ = slump_results.summarize(out)
        return {"height_d50": s["height_d50"]}, {}, float("nan"), particles(out, scene)
    if scene == "ground":
        p = epb_post.read_dump(out / "ground.dump")
        _, _, e, e_all = epb_post.planar_void_ratio_bands(p, 10)
        return ({"void_ratio": e_all, "band_spread": float(max(abs(e - e_all)))}, {}, float("nan"),
                particles(out, scene))
    sc = epb_post.read_scene(out)
    curves = tunnel_curves(out, milestone)
    settle = curves["settlement"][1]
    rho = float(v.get("rho", a.defaults["rho"]))
    g = float(v.get("g", a.defaults["g"]))
    depth = sc["surface_z"] - sc["axis_z"]
    p = rho * g * depth / 1.196  # bulk density at planar void ratio 0.196
    inertial = float(v["speed"]) * sc["lambda"] / sc["diameter"] * sc["d50"] * math.sqrt(rho / p)
    return {"max_settlement_mm": float(np.max(settle))}, curves, inertial, int(sc["particles"])


def tunnel_curves(out, milestone):
    """A tunnel case's curves the errors are read on: the surface settlement
    [mm, prototype] against x/d at `milestone` [prototype m of advance] and
    the vertical displacement histories of A, B and C [mm, prototype]
    against the face position."""
    sc = epb_post.read_scene(out)
    dump = dict(tunnel_results.milestones(out))[milestone]
    xd, settle = tunnel_results.surface_settlement(epb_post.read_dump(dump), sc, milestone * sc["lambda"])
    h = epb_post.read_csv(out / "history.csv")
    conv = 1e3 / sc["lambda"]
    curves = {"settlement": (xd, settle)}
    curves.update({f"point_{k[0].upper()}": (h["face_proto"], h[k] * conv) for k in ("az", "bz", "cz")})
    return curves


def ground_for(a, size_scale, out, np_):
    """(folder, wall time) of the ground of one size_scale setting of the
    tunnel: made once with decks/ground/in.ground and kept (a ground made
    before is reused: wall time NaN)."""
    gdir = out / f"ground_size_scale_{size_scale:g}"
    if (gdir / "ground.restart").is_file():
        print(f"tunnel size_scale {size_scale:g}: ground exists: {gdir} (delete it to regenerate)", flush=True)
        return str(gdir), float("nan")
    v = dict(a.set, scene=a.tunnel_scene, layers=a.ground_layers, size_scale=size_scale)
    wall, failed = run(a.exe, "ground", v, gdir, np_)
    if failed:
        sys.exit(f"error_vs_time.py: the ground of size_scale {size_scale:g} failed in {gdir}: {failed}")
    print(f"tunnel size_scale {size_scale:g}: ground in {wall:.0f} s", flush=True)
    return str(gdir), wall


def realization(a, v, seed):
    """The deck variables of realization `seed` of a setting: shear and slump
    draw another packing; the tunnel (one ground) runs with the neighbour skin
    10 % x (seed - 1) larger: the skin does not enter the contact law, it only
    reorders the force sums, and the flow's chaos turns that round-off into
    another realization of the same physics."""
    if a.scene != "tunnel":
        return dict(v, seed=seed)
    return dict(v, skin=realization_skin(float(v.get("skin", a.defaults["skin"])), seed)) if seed > 1 else v


def realization_skin(skin, seed):
    """The neighbour skin of the tunnel's realization `seed` (1, 2, ...) of a setting run at skin."""
    return skin * (1 + 0.1 * (seed - 1))


def on_grid(x, curve):
    """curve = (xi, yi) interpolated onto x (xi in any order)."""
    xi, yi = curve
    order = np.argsort(xi)
    return np.interp(x, xi[order], yi[order])


def mean_curves(realizations):
    """Each curve averaged over the realizations, on the first one's x."""
    if not realizations or not realizations[0]:
        return {}
    out = {}
    for k, (x, y) in realizations[0].items():
        out[k] = (x, np.mean([y] + [on_grid(x, r[k]) for r in realizations[1:]], axis=0))
    return out


def curve_floor(realizations, mean):
    """The reference's own uncertainty: the standard error of its mean curve,
    as RMS over x over the largest |value| (what no setting can be told apart
    from); needs two or more realizations."""
    if len(realizations) < 2:
        return {}
    floor = {}
    for k, (x, ym) in mean.items():
        ys = np.array([on_grid(x, r[k]) for r in realizations])
        se = ys.std(axis=0, ddof=1) / math.sqrt(len(ys))
        floor[f"{k}_rms"] = float(np.sqrt(np.mean(se ** 2)) / (float(np.max(np.abs(ym))) or 1.0))
    return floor


def curve_errors(curves, ref, name):
    """RMS (and, for the settlement, largest) difference of each curve from the
    reference's, over the reference's largest |value|, on the reference's x.
    A curve that misses a tenth of the reference's span or more (a run
    stopped short) would be judged on the part it has: BadInput naming the
    run (name)."""
    err = {}
    for k, (x, y) in curves.items():
        xr, yr = ref[k]
        inside = (xr >= x.min()) & (xr <= x.max())
        covered = min(x.max(), xr.max()) - max(x.min(), xr.min())
        if inside.sum() < 2 or covered < 0.9 * (xr.max() - xr.min()):
            raise epb_post.BadInput(f"{name}: the {k} curve spans {x.min():.4g} to {x.max():.4g}, the reference's "
                                    f"{xr.min():.4g} to {xr.max():.4g}: compare runs that went as far")
        d = on_grid(xr[inside], (x, y)) - yr[inside]
        scale = float(np.max(np.abs(yr))) or 1.0
        err[f"{k}_rms"] = float(np.sqrt(np.mean(d ** 2)) / scale)
        if k == "settlement":
            err[f"{k}_max"] = float(np.max(np.abs(d)) / scale)
    return err


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=str(ROOT / "build/liggghts-epb"), type=epb_post.executable)
    ap.add_argument("--scene", choices=sorted(DECK), required=True)
    ap.add_argument("--lever", choices=sorted(LADDERS), required=True)
    ap.add_argument("--values", default="", help="comma-separated ladder (the first is the reference)")
    ap.add_argument("--np", type=int, default=1, help="MPI ranks of every run (the ranks lever overrides it)")
    ap.add_argument("--seeds", type=int, default=3, help="realizations per setting (packings 1..N; the tunnel: skin +10 %% each)")
    ap.add_argument("--ground", type=pathlib.Path, help="tunnel: folder with ground.restart")
    ap.add_argument("--tunnel-scene", default="tiny",
                    help="tunnel: the scene the ground was made for; ground: the scene to make")
    ap.add_argument("--ground-layers", type=int, default=3,
                    help="ground scene, and the tunnel's grounds of the size_scale lever: layers")
    ap.add_argument("--milestone", type=float, default=1.4, help="tunnel: advance [prototype m] of the profile")
    ap.add_argument("--set", default="", help="deck variables for every run, NAME=VALUE,... (e.g. width=0.3)")
    ap.add_argument("--fast-set", default="",
                    help="deck variables for every setting but the first (the reference), NAME=VALUE,...")
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "runs/bench")
    a = ap.parse_args(argv)
    try:
        a.set = epb_post.deck_variables(a.set.split(",")) if a.set else {}
        a.fast_set = epb_post.deck_variables(a.fast_set.split(",")) if a.fast_set else {}
    except ValueError as e:
        sys.exit(f"error_vs_time.py: --set/--fast-set {e}")
    if a.lever not in APPLIES[a.scene]:
        sys.exit(f"error_vs_time.py: --lever {a.lever} does not apply to --scene {a.scene} "
                 f"(its levers: {', '.join(sorted(APPLIES[a.scene]))})")
    if a.scene == "tunnel" and a.lever != "size_scale":
        if a.ground is None or not (a.ground / "ground.restart").is_file():
            sys.exit(f"error_vs_time.py: --ground '{a.ground}' holds no ground.restart (decks/ground/in.ground)")
        a.ground = a.ground.resolve()
    ladder = [float(x) for x in a.values.split(",")] if a.values else LADDERS[a.lever]
    a.defaults = epb_post.deck_defaults(a.exe, SCALED, scene_variables(a))
    out = a.out.resolve()
    rows, sems, ref_curves, failures, floor = [], [], None, [], {}
    for value in ladder:
        v = variables(a, value)
        fast = bool(a.fast_set) and bool(rows or failures)
        if fast:
            v.update(a.fast_set)
        np_ = int(value) if a.lever == "ranks" else a.np
        ground_wall = None
        if a.scene == "tunnel" and a.lever == "size_scale":
            v["ground"], ground_wall = ground_for(a, value, out, np_)
        walls, runs, realizations, failed, run_dirs = [], [], [], None, []
        for seed in range(1, a.seeds + 1):
            run_dir = out / (f"{a.scene}_{a.lever}_{value:g}" + "".join(f"_{k}{x}" for k, x in a.set.items())
                             + ("_fast" if fast else "") + f"_seed{seed}")
            run_dirs.append(run_dir)
            wall, failed = run(a.exe, a.scene, realization(a, v, seed), run_dir, np_)
            walls.append(wall)
            if failed:
                break
            m, curves, inertial, n = measure(a, run_dir, v)
            runs.append(m)
            realizations.append(curves)
        curves = mean_curves(realizations)
        if realizations and realizations[0] and not rows:
            floor = curve_floor(realizations, curves)
        if failed:
            if not rows:
                sys.exit(f"error_vs_time.py: the reference run ({a.lever} {value:g}) failed in {run_dir}: {failed}")
            print(f"{a.scene} {a.lever} {value:g}: FAILED after {walls[-1]:.1f} s: {failed}", flush=True)
            failures.append((value, walls[-1], failed))
            continue
        ref_curves = ref_curves or curves
        m = {k: sum(r[k] for r in runs) / len(runs) for k in runs[0]}
        sem = {k: (sum((r[k] - m[k]) ** 2 for r in runs) / max(len(runs) - 1, 1)) ** 0.5 / len(runs) ** 0.5
               for k in runs[0]}
        wall = sum(walls) / len(walls)
        info = {"particles": n} if ground_wall is None else {"particles": n, "ground_wall_s": round(ground_wall, 1)}
        if a.fast_set:
            info["fast_set"] = int(fast)
        if a.scene == "ground":
            info["steps"] = int(round(float(np.mean([total_steps(d, a.scene) for d in run_dirs]))))
        if a.lever.startswith("sleep_"):
            info["asleep_share"] = round(float(np.mean([asleep_share(d) for d in run_dirs])), 3)
        rows.append((value, wall, m, inertial, curve_errors(curves, ref_curves, f"{a.lever} {value:g}") if curves else {}, info))
        sems.append(sem)
        print(f"{a.scene} {a.lever} {value:g}: wall {wall:.1f} s per run, " +
              "".join(f"{k} {x:g}, " for k, x in info.items()) +
              ", ".join(f"{k} {x:.4g}" + (f" +/- {sem[k]:.2g}" if a.seeds > 1 else "") for k, x in m.items()) +
              "".join(f", {k} {100 * x:.1f} %" for k, x in rows[-1][4].items()) +
              (f", I {inertial:.2g}" if math.isfinite(inertial) else ""), flush=True)
    write_outputs(a, ladder, out, rows, sems, failures, floor)


def write_outputs(a, ladder, out, rows, sems, failures, floor):
    ref = rows[0][2]
    table, infos = [], [r[5] for r in rows]
    for value, wall, m, inertial, cerr, _ in rows:
        err = {k: abs(m[k] - ref[k]) / abs(ref[k]) if ref[k] else abs(m[k] - ref[k]) for k in m}
        err.update(cerr)
        table.append((value, wall, m, err, inertial))
    ikeys = list(infos[0])
    name = f"{a.scene}_{a.lever}" + "".join(f"_{k}{v}" for k, v in a.set.items())
    keys, ekeys = list(ref), list(table[0][3])
    epb_post.write_csv(out / f"{name}.csv", [a.lever, "wall_s"] + ikeys + keys + [f"rel_error_{k}" for k in ekeys]
                       + ["inertial"],
                       [(f"{v:g}", f"{w:.2f}", *(info[k] for k in ikeys), *(f"{m[k]:.5g}" for k in keys),
                         *(f"{e[k]:.4g}" for k in ekeys), f"{i:.3g}") for (v, w, m, e, i), info in zip(table, infos)]
                       + [(f"{v:g}", f"{w:.2f}", *(["failed"] * (len(ikeys) + len(keys) + len(ekeys))), why)
                          for v, w, why in failures])
    head = (f"Mean over {a.seeds} seeds; the reference's standard error: "
            + ", ".join(f"{k} {100 * sems[0][k] / abs(ref[k]):.1f} %" if ref[k] else f"{k} {sems[0][k]:.2g}"
                        for k in keys)) if a.seeds > 1 else "One run per setting."
    if a.scene == "tunnel":
        grounds = (f"One ground per setting (ground_size_scale_X beside the runs, scene {a.tunnel_scene}, "
                   f"{a.ground_layers} layers; errors in prototype units)" if a.lever == "size_scale" else
                   f"One ground ({pathlib.Path(os.path.relpath(a.ground, ROOT))}, scene {a.tunnel_scene})")
        head = (f"{grounds}, "
                f"profile at advance {a.milestone:g} m, {a.seeds} realization(s) per setting (mean curves); curve "
                "errors are over the reference's largest |value|. " +
                ("The reference's own standard error (the floor): " +
                 ", ".join(f"{k} {100 * x:.1f} %" for k, x in floor.items()) if floor else
                 "One realization: no floor measured (chaos alone moves a rerun; see bench/README.md)."))
    if a.fast_set:
        head += (" Every setting after the reference also runs with "
                 + ", ".join(f"{k} {x}" for k, x in a.fast_set.items()) + ".")
    md = [head, "", f"| {a.lever} | wall per run [s] | speed-up | " + "".join(f"{k} | " for k in ikeys)
          + " | ".join(keys) + " | " + " | ".join(f"error {k}" for k in ekeys) + " | inertial number |",
          "|---|---|---|" + "---|" * (len(ikeys) + len(keys) + len(ekeys)) + "---|"]
    for (v, w, m, e, i), info in zip(table, infos):
        md.append(f"| {v:g} | {w:.1f} | {table[0][1] / w:.2f} | " + "".join(f"{info[k]:g} | " for k in ikeys)
                  + " | ".join(f"{m[k]:.4g}" for k in keys) + " | "
                  # an absolute error where the reference is 0 (rows_off_sigma), else per cent
                  + " | ".join(f"{e[k]:.2g}" if ref.get(k, 1) == 0 else f"{100 * e[k]:.1f} %" for k in ekeys)
                  + f" | {i:.2g} |")
    md += [f"| {v:g} | {w:.1f} (stopped) | | failed: {why} |" for v, w, why in failures]
    (out / f"{name}.md").write_text("\n".join(md) + "\n")
    plt = epb_post.pyplot()
    fig, ax = plt.subplots(figsize=(5, 3.5))
    for k in ekeys:
        ax.plot([w for _, w, *_ in table[1:]], [100 * e[k] for *_, e, _ in table[1:]], "o-", label=k)
        for v, w, _, e, _ in table[1:]:
            ax.annotate(f"{v:g}", (w, 100 * e[k]), fontsize=7)
    ax.set_xlabel("wall time per run [s]")
    ax.set_ylabel(f"error against {a.lever} {ladder[0]:g} [%]")
    ax.set_title(f"{a.scene}: error against run time, lever {a.lever}", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / f"{name}.png", dpi=120)
    print("\n".join(md))
    print(f"wrote {out / name}.csv/.md/.png")


if __name__ == "__main__":
    main()
