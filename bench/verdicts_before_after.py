#!/usr/bin/env python3
"""Two sets of study reports side by side, verdict by verdict: the
conclusions.csv of each report before (BEFORE_DIR) and after (AFTER_DIR) a
change of the rules, as a markdown table ('(new)' where the rule did not
exist before, n/m for not measured).

  verdicts_before_after.py --label NAME BEFORE_DIR AFTER_DIR [--label NAME BEFORE AFTER ...]
"""
import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "post"))
import epb_post  # noqa: E402

SHORT = {"holds": "holds", "does not hold": "fails", "not measured": "n/m"}


def verdicts(folder):
    return {r["id"]: SHORT[r["verdict"]] for r in epb_post.read_rows(pathlib.Path(folder) / "conclusions.csv")}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--label", nargs=3, action="append", required=True, metavar=("NAME", "BEFORE", "AFTER"))
    a = ap.parse_args(argv)
    pairs = [(name, verdicts(b), verdicts(f)) for name, b, f in a.label]
    ids = list(dict.fromkeys(i for _, _, after in pairs for i in after))
    print("| id | " + " | ".join(f"{n} before | {n} after" for n, _, _ in pairs) + " |")
    print("|---|" + "---|" * (2 * len(pairs)))
    for i in ids:
        cells = [c for _, before, after in pairs for c in (before.get(i, "(new)"), after.get(i, "-"))]
        print(f"| {i} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
