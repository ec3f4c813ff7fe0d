#!/usr/bin/env python3
"""./epb, the root script: an unknown word is named in one line on stderr,
followed by the usage (its header), exit status 2; no word at all gives the
usage alone, exit 2; -h the usage on stdout, exit 0.  Nothing is installed
or built on the way (the word is read first).

  test_epb_script.py
"""
import subprocess

from epb_testlib import ROOT, check

EPB = ROOT / "epb"


def usage():
    """The script's usage: its header, the comment lines after the first,
    as it prints them."""
    lines = EPB.read_text().splitlines()[1:]
    return lines[:next(i for i, l in enumerate(lines) if not l.startswith("#"))]


def main():
    want = usage()
    check(want[0].startswith("# epb:") and any("./epb bench" in l for l in want), "the usage text (epb, its header)",
          "the header, './epb bench' in it", want[0])
    p = subprocess.run([str(EPB), "frobnicate"], capture_output=True, text=True, timeout=30)
    err = p.stderr.splitlines()
    check(p.returncode == 2, "./epb frobnicate: exit status", 2, p.returncode)
    check(p.stdout == "", "./epb frobnicate: stdout", "empty", repr(p.stdout[:200]))
    line = "epb: unknown command 'frobnicate' (build, test, demo, study, bench, install)"
    check(err[:1] == [line], "./epb frobnicate: first line of stderr", line, err[:1])
    check(err[1:] == want, "./epb frobnicate: the lines after it", "the usage", err[1:3])
    p = subprocess.run([str(EPB)], capture_output=True, text=True, timeout=30)
    check(p.returncode == 2 and p.stderr.splitlines() == want, "./epb with no word: exit status, stderr",
          "2, the usage alone", f"{p.returncode}, {p.stderr.splitlines()[:1]}")
    p = subprocess.run([str(EPB), "-h"], capture_output=True, text=True, timeout=30)
    check(p.returncode == 0 and p.stdout.splitlines() == want, "./epb -h: exit status, stdout", "0, the usage",
          f"{p.returncode}, {p.stdout.splitlines()[:1]}")


if __name__ == "__main__":
    main()
