"""Shared helpers of the epb-dem test suite: run the real liggghts-epb on a
deck (serially or under mpirun), read its thermo output, and state checks
that say what was expected and what came."""
import atexit
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
DECKS = ROOT / "decks"
MESHES = ROOT / "meshes"
POST = ROOT / "post"
sys.path.insert(0, str(POST))
import epb_post  # noqa: E402

EXE = os.environ.get("EPB_EXE", str(ROOT / "build" / "liggghts-epb"))


class CheckFailed(AssertionError):
    pass


def check(ok, what, expected, got):
    """Fail with one line naming the quantity, what was expected, what came."""
    if not ok:
        raise CheckFailed(f"{what}: expected {expected}, got {got}")
    print(f"ok: {what}: {got} (expected {expected})", flush=True)


def close(what, got, want, rel):
    check(abs(got - want) <= rel * abs(want), what, f"{want:.6g} within {rel:.1%}", f"{got:.6g}")


_workdirs = []
_failed = False


def _note_failure(*exc):
    global _failed
    _failed = True
    sys.__excepthook__(*exc)


sys.excepthook = _note_failure


@atexit.register
def _remove_workdirs():
    """A passing test leaves no folders behind; a failing one keeps them to
    look at (and EPB_KEEP=1 keeps them always)."""
    if _failed or os.environ.get("EPB_KEEP"):
        return
    for d in _workdirs:
        shutil.rmtree(d, ignore_errors=True)


def workdir(name):
    d = pathlib.Path(tempfile.mkdtemp(prefix=f"epb_{name}_"))
    _workdirs.append(d)
    return d


def engine(deck, variables, np=1, cwd=None, timeout=900, stdbuf=True):
    """Run liggghts-epb on deck with -var NAME VALUE pairs (the log in cwd,
    log.lammps); returns the CompletedProcess.  stdbuf=False: the engine's
    own buffering, as a user redirecting its output gets it."""
    cwd = pathlib.Path(cwd or workdir(pathlib.Path(deck).stem))
    cmd = epb_post.liggghts_command(EXE, deck, variables, cwd / "log.lammps", np,
                                    wrapper=["stdbuf", "-o0", "-e0"] if stdbuf else [])
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, errors="replace", timeout=timeout)


def run(deck, variables, np=1, cwd=None, timeout=900, expect_ok=True):
    """Run liggghts-epb on deck with -var NAME VALUE pairs; returns (rc, text)."""
    p = engine(deck, variables, np=np, cwd=cwd, timeout=timeout)
    text = p.stdout + p.stderr
    if expect_ok and p.returncode != 0:
        tail = "\n".join(text.splitlines()[-15:])
        raise CheckFailed(f"liggghts-epb on {deck} exited {p.returncode}; last lines:\n{tail}")
    return p.returncode, text


def deck_defaults(*names, **variables):
    """The decks' defaults of names (epb_post.deck_defaults on the suite's
    engine), in order: the values a test scales or checks against."""
    values = epb_post.deck_defaults(EXE, names, variables)
    return tuple(values[n] for n in names)


def thermo_blocks(text):
    """Every thermo table of a log, as a list of {column: [values]}."""
    blocks, cols, rows = [], None, []
    for line in text.splitlines():
        parts = line.split()
        if parts and parts[0] == "Step":
            cols, rows = parts, []
            continue
        if cols is not None:
            if line.startswith("Loop time") or not parts:
                if rows:
                    blocks.append({c: [r[i] for r in rows] for i, c in enumerate(cols)})
                cols = None
                continue
            try:
                vals = [float(x) for x in parts]
            except ValueError:
                continue
            if len(vals) == len(cols):
                rows.append(vals)
    return blocks


def history(out):
    """The rows of a tunnel run's history.csv as dicts of floats (read by
    epb_post.read_csv, which skips the header a resumed run repeats)."""
    cols = epb_post.read_csv(pathlib.Path(out) / "history.csv")
    return [dict(zip(cols, map(float, row))) for row in zip(*cols.values())]


def servo_spread(rows):
    """The epb servo's chamber pressure about its target over a drive's
    history rows, from the first row where the chamber had reached it
    (removal begun): (mean p / target, RMS of (p - target) / target over the
    first and over the second half of those rows).  None before removal."""
    begun = [r for r in rows if r["removed_area"] > 0 and r["target_pressure"] > 0]
    if len(begun) < 4:
        return None
    e = [(r["chamber_pressure"] - r["target_pressure"]) / r["target_pressure"] for r in begun]
    half = len(e) // 2

    def rms(v):
        return (sum(x * x for x in v) / len(v)) ** 0.5

    return 1 + sum(e) / len(e), rms(e[:half]), rms(e[half:])


def make_box(outdir, width, height, **kw):
    args = [sys.executable, str(MESHES / "make_meshes.py"), "box", "--width", str(width),
            "--height", str(height), "--out", str(outdir)]
    for k, v in kw.items():
        args += ["--" + k.replace("_", "-"), str(v)]
    subprocess.run(args, check=True, capture_output=True)


def make_packing(out, **kw):
    args = [sys.executable, str(DECKS / "common" / "make_packing.py"), "--out", str(out)]
    for k, v in kw.items():
        args += ["--" + k.replace("_", "-")] + str(v).split()
    subprocess.run(args, check=True, capture_output=True)


def main_np():
    """The rank count a test was registered with (--np N)."""
    if "--np" in sys.argv:
        return int(sys.argv[sys.argv.index("--np") + 1])
    return 1
