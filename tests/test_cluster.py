#!/usr/bin/env python3
"""decks/cluster/ (the study as Slurm jobs) under a real Slurm.

errors (no Slurm needed): decks/cluster/submit_study.sh
  - with no sbatch on PATH says so in one line, exit 2;
  - with sbatch but no controller that answers (SLURM_CONF naming none)
    says so in one line, exit 2 (when Slurm's programs are installed);
  - refuses a scene the decks do not have, bad milestones, a bad seed, in
    one line each, before anything is queued (an sbatch on PATH that
    records its calls is never called).

slurm (label cluster; tests/slurm_cluster.py: a one-node Slurm on
localhost, as root): the tiny study, `submit_study.sh tiny 1 2`: the
ground, the four cases as an array after it, each case on 2 MPI ranks
inside its allocation (post/run_demo.py's mpirun), the report after them.
While case 1 (friction 0.3) runs, past its first periodic restart, it is
requeued (`scontrol requeue`, a hard stop); case 2 (friction 0.1) gets the
wall-time warning (USR1 to its batch shell, as --signal=B:USR1@600 sends:
it stops its run and requeues itself).  Slurm holds a requeued job two
minutes; the test lets each start at once (scontrol update StartTime=now).
Checked: every job COMPLETED, cases 1 and 2 started twice and resumed from
a restart, every case at its last milestone, the report written, and case
1's history.csv equal, row for row and digit for digit, with one header, to
the same case run straight through on 2 ranks outside Slurm.  Then the
refusal of an unknown scene with Slurm up (nothing queued), and a chain
whose cases fail (deck variable speed=0): each case FAILED with its log's
ERROR line in its output file, the report cancelled, not run.

  test_cluster.py errors
  test_cluster.py slurm [--seed S]
"""
import os
import random
import re
import shutil
import subprocess
import sys
import time

from epb_testlib import EXE, POST, ROOT, check, workdir

SUBMIT = ROOT / "decks/cluster/submit_study.sh"
MODE = sys.argv[1] if len(sys.argv) > 1 else "errors"
# the tiny study kept short: two milestones 0.03 and 0.06 m past the launch
# at 0.3 m (8 100 steps), the fast drive of the tunnel tests, restarts every
# 1500 steps, no calibration
MILESTONES = "0.33,0.36"
EVERY = "1500"
STUDY_ENV = {"EPB_MILESTONES": MILESTONES, "EPB_RESTART_EVERY": EVERY,
             "EPB_TUNNEL_VARS": "speed=0.4 chamber_length=0.25", "EPB_CALIBRATION": "no", "EPB_EXE": EXE}
FRICTIONS = ("0.5", "0.3", "0.1", "0")


def submit(args, env, timeout=120):
    p = subprocess.run([shutil.which("bash"), str(SUBMIT), *args], env=env, capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr.strip().splitlines()


def one_line_refusal(what, rc, err, want):
    check(rc == 2 and len(err) == 1 and want in err[0], what, f"exit 2, one line with '{want}'", f"exit {rc}: {err}")


def errors():
    tmp = workdir("cluster_errors")
    # a PATH with the shell's helpers and no Slurm
    bare = tmp / "bin"
    bare.mkdir()
    for tool in ("dirname", "env", "ls", "sed", "tr", "head", "timeout", "mkdir"):
        (bare / tool).symlink_to(shutil.which(tool))
    env = dict(os.environ, PATH=str(bare), EPB_RUNS=str(tmp / "runs"))
    rc, _, err = submit(["tiny", "1", "2"], env)
    one_line_refusal("submit_study.sh without Slurm", rc, err, "no Slurm here (no sbatch on PATH)")
    if shutil.which("sinfo"):
        # a configuration naming a controller that is not there (a port no
        # one listens on): Slurm's client gives up after about 10 s
        from slurm_cluster import free_port
        conf = tmp / "slurm.conf"
        conf.write_text(f"ClusterName=none\nSlurmctldHost=localhost\nSlurmctldPort={free_port()}\n"
                        f"AuthType=auth/munge\nAuthInfo=socket={tmp}/no_munge.sock\n"
                        "NodeName=localhost CPUs=1\nPartitionName=p Nodes=localhost\n")
        env = dict(os.environ, SLURM_CONF=str(conf), EPB_RUNS=str(tmp / "runs"))
        rc, _, err = submit(["tiny", "1", "2"], env)
        one_line_refusal("submit_study.sh with Slurm's programs and no controller", rc, err,
                         "no Slurm controller answers")
    # an sbatch that records its calls: the refusals come before any
    fake = tmp / "fake"
    fake.mkdir()
    calls = tmp / "sbatch_calls.txt"
    for tool in ("sbatch", "sinfo", "scancel"):
        (fake / tool).write_text(f"#!/bin/sh\necho {tool} \"$@\" >> {calls}\necho 1\n")
        (fake / tool).chmod(0o755)
    env = dict(os.environ, PATH=f"{fake}:{os.environ['PATH']}", EPB_RUNS=str(tmp / "runs"))
    rc, _, err = submit(["huge", "1", "2"], env)
    one_line_refusal("submit_study.sh with scene 'huge'", rc, err, "no scene 'huge'")
    check("tiny" in err[0] and "paper" in err[0], "the refusal of scene 'huge' lists the scenes",
          "tiny ... paper", err[0])
    rc, _, err = submit(["tiny", "0", "2"], env)
    one_line_refusal("submit_study.sh with seed 0", rc, err, "seed and ranks must be integers >= 1")
    rc, _, err = submit(["tiny", "1", "2"], dict(env, EPB_MILESTONES="0.9;1.4"))
    one_line_refusal("submit_study.sh with EPB_MILESTONES '0.9;1.4'", rc, err, "EPB_MILESTONES must be numbers")
    rc, _, err = submit(["tiny", "1", "2"], dict(env, EPB_CALIBRATION="maybe"))
    one_line_refusal("submit_study.sh with EPB_CALIBRATION 'maybe'", rc, err, "EPB_CALIBRATION must be yes or no")
    queued = calls.read_text() if calls.exists() else ""
    check("sbatch" not in queued, "sbatch calls made by the refused submissions", "none", queued.strip() or "none")
    # the stand-in Slurm takes a valid submission: three sbatch calls, in
    # order, with the chain's dependencies and the study's output folder
    rc, out, err = submit(["tiny", "2", "2"], env)
    lines = calls.read_text().splitlines() if calls.exists() else []
    sb = [l for l in lines if l.startswith("sbatch ")]
    check(rc == 0 and len(sb) == 3, "sbatch calls of a valid submission (stand-in sbatch)", 3,
          len(sb) if rc == 0 else f"exit {rc}: {sb} {err}")
    check("--dependency=afterok:1" in sb[1] and "--array=0-3" in sb[1] and "--dependency=afterok:1" in sb[2],
          "the array after the ground, the report after the array", "afterok:1 on both", "yes")
    n = sum("--kill-on-invalid-dep=yes" in l for l in sb)
    check(n == 3, "sbatch calls with --kill-on-invalid-dep=yes (a failed job stops the chain)", 3, n)
    n = sum(f"{tmp}/runs/tiny_seed2/slurm/" in l for l in sb)
    check(n == 3, "sbatch calls whose output files go to the study's slurm/ folder", 3, n)


# -- the cluster ---------------------------------------------------------------

def study_dir(runs):
    return runs / "tiny"


def rows_of(path):
    return path.read_text().count("\n") - 1 if path.exists() else 0


class Faults:
    """The two faults, each sent once while its case runs past its first
    periodic restart and a seeded number of history rows."""

    def __init__(self, cluster, runs, seed):
        self.c, self.runs = cluster, runs
        rng = random.Random(seed)
        # case 1: scontrol requeue; case 2: the wall-time warning
        self.todo = {"1": ("requeue", rng.randint(3, 8)), "2": ("usr1", rng.randint(3, 8))}
        self.done, self.released = {}, set()
        self.log = []

    def __call__(self, records):
        for r in records:
            task = r.get("ArrayTaskId")
            if task in self.todo and task not in self.done and r.get("JobState") == "RUNNING":
                out = study_dir(self.runs) / f"tunnel_mu{FRICTIONS[int(task)]}"
                kind, rows = self.todo[task]
                restarts = list(out.glob("tunnel_[ab].restart"))
                if restarts and rows_of(out / "history.csv") >= rows:
                    jid = r["JobId"]
                    if kind == "requeue":
                        p = self.c.run(["scontrol", "requeue", jid])
                    else:
                        p = self.c.run(["scancel", "--batch", "--signal=USR1", jid])
                    n = rows_of(out / "history.csv")
                    self.done[task] = (kind, jid, n)
                    self.log.append(f"case {task} (job {jid}): {kind} at {n} history rows, restarts "
                                    f"{sorted(f.name for f in restarts)} -> exit {p.returncode} {p.stderr.strip()}")
                    print("fault:", self.log[-1], flush=True)
            # a requeued job is held two minutes (Slurm's own delay): start it now
            if (task in self.done and task not in self.released and r.get("JobState") == "PENDING"
                    and r.get("Reason") == "BeginTime"):
                p = self.c.run(["scontrol", "update", f"JobId={r['JobId']}", "StartTime=now"])
                self.released.add(task)
                print(f"fault: case {task} released at once (StartTime=now): exit {p.returncode}", flush=True)


def chain_ids(out):
    m = re.search(r"ground (\d+), cases (\d+) \(array 0-3\), report (\d+)", out)
    return m.groups() if m else None


def slurm_test():
    from slurm_cluster import SlurmCluster, Unavailable, stop_on_signals
    stop_on_signals()
    seed = int(sys.argv[sys.argv.index("--seed") + 1]) if "--seed" in sys.argv else 1
    t0 = time.time()
    tmp = workdir("cluster")
    runs = tmp / "runs"
    try:
        cluster = SlurmCluster()
        cluster.__enter__()
    except Unavailable as e:
        print(f"skipped: {e}")
        sys.exit(77)
    try:
        env = dict(cluster.env, EPB_RUNS=str(runs), **STUDY_ENV)
        print(f"cluster up after {time.time() - t0:.0f} s", flush=True)
        rc, out, err = submit(["tiny", "1", "2"], env)
        check(rc == 0, "submit_study.sh tiny 1 2: exit status", 0, rc if rc == 0 else f"{rc}: {err}")
        ids = chain_ids(out)
        check(ids is not None, "the submission's job ids (ground, cases, report)", "three ids", out.strip())
        g, c, r = ids
        faults = Faults(cluster, runs, seed)
        final = cluster.wait_final([g, c, r], timeout=480, poll=1.0, on_poll=faults)
        print(f"chain finished after {time.time() - t0:.0f} s", flush=True)
        states = {f"{j['JobName']}[{j.get('ArrayTaskId', '-')}]": j["JobState"] for j in final.values()}
        check(len(states) == 6 and set(states.values()) == {"COMPLETED"}, "the chain's jobs (ground, 4 cases, report)",
              "6, every one COMPLETED", states)
        check(sorted(faults.done) == ["1", "2"], "faults sent (case 1 requeued, case 2 warned of its wall time)",
              "both", faults.log)
        slurm_out = study_dir(runs) / "slurm"
        for task in ("1", "2"):
            rec = next(j for j in final.values() if j.get("ArrayTaskId") == task)
            check(rec.get("Restarts") == "1", f"starts of case {task} after its fault (Restarts)", 1, rec.get("Restarts"))
            text = (slurm_out / f"epb-case-tiny-1-{c}_{task}.out").read_text()
            m = re.search(r"resumes from (\S+)", text)
            check(m is not None and "tunnel_" in m.group(1), f"case {task}'s second start resumes from a restart",
                  "a 'resumes from .../tunnel_*.restart' line in its output", m.group(1) if m else text[-400:])
        text = (slurm_out / f"epb-case-tiny-1-{c}_2.out").read_text()
        check("wall time nearly over: stopping, requeue job" in text, "case 2 stopped and requeued itself on USR1",
              "the chain's line in its output", "found" if "wall time nearly over" in text else text[-300:])
        # the ground and each case on the job's 2 ranks (mpirun in the allocation)
        logs = [study_dir(runs) / "ground/log.ground", *(study_dir(runs) / f"tunnel_mu{mu}/log.tunnel" for mu in FRICTIONS)]
        procs = {f.parent.name: sorted(set(re.findall(r"Loop time of \S+ on (\d+) procs", f.read_text())))
                 for f in logs}
        check(all(v == ["2"] for v in procs.values()), "ranks of the ground's and the cases' runs (their logs)",
              "2 everywhere", procs)
        last = MILESTONES.split(",")[-1]
        for mu in FRICTIONS:
            case = study_dir(runs) / f"tunnel_mu{mu}"
            hist = case / "history.csv"
            faces = [float(l.split(",")[0]) for l in hist.read_text().splitlines()[1:]] if hist.exists() else [0]
            ok = (case / f"field_{last}.dump").exists() and (case / "tunnel_end.restart").exists()
            check(ok and abs(faces[-1] - float(last)) <= 0.01, f"case {mu} at its last milestone {last} m",
                  f"field_{last}.dump, tunnel_end.restart, last face {last} +/- 0.01", f"{faces[-1]:.4f}")
        report = study_dir(runs) / "report/report.md"
        check(report.exists() and report.stat().st_size > 0, "the study report", "written", report)

        # case 1 straight through on 2 ranks, outside Slurm, as case.sbatch runs it
        ref = tmp / "straight"
        (ref / "tiny").mkdir(parents=True)
        (ref / "tiny/ground").symlink_to(study_dir(runs) / "ground")
        cmd = [sys.executable, str(POST / "run_demo.py"), "--exe", EXE, "--runs", str(ref), "--scene", "tiny",
               "--seed", "1", "--cases", "0.3", "--milestones", MILESTONES, "--tunnel-var", "speed=0.4",
               "--tunnel-var", "chamber_length=0.25", "--np", "2", "--restart-every", EVERY, "--no-plots"]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        check(p.returncode == 0, "case 0.3 straight through: exit status", 0,
              p.returncode if p.returncode == 0 else (p.stdout + p.stderr)[-400:])
        a = (ref / "tiny/tunnel_mu0.3/history.csv").read_text()
        b = (study_dir(runs) / "tunnel_mu0.3/history.csv").read_text()
        la, lb = a.splitlines(), b.splitlines()
        diff = next((i for i, (x, y) in enumerate(zip(la, lb)) if x != y), None)
        check(b.count("face_proto,") == 1, "header lines in the requeued case's history.csv", 1, b.count("face_proto,"))
        check(a == b, "the requeued case's history.csv against the straight run's (2 ranks)",
              f"identical, {len(la)} lines", "identical" if a == b else
              f"{len(lb)} lines, first difference at line {diff}: {lb[diff] if diff is not None else '(length)'}")
        print(f"straight case done after {time.time() - t0:.0f} s", flush=True)

        # an unknown scene with Slurm up: refused, nothing queued
        rc, _, err = submit(["huge", "1", "2"], env)
        one_line_refusal("submit_study.sh with scene 'huge', Slurm up", rc, err, "no scene 'huge'")
        queued = cluster.run(["squeue", "-h", "-o", "%A"]).stdout.split()
        check(not queued, "jobs queued after the refusal", "none", queued)

        # a chain whose cases fail: their output files end with the ERROR
        # line, the report is cancelled (the ground exists: done at once)
        fail_runs = tmp / "runs_fail"
        (fail_runs / "tiny").mkdir(parents=True)
        (fail_runs / "tiny/ground").symlink_to(study_dir(runs) / "ground")
        rc, out, err = submit(["tiny", "1", "2"], dict(env, EPB_RUNS=str(fail_runs), EPB_TUNNEL_VARS="speed=0"))
        check(rc == 0, "the failing chain's submission", 0, f"{rc}: {err}")
        g2, c2, r2 = chain_ids(out)
        final = cluster.wait_final([g2, c2, r2], timeout=120, poll=1.0)
        by = {(j["JobName"], j.get("ArrayTaskId", "-")): j for j in final.values()}
        cases = [by[("epb-case-tiny-1", t)]["JobState"] if ("epb-case-tiny-1", t) in by else "?" for t in "0123"]
        check(set(cases) == {"FAILED"}, "the failing chain's cases", "FAILED x 4", cases)
        rep = by.get(("epb-report-tiny-1", "-"), {})
        check(rep.get("JobState") == "CANCELLED" and rep.get("RunTime") == "00:00:00",
              "the failing chain's report", "CANCELLED without running (its dependency failed)",
              f"{rep.get('JobState')} {rep.get('Reason')} run {rep.get('RunTime')}")
        want = "ERROR: deck tunnel: 'speed' must be > 0, got '0'"
        text = (fail_runs / "tiny/slurm" / f"epb-case-tiny-1-{c2}_0.out").read_text()
        line = next((l for l in text.splitlines() if l.startswith("epb cluster: job")), "")
        check(want in line and "log.tunnel" in line, "the failed case's output file: the chain's failure line",
              f"'epb cluster: job ... failed ...log.tunnel: {want}'", line or text[-300:])
        print(f"cluster test done after {time.time() - t0:.0f} s", flush=True)
    except BaseException:
        cluster.__exit__(*sys.exc_info())
        raise
    cluster.__exit__(None, None, None)


if __name__ == "__main__":
    if MODE == "errors":
        errors()
    elif MODE == "slurm":
        slurm_test()
    else:
        sys.exit(f"test_cluster.py: unknown mode '{MODE}' (errors, slurm)")
