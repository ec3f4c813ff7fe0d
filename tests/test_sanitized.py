#!/usr/bin/env python3
"""The project's code under AddressSanitizer and UndefinedBehaviorSanitizer:
builds liggghts-epb with -DEPB_SANITIZE=ON (every project
source instrumented; Debian's libliggghts is not) and runs the small test
decks on it: slab mapping, conditioning zone, the tiny tunnel drive, the
slump extremes, unfix of the machine and its meshes in both orders.  Any sanitizer report ends the run with a non-zero exit,
which fails the test.

  test_sanitized.py --build-dir DIR --ground DIR
"""
import os
import pathlib
import subprocess
import sys

from epb_testlib import ROOT, check

BUILD = pathlib.Path(sys.argv[sys.argv.index("--build-dir") + 1]).resolve()
GROUND = pathlib.Path(sys.argv[sys.argv.index("--ground") + 1]).resolve()


def main():
    subprocess.run(["cmake", "-S", str(ROOT), "-B", str(BUILD), "-DEPB_SANITIZE=ON", "-DCMAKE_BUILD_TYPE=Debug"],
                   check=True, capture_output=True)
    b = subprocess.run(["cmake", "--build", str(BUILD), "--target", "liggghts-epb", "-j2"], capture_output=True,
                       text=True)
    check(b.returncode == 0, "sanitized build of liggghts-epb", "exit 0", f"exit {b.returncode} {b.stderr[-300:]}")
    env = dict(os.environ, EPB_EXE=str(BUILD / "liggghts-epb"),
               # LAMMPS and Open MPI free little at exit: leaks are not what this test looks for
               # (the tests run the engine under stdbuf, whose LD_PRELOAD library loads
               # before the ASan runtime: harmless, but ASan refuses unless told)
               ASAN_OPTIONS="detect_leaks=0:abort_on_error=0:exitcode=23:verify_asan_link_order=0",
               UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    here = pathlib.Path(__file__).resolve().parent
    runs = [["test_slab_mapping.py", "--np", "1"], ["test_zone.py", "--np", "1"],
            ["test_extreme.py", "slump", "--np", "1"], ["test_fix_errors.py", "unfix", "--np", "1"],
            ["test_tunnel.py", "invariants", "--np", "1", "--ground", str(GROUND)],
            ["test_sleep.py", "block", "--np", "1"], ["test_sleep.py", "tunnel", "--np", "1", "--ground", str(GROUND)]]
    for args in runs:
        p = subprocess.run([sys.executable, str(here / args[0])] + args[1:], env=env, capture_output=True, text=True)
        text = p.stdout + p.stderr
        report = next((l for l in text.splitlines() if "Sanitizer" in l or "runtime error" in l), "")
        clean = p.returncode == 0 and not report
        check(clean, f"{' '.join(args)} on the sanitized build", "exit 0, no sanitizer report",
              f"exit {p.returncode}" + ("" if clean else f": {report or text[-400:]}"))


if __name__ == "__main__":
    main()
