#!/usr/bin/env python3
"""Hostile arguments to every project fix, and hostile -var values to every
deck: each must stop the run with a non-zero exit and one ERROR line that
names the fix (or deck), the argument and the value, with no crash and no
hang.  Cases are generated from tables of keywords (variables) and their
kinds, so every keyword meets every fault of its kind.

  test_fix_errors.py [abort|unfix|resplit] --np N
abort: error->one output kept with the output redirected; unfix: unfix of
fix tunnel_advance and its mesh in either order; resplit: fix rank_split
cuts again after change_box."""

import re
import subprocess
import sys

from epb_testlib import DECKS, EXE, MESHES, ROOT, check, engine, epb_post, main_np, run, workdir

NP = main_np()
DECK = ROOT / "tests/decks/bad_fix.in"

# style -> (required part of the line, {keyword: (kind, good value)}, prelude)
# kinds: pos (> 0), nonneg (>= 0), num (any finite), int1 (integer >= 1), word:<a|b>
FIXES = {
    "slab2d": ("", {"density": ("pos", "2600"), "thickness": ("pos", "1"),
                    "ytol": ("nonneg", "0"), "inertia": ("word:disc|sphere", "disc")}, ""),
    "local_damping": ("0.3", {}, ""),
    # after the machine's meshes: every fault below is named before the
    # meshes are (the last check), and the plain line meets that one
    "rank_split": ("", {}, "MACHINE"),
    "timestep_guard": ("", {"kmax": ("pos", "1.5e8"), "fmax": ("pos", "0.2")}, ""),
    "shear_platen": ("", {"stress": ("pos", "1e5"), "area": ("pos", "0.2"), "vx": ("num", "0.05"),
                          "gain": ("pos", "0.2"), "vmax": ("pos", "1"), "approach": ("pos", "0.2")}, ""),
    "tunnel_advance": ("meshes 3 shield cutterhead bulkhead",
                       {"diameter": ("pos", "0.1"), "axis_z": ("num", "0"), "chamber": ("pos", "0.02"),
                        "face": ("num", "0.05"), "target": ("num", "0.08"), "speed": ("nonneg", "0.1"),
                        "progress": ("int0", "0"), "clear": ("word:yes|no", "no")}, "MACHINE"),
    "chamber_delete": ("tunnel tbm", {"every": ("int1", "10"), "rate": ("nonneg", "0.01"),
                                      "gain": ("nonneg", "1"), "integral": ("nonneg", "4"), "thickness": ("pos", "1"),
                                      "porosity": ("nonneg", "0.2"),
                                      "mode": ("word:rate|pressure|balance|solid|epb", "rate")}, "MACHINE"),
    "region_friction": ("tunnel tbm", {"soil_type": ("int1", "1"), "cond_type": ("int1", "2"),
                                       "cap_depth": ("nonneg", "0.05"), "every": ("int1", "10"),
                                       "mode": ("word:zone|sticky", "zone"), "cap": ("word:circle|ellipse", "circle")},
                        "MACHINE"),
    # MESHDIR: the machine meshes' folder (make_machine_meshes), put in at run time
    "wall/disc2d": ("file MESHDIR/segments.txt", {"type": ("int1", "4")}, ""),
    "far_field_sleep": ("tunnel tbm distance 0.05", {"still": ("pos", "0.0001"), "window": ("int1", "1000"),
                                                     "every": ("int1", "50"), "force": ("pos", "2")}, "MACHINE"),
}

# whole-line faults: (style, line, expected message) beyond the per-keyword table
LINE_FAULTS = [
    ("wall/disc2d", "fix bad all wall/disc2d type 4",
     "missing required keyword 'file' (segments.txt of make_meshes.py machine or box)"),
    ("wall/disc2d", "fix bad all wall/disc2d file MESHDIR/segments.txt",
     "missing required keyword 'type' (the walls' atom type)"),
    ("wall/disc2d", "fix bad all wall/disc2d file MESHDIR/segments.txt type 7", "'type' 7 > atom types 4"),
    ("wall/disc2d", "fix bad all wall/disc2d file /nonexistent/segments.txt type 4",
     "cannot read 'file' /nonexistent/segments.txt"),
    ("wall/disc2d", "fix bad all wall/disc2d file MESHDIR/shield.stl type 4",
     "'file' MESHDIR/shield.stl line 1: expected 'part x0 z0 x1 z1', got 'solid shield'"),
    ("wall/disc2d", "fix bad all wall/disc2d file MESHDIR/segments.txt type 4 parts 2 shield cutterhead",
     "'file' MESHDIR/segments.txt line 8 draws part 'bulkhead', which 'parts' does not list"),
    ("wall/disc2d", "fix bad all wall/disc2d file MESHDIR/segments.txt type 4 parts 4 shield cutterhead bulkhead nose",
     "'parts' names 'nose', which 'file'"),
    ("wall/disc2d", "fix bad all wall/disc2d file MESHDIR/segments.txt type 4 parts 2 shield shield",
     "'parts' lists 'shield' twice"),
    ("tunnel_advance", "fix bad all tunnel_advance diameter 0.1 axis_z 0 chamber 0.02 face 0.05",
     "missing required keyword 'meshes' or 'walls' (the machine's walls)"),
    ("tunnel_advance", "fix bad all tunnel_advance walls shield diameter 0.1 axis_z 0 chamber 0.02 face 0.05",
     "'walls' fix 'shield' is style mesh/surface, expected wall/disc2d"),
    ("tunnel_advance", "fix bad all tunnel_advance walls tbm meshes 1 shield diameter 0.1 axis_z 0 chamber 0.02 face 0.05",
     "'meshes' and 'walls' both given: the machine is drawn one way"),
    ("tunnel_advance", "fix bad all tunnel_advance meshes 1 nomesh diameter 0.1 axis_z 0 chamber 0.02 face 0.05",
     "'meshes' names no fix: 'nomesh'"),
    ("tunnel_advance", "fix bad all tunnel_advance meshes 2 shield shield diameter 0.1 axis_z 0 chamber 0.02 face 0.05",
     "'meshes' lists 'shield' twice"),
    ("tunnel_advance", "fix bad all tunnel_advance meshes 1 tbm diameter 0.1 axis_z 0 chamber 0.02 face 0.05",
     "'meshes' fix 'tbm' is style tunnel_advance, expected mesh/surface"),
    ("tunnel_advance", "fix bad all tunnel_advance meshes 1 shield diameter 0.1 axis_z 0 chamber 0.02 face 0.05 target 0.01",
     "'target' 0.01 is behind 'face' 0.05: the machine only advances"),
    ("tunnel_advance", "fix bad all tunnel_advance meshes 1 shield axis_z 0 chamber 0.02 face 0.05",
     "missing required keyword 'diameter'"),
    ("tunnel_advance", "fix bad all tunnel_advance meshes 0 shield diameter 0.1 axis_z 0 chamber 0.02 face 0.05",
     "'meshes' must be an integer >= 1, got '0'"),
    ("tunnel_advance", "fix bad all tunnel_advance meshes 1 shield diameter 0.1 axis_z 0 chamber 0.02 face 0.05 lining nomesh still",
     "'lining' names 'nomesh', which is not one of the 'meshes'"),
    ("tunnel_advance", "fix bad all tunnel_advance meshes 1 shield diameter 0.1 axis_z 0 chamber 0.02 face 0.05 lining shield sometimes",
     "'lining' must be moving|still, got 'sometimes'"),
    ("tunnel_advance", "fix bad all tunnel_advance meshes 1 shield diameter 0.1 axis_z 0 chamber 0.02 face 0.05 lining shield",
     "missing value for 'lining'"),
    ("far_field_sleep", "fix bad all far_field_sleep distance 0.05", "missing required keyword 'still' (a displacement [m])"),
    ("far_field_sleep", "fix bad all far_field_sleep tunnel tbm still 0.001", "keyword 'tunnel' needs 'distance'"),
    ("far_field_sleep", "fix bad all far_field_sleep still 0.001 distance 0.05", "'distance' and 'condition' are measured from the machine"),
    ("far_field_sleep", "fix bad all far_field_sleep still 0.001 window 1000 every 30", "'window' must be a multiple of 'every' (30), got '1000'"),
    ("far_field_sleep", "fix bad all far_field_sleep tunnel shield distance 0.05 still 0.001", "'tunnel' fix 'shield' is style mesh/surface, expected tunnel_advance"),
    ("far_field_sleep", "fix bad all far_field_sleep tunnel tbm distance 0.05 still 0.001 condition tbm", "'condition' fix 'tbm' is style tunnel_advance, expected region_friction"),
    ("chamber_delete", "fix bad all chamber_delete tunnel nofix", "'tunnel' names no fix: 'nofix'"),
    ("chamber_delete", "fix bad all chamber_delete tunnel shield", "'tunnel' fix 'shield' is style mesh/surface, expected tunnel_advance"),
    ("chamber_delete", "fix bad all chamber_delete every 10", "missing required keyword 'tunnel'"),
    ("chamber_delete", "fix bad all chamber_delete tunnel tbm mode pressure bulkhead bulkhead", "mode pressure needs keyword 'pressure'"),
    ("chamber_delete", "fix bad all chamber_delete tunnel tbm mode pressure pressure 1e4", "mode pressure needs keyword 'bulkhead'"),
    ("chamber_delete", "fix bad all chamber_delete tunnel tbm mode solid", "mode solid needs keyword 'porosity'"),
    ("chamber_delete", "fix bad all chamber_delete tunnel tbm porosity 1", "porosity 1 must be below 1"),
    ("chamber_delete", "fix bad all chamber_delete tunnel tbm mode epb bulkhead bulkhead porosity 0.2",
     "mode epb needs keyword 'pressure'"),
    ("chamber_delete", "fix bad all chamber_delete tunnel tbm mode epb pressure 1e5 porosity 0.2",
     "mode epb needs keyword 'bulkhead'"),
    ("chamber_delete", "fix bad all chamber_delete tunnel tbm mode epb pressure 1e5 bulkhead bulkhead",
     "mode epb needs keyword 'porosity'"),
    ("chamber_delete", "fix bad all chamber_delete tunnel tbm mode pressure pressure 1e4 bulkhead shield",
     "'bulkhead' fix 'shield' is style mesh/surface, expected mesh/surface/stress or wall/disc2d"),
    ("region_friction", "fix bad all region_friction tunnel tbm soil_type 2 cond_type 2", "'soil_type' and 'cond_type' are both 2"),
    ("region_friction", "fix bad all region_friction tunnel tbm cond_type 7", "'cond_type' 7 > atom types 4"),
    ("region_friction", "fix bad all region_friction cap circle", "missing required keyword 'tunnel'"),
    ("slab2d", "fix bad all slab2d thickness 1", "missing required keyword 'density'"),
    ("shear_platen", "fix bad all shear_platen area 0.2 gain 0.2", "missing required keyword 'stress'"),
    ("local_damping", "fix bad all local_damping", "missing value for 'alpha'"),
    ("local_damping", "fix bad all local_damping 1", "'alpha' must be < 1, got '1'"),
    ("local_damping", "fix bad all local_damping 1.5", "'alpha' must be < 1, got '1.5'"),
    ("local_damping", "fix bad all local_damping -0.1", "'alpha' must be >= 0, got '-0.1'"),
    ("local_damping", "fix bad all local_damping abc", "'alpha' must be a finite number, got 'abc'"),
    ("local_damping", "fix bad all local_damping nan", "'alpha' must be a finite number, got 'nan'"),
    ("local_damping", "fix bad all local_damping 0.3 alpha 0.5", "unknown keyword 'alpha'"),
    ("rank_split", "fix bad all rank_split grid 3 1", "'grid' 3 1 must multiply to the"),
    ("rank_split", "fix bad all rank_split grid 2", "missing value for 'grid'"),
    ("rank_split", "fix bad all rank_split grid 0 1", "'grid' must be an integer >= 1, got '0'"),
    ("rank_split", "fix bad all rank_split bins 8", "'bins' must be an integer >= 16, got '8'"),
    ("rank_split", "fix bad all rank_split", "fix shield (mesh/surface) is defined before it: define rank_split before the meshes"),
    ("rank_split", "fix bad all rank_split bins 2000000000", "'bins' must be <= 1048576 (two 8-byte counts per bin), got '2000000000'"),
    ("rank_split", "fix bad all rank_split bins 1048577", "'bins' must be <= 1048576 (two 8-byte counts per bin), got '1048577'"),
    ("timestep_guard", "fix bad all timestep_guard fmax 0.1", "missing required keyword 'kmax'"),
    ("timestep_guard", "fix bad all timestep_guard kmax 1e8 fmax 2.5", "'fmax' must be < 2 (velocity Verlet's stability limit), got 2.5"),
    ("timestep_guard", "fix bad all timestep_guard kmax 1e30 fmax 0.2", "timestep"),
]

# faults of the deck around the fix line (bad_fix.in's variables): (style,
# line, variables, expected message)
SETTING_FAULTS = [
    ("rank_split", "fix bad all rank_split", {"boundary": "f f s"},
     "needs fixed or periodic boundaries (boundary f|p), got shrink-wrapped zlo: the box would move at every "
     "re-neighbouring, and the cuts with it"),
    ("rank_split", "fix bad all rank_split", {"boundary": "m f f"},
     "needs fixed or periodic boundaries (boundary f|p), got shrink-wrapped xlo"),
    # set after the fix is defined: refused at the run's init
    ("rank_split", "fix bad all rank_split", {"postlude": "change_box all boundary f f s"},
     "needs fixed or periodic boundaries (boundary f|p), got shrink-wrapped zlo"),
]

# fix deck_check lines run on their own: (line, the ERROR text expected, or
# None for a run that must pass)
DECK_CHECK_CASES = [
    ("fix c all deck_check tunnel n 2.5 integer no", None),
    ("fix c all deck_check tunnel n 2 ge 1 integer yes", None),
    ("fix c all deck_check tunnel n 2.5 integer yes", "deck tunnel: 'n' must be an integer, got '2.5'"),
    ("fix c all deck_check tunnel n 2 integer maybe", "fix deck_check: 'integer' must be yes|no, got 'maybe'"),
    ("fix c all deck_check tunnel w b one_of a|b", None),
    ("fix c all deck_check tunnel w c one_of a|b", "deck tunnel: 'w' must be a|b, got 'c'"),
    ("fix c all deck_check tunnel w c one_of a|b hint 'from a file'",
     "deck tunnel: 'w' must be a|b, got 'c': from a file"),
    ("fix c all deck_check tunnel w a one_of a|b integer yes", "fix deck_check: after one_of WORDS only 'hint TEXT'"),
]

# a fix line and a second one after it (postlude): (style, line, postlude, expected message)
ORDER_FAULTS = [
    ("shear_platen", "fix bad all shear_platen stress 1e5 area 0.2 gain 0.2", "fix g all gravity 9.81 vector 0 0 -1",
     "fix g (gravity) adds forces and is defined after it: define the platen last"),
    ("shear_platen", "fix bad all shear_platen stress 1e5 area 0.2 gain 0.2", "fix f all addforce 0 0 1",
     "fix f (addforce) adds forces and is defined after it: define the platen last"),
    ("far_field_sleep", "fix bad all far_field_sleep still 0.001", "fix f all addforce 0 0 1",
     "fix f (addforce) adds forces and is defined after it: define far_field_sleep last"),
    ("far_field_sleep", "fix bad all far_field_sleep still 0.001", "unfix gravity",
     "needs fix gravity: the wake threshold is a fraction of the weight"),
]

FAULTS = {
    "pos": [("-1", "must be > 0"), ("0", "must be > 0"), ("abc", "must be a finite number"),
            ("nan", "must be a finite number"), ("inf", "must be a finite number"),
            ("1.5x", "must be a finite number")],
    "nonneg": [("-1", "must be >= 0"), ("abc", "must be a finite number"), ("nan", "must be a finite number"),
               ("-inf", "must be a finite number")],
    "num": [("abc", "must be a finite number"), ("nan", "must be a finite number"), ("inf", "must be a finite number")],
    "int1": [("0", "must be an integer >= 1"), ("-3", "must be an integer >= 1"), ("2.5", "must be an integer >= 1"),
             ("abc", "must be an integer >= 1"), ("nan", "must be an integer >= 1")],
    "int0": [("-1", "must be an integer >= 0"), ("2.5", "must be an integer >= 0"), ("abc", "must be an integer >= 0")],
}


# deck -> {variable: kind}; a "box:" kind is a variable that sizes the
# simulation box: it is checked after create_box (a fix needs a box), so only
# its numeric faults are named by the deck; text there meets LIGGGHTS's own
# variable-formula error first
DECKS_VARS = {
    "ground/in.ground": {"width": "box:pos", "height": "box:pos", "layers": "box:int1", "e_target": "pos",
                         "mu_deposit": "nonneg", "compact": "nonneg", "v_compact": "pos",
                         "ke_tol": "pos", "settle_max": "int1", "g": "pos", "box_top": "pos", "scene": "-",
                         "t_check": "pos", "local_damping": "nonneg", "plate_stress_max": "pos",
                         "stop_layer": "int1", "ke_tol_layer": "pos", "plate_damping": "nonneg",
                         "final_damping": "nonneg"},
    "slump/in.slump": {"col_width": "pos", "col_height": "box:pos", "lift_speed": "pos", "e_target": "pos",
                       "ke_tol": "pos", "size_scale": "box:pos", "settle_max": "int1", "g": "pos",
                       "rho": "pos", "thickness": "pos", "kn": "pos", "kt": "nonneg", "mu_soil": "nonneg",
                       "damping": "nonneg", "dt_frac": "pos", "skin": "pos",
                       "machine_friction_factor": "nonneg"},
    "shear/in.shear": {"width": "box:pos", "height": "box:pos", "sigma": "pos", "mu_prep": "nonneg",
                       "shear_rate": "pos", "shear_strain": "pos", "gain": "pos", "settle_max": "int1"},
}
DECK_FAULTS = {"pos": ["-1", "0", "abc", "nan"], "nonneg": ["-1", "abc"], "int1": ["0", "2.5", "abc"]}

# choices that name an include file: the words a deck accepts are the files
# there are (model_damping.in is no model: the model's damping, applied by
# every deck), so a file added without its word, or a word without its file,
# fails here
MODELS = "|".join(sorted(f.stem.removeprefix("model_") for f in (DECKS / "common").glob("model_*.in")
                         if f.stem != "model_damping"))
GENERATIONS = "|".join(sorted(f.stem.removeprefix("generation_") for f in (DECKS / "ground").glob("generation_*.in")))
# (deck, -var values, the one ERROR line expected, without its source location)
WORD_CASES = [
    ("ground/in.ground", {"generation": "bogus"},
     f"ERROR: deck ground: 'generation' must be {GENERATIONS}, got 'bogus'"),
    ("ground/in.ground", {"model": "bogus"}, f"ERROR: deck material: 'model' must be {MODELS}, got 'bogus'"),
    ("shear/in.shear", {"model": "bogus"}, f"ERROR: deck material: 'model' must be {MODELS}, got 'bogus'"),
    ("slump/in.slump", {"model": "damping"}, f"ERROR: deck material: 'model' must be {MODELS}, got 'damping'"),
]


def deck_cases():
    for deck, variables in DECKS_VARS.items():
        for var, kind in variables.items():
            if kind == "-":
                continue
            numeric_only = kind.startswith("box:")
            for value in DECK_FAULTS[kind.removeprefix("box:")]:
                if numeric_only and value in ("abc", "nan"):
                    continue
                yield deck, var, value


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
    for style, line, want in LINE_FAULTS:
        yield style, line, want, FIXES[style][2]


def refused(style, variables, label):
    """Runs the bad-fix deck with variables; the failure text, or None when
    it stopped with the one-line error of fix style ('fix STYLE bad: ...')
    that variables['want'] gives."""
    want = variables.pop("want")
    rc, text = run(DECK, variables, np=NP, timeout=60, expect_ok=False)
    errors = [l for l in text.splitlines() if l.startswith("ERROR")]
    expected = f"ERROR: fix {style} bad: {want}"
    got = f"rc {rc}: " + (errors[0] if errors else "(no ERROR line)")
    if rc == 0 or not errors or not errors[0].startswith(expected):
        return f"[{label}] expected '{expected}', got {got}"
    return None


def setting_cases():
    """A fix line in a deck whose settings it refuses; returns the failures."""
    found = (refused(style, dict(variables, fixline=line, want=want), f"{line}; {variables}")
             for style, line, variables, want in SETTING_FAULTS)
    return [f for f in found if f]


def order_cases():
    """A fix that must come after others, with one defined after it."""
    found = (refused(style, {"fixline": line, "postlude": postlude, "want": want}, f"{line}; {postlude}")
             for style, line, postlude, want in ORDER_FAULTS)
    return [f for f in found if f]


def deck_check_cases():
    """Each fix deck_check line passes or stops with its one-line error;
    returns the failures."""
    failures = []
    for line, want in DECK_CHECK_CASES:
        rc, text = run(DECK, {"fixline": line}, np=NP, timeout=60, expect_ok=False)
        errors = [l for l in text.splitlines() if l.startswith("ERROR")]
        got = f"rc {rc}: " + (errors[0] if errors else "(no ERROR line)")
        ok = (rc == 0 and not errors) if want is None else (rc != 0 and errors and errors[0].startswith("ERROR: " + want))
        if not ok:
            failures.append(f"[{line}] expected " + ("rc 0, no ERROR" if want is None else f"'ERROR: {want}'") +
                            f", got {got}")
    return failures


def source_stripped(line):
    """An ERROR line without the source location LIGGGHTS appends, ' (file.cpp:N)'."""
    return re.sub(r" \([^()]*:\d+\)$", "", line)


def word_cases():
    """A choice that names a file (model, generation) refused in one line
    naming the deck, the variable, the value and the words there are;
    returns the failures."""
    failures = []
    for deck, variables, want in WORD_CASES:
        out = workdir("bad_word")
        rc, text = run(ROOT / "decks" / deck, dict(variables, out=out, python=sys.executable), np=NP, cwd=out,
                       timeout=60, expect_ok=False)
        errors = [source_stripped(l) for l in text.splitlines() if l.startswith("ERROR")]
        if rc == 0 or errors != [want] or "Cannot open input script" in text:
            failures.append(f"[{deck} {variables}] expected rc != 0 and the one line '{want}', got rc {rc}: {errors}")
    return failures


# each deck's own log (its log command), written into its out folder on a
# run that names no -log, with the line the run stopped at; none in the
# working folder: (deck, -var values that stop it, its log's name)
DECK_LOGS = [
    ("tunnel/in.tunnel", {"ground": "nonexistent"}, "log.tunnel"),
    ("ground/in.ground", {"kn": "-1"}, "log.ground"),
    ("ground/in.ground", {"resume_layer": "1", "stop_layer": "2", "layers": "2"}, "log.ground_from_layer1"),
    ("shear/in.shear", {"kn": "-1"}, "log.shear"),
    ("slump/in.slump", {"kn": "-1"}, "log.slump"),
]


def deck_logs():
    """Every deck run with no -log (as the README's manual lines) writes its
    log into its out folder and no log.liggghts where it runs; returns the
    failures."""
    failures = []
    for deck, variables, name in DECK_LOGS:
        cwd = workdir("deck_log")
        cmd = epb_post.mpi_prefix(NP) + [EXE, "-echo", "none", "-in", str(DECKS / deck), "-var", "decks", str(DECKS),
                                         "-var", "out", "out", "-var", "python", sys.executable]
        for k, v in variables.items():
            cmd += ["-var", k, v]
        p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, errors="replace", timeout=60)
        errors = [l for l in p.stdout.splitlines() if l.startswith("ERROR")]
        log = cwd / "out" / name
        logged = log.read_text(errors="replace").splitlines() if log.exists() else []
        stray = sorted(f.name for f in cwd.iterdir() if f.name.startswith("log."))
        if p.returncode == 0 or not errors or errors[0] not in logged or stray:
            failures.append(f"[{deck} {variables}, no -log] expected rc != 0, out/{name} holding the ERROR line and no "
                            f"log file in the working folder; got rc {p.returncode}, "
                            f"{'out/' + name if log.exists() else 'no out/' + name}, ERROR {errors[:1]}, "
                            f"there: {stray}")
    return failures


def last_line(text):
    lines = [l for l in text.splitlines() if l.strip()]
    return lines[-1] if lines else "(nothing)"


def abort_output():
    """error->one (MPI_Abort) with the output redirected, no stdbuf: the
    ERROR line is the last line of stdout (stderr holds Open MPI's banner)
    and of the log file, for an error on rank 0 and, on 2 ranks, on rank 1
    (a per-rank dump file whose rank-1 name is a folder), and a project
    style's per-particle refusal from the rank that holds the particle (a
    disc of radius 0 for fix nve/disc2d: bad_fix.in's one particle is on
    the last rank), which must not wait for the other ranks (no hang)."""
    last = NP - 1
    cases = [(ROOT / "decks/tunnel/in.tunnel", {"ground": "/nonexistent"}, "Cannot open restart file"),
             (ROOT / "decks/tunnel/in.tunnel", {"scene": "nosuch"}, "Cannot open input script"),
             (DECK, {"fixline": "set atom 1 diameter 0"},
              f"ERROR on proc {last}: fix nve/disc2d integrate: particle 1 has radius 0: a disc needs radius > 0")]
    if NP == 2:
        d = workdir("abort_dump")
        (d / "d1.txt").mkdir()
        cases.append((DECK, {"fixline": f"dump d all custom 1 {d}/d%.txt id x"}, "ERROR on proc 1: Cannot open dump"))
    for deck, variables, want in cases:
        out = workdir("abort")
        what = f"{deck.name} {variables} on {NP} rank(s), output to a pipe"
        try:
            p = engine(deck, dict(variables, out=out), np=NP, cwd=out, timeout=60, stdbuf=False)
        except subprocess.TimeoutExpired:
            check(False, f"run ({what})", "stopped by its error within 60 s", "still running after 60 s (hang)")
        check(p.returncode != 0, f"exit status ({what})", "!= 0", p.returncode)
        got = last_line(p.stdout)
        check(got.startswith("ERROR") and want in got, f"last line of stdout ({what})", f"the ERROR line ({want})", got)
        # a project deck writes its own log into its out folder (its log command)
        log = out / ("log.tunnel" if deck.name == "in.tunnel" else "log.lammps")
        got_log = last_line(log.read_text(errors="replace")) if log.exists() else "(no log file)"
        check(got_log == got, f"last line of the log file ({what})", got, got_log)


def make_machine_meshes():
    mesh = workdir("bad_fix_mesh")
    subprocess.run([sys.executable, str(MESHES / "make_meshes.py"), "machine", "--out", str(mesh), "--diameter", "0.1",
                    "--ground-height", "0.3", "--depth-ratio", "2", "--embed", "0.05", "--chamber-length", "0.02",
                    "--travel", "0.05"], check=True, capture_output=True)
    return mesh


def unfix_order():
    """unfix of fix tunnel_advance and of one of its meshes, in both orders,
    then a run: clean (under test_sanitized.py: no use of the freed mesh)."""
    mesh = make_machine_meshes()
    prelude = f"include {ROOT / 'tests/decks/machine_prelude.in'}"
    for first, second in (("shield", "tbm"), ("tbm", "shield")):
        rc, text = run(DECK, {"prelude": prelude, "meshdir": mesh, "fixline": f"unfix {first}",
                              "postlude": f"unfix {second}"}, np=NP, timeout=60, expect_ok=False)
        bad = next((l for l in text.splitlines() if l.startswith("ERROR") or "Sanitizer" in l
                    or "runtime error" in l), "")
        check(rc == 0 and not bad, f"unfix {first}, then unfix {second}, then run 0", "exit 0, no error",
              f"exit {rc}" + (f": {bad}" if bad else ""))


def resplit():
    """fix rank_split, then change_box doubling the box in x with the
    particles left where they were (tests/decks/rank_split_box.in): the
    next run cuts again for the new box, and its ranks hold near-equal
    shares (Nlocal of the run, as after the first split) instead of all
    particles on the first rank."""
    _, text = run(ROOT / "tests/decks/rank_split_box.in", {}, np=NP)
    reports = [l for l in text.splitlines() if l.startswith("fix rank_split:")]
    check(len(reports) == 2, f"rank_split report lines, a run before and one after change_box ({NP} ranks)", 2,
          len(reports))
    shares = [tuple(map(int, m)) for m in re.findall(r"Nlocal:\s+\S+ ave (\d+) max (\d+) min", text)]
    total = int(re.search(r"Created (\d+) atoms", text).group(1))
    check(len(shares) == 2, "Nlocal lines (one per run)", 2, len(shares))
    most, fewest = shares[1]
    check(most <= 0.55 * total, f"largest particle count of a rank in the run after change_box (of {total}, {NP} ranks)",
          f"<= {0.55 * total:g} (55 %), as after the first split ({shares[0][0]})", f"{most} (fewest {fewest})")


def main():
    if "abort" in sys.argv[1:]:
        return abort_output()
    if "resplit" in sys.argv[1:]:
        return resplit()
    if "unfix" in sys.argv[1:]:
        return unfix_order()
    mesh = make_machine_meshes()
    machine = f"include {ROOT / 'tests/decks/machine_prelude.in'}"
    n, failures = 0, []
    for style, line, want, prelude in cases():
        n += 1
        line = line.replace("MESHDIR", str(mesh))
        variables = {"fixline": line, "meshdir": mesh}
        if prelude:
            variables["prelude"] = machine
        rc, text = run(DECK, variables, np=NP, timeout=60, expect_ok=False)
        errors = [l for l in text.splitlines() if l.startswith("ERROR")]
        expected = f"fix {style} bad: {want}".replace("MESHDIR", str(mesh))
        got = errors[0] if errors else "(no ERROR line; rc %d)" % rc
        if rc == 0 or not errors or not got.startswith(f"ERROR: {expected}") or "Segmentation" in text:
            failures.append(f"[{line}] expected rc != 0 and 'ERROR: {expected}', got rc {rc}: {got}")
    n_fix = n
    failures += deck_check_cases() + order_cases() + setting_cases() + word_cases() + deck_logs()
    n += len(DECK_CHECK_CASES) + len(ORDER_FAULTS) + len(SETTING_FAULTS) + len(WORD_CASES) + len(DECK_LOGS)
    for deck, var, value in deck_cases():
        n += 1
        out = workdir("bad_deck")
        rc, text = run(ROOT / "decks" / deck, {var: value, "out": out, "python": sys.executable}, np=NP, cwd=out,
                       timeout=60, expect_ok=False)
        errors = [l for l in text.splitlines() if l.startswith("ERROR")]
        got = errors[0] if errors else "(no ERROR line; rc %d)" % rc
        # the deck's own check, or a shared include's (material, slab) that reads the same variable
        ok = rc != 0 and got.startswith("ERROR: deck ") and f"'{var}' must be" in got and f"got '{value}'" in got
        if not ok or "Segmentation" in text:
            failures.append(f"[{deck} -var {var} {value}] expected rc != 0 and 'ERROR: deck ...: '{var}' must be "
                            f"... got '{value}'', got rc {rc}: {got}")
    for f in failures:
        print("FAIL", f)
    check(not failures, f"hostile-argument cases rejected with the right one-line error ({n_fix} fix cases, "
          f"{n - n_fix} deck cases)", f"{n} of {n}", f"{n - len(failures)} of {n}")


if __name__ == "__main__":
    main()
