"""Readers and geometry shared by the epb-dem post-processing tools.

Particles are discs of the quasi-2D slab (centres on y = 0): areas are disc
areas pi r^2, the 2D model's measure.  Readers take LIGGGHTS text dumps
(`dump custom ... id type x y z radius ...`) and the CSV files the decks write.
"""
import csv
import io
import lzma
import os
import pathlib
import re
import sys

import numpy as np

DECKS = pathlib.Path(__file__).resolve().parent.parent / "decks"


class BadInput(SystemExit):
    """An input file a post tool cannot use (missing, empty, cut short):
    ends the tool with one line naming the tool and the file, as the tools'
    own refusals do, wherever the reader was called from."""

    def __init__(self, what):
        super().__init__(f"{pathlib.Path(sys.argv[0]).name}: {what}")


def mpi_prefix(np_):
    """The command prefix that runs np_ ranks (none for one): the one place
    the project spells its mpirun line (root in containers, more ranks than
    cores allowed for the 2-rank checks on small machines)."""
    if np_ <= 1:
        return []
    return ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np_)]


def deck_log(deck, out):
    """The log a project deck writes into its output folder out (its log
    command): log.tunnel for decks/tunnel/in.tunnel, log.ground, log.shear,
    log.slump (a resumed ground leg's is log.ground_from_layerK)."""
    return pathlib.Path(out) / ("log." + pathlib.Path(deck).name.removeprefix("in."))


def liggghts_command(exe, deck, variables, log, np_=1, wrapper=()):
    """The command line that runs liggghts-epb (exe) on deck on np_ ranks,
    its log in log, with -var decks (the project's decks/) and -var NAME
    VALUE for each of variables (a list value: one argument per element, an
    index variable's several values).  wrapper goes between mpirun and the
    engine (the tests' stdbuf)."""
    cmd = mpi_prefix(np_) + [*wrapper, str(exe), "-echo", "none", "-in", str(deck), "-log", str(log),
                             "-var", "decks", str(DECKS)]
    for k, v in variables.items():
        cmd += ["-var", k] + ([str(x) for x in v] if isinstance(v, (list, tuple)) else [str(v)])
    return cmd


def deck_defaults(exe, names, variables):
    """{NAME: float} for the deck variables names as a deck sees them after
    its common includes (decks/common/scene.in when variables name a scene,
    then material.in and slab.in; -var for each of variables), evaluated by
    liggghts-epb itself: the values a bench lever scales (rho, kn, kt, skin,
    the scene's g = 98.1 / lambda) are the decks' own, not copies of them."""
    import subprocess
    deck = ["units si", "atom_style sphere", "region box block 0 1 -1 1 0 1 units box", "create_box 4 box",
            *(["include ${decks}/common/scene.in"] if "scene" in variables else []),
            "include ${decks}/common/material.in", "include ${decks}/common/slab.in",
            'print "deck defaults:' + "".join(f" ${{{n}}}" for n in names) + '"']
    p = subprocess.run(liggghts_command(exe, "/dev/stdin", variables, "none"), input="\n".join(deck) + "\n",
                       capture_output=True, text=True)
    line = next((l for l in p.stdout.splitlines() if l.startswith("deck defaults:")), None)
    if p.returncode != 0 or line is None:
        errors = [l for l in (p.stdout + p.stderr).splitlines() if l.startswith("ERROR")]
        raise RuntimeError(f"deck defaults of {' '.join(names)}: {errors[-1] if errors else f'exit {p.returncode}'}")
    return dict(zip(names, map(float, line.split()[2:])))


def friction_of(run):
    """The friction a run's folder is named for, as written there: '0.5' of
    tunnel_mu0.5 or shear_mu0.5 (post/run_demo.py, run_calibration.py) and
    of ..._mu_soil0.5_seed1 (bench/error_vs_time.py); None for another name."""
    m = re.search(r"mu(?:_soil)?([0-9.]+)(?:_seed[0-9]+)?$", pathlib.Path(run).name)
    return m.group(1) if m else None


def read_scene(run):
    """A tunnel run's scene.csv (decks/tunnel/in.tunnel: lambda, diameter,
    axis_z, surface_z, ..., particles, d50, porosity, excavation) as {name:
    float}, a word (the excavation mode) as a string."""
    return {k: (float(v[0]) if v.dtype.kind == "f" else str(v[0]))
            for k, v in read_csv(pathlib.Path(run) / "scene.csv").items()}


def deck_variables(pairs):
    """{NAME: VALUE} from NAME=VALUE strings (deck variables passed on by the
    drivers); a pair without a deck variable's name or a value raises
    ValueError naming it."""
    out = {}
    for kv in pairs:
        name, eq, value = kv.partition("=")
        if not (eq and value and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name)):
            raise ValueError(f"'{kv}' is not NAME=VALUE")
        out[name] = value
    return out


def executable(path):
    """argparse type of --exe: an absolute path (the scripts run LIGGGHTS in
    other folders), a bare name looked up on PATH; a missing one is refused."""
    import argparse
    import shutil
    found = shutil.which(path) if "/" not in path else (path if pathlib.Path(path).is_file() else None)
    if not found:
        raise argparse.ArgumentTypeError(f"no executable '{path}' (build it: cmake --build build)")
    if not os.access(found, os.X_OK):
        raise argparse.ArgumentTypeError(f"'{path}' is not executable (chmod +x, or give the built liggghts-epb)")
    return str(pathlib.Path(found).resolve())


def require_case(folder):
    """Stops (BadInput) unless folder is a tunnel case's: its scene.csv and
    history.csv (a case not started, or stopped before its first output,
    has neither)."""
    lacking = [n for n in ("history.csv", "scene.csv") if not (pathlib.Path(folder) / n).is_file()]
    if lacking:
        raise BadInput(f"{folder} has no {' or '.join(lacking)} (not a tunnel case's folder, or one not started "
                       "or stopped before its first output)")


def milestone_dumps(run):
    """[(face position [prototype m], its text as in the file names)] of
    every field_<m>.dump of a case, by position (another field_*.dump, a
    copy a user named, is not a milestone)."""
    found = []
    for f in pathlib.Path(run).glob("field_*.dump"):
        text = f.name[len("field_"):-len(".dump")]
        try:
            found.append((float(text), text))
        except ValueError:
            continue
    return sorted(found)


def read_dump(path):
    """Last snapshot of a LIGGGHTS text dump, as {column: numpy array}, plus
    'timestep'.  A file that is not a dump, or whose snapshot is cut short,
    is BadInput naming it."""
    path = pathlib.Path(path)
    lines = read_text(path).splitlines()
    starts = [i for i, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]
    if not starts:
        raise BadInput(f"{path}: not a LIGGGHTS dump (no 'ITEM: TIMESTEP')")
    return read_snapshot(lines, starts[-1], path)


def read_data_atoms(path):
    """(id, type, diameter, x, z) of every disc in the Atoms section of a
    write_data file of atom_style sphere (id type diameter density x y z
    ...).  A file that holds none is BadInput naming it."""
    path = pathlib.Path(path)
    lines = read_text(path).splitlines()
    start = next((i for i, l in enumerate(lines) if l.strip() == "Atoms"), None)
    atoms = []
    for line in lines[start + 2:] if start is not None else []:
        w = line.split()
        if not w:
            break
        atoms.append((int(w[0]), int(w[1]), float(w[2]), float(w[4]), float(w[6])))
    if not atoms:
        raise BadInput(f"{path}: no particles in an Atoms section")
    return atoms


def read_dump_series(path):
    """Every snapshot of a LIGGGHTS text dump, in order."""
    lines = read_text(path).splitlines()
    return [read_snapshot(lines, i, path) for i, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]


def read_text(path):
    """A file's text.  A missing or unreadable one, or one whose last line
    has no end (cut short while it was written: the decks and tools end
    every line), is BadInput naming it."""
    try:
        text = pathlib.Path(path).read_text()
    except FileNotFoundError:
        raise BadInput(f"{path}: no such file") from None
    except (IsADirectoryError, PermissionError) as e:
        raise BadInput(f"{path}: cannot be read ({e.strerror})") from None
    if text and not text.endswith("\n"):
        raise BadInput(f"{path}: its last line has no end (cut short while it was written?)")
    return text


def header_counts(lines, *at, path):
    """The integers of a dump's header lines at (the step, the count of
    atoms or entries); a header cut short is BadInput naming path."""
    try:
        return [int(lines[i]) for i in at]
    except (IndexError, ValueError):
        raise BadInput(f"{path}: a snapshot's header is cut short (a run stopped while it dumped)") from None


def read_snapshot(lines, start, path):
    """The snapshot whose 'ITEM: TIMESTEP' is lines[start]; one cut short
    (a run stopped while it dumped) is BadInput naming path."""
    step, n = header_counts(lines, start + 1, start + 3, path=path)
    head = next((i for i in range(start, len(lines)) if lines[i].startswith("ITEM: ATOMS")), None)
    cols = lines[head].split()[2:] if head is not None else []
    rows = [l.split() for l in lines[head + 1:head + 1 + n]] if head is not None else []
    if len(rows) < n or any(len(r) != len(cols) for r in rows):
        raise BadInput(f"{path}: the snapshot of step {step} is cut short ({n} atoms announced): "
                       "a run stopped while it dumped; run the case on to write it again")
    data = np.array(rows, dtype=float).reshape(n, len(cols))
    out = {c: data[:, k] for k, c in enumerate(cols)}
    out["timestep"] = step
    if "id" in out:
        order = np.argsort(out["id"])
        out = {k: (v[order] if isinstance(v, np.ndarray) else v) for k, v in out.items()}
    return out


CONTACT_COLUMNS = ("x1", "z1", "x2", "z2", "id1", "id2", "fx", "fz")


def read_contacts(path):
    """The contacts of a `dump local` of `compute pair/gran/local pos id
    force` (decks/tunnel/in.tunnel: x1 z1 x2 z2 id1 id2 fx fz), as {column:
    numpy array}; a dump of the deck before it wrote the ids (x1 z1 x2 z2 fx
    fz) reads without id1 and id2."""
    lines = read_text(path).splitlines()
    head = next((i for i, l in enumerate(lines) if l.startswith("ITEM: ENTRIES")), None)
    if not lines or not lines[0].startswith("ITEM: TIMESTEP") or head is None:
        raise BadInput(f"{path}: not a LIGGGHTS local dump (no 'ITEM: TIMESTEP' and 'ITEM: ENTRIES')")
    n, = header_counts(lines, 3, path=path)
    ncol = len(lines[head].split()) - 2
    names = CONTACT_COLUMNS if ncol == 8 else tuple(c for c in CONTACT_COLUMNS if not c.startswith("id"))
    if ncol != len(names):
        raise BadInput(f"{path}: {ncol} columns per contact, expected 8 ({' '.join(CONTACT_COLUMNS)})")
    rows = [l.split() for l in lines[head + 1:head + 1 + n]]
    if len(rows) < n or any(len(r) != ncol for r in rows):
        raise BadInput(f"{path}: cut short ({n} contacts announced): a run stopped while it dumped")
    c = np.array(rows, dtype=float).reshape(n, ncol)
    return {name: c[:, k] for k, name in enumerate(names)}


def area_below(zc, r, t):
    """Area of the discs (centres zc, radii r) lying below the line z = t."""
    h = np.clip(t - (zc - r), 0.0, 2.0 * r)
    return r * r * np.arccos((r - h) / r) - (r - h) * np.sqrt(np.maximum(2.0 * r * h - h * h, 0.0))


def surface_height(x, z, r, bin_width):
    """Mean over x-bins of the highest particle top: the ground surface."""
    bins = np.floor((x - x.min()) / bin_width).astype(int)
    tops = [np.max(z[bins == b] + r[bins == b]) for b in np.unique(bins)]
    return float(np.mean(tops))


def planar_void_ratio_bands(p, nbands=10, x_margin=None):
    """Planar void ratio e = (A - A_solid) / A_solid in nbands horizontal bands
    from x_margin above the base to one largest diameter below the surface,
    over x at least x_margin (default two largest diameters) from the side
    walls: next to a flat wall discs pack looser whatever the method, and that
    wall layer is not part of the ground's state.
    Returns (band bottoms, band tops, e per band, e overall)."""
    x, z, r = p["x"], p["z"], p["radius"]
    dmax = 2.0 * r.max()
    x_margin = 2.0 * dmax if x_margin is None else x_margin
    xa, xb = x.min() - r.min() + x_margin, x.max() + r.min() - x_margin
    top = surface_height(x, z, r, 2.0 * dmax) - dmax
    sel = (x > xa) & (x < xb)
    edges = np.linspace(x_margin, top, nbands + 1)
    solid = np.array([np.sum(area_below(z[sel], r[sel], b) - area_below(z[sel], r[sel], a))
                      for a, b in zip(edges[:-1], edges[1:])])
    area = (xb - xa) * np.diff(edges)
    e = (area - solid) / solid
    e_all = (area.sum() - solid.sum()) / solid.sum()
    return edges[:-1], edges[1:], e, float(e_all)


def pyplot():
    """matplotlib.pyplot on the Agg backend: the figures are written to files,
    headless (batch jobs, CI), and a tool that draws nothing need not load it."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def out_file(out, ext):
    """The file of extension ext (".csv", ".md", ".png") of a tool's --out
    OUT: a name ending in one of those has it swapped, any other has ext
    appended (a name may hold a dot: cost_dt0.2)."""
    out = pathlib.Path(out)
    return out.with_suffix(ext) if out.suffix in (".csv", ".md", ".png") else out.parent / (out.name + ext)


def write_csv(path, header, rows):
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def write_table(folder, name, rows):
    """rows (dicts with the same keys, in column order) as folder/name.csv and
    folder/name.md (a Markdown table); returns the Markdown lines."""
    folder = pathlib.Path(folder)
    cols = list(rows[0])
    write_csv(folder / f"{name}.csv", cols, [[r[c] for c in cols] for r in rows])
    md = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    md += ["| " + " | ".join(str(r[c]) for c in cols) + " |" for r in rows]
    (folder / f"{name}.md").write_text("\n".join(md) + "\n")
    return md


LOOP_TIME = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", re.M)


def read_log(path):
    """A LIGGGHTS log's text, plain or xz-compressed (as data/ keeps them)."""
    path = pathlib.Path(path)
    if path.suffix == ".xz":
        return lzma.decompress(path.read_bytes()).decode(errors="replace")
    return path.read_text(errors="replace")


LEG_LOG = re.compile(r"log\.tunnel_leg(\d+)(?:\.xz)?$")


def leg_logs(case):
    """A tunnel case's logs of its earlier legs, first leg first: the
    log.tunnel_legN (or .xz) post/run_demo.py keeps each time it resumes
    the case (log.tunnel is the newest leg's)."""
    logs = [(int(m.group(1)), f) for f in pathlib.Path(case).iterdir() if (m := LEG_LOG.match(f.name))]
    return [f for _, f in sorted(logs)]


def loop_times(text):
    """Every timed run of a LIGGGHTS log's text, as (seconds, ranks, steps,
    atoms) from its "Loop time of ..." line."""
    return [(float(t), int(n), int(k), int(a)) for t, n, k, a in LOOP_TIME.findall(text)]


NLOCAL = re.compile(r"Nlocal:\s+(\S+) ave (\S+) max (\S+) min")
NEIGHS = re.compile(r"Ave neighs/atom = (\S+)")


def run_rate(text):
    """A benchmark run's speed from its LIGGGHTS output: particle-steps per
    second over its timed runs (start-up and runs of no steps excluded), and
    what says what the rate means, the last run's particles, the ranks'
    particle counts (Nlocal min, max) and neighbours per atom."""
    loops = [(t, k, a) for t, _, k, a in loop_times(text) if k > 0]
    seconds = sum(t for t, _, _ in loops)
    nloc, neighs = NLOCAL.findall(text), NEIGHS.findall(text)
    return {"rate": sum(k * a for _, k, a in loops) / seconds / 1e6, "seconds": seconds, "particles": loops[-1][2],
            "nlocal_min": float(nloc[-1][2]) if nloc else float("nan"),
            "nlocal_max": float(nloc[-1][1]) if nloc else float("nan"),
            "neighs": float(neighs[-1]) if neighs else float("nan")}


def read_rows(path):
    """A CSV with a header as a list of {column: text} rows (the reports'
    tables, read as written; a header alone is no rows).  A missing or
    empty file, or a row of other length than the header, is BadInput
    naming it."""
    text = read_text(path)
    if not text.strip():
        raise BadInput(f"{path}: empty (no header)")
    rows = list(csv.DictReader(io.StringIO(text, newline="")))
    if any(None in r or None in r.values() for r in rows):
        raise BadInput(f"{path}: a row of other length than its header (cut short while written?)")
    return rows


def read_csv(path):
    """A CSV written by a deck or a post tool, as {column: numpy array}: a
    column of numbers as floats, any other (a case label) as strings.  A
    missing file, or one with no row under its header (a run stopped before
    its first output), is BadInput naming it."""
    rows = [r for r in csv.reader(l for l in read_text(path).splitlines() if not l.startswith("#")) if r]
    head = rows[0] if rows else []
    body = [r for r in rows[1:] if r != head]  # a resumed run repeats the header
    if not body:
        raise BadInput(f"{path}: no row under its header (a run stopped before its first output?)")
    if any(len(r) != len(head) for r in body):
        raise BadInput(f"{path}: a row of other length than its header (cut short while written?)")

    def column(k):
        cells = [r[k] for r in body]
        try:
            return np.array([float(c) for c in cells])
        except ValueError:
            return np.array(cells)

    return {h: column(k) for k, h in enumerate(head)}


def point_emptied(hist, name):
    """History rows (tunnel deck's history.csv as read_csv gives it) where
    observation point name ('a', 'b', 'c') measures no disc any more: the
    excavation took every disc of its circle, and the engine's mean over an
    empty group reads exactly 0 in both components (a displacement of the
    ground is never exactly 0 after the first row)."""
    empty = (hist[name + "x"] == 0.0) & (hist[name + "z"] == 0.0)
    empty[0] = False
    # once emptied it stays empty: the deleted discs do not come back
    return np.maximum.accumulate(empty)


def grading(r):
    """Mass-based grading of discs (mass ~ d^2): d50, d10, d60 and Cu."""
    d = np.sort(2.0 * r)
    m = np.cumsum(d * d) / np.sum(d * d)
    dq = lambda q: float(np.interp(q, m, d))
    return {"d50": dq(0.5), "d10": dq(0.1), "d60": dq(0.6), "Cu": dq(0.6) / dq(0.1)}
