#!/usr/bin/env python3
"""The tunnel deck's check that its ground was made for its scene, written as
a LIGGGHTS include: the ground deck records the scene in ground_info.csv
beside ground.restart; this writes the fix deck_check line that holds -var
scene to it, with a hint naming the ground and its scene.  A ground folder
without ground_info.csv (made before the ground deck wrote one) gets no
scene check here; the deck then checks the ground's width alone.

  ground_scene.py GROUND_DIR OUT.in
"""
import csv
import pathlib
import sys


def include_text(ground):
    info = ground / "ground_info.csv"
    if not info.is_file():
        return (f"# {ground} has no ground_info.csv (a ground made before the ground deck wrote one):\n"
                "# no scene check; the tunnel deck checks the ground's width\n")
    with open(info, newline="") as f:
        rows = list(csv.DictReader(f))
    scene = rows[0].get("scene", "").strip() if rows else ""
    if not scene or any(c in scene for c in " \"'|$#"):
        sys.exit(f"ground_scene.py: {info}: no scene in its first row (got '{scene}')")
    hint = (f"the ground {ground} was made for scene {scene} (its ground_info.csv): "
            f"run with -var scene {scene}, or make a ground for this scene")
    return (f"# from {info} (decks/tunnel/ground_scene.py)\n"
            f"fix deck_check all deck_check tunnel scene ${{scene}} one_of {scene} hint \"{hint}\"\n"
            "unfix deck_check\n")


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: ground_scene.py GROUND_DIR OUT.in")
    pathlib.Path(sys.argv[2]).write_text(include_text(pathlib.Path(sys.argv[1])))


if __name__ == "__main__":
    main()
