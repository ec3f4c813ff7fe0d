#!/usr/bin/env python3
"""Zone membership of fix region_friction for hand-placed particles (see
tests/decks/zone.in for the positions), for the circular and elliptic cap,
and the zone/sticky modes when a conditioned particle leaves the zone."""
import subprocess
import sys

from epb_testlib import MESHES, ROOT, check, main_np, run, thermo_blocks, workdir

NP = main_np()
DECK = ROOT / "tests/decks/zone.in"
# expected type (1 soil, 2 conditioned) of particles 1..8 at the first run 0
#            chamber  cap-face cap-mid  ahead  crown  lining  cap-edge invert
EXPECT = {
    # circle of depth h=R=0.05 is the half disc of radius 0.05 centred on the face:
    # particle 7 at (0.015, 0.040) from the face centre is at 0.0427 < 0.05: in
    ("circle", 0.05): [2, 2, 2, 1, 1, 1, 2, 1],
    # shallow circular segment h=0.02: rho=(0.0025+0.0004)/0.04=0.0725, centre x=0.1475;
    # particle 3 (0.230,0.110) is at 0.0831 > rho: out; particle 2 (0.205,0.1) at 0.0575: in
    ("circle", 0.02): [2, 2, 1, 1, 1, 1, 1, 1],
    # half ellipse, semi-axes 0.08 (x) and 0.05 (z): particle 4 (0.07, 0) in; 7 (0.015, 0.04): 0.035+0.64 in
    ("ellipse", 0.08): [2, 2, 2, 2, 1, 1, 2, 1],
}


def main():
    mesh = workdir("zone_mesh")
    subprocess.run([sys.executable, str(MESHES / "make_meshes.py"), "machine", "--out", str(mesh),
                    "--diameter", "0.1", "--ground-height", "0.4", "--depth-ratio", "3", "--embed", "0.2",
                    "--chamber-length", "0.04", "--travel", "0.2"], check=True, capture_output=True)
    for (cap, depth), want in EXPECT.items():
        for mode in ("zone", "sticky"):
            _, text = run(DECK, {"meshdir": mesh, "cap": cap, "cap_depth": depth, "mode": mode}, np=NP)
            first, second = thermo_blocks(text)[-2:]
            got = [int(first[f"t{k}"][0]) for k in range(1, 9)]
            check(got == want, f"types of particles 1-8, cap {cap} depth {depth}, mode {mode}", want, got)
            after = int(second["t1"][0])
            expected_after = 1 if mode == "zone" else 2
            check(after == expected_after, f"type of particle 1 after leaving the zone (mode {mode})",
                  expected_after, after)


if __name__ == "__main__":
    main()
