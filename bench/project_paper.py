#!/usr/bin/env python3
"""Projected wall time of the paper-scale study, from
measured rates only: the tunnel scene's particle-steps per second and per
rank (the loop times in the logs of a bench/error_vs_time.py tunnel ladder,
start-up excluded) and the 1 -> 2 rank efficiency: from the tunnel scene's
own ranks ladder (--ranks, the CSV of error_vs_time.py --scene tunnel
--lever ranks: wall(1 rank) / wall(2 ranks) / 2), or else from
bench/peers/peers.py (liggghts-epb on the 20 000-disc settling and slump).

  project_paper.py --ladders runs/bench --ranks runs/bench/tunnel_ranks.csv \
      --settings "accurate:dt_frac=0.1,rate=1" "fast:dt_frac=0.2,rate=1" [--cores 2,16]

A case drives the face from 0.3 to 3.4 m (the paper's advance) through
150 000 particles (the paper scene) at speed 0.1 m/s x rate, with the time step
dt_frac x sqrt(m_min / kn) of 6 mm discs (2600 kg/m3, unit thickness,
kn 1.5e8 N/m).  Beyond 2 ranks nothing was measured here: the N-core line
assumes the 2-rank efficiency holds (stated in the table), an upper bound on
speed for a 2D slab whose ranks exchange one boundary each.

--step-speed CSV (bench/step_speed.py's table, run with --np 1,2) does the same
for each variant measured on both rank counts (e.g. the medium tunnel: an
earlier commit's default path and this build's).

--contact-path CSV (bench/contact_path.py's table) replaces --ladders and
--ranks / --peers: the tunnel scene's rate on 1 rank and its 1 -> 2 rank
speed-up, for the stock and the fast contact path, each projected.

--ground-log LOG (the log.ground of a small or tiny ground, with --ground-scene)
adds the paper-scale ground: its particle-steps scaled by (size_scale /
lambda)^3 (particles by (size_scale / lambda)^2; steps by size_scale / lambda:
the time step grows with the disc size, and the simulated time of falling,
settling and plate travel shrinks with lambda under N g), run at that log's
own rate per rank (at the log's rank count; other counts move it by the
2-rank efficiency).  The lambda scaling of the simulated time is assumed, not
measured.

--sleep CSV --sleep-value V (the CSV of an error_vs_time.py tunnel ladder of a
sleep lever, e.g. tunnel_sleep_force.csv) adds, for each source, the case with
the sleeping far field at that setting: its rate times the ladder's measured
speed-up, wall(sleep off) / wall(V), measured on the fast path (so not for
the stock path's rows), at the ladder's own scene (the CSV's
asleep_share says how much of it slept).  A paper-scale ground has more far
field per machine than the scene measured, so this is a lower bound on its
gain, not a measurement of it.
"""
import argparse
import csv
import math
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "post"))
import epb_post  # noqa: E402

LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
# the paper's drive; its discs' rho, dmin, thickness and kn are the decks' (epb_post.deck_defaults)
PAPER = {"particles": 150000, "travel": 3.4 - 0.3, "speed": 0.1, "cases": 4}


def loop_work(log_files):
    """(particle-steps, seconds x ranks) over the timed runs of the given logs."""
    work, time_ranks = 0.0, 0.0
    for f in log_files:
        for loop, procs, steps, atoms in LOOP.findall(f.read_text()):
            work += int(steps) * int(atoms)
            time_ranks += float(loop) * int(procs)
    if not time_ranks:
        sys.exit(f"project_paper.py: no loop times in {', '.join(map(str, log_files))}")
    return work, time_ranks


def rate_per_rank(log_files):
    """Particle-steps per second per rank over the timed runs of the given logs."""
    work, time_ranks = loop_work(log_files)
    return work / time_ranks


def efficiency_from_peers(peers_csv):
    with open(peers_csv) as f:
        effs = [float(r["ratio_to_epb_1rank"]) / 2 for r in csv.DictReader(f)
                if r["code"] == "liggghts-epb" and r["ranks"] == "2"]
    if not effs:
        sys.exit(f"project_paper.py: {peers_csv} has no liggghts-epb 2-rank row (run bench/peers/peers.py)")
    return min(effs)


def efficiency_from_ranks(ranks_csv):
    with open(ranks_csv) as f:
        wall = {int(float(r["ranks"])): float(r["wall_s"]) for r in csv.DictReader(f)}
    if 1 not in wall or 2 not in wall:
        sys.exit(f"project_paper.py: --ranks {ranks_csv} needs rows for 1 and 2 ranks, has {sorted(wall)}")
    return wall[1] / wall[2] / 2


def ground_projection(exe, log, scene, eff, cores):
    """Rows (cores, hours) for the paper-scale ground, from a smaller scene's ground log."""
    if not log.is_file():
        sys.exit(f"project_paper.py: --ground-log {log}: no such file")
    work, time_ranks = loop_work([log])
    per_rank = work / time_ranks
    procs = {int(p) for _, p, _, _ in LOOP.findall(log.read_text())}
    if len(procs) != 1:
        sys.exit(f"project_paper.py: --ground-log {log} mixes rank counts {sorted(procs)}")
    ranks, = procs
    s = epb_post.deck_defaults(exe, ["lambda", "size_scale"], {"scene": scene})
    lam, size = s["lambda"], s["size_scale"]
    factor = (size / lam) ** 3
    print(f"ground ({scene}, {log}): {work:.3g} particle-steps at {per_rank / 1e6:.2f} M/s per rank on {ranks} "
          f"rank(s); paper scale x (size_scale {size:g} / lambda {lam:g})^3 = x{factor:.0f}")

    # the rate per rank holds at the log's own rank count; other counts move
    # it by the 2-rank efficiency (1 on one rank)
    def efficiency(c):
        return 1.0 if c == 1 else eff
    return [(c, work * factor / (per_rank * c * efficiency(c) / efficiency(ranks)) / 3600) for c in cores]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=str(ROOT / "build/liggghts-epb"), type=epb_post.executable,
                    help="liggghts-epb, to read the decks' defaults (the paper scene's discs and springs)")
    ap.add_argument("--ladders", type=pathlib.Path, help="--out folder of the tunnel ladders")
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--contact-path", type=pathlib.Path, help="contact_path.csv of bench/contact_path.py")
    src.add_argument("--ranks", type=pathlib.Path, help="CSV of a tunnel ranks ladder (error_vs_time.py --lever ranks)")
    src.add_argument("--peers", type=pathlib.Path, help="peers.csv of bench/peers/peers.py")
    src.add_argument("--step-speed", type=pathlib.Path,
                     help="step_speed.csv of bench/step_speed.py run with --np 1,2 (each variant projected)")
    ap.add_argument("--settings", nargs="+", required=True, help="NAME:dt_frac=X,rate=Y (rate x 0.1 m/s)")
    ap.add_argument("--cores", default="2,16")
    ap.add_argument("--out", type=pathlib.Path, default=None, help="CSV (default: beside --ranks / --peers)")
    ap.add_argument("--ground-log", type=pathlib.Path, help="log.ground of a smaller scene's ground")
    ap.add_argument("--ground-scene", default="small", choices=["small", "tiny"], help="the scene of --ground-log")
    ap.add_argument("--sleep", type=pathlib.Path, help="CSV of an error_vs_time.py tunnel sleep_* ladder")
    ap.add_argument("--sleep-value", type=float, help="the ladder's setting to project (with --sleep)")
    a = ap.parse_args(argv)
    if (a.sleep is None) != (a.sleep_value is None):
        sys.exit("project_paper.py: --sleep and --sleep-value go together")
    if a.contact_path:
        sources = contact_path_rates(a.contact_path)
        eff_file = a.contact_path
    elif a.step_speed:
        sources = step_speed_rates(a.step_speed)
        eff_file = a.step_speed
    else:
        if not a.ladders:
            sys.exit("project_paper.py: --ladders is needed with --ranks or --peers")
        logs = sorted(a.ladders.glob("tunnel_*_seed1/log.tunnel"))
        logs = [f for f in logs if "ranks_2" not in str(f) and "rho_" not in str(f) and "kn_" not in str(f)]
        if not logs:
            sys.exit(f"project_paper.py: no tunnel ladder logs in {a.ladders} (bench/error_vs_time.py --scene tunnel)")
        eff_file = a.ranks or a.peers
        eff = efficiency_from_ranks(a.ranks) if a.ranks else efficiency_from_peers(a.peers)
        eff_source = "tunnel ranks ladder" if a.ranks else "peers scenes"
        sources = [("", rate_per_rank(logs), eff, eff_source, f"{len(logs)} logs")]
    if a.sleep:
        gain, share = sleep_speedup(a.sleep, a.sleep_value)
        print(f"sleeping far field: speed-up {gain:.2f} at {a.sleep_value:g}, {100 * share:.0f} % asleep ({a.sleep})")
        sources += [(f"{label}, sleep {a.sleep_value:g}", per_rank * gain, eff, eff_source, what)
                    for label, per_rank, eff, eff_source, what in sources
                    if "stock" not in label]  # the stock pair computes every contact: nothing skipped
    rows = []
    for label, per_rank, eff, eff_source, what in sources:
        rows += projection_rows(a, label, per_rank, eff, eff_source)
        print(f"tunnel scene{label}: {per_rank / 1e6:.2f} M particle-steps/s per rank ({what}), "
              f"2-rank efficiency {eff:.2f} ({eff_source}, {eff_file})")
    write_projection(a, rows, eff_file)
    if a.ground_log:
        eff = sources[-1][2]
        ground_rows = ground_projection(a.exe, a.ground_log, a.ground_scene, eff, map(int, a.cores.split(",")))
        print("| paper-scale ground | cores | hours |\n|---|---|---|")
        for cores, hours in ground_rows:
            print(f"| {a.ground_scene} ground's log scaled | {cores} | {hours:.1f} |")


def sleep_speedup(path, value):
    """(wall(sleep off) / wall(value), mean share asleep) of a sleep ladder's CSV."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    lever = next(iter(rows[0]))
    ref = next((r for r in rows if float(r[lever]) == 0), None)
    got = next((r for r in rows if float(r[lever]) == value and r["wall_s"] and r.get("asleep_share") != "failed"), None)
    if not lever.startswith("sleep_") or ref is None or got is None:
        sys.exit(f"project_paper.py: --sleep {path} needs a sleep_* ladder with rows for 0 and {value:g}")
    return float(ref["wall_s"]) / float(got["wall_s"]), float(got["asleep_share"])


def contact_path_rates(path):
    """(label, rate per rank, 2-rank efficiency, source, note) for each path of
    bench/contact_path.py's tunnel rows."""
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if r["scene"] == "tunnel"]
    by_ranks = {int(r["ranks"]): r for r in rows}
    if 1 not in by_ranks or 2 not in by_ranks:
        sys.exit(f"project_paper.py: --contact-path {path} needs tunnel rows for 1 and 2 ranks")
    out = []
    for p in ("stock", "fast"):
        rate1 = float(by_ranks[1][f"{p}_Mps"]) * 1e6
        eff = float(by_ranks[2][f"{p}_Mps"]) * 1e6 / rate1 / 2
        out.append((f" ({p} path)", rate1, eff, "tunnel, contact_path.py", f"{by_ranks[1]['particles']} particles"))
    return out


def step_speed_rates(path):
    """(label, rate per rank, 2-rank efficiency, source, note) for each variant
    of bench/step_speed.py's table measured on 1 and 2 ranks."""
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if r["variant"] != "stick"]
    by = {(r["variant"], int(r["ranks"])): r for r in rows}
    out = []
    for v in dict.fromkeys(r["variant"] for r in rows):
        if (v, 1) in by and (v, 2) in by:
            rate1 = float(by[(v, 1)]["Mps_median"]) * 1e6
            eff = float(by[(v, 2)]["Mps_median"]) * 1e6 / rate1 / 2
            out.append((f" ({v})", rate1, eff, "tunnel, step_speed.py", f"{by[(v, 1)]['particles']} particles"))
    if not out:
        sys.exit(f"project_paper.py: --step-speed {path} needs a variant measured on 1 and 2 ranks (--np 1,2)")
    return out


def projection_rows(a, label, per_rank, eff, eff_source):
    d = epb_post.deck_defaults(a.exe, ["rho", "dmin", "thickness", "kn"], {"scene": "paper"})
    m_min = d["rho"] * math.pi * (d["dmin"] / 2) ** 2 * d["thickness"]
    rows = []
    for spec in a.settings:
        name, _, kv = spec.partition(":")
        s = dict(x.split("=") for x in kv.split(","))
        dt = float(s["dt_frac"]) * math.sqrt(m_min / d["kn"])
        steps = PAPER["travel"] / (PAPER["speed"] * float(s["rate"]) * dt)
        work = steps * PAPER["particles"]
        for cores in map(int, a.cores.split(",")):
            e = 1.0 if cores == 1 else eff
            seconds = work / (per_rank * cores * e)
            rows.append((name + label, s["dt_frac"], s["rate"], f"{steps:.3g}", f"{work:.3g}", cores, f"{e:.2f}",
                         f"{seconds / 3600:.1f}", f"{PAPER['cases'] * seconds / 3600:.1f}",
                         f"measured, {eff_source}" if cores <= 2 else "assumed = 2-rank efficiency"))
    return rows


def write_projection(a, rows, eff_file):
    out = a.out or eff_file.parent / "paper_projection.csv"
    head = ["setting", "dt_frac", "rate", "steps_per_case", "particle_steps_per_case", "cores", "efficiency",
            "hours_per_case", "hours_four_cases", "efficiency_source"]
    epb_post.write_csv(out, head, rows)
    print("| setting | dt_frac | rate | steps per case | cores | efficiency | hours per case | hours, four cases |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r[0]} | {r[1]} | {r[2]} | {r[3]} | {r[5]} | {r[6]} ({r[9]}) | {r[7]} | {r[8]} |")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
