#!/usr/bin/env python3
"""The error of finished tunnel cases against a reference case, beside the
chaos floor: what a setting (a time step, a skin, a build) moves in the
curves the study reads, against what round-off alone moves in them.

  case_errors.py --reference runs/medium/tunnel_mu0.5 \\
      --floor runs/medium_skin/tunnel_mu0.5 --cases runs/medium_dt0.2/tunnel_mu0.5 \\
      --milestone 0.9 --out doc/results/bench/dt_medium_mu0.5

Each case, and each floor case, is read as bench/error_vs_time.py reads a
tunnel run: the surface settlement against x/d at --milestone (its RMS and
largest difference from the reference's, over the reference's largest
|settlement|) and the vertical displacement histories of A, B and C (RMS
difference over the reference's largest |displacement|), on the reference's
x and face positions.  The floor cases are the reference's physics with
another round-off order (bench/error_vs_time.py's realizations: the
neighbour skin 10 % larger); the floor of a metric is the largest of theirs.
A case is within the floor on a metric when its error is at most --factor
times the floor (3, as the contact-path tests take it).  The table adds each
run's loop time per prototype metre of advance (post/case_cost.py), so
error stands against run time.  Writes OUT.csv and OUT.md, naming the cases
as given (give relative paths for a table to commit).
"""
import argparse
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "post"))
import case_cost  # noqa: E402
import epb_post  # noqa: E402
import error_vs_time  # noqa: E402


def hours_per_metre(case):
    """Loop time per prototype metre of advance, from the case's own log."""
    return case_cost.case_cost(case)[case_cost.HEADER.index("hours_per_proto_metre")]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--reference", type=pathlib.Path, required=True, help="the reference case's folder")
    ap.add_argument("--floor", type=pathlib.Path, nargs="+", required=True,
                    help="the reference's physics at another round-off order (e.g. skin x1.1)")
    ap.add_argument("--cases", type=pathlib.Path, nargs="+", required=True, help="the cases to judge")
    ap.add_argument("--milestone", type=float, required=True, help="[prototype m] the settlement profile's advance")
    ap.add_argument("--factor", type=float, default=3.0, help="within the floor: error <= factor x floor")
    ap.add_argument("--out", type=pathlib.Path, required=True, help="OUT.csv and OUT.md are written")
    a = ap.parse_args(argv)
    for d in [a.reference, *a.floor, *a.cases]:
        epb_post.require_case(d)
        if a.milestone not in dict(error_vs_time.tunnel_results.milestones(d)):
            have = ", ".join(f"{m:g}" for m, _ in error_vs_time.tunnel_results.milestones(d)) or "none"
            sys.exit(f"case_errors.py: case '{d}' has no field at --milestone {a.milestone:g} m (it has: {have})")
    # each case's cost first: a log it cannot be read from stops the tool before the curves are read
    hours = {d: hours_per_metre(d) for d in [a.reference, *a.floor, *a.cases]}
    ref = error_vs_time.tunnel_curves(a.reference, a.milestone)
    floors = [error_vs_time.curve_errors(error_vs_time.tunnel_curves(d, a.milestone), ref, d) for d in a.floor]
    floor = {k: max(f[k] for f in floors) for k in floors[0]}
    keys = list(floor)
    rows = []
    for kind, dirs, errs in (("floor", a.floor, floors),
                             ("case", a.cases,
                              [error_vs_time.curve_errors(error_vs_time.tunnel_curves(d, a.milestone), ref, d)
                               for d in a.cases])):
        for d, e in zip(dirs, errs):
            within = all(e[k] <= a.factor * floor[k] for k in keys) if kind == "case" else None
            rows.append((kind, d, hours[d], e, within))
    ref_h = hours[a.reference]
    csv_rows = [("reference", str(a.reference), f"{ref_h:.3f}", *([""] * len(keys)), "")]
    for kind, d, h, e, within in rows:
        csv_rows.append((kind, str(d), f"{h:.3f}", *(f"{e[k]:.4g}" for k in keys),
                         "" if within is None else ("yes" if within else "no")))
    a.out.parent.mkdir(parents=True, exist_ok=True)
    csv_path, md_path = epb_post.out_file(a.out, ".csv"), epb_post.out_file(a.out, ".md")
    head = ["kind", "case", "hours_per_metre", *keys, f"within_{a.factor:g}x_floor"]
    epb_post.write_csv(csv_path, head, csv_rows)
    md = [f"Written by `bench/case_errors.py`: errors against the reference at milestone {a.milestone:g} m "
          f"(settlement profile and A/B/C histories, over the reference's largest |value|); the floor is the "
          f"largest error of the floor cases (the reference's physics, another round-off order); a case is "
          f"within it at <= {a.factor:g}x on every metric.", "",
          "| kind | case | hours per metre | " + " | ".join(keys) + " | within |",
          "|---" * (len(keys) + 4) + "|"]
    md += ["| " + " | ".join(r) + " |" for r in csv_rows]
    md_path.write_text("\n".join(md) + "\n")
    for r in csv_rows:
        print("  ".join(r))


if __name__ == "__main__":
    main()
