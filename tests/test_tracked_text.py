#!/usr/bin/env python3
"""Every tracked text file, and every tracked .xz file whose content is text
(the kept LIGGGHTS logs, the ground dumps), is free of two things: absolute
paths of the machine it was made on (under the root folders work, root,
home, tmp) and talk of the project's own working history (numbered working
periods, and the like).  Paths are written relative to the repository root;
history is named by commit and date.  Binary files (PNG, restart files) are
passed over.

  test_tracked_text.py
"""
import lzma
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SKIP = 77  # ctest's SKIP_RETURN_CODE: not a git checkout

# (the patterns spelled so that this file does not match them itself)
PATTERNS = [
    ("an absolute path", re.compile(r"(?<![\w.~$-])/(?:w[o]rk|r[o]ot|h[o]me|t[m]p)/")),
    ("a numbered working period", re.compile(r"\bs[e]ssions?[ -]\d", re.I)),
    ("a work-period word", re.compile(r"\bs[i]ttings?\b", re.I)),
    ("a machine said not to be at hand", re.compile(r"\bnot l[e]nt\b", re.I)),
]
CHUNK = 1 << 20


def text_chunks(path):
    """The file's text in chunks (an .xz file decompressed); nothing for a
    binary file (a NUL byte in its first chunk)."""
    opener = lzma.open if path.suffix == ".xz" else open
    with opener(path, "rb") as f:
        first = True
        tail = b""
        while True:
            data = f.read(CHUNK)
            if not data:
                return
            if first and b"\0" in data:
                return
            first = False
            # keep a line's worth across chunk borders
            block = tail + data
            cut = block.rfind(b"\n") + 1 or len(block)
            yield block[:cut].decode("utf-8", errors="replace")
            tail = block[cut:]
            if len(tail) > 4096:
                yield tail.decode("utf-8", errors="replace")
                tail = b""
        yield tail.decode("utf-8", errors="replace")


def main():
    p = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-z"], capture_output=True)
    if p.returncode != 0:
        print("skipped: not a git checkout (git ls-files failed)")
        sys.exit(SKIP)
    files = [ROOT / f for f in p.stdout.decode().split("\0") if f]
    found, checked = [], 0
    for path in files:
        if not path.is_file():
            continue
        seen = False
        for text in text_chunks(path):
            seen = True
            for n, line in enumerate(text.splitlines()):
                for what, rx in PATTERNS:
                    m = rx.search(line)
                    if m:
                        found.append(f"{path.relative_to(ROOT)}: {what}: ...{line[max(0, m.start() - 40):m.end() + 40]}...")
        checked += seen
    for f in found[:40]:
        print("FAIL", f)
    if len(found) > 40:
        print(f"FAIL ... and {len(found) - 40} more")
    ok = not found
    print(("ok" if ok else "FAIL") + f": {checked} tracked text files (and .xz texts) checked: expected none of "
          f"{', '.join(w for w, _ in PATTERNS)}, got {len(found)}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
