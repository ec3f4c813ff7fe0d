#!/usr/bin/env python3
"""Per-layer table of a ground generation, read from the LIGGGHTS logs of
decks/ground/in.ground (one log per leg, in the order the legs ran; plain
or .xz): the discs, steps and run time of each layer, the plate's stress
and the planar void ratio under it, and the final settle.  A layer
counts when its log says it was written; a layer a stopped leg left
unfinished is passed over (the next leg made it again from the restart
before it).

  ground_log.py runs/ground/log.ground --out doc/results/ground/log_small
  ground_log.py data/paper_ground/logs/log.ground_leg*.xz --out doc/results/ground/log_paper

Run time is the sum of the log's "Loop time" lines inside the layer (the
engine's own clock; the setup between runs and the writing of restarts are
left out, and a run stopped by SIGSTOP counts its pause).
"""
import argparse
import pathlib
import re
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import epb_post  # noqa: E402

LAYER_START = re.compile(r"ground: layer (\d+)/\d+: (\d+) particles$")
LAYER_PLATE = re.compile(r"ground: layer \d+/\d+: plate at z .*void ratio below it (\S+), plate stress (\S+) Pa")
LAYER_WRITTEN = re.compile(r"ground: layer (\d+)/\d+ written")
FINAL_START = re.compile(r"ground: local damping .* off for the final settle")
DONE = re.compile(r"ground: done: (\d+) particles")


def layers_of_log(path):
    """{layer: row} for the layers this log finished, and the final settle's
    row if it ran to the end ('final' key)."""
    done, current, ranks = {}, None, None
    for line in epb_post.read_log(path).splitlines():
        if m := LAYER_START.match(line):
            current = {"layer": int(m[1]), "discs": int(m[2]), "steps": 0, "run_s": 0.0}
        elif (m := LAYER_PLATE.match(line)) and current:
            current.update(void_ratio=float(m[1]), plate_stress=float(m[2]))
        elif (m := LAYER_WRITTEN.match(line)) and current and int(m[1]) == current["layer"]:
            done[current["layer"]] = current
            current = None
        elif FINAL_START.match(line):
            current = {"layer": "final", "steps": 0, "run_s": 0.0}
        elif (m := DONE.match(line)) and current and current["layer"] == "final":
            current["discs"] = int(m[1])
            done["final"] = current
            current = None
        elif current and (loop := epb_post.loop_times(line)):
            seconds, ranks, steps, _ = loop[0]
            current["steps"] += steps
            current["run_s"] += seconds
    for row in done.values():
        row.update(log=str(path), ranks=ranks)
    return done


def gather(logs):
    rows = {}
    for log in logs:
        for key, row in layers_of_log(log).items():
            if key in rows:
                sys.exit(f"ground_log.py: layer {key} was finished in two logs: {rows[key]['log']} and {log}")
            rows[key] = row
    if not rows:
        sys.exit(f"ground_log.py: no finished layer in {', '.join(map(str, logs))} (not logs of decks/ground/in.ground?)")
    return [rows[k] for k in sorted((k for k in rows if k != "final"))] + ([rows["final"]] if "final" in rows else [])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("logs", type=pathlib.Path, nargs="+", help="logs of decks/ground/in.ground, in the order run")
    ap.add_argument("--out", type=pathlib.Path, required=True, help="output prefix: PREFIX.csv and PREFIX.md")
    a = ap.parse_args(argv)
    for log in a.logs:
        if not log.is_file():
            sys.exit(f"ground_log.py: no log '{log}'")
    rows = gather(a.logs)
    layers = [r["layer"] for r in rows if r["layer"] != "final"]
    missing = sorted(set(range(1, max(layers) + 1)) - set(layers))
    header = ["layer", "discs", "steps", "run_s", "min_per_10k_discs", "particle_steps_per_s", "plate_stress_Pa",
              "void_ratio_under_plate", "ranks", "log"]
    table = []
    for r in rows:
        r["per_10k"] = per_10k = r["run_s"] / 60 / (r["discs"] / 1e4)
        rate = r["steps"] * r["discs"] / r["run_s"] if r["run_s"] > 0 else 0.0
        table.append([r["layer"], r["discs"], r["steps"], f"{r['run_s']:.1f}", f"{per_10k:.3g}", f"{rate:.4g}",
                      f"{r.get('plate_stress', float('nan')):.6g}", f"{r.get('void_ratio', float('nan')):.6g}",
                      r["ranks"], r["log"]])
    epb_post.write_csv(epb_post.out_file(a.out, ".csv"), header, table)
    total_s = sum(r["run_s"] for r in rows)
    lines = [f"Ground generation from {len(a.logs)} log(s) (post/ground_log.py): "
             f"{len(layers)} layers finished" + (f", missing {missing}" if missing else "") +
             (", final settle done" if rows[-1]["layer"] == "final" else ", final settle not in these logs") +
             f"; run time {total_s / 3600:.2f} h in all.", "",
             "| layer | discs | steps | run time [min] | min per 10 000 discs | plate stress [MPa] | void ratio under the plate |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        stress = f"{r['plate_stress'] / 1e6:.3g}" if "plate_stress" in r else ""
        e = f"{r['void_ratio']:.4f}" if "void_ratio" in r else ""
        lines.append(f"| {r['layer']} | {r['discs']} | {r['steps']} | {r['run_s'] / 60:.1f} | "
                     f"{r['per_10k']:.2f} | {stress} | {e} |")
    epb_post.out_file(a.out, ".md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
