#!/usr/bin/env python3
"""The committed machine meshes (meshes/paper, meshes/small) are exactly what
meshes/make_meshes.py writes from their params.txt, and the cutterhead's
openings total the opening ratio of its height."""
import filecmp
import subprocess
import sys

from epb_testlib import MESHES, check, workdir


def solid_height(stl):
    zs = []
    for line in stl.read_text().splitlines():
        if line.strip().startswith("vertex"):
            zs.append(float(line.split()[3]))
    # two triangles per segment, 6 vertices: the segment's z extent
    return sum(max(zs[k:k + 6]) - min(zs[k:k + 6]) for k in range(0, len(zs), 6))


def main():
    for scene in ("paper", "small"):
        params = (MESHES / scene / "params.txt").read_text().split()
        out = workdir(f"meshes_{scene}")
        subprocess.run([sys.executable, str(MESHES / "make_meshes.py"), "machine", "--out", str(out)] + params,
                       check=True, capture_output=True)
        written = sorted(f.name for f in out.glob("*.stl"))
        committed = sorted(f.name for f in (MESHES / scene).glob("*.stl"))
        check(written == committed, f"meshes/{scene}: the files the script writes", committed, written)
        for name in written:
            same = filecmp.cmp(out / name, MESHES / scene / name, shallow=False)
            check(same, f"meshes/{scene}/{name} equals the regenerated file", True, same)
        d = float(params[params.index("--diameter") + 1])
        ratio = float(params[params.index("--opening-ratio") + 1])
        open_frac = 1.0 - solid_height(MESHES / scene / "cutterhead.stl") / d
        check(abs(open_frac - ratio) < 1e-6, f"cutterhead opening fraction ({scene})", ratio, round(open_frac, 9))


if __name__ == "__main__":
    main()
