#!/usr/bin/env python3
"""What a researcher opens of a tunnel case, on the tiny ground (fixture of
test_ground.py), after a short drive (face 0.3 -> 0.6 m, milestones 0.45 and
0.6, prototype):

  series   the VTK series (post/write_pvd.py, run by the deck): the .pvd files
           list one .vtp per milestone, the face position as time, and no
           legacy .vtk is written; VTK's XML reader reads every file, and its
           arrays equal the dumps in prototype units (positions, displacement,
           velocity, radius, conditioned, the net contact force, ids; the
           machine's parts and velocity; one line per contact); ParaView itself
           (pvbatch, OpenDataFile, every timestep) opens every series with
           those arrays, components and values; pyvista too, where installed
  results  post/tunnel_results.py refuses a milestone the case lacks in one
           line naming the ones it has, and at one it has writes its CSVs
           (columns unchanged), plots and force chains (prototype metres);
           post/ground_profile.py gives the ground's heights in prototype metres

  test_post_outputs.py {series|results} --np N --ground DIR
"""
import json
import pathlib
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np

from epb_testlib import DECKS, POST, check, main_np, run, workdir

sys.path.insert(0, str(POST))
import epb_post  # noqa: E402
import epb_vtk  # noqa: E402

NP = main_np()
GROUND = pathlib.Path(sys.argv[sys.argv.index("--ground") + 1]).resolve()
MODE = sys.argv[1]
MILESTONES = [0.45, 0.6]
SPEED = 0.4
CASE = {"scene": "tiny", "ground": GROUND, "speed": SPEED, "chamber_length": 0.25, "openings": 1,
        "milestones": MILESTONES, "last_milestone": 0.6, "mu_cond": 0.1, "python": sys.executable,
        "progress": 100000}
POINT_ARRAYS = {"id": 1, "type": 1, "radius": 1, "conditioned": 1, "asleep": 1, "displacement": 3, "velocity": 3,
                "force": 3}
CELL_ARRAYS = {"machine": {"part": 1, "velocity": 3}, "forces": {"force": 1, "force_vector": 3, "id1": 1, "id2": 1}}


def drive():
    out = workdir("post_outputs") / "tunnel_mu0.1"
    out.mkdir()
    run(DECKS / "tunnel/in.tunnel", dict(CASE, out=out), np=NP, cwd=out, timeout=900)
    return out


def plane(x, z, scale):
    return np.c_[x, np.zeros_like(x), z] / scale


def expected_particles(p, c, lam):
    """What particles_<m>.vtp must hold, computed here from the dumps: the
    contact force summed per particle with bincount (epb_vtk uses add.at)."""
    idx = {int(i): k for k, i in enumerate(p["id"])}
    i = np.array([idx[int(a)] for a in c["id1"]])
    j = np.array([idx[int(b)] for b in c["id2"]])
    n = len(p["id"])
    fx = np.bincount(i, c["fx"], n) - np.bincount(j, c["fx"], n)
    fz = np.bincount(i, c["fz"], n) - np.bincount(j, c["fz"], n)
    return {"xyz": plane(p["x"], p["z"], lam), "id": p["id"], "type": p["type"], "radius": p["radius"] / lam,
            "conditioned": (p["type"] == 2).astype(float), "asleep": p["v_asleep_atom"],
            "displacement": plane(p["v_ux"], p["v_uz"], lam), "velocity": plane(p["vx"], p["vz"], 1.0),
            "force": plane(fx, fz, lam)}


def expected_machine_velocity(m, part):
    """x velocity [m/s] of a part at milestone m: the machine advances at
    SPEED until it stops at the last milestone; the still lining never moves."""
    return 0.0 if part == "lining" or m >= MILESTONES[-1] else SPEED


def worst(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b))) if a.size else 0.0


def vtk_files(out, sc):
    """Every file of the three series through VTK's XML reader, against the dumps."""
    lam = sc["lambda"]
    legacy = sorted(f.name for f in (out / "vtk").glob("*.vtk"))
    check(not legacy, "legacy .vtk files in vtk/", "none", legacy)
    for stem in ("particles", "machine", "forces"):
        sets = ET.parse(out / f"vtk/{stem}.pvd").getroot().findall("./Collection/DataSet")
        times = [float(d.get("timestep")) for d in sets]
        files = [d.get("file") for d in sets]
        check(times == MILESTONES, f"timesteps of vtk/{stem}.pvd (face position, prototype m)", MILESTONES, times)
        want = [f"{stem}_{m:g}.vtp" for m in MILESTONES]
        check(files == want, f"files of vtk/{stem}.pvd", want, files)
    for m in MILESTONES:
        p = epb_post.read_dump(out / f"field_{m:g}.dump")
        c = epb_post.read_contacts(out / f"contacts_{m:g}.dump")
        v = epb_vtk.read_vtk(out / f"vtk/particles_{m:g}.vtp")
        pd = v["point_data"]
        check(len(v["points"]) == len(p["id"]) and v["cells"] == len(p["id"]),
              f"points and vertex cells in particles_{m:g}.vtp", f"{len(p['id'])} each (the dump)",
              f"{len(v['points'])}, {v['cells']}")
        got = {k: (pd[k].shape[1] if pd[k].ndim == 2 else 1) for k in pd}
        check(got == POINT_ARRAYS, f"point arrays (components) of particles_{m:g}.vtp", POINT_ARRAYS, got)
        e = expected_particles(p, c, lam)
        for k, scale in (("xyz", 1.0), ("displacement", 1e-3), ("velocity", 1e-2), ("radius", 1e-3),
                         ("force", 1.0)):
            ref = e[k]
            err = worst(v["points"] if k == "xyz" else pd[k], ref)
            check(err <= 1e-9 * max(float(np.max(np.abs(ref))), scale),
                  f"largest |VTK - dump| of {k} at {m:g} (prototype units)", "<= 1e-9 relative", f"{err:.3g}")
        for k in ("id", "type", "conditioned", "asleep"):
            same = np.array_equal(pd[k], e[k])
            check(same, f"{k} in particles_{m:g}.vtp", "the dump's", "same" if same else "differs")
        check(int(pd["conditioned"].sum()) > 0, f"conditioned discs at {m:g}", "> 0", int(pd["conditioned"].sum()))
        # the sign of the force: the ground's discs away from the machine and
        # walls carry their weight through their contacts (net force up)
        x, z = v["points"][:, 0], v["points"][:, 2]
        weight = 2600 * np.pi * (pd["radius"] * lam) ** 2 * (98.1 / lam) / lam
        # (the ground is 4 m wide, prototype)
        far = ((z > 0.1) & (x > 0.15) & (x < 3.85) & (z < sc["surface_z"] / lam - 0.1)
               & (np.hypot(x - m, z - sc["axis_z"] / lam) > 2 * sc["diameter"] / lam))
        ratio = float(np.median(pd["force"][far, 2] / weight[far]))
        check(0.7 <= ratio <= 1.3, f"median vertical contact force / weight of {int(far.sum())} discs far from "
              f"the machine at {m:g}", "0.7 .. 1.3 (holding their weight)", f"{ratio:.3f}")
        check(abs(float(v["field_data"]["face_position"][0]) - m) < 1e-12, f"field data face_position of particles_{m:g}.vtp",
              m, float(v["field_data"]["face_position"][0]))
        check("prototype" in v["field_data"]["units"][0], "field data units", "'prototype ...'", v["field_data"]["units"][0][:40])

        mach = epb_vtk.read_vtk(out / f"vtk/machine_{m:g}.vtp")
        cd = mach["cell_data"]
        got = {k: (cd[k].shape[1] if cd[k].ndim == 2 else 1) for k in cd}
        check(got == CELL_ARRAYS["machine"], f"cell arrays of machine_{m:g}.vtp", CELL_ARRAYS["machine"], got)
        names = mach["field_data"]["part_names"]
        check(names == list(epb_vtk.PARTS), "field data part_names", list(epb_vtk.PARTS), names)
        parts = sorted(set(cd["part"].tolist()))
        check(parts == [0, 1, 2, 3], f"part ids in machine_{m:g}.vtp", [0, 1, 2, 3], parts)
        cell_x = mach["points"][:, 0].reshape(-1, 3)
        head = cell_x[cd["part"] == 1]
        bulk = cell_x[cd["part"] == 2]
        check(abs(head.max() - m) < 1e-6 and abs(head.min() - m) < 1e-6, f"cutterhead x at {m:g} [prototype m]",
              f"{m} (the face)", f"{head.min():.9g} .. {head.max():.9g}")
        back = m - sc["chamber"] / lam
        check(abs(bulk.mean() - back) < 1e-6, f"bulkhead x at {m:g} [prototype m]", f"{back:.6g}", f"{bulk.mean():.9g}")
        for k, name in enumerate(epb_vtk.PARTS):
            vel = cd["velocity"][cd["part"] == k]
            want = expected_machine_velocity(m, name)
            check(np.all(vel[:, 0] == want) and np.all(vel[:, 1:] == 0), f"velocity of the {name} at {m:g} [m/s]",
                  f"({want:g}, 0, 0)", f"x {vel[:, 0].min():g} .. {vel[:, 0].max():g}")

        ch = epb_vtk.read_vtk(out / f"vtk/forces_{m:g}.vtp")
        cd = ch["cell_data"]
        got = {k: (cd[k].shape[1] if cd[k].ndim == 2 else 1) for k in cd}
        check(got == CELL_ARRAYS["forces"], f"cell arrays of forces_{m:g}.vtp", CELL_ARRAYS["forces"], got)
        check(ch["cells"] == len(c["x1"]), f"line cells in forces_{m:g}.vtp", f"{len(c['x1'])} (contacts)", ch["cells"])
        err = worst(cd["force"], np.hypot(c["fx"], c["fz"]) / lam) / float(np.max(np.hypot(c["fx"], c["fz"]) / lam))
        check(err <= 1e-12, f"force of forces_{m:g}.vtp against the dump / lambda, relative", "<= 1e-12", f"{err:.2g}")
        ends = ch["points"].reshape(-1, 2, 3)
        err = max(worst(ends[:, 0], plane(c["x1"], c["z1"], lam)), worst(ends[:, 1], plane(c["x2"], c["z2"], lam)))
        check(err <= 1e-9, f"line ends of forces_{m:g}.vtp against the contact positions / lambda [m]", "<= 1e-9",
              f"{err:.2g}")
        check(np.array_equal(cd["id1"], c["id1"]) and np.array_equal(cd["id2"], c["id2"]),
              f"id1, id2 of forces_{m:g}.vtp", "the dump's", "same")


def paraview(out, sc):
    """Every series opened by ParaView itself: pvbatch, offscreen."""
    pvbatch = shutil.which("pvbatch")
    check(pvbatch is not None, "pvbatch on PATH (Debian's paraview, python3-paraview; ./epb installs them)",
          "found", pvbatch)
    series = [str(out / f"vtk/{s}.pvd") for s in ("particles", "machine", "forces")]
    report = out / "paraview.json"
    p = subprocess.run([pvbatch, "--force-offscreen-rendering", str(pathlib.Path(__file__).with_name("pv_series.py")),
                        str(report), *series], capture_output=True, text=True, timeout=300)
    errors = [l for l in (p.stdout + p.stderr).splitlines() if "ERR|" in l or "Error" in l]
    check(p.returncode == 0 and not errors, "pvbatch on the three series", "exit 0, no reader error",
          f"exit {p.returncode}, {errors[:2]}")
    got = json.loads(report.read_text())
    lam = sc["lambda"]
    for path in series:
        r = got[path]
        stem = pathlib.Path(path).stem
        check(r["reader"] == "PVDReader", f"ParaView's reader of {stem}.pvd", "PVDReader", r["reader"])
        check(r["times"] == MILESTONES, f"timesteps ParaView reports for {stem}.pvd", MILESTONES, r["times"])
        for step in r["steps"]:
            m = step["time"]
            check(step["class"] == "vtkPolyData" and step["points"] > 0,
                  f"ParaView's dataset of {stem}.pvd at {m:g}", "vtkPolyData with points",
                  f"{step['class']} with {step.get('points')} points")
            if stem == "particles":
                check(step["point_arrays"] == POINT_ARRAYS, f"point arrays ParaView reads of {stem} at {m:g}",
                      POINT_ARRAYS, step["point_arrays"])
                p = epb_post.read_dump(out / f"field_{m:g}.dump")
                e = expected_particles(p, epb_post.read_contacts(out / f"contacts_{m:g}.dump"), lam)
                for k, s in step["point_samples"].items():
                    row = int(np.searchsorted(p["id"], s["id"][0]))
                    bad = [name for name in ("xyz", *POINT_ARRAYS)
                           if worst(s[name], np.atleast_1d(e[name][row])) > 1e-9 * max(1.0, float(np.max(np.abs(e[name][row]))))]
                    check(not bad, f"ParaView's values at particle id {s['id'][0]:.0f} ({stem} at {m:g})",
                          "the dump's, every array", bad or "all equal")
            else:
                want = CELL_ARRAYS[stem]
                check(step["cell_arrays"] == want, f"cell arrays ParaView reads of {stem} at {m:g}", want,
                      step["cell_arrays"])
                c = epb_post.read_contacts(out / f"contacts_{m:g}.dump") if stem == "forces" else None
                for k, s in step["cell_samples"].items():
                    k = int(k)
                    if stem == "machine":
                        name = epb_vtk.PARTS[int(s["part"][0])]
                        ref = {"velocity": [expected_machine_velocity(m, name), 0.0, 0.0]}
                    else:
                        ref = {"force": [np.hypot(c["fx"][k], c["fz"][k]) / lam],
                               "force_vector": [c["fx"][k] / lam, 0.0, c["fz"][k] / lam],
                               "id1": [c["id1"][k]], "id2": [c["id2"][k]]}
                    bad = [n for n, v in ref.items() if worst(s[n], v) > 1e-9 * max(1.0, float(np.max(np.abs(v))))]
                    check(not bad, f"ParaView's values of cell {k} ({stem} at {m:g})", "as written", bad or "all equal")


def pyvista_reads(out):
    """pyvista's PVDReader, where pyvista is installed (Debian 12 has no package)."""
    try:
        import pyvista
    except ImportError:
        print("note: pyvista is not importable here; its PVDReader was not tried", flush=True)
        return
    for stem, arrays in (("particles", POINT_ARRAYS), ("machine", CELL_ARRAYS["machine"]),
                         ("forces", CELL_ARRAYS["forces"])):
        reader = pyvista.PVDReader(str(out / f"vtk/{stem}.pvd"))
        check(list(reader.time_values) == MILESTONES, f"pyvista's times of {stem}.pvd", MILESTONES,
              list(reader.time_values))
        for t in reader.time_values:
            reader.set_active_time_value(t)
            mesh = reader.read()[0]
            names = set(mesh.point_data.keys()) | set(mesh.cell_data.keys())
            check(set(arrays) <= names, f"arrays pyvista reads of {stem} at {t:g}", sorted(arrays), sorted(names))


def vtk_mode():
    out = drive()
    sc = epb_post.read_scene(out)
    vtk_files(out, sc)
    paraview(out, sc)
    pyvista_reads(out)


def results_mode():
    out = drive()
    plots = out.parent / "plots"
    cmd = [sys.executable, str(POST / "tunnel_results.py"), str(out), "--out", str(plots)]
    p = subprocess.run(cmd + ["--milestone", "1.4"], capture_output=True, text=True)
    lines = p.stderr.strip().splitlines()
    check(p.returncode != 0 and len(lines) == 1 and "1.4" in lines[0] and "0.45, 0.6" in lines[0],
          "tunnel_results.py --milestone 1.4 on a case with 0.45 and 0.6", "refused in one line naming 0.45, 0.6",
          f"exit {p.returncode}, stderr {p.stderr.strip()[-300:]!r}")
    written = sorted(f.name for f in plots.glob("*.png"))
    check(not written, "plots written by the refused call", "none", written)
    p = subprocess.run(cmd + ["--milestone", "0.6"], capture_output=True, text=True)
    check(p.returncode == 0, "tunnel_results.py --milestone 0.6", "exit 0", f"{p.returncode} {p.stderr[-300:]}")
    for name in ("settlement_all.png", "settlement_mu0.1.png", "points_vertical.png", "points_horizontal.png",
                 "field_mu0.1.png", "forces_mu0.1.png"):
        check((plots / name).stat().st_size > 10000 if (plots / name).exists() else False, f"plot {name}",
              "written", "yes" if (plots / name).exists() else "missing")
    heads = {"settlement_all.csv": ["case", "x_over_d", "settlement_mm"],
             "settlement_mu0.1.csv": ["milestone_m", "x_over_d", "settlement_mm"],
             "points.csv": ["case", "face_m", "ax_mm", "az_mm", "bx_mm", "bz_mm", "cx_mm", "cz_mm"]}
    for name, head in heads.items():
        got = (plots / name).read_text().splitlines()
        check(got and got[0].split(",") == head and len(got) > 2, f"{name}: header and rows", ",".join(head),
              f"{got[0] if got else 'empty'} ({len(got) - 1} rows)")
    rows = epb_post.read_csv(plots / "settlement_all.csv")
    check(set(rows["case"]) == {"mu=0.1"}, "cases in settlement_all.csv", "mu=0.1", sorted(set(rows["case"])))
    sc = epb_post.read_scene(out)
    chains = epb_vtk.read_vtk(plots / "forces_mu0.1.vtp")
    c = epb_post.read_contacts(out / "contacts_0.6.dump")
    err = worst(chains["points"][0::2, 0], c["x1"] / sc["lambda"])
    check(chains["cells"] == len(c["x1"]) and err <= 1e-9, "forces_mu0.1.vtp: cells, x of the first ends",
          f"{len(c['x1'])}, prototype m (x1 / lambda)", f"{chains['cells']}, |error| {err:.2g}")
    # the ground's profile in prototype metres: band tops up to the surface
    prof = out.parent / "ground_profile"
    p = subprocess.run([sys.executable, str(POST / "ground_profile.py"), str(GROUND / "ground.dump"), "--out",
                        str(prof)], capture_output=True, text=True)
    check(p.returncode == 0, "ground_profile.py on the fixture's ground", "exit 0", f"{p.returncode} {p.stderr[-200:]}")
    g = epb_post.read_csv(epb_post.out_file(prof, ".csv"))
    top = float(g["z_top_proto_m"].max())
    surface = sc["surface_z"] / sc["lambda"]
    check(0.5 * surface < top < surface, "highest band top of ground_profile.csv [prototype m]",
          f"below the surface {surface:.3f} and above half of it", f"{top:.3f}")


if __name__ == "__main__":
    {"series": vtk_mode, "results": results_mode}[MODE]()
