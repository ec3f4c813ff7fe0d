#!/usr/bin/env python3
"""The tunnel deck's history on resume: history.csv cut back to the rows of
the restart's step and before, under one header, so that the resumed run's
rows (appended by its fix print, without a title) go on from there.  A run
stopped between two restart files (a requeue, a kill) had written rows past
the restart it resumes from; those rows are written again by the resumed
run, so they are dropped here, as are a repeated header (a history resumed
by an older deck) and a last line cut short by the stop.  Written as a
LIGGGHTS include (a comment), which the deck checks for: a history whose
header is not the deck's (an older deck's, without the step column) is
refused in one line and the include not written.  A history whose header
is the start of the deck's (a deck before the columns after the step were
added: target pressure, face support, chamber solid fraction) goes on under
the deck's header, its rows given -1 there (not recorded), as the laws
that hold no pressure write.  The step is read from its named column.

  history_resume.py HISTORY STEP HEADER OUT.in
"""
import os
import pathlib
import sys


def cut(history, step, header):
    """Rewrite history with the rows up to step; returns (kept, dropped)."""
    if not history.exists():
        history.write_text(header + "\n")
        return 0, 0
    text = history.read_text()
    lines = text.split("\n")
    tail = lines.pop()  # "" when the file ends with a newline; else a line cut short
    older = bool(lines) and lines[0] != header and header.startswith(lines[0] + ",") and \
        "step" in lines[0].split(",")
    if not lines or (lines[0] != header and not older):
        got = lines[0] if lines else tail
        sys.exit(f"history_resume.py: {history}: its header is not the deck's (a history of an older deck, "
                 f"without the step column?): '{got[:80]}'; start the case again in a new out folder")
    own = lines[0]
    pad = ",-1" * (header.count(",") - own.count(","))
    ncol = own.count(",") + 1
    at = own.split(",").index("step")
    kept, dropped = [], int(bool(tail))
    for line in lines[1:]:
        if line in (header, own):
            continue
        cells = line.split(",")
        try:
            ok = len(cells) == ncol and float(cells[at]) <= step
        except ValueError:
            ok = False
        if ok:
            kept.append(line + pad)
        else:
            dropped += 1
    part = history.with_name(history.name + ".part")
    part.write_text("\n".join([header, *kept]) + "\n")
    os.replace(part, history)
    return len(kept), dropped


def main():
    if len(sys.argv) != 5:
        sys.exit("usage: history_resume.py HISTORY STEP HEADER OUT.in")
    history, step, header, out = pathlib.Path(sys.argv[1]), float(sys.argv[2]), sys.argv[3], pathlib.Path(sys.argv[4])
    kept, dropped = cut(history, step, header)
    line = f"{history.name}: {kept} rows kept up to step {step:.0f}, {dropped} after it dropped"
    print(f"history_resume.py: {line}")
    out.write_text(f"# {line} (decks/tunnel/history_resume.py)\n")


if __name__ == "__main__":
    main()
