#!/usr/bin/env python3
"""The fixes as plain sources of a LIGGGHTS src/ tree (doc/in_tree_build.md):
reads the page's file list, copies exactly those files of fixes/ into a
folder of their own and compiles every source there against the LIGGGHTS
headers alone (libliggghts-dev's and the style headers Debian omits,
generated from them as Make.sh would) with no project include path.  Fails
when a listed file is absent, when a file of fixes/ is neither listed nor
one of the driver's own lists, or when a source does not compile there (a
header it needs that the list lacks).

  test_in_tree.py --work DIR --cxx MPICXX --liggghts-include DIR --generated DIR [--jobs N]
"""
import argparse
import concurrent.futures
import pathlib
import re
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
DOC = ROOT / "doc/in_tree_build.md"
FIXES = ROOT / "fixes"
# the project driver's style lists, which a LIGGGHTS tree's style_*.h replace
DRIVER_ONLY = {"fix_list.h", "pair_list.h"}


def listed_files(doc=DOC):
    """The file names in the fenced block that follows the page's 'Copy these
    files of `fixes/`' line."""
    text = doc.read_text()
    m = re.search(r"Copy these files of `fixes/`[^\n]*\n\s*```[^\n]*\n(.*?)```", text, re.S)
    if not m:
        sys.exit(f"test_in_tree.py: {doc}: no fenced file list after 'Copy these files of `fixes/`'")
    return m.group(1).split()


def fail(what, expected, got):
    print(f"FAIL: {what}: expected {expected}, got {got}", flush=True)
    sys.exit(1)


def compile_one(cxx, src, tree, includes):
    obj = tree / (src.stem + ".o")
    cmd = [cxx, "-std=c++14", "-O0", "-c", str(src), "-o", str(obj), "-I", str(tree)]
    for d in includes:
        cmd += ["-I", str(d)]
    p = subprocess.run(cmd, cwd=tree, capture_output=True, text=True)
    return src.name, p.returncode, p.stderr


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--work", type=pathlib.Path, required=True, help="folder for the LIGGGHTS-style src/ tree")
    ap.add_argument("--cxx", required=True, help="the MPI C++ compiler (mpicxx)")
    ap.add_argument("--liggghts-include", type=pathlib.Path, required=True, help="LIGGGHTS headers (libliggghts-dev)")
    ap.add_argument("--generated", type=pathlib.Path, required=True,
                    help="the style_*.h headers generated from them (cmake/gen_style_headers.py)")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()

    names = listed_files()
    absent = [n for n in names if not (FIXES / n).is_file()]
    if absent:
        fail("files doc/in_tree_build.md lists, in fixes/", "all there", f"absent: {' '.join(absent)}")
    unlisted = sorted(f.name for f in FIXES.iterdir() if f.suffix in (".h", ".cpp")
                      and f.name not in names and f.name not in DRIVER_ONLY)
    if unlisted:
        fail("files of fixes/ in doc/in_tree_build.md's list (or the driver's fix_list.h, pair_list.h)",
             "every one", f"not listed: {' '.join(unlisted)}")
    print(f"ok: doc/in_tree_build.md lists {len(names)} files, every file of fixes/ but "
          f"{', '.join(sorted(DRIVER_ONLY))}", flush=True)

    tree = a.work.resolve() / "src"
    shutil.rmtree(tree, ignore_errors=True)
    tree.mkdir(parents=True)
    for n in names:
        shutil.copy(FIXES / n, tree / n)
    sources = sorted(tree.glob("*.cpp"))
    if not sources:
        fail("sources in the list", "at least one .cpp", "none")
    includes = [a.liggghts_include, a.generated]
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(a.jobs, 1)) as pool:
        results = list(pool.map(lambda s: compile_one(a.cxx, s, tree, includes), sources))
    failed = [(n, err) for n, rc, err in results if rc != 0]
    for n, err in failed:
        first = next((l for l in err.splitlines() if "error" in l), err.strip()[:300])
        print(f"FAIL: {n} in {tree}: {first}", flush=True)
    if failed:
        fail("sources compiled in the LIGGGHTS-style tree", f"all {len(sources)}",
             f"{len(sources) - len(failed)} (failed: {' '.join(n for n, _ in failed)})")
    print(f"ok: {len(sources)} sources compiled in {tree} against {a.liggghts_include} and {a.generated} alone",
          flush=True)


if __name__ == "__main__":
    main()
