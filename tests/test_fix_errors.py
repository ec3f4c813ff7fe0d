#!/usr/bin/env python3
"""Hostile arguments to every project fix: each must stop the run with a
non-zero exit and one ERROR line that names the fix, the argument and the
value, with no crash and no hang.  Cases are generated from a per-fix table
of keywords and their kinds, so every keyword meets every fault."""
import re

from epb_testlib import ROOT, check, main_np, run

NP = main_np()
DECK = ROOT / "tests/decks/bad_fix.in"

# style -> (required part of the line, {keyword: (kind, good value)}, prelude)
# kinds: pos (> 0), nonneg (>= 0), num (any finite), int1 (integer >= 1), word:<a|b>
FIXES = {
    "slab2d": ("", {"density": ("pos", "2600"), "thickness": ("pos", "1"),
                    "ytol": ("nonneg", "0"), "inertia": ("word:disc|sphere", "disc")}, ""),
    "timestep_guard": ("", {"kmax": ("pos", "1.5e8"), "fmax": ("pos", "0.2")}, ""),
}

FAULTS = {
    "pos": [("-1", "must be > 0"), ("0", "must be > 0"), ("abc", "must be a finite number"),
            ("nan", "must be a finite number"), ("inf", "must be a finite number"),
            ("1.5x", "must be a finite number")],
    "nonneg": [("-1", "must be >= 0"), ("abc", "must be a finite number"), ("nan", "must be a finite number"),
               ("-inf", "must be a finite number")],
    "num": [("abc", "must be a finite number"), ("nan", "must be a finite number"), ("inf", "must be a finite number")],
    "int1": [("0", "must be an integer >= 1"), ("-3", "must be an integer >= 1"), ("2.5", "must be an integer >= 1"),
             ("abc", "must be an integer >= 1")],
}


def cases():
    for style, (head, keys, prelude) in FIXES.items():
        base = " ".join(f"{k} {v}" for k, (_, v) in keys.items())
        for key, (kind, _) in keys.items():
            others = " ".join(f"{k} {v}" for k, (_, v) in keys.items() if k != key)
            line = f"fix bad all {style} {head} {others}".split()
            faults = FAULTS.get(kind, [])
            if kind.startswith("word:"):
                faults = [("bogus", "must be " + kind[5:]), ("1", "must be " + kind[5:])]
            for value, words in faults:
                yield style, " ".join(line + [key, value]), f"'{key}' {words}, got '{value}'", prelude
            # missing value: keyword last on the line
            yield style, " ".join(line + [key]), f"missing value for '{key}'", prelude
        yield style, f"fix bad all {style} {head} {base} frobnicate 1", "unknown keyword 'frobnicate'", prelude


def main():
    n, failures = 0, []
    for style, line, want, prelude in cases():
        n += 1
        variables = {"fixline": line}
        if prelude:
            variables["prelude"] = prelude
        rc, text = run(DECK, variables, np=NP, timeout=60, expect_ok=False)
        errors = [l for l in text.splitlines() if l.startswith("ERROR")]
        expected = f"fix {style} bad: {want}"
        got = errors[0] if errors else "(no ERROR line; rc %d)" % rc
        if rc == 0 or not errors or not got.split(" (")[0].endswith(expected) or "Segmentation" in text:
            failures.append(f"[{line}] expected rc != 0 and 'ERROR: {expected}', got rc {rc}: {got}")
    for f in failures:
        print("FAIL", f)
    check(not failures, f"hostile-argument cases rejected with the right one-line error ({n} tried)",
          f"{n} of {n}", f"{n - len(failures)} of {n}")


if __name__ == "__main__":
    main()
