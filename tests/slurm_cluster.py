#!/usr/bin/env python3
"""A one-node Slurm on localhost for the cluster test: munged with a key of
its own, slurmctld and slurmd (Slurm 22.05, Debian 12) as root, every file
(configuration, key, sockets, state, spool, logs) in one temporary folder,
the ports free ones.  What is missing of slurm-wlm and munge is installed
first through ./epb install (apt).

    with SlurmCluster() as c:           # starts the three, waits until the node is idle
        c.run(["sbatch", ...])          # Slurm's commands, SLURM_CONF pointing at this cluster
        c.jobs("123")                   # scontrol show job, one dict per job (array tasks too)
    # stopped on leaving, pass or fail: jobs cancelled, then slurmd,
    # slurmctld and munged by the process ids it started

    tests/slurm_cluster.py [-- COMMAND ...]   (a cluster for COMMAND, e.g. a shell, then stopped)

The configuration: proctrack/linuxproc, task/none, select/cons_tres on
cores, no accounting (finished jobs stay in `scontrol show job` for
MinJobAge, an hour), the node as `slurmd -C` describes this machine, one
partition.  Every wait is bounded; a daemon that does not come up stops
the start with its log's last lines.  The daemons get SIGTERM if this
process dies (PR_SET_PDEATHSIG), so none outlives it.
"""
import contextlib
import ctypes
import os
import pathlib
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
PACKAGES = ("slurm-wlm", "munge")
PROGRAMS = ("munged", "mungekey", "slurmctld", "slurmd", "sbatch", "scontrol", "sinfo", "squeue", "scancel")
FINAL = {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY", "BOOT_FAIL", "DEADLINE",
         "PREEMPTED"}


class Unavailable(RuntimeError):
    """No cluster can be made here (not root, or Slurm missing and not
    installable): the test skips."""


def ensure_installed():
    missing = [p for p in PROGRAMS if not shutil.which(p, path=os.environ.get("PATH", "") + ":/usr/sbin:/sbin")]
    if not missing:
        return
    if os.geteuid() != 0:
        raise Unavailable(f"Slurm programs missing ({' '.join(missing)}) and not root to install "
                          f"{' '.join(PACKAGES)}")
    print(f"slurm_cluster: {' '.join(missing)} missing: ./epb install {' '.join(PACKAGES)}", flush=True)
    p = subprocess.run([str(ROOT / "epb"), "install", *PACKAGES], capture_output=True, text=True, timeout=900)
    if p.returncode != 0:
        raise Unavailable(f"./epb install {' '.join(PACKAGES)} failed ({p.returncode}): {p.stderr.strip()[-300:]}")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _die_with_parent():
    """In the daemon's child before exec: SIGTERM when this process dies."""
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG


def parse_record(line):
    """One line of `scontrol show ... -o` as {key: value}."""
    out, key = {}, None
    for word in line.split():
        if "=" in word and not word.startswith("="):
            key, value = word.split("=", 1)
            out[key] = value
        elif key:  # a value with spaces (e.g. Command=... args)
            out[key] += " " + word
    return out


class SlurmCluster:
    def __init__(self, start_timeout=120, keep=False):
        self.start_timeout = start_timeout
        self.keep = keep or bool(os.environ.get("EPB_KEEP"))
        self.procs = {}
        self.dir = None

    # -- start ---------------------------------------------------------------
    def __enter__(self):
        try:
            self.start()
        except BaseException:
            self.stop(failed=True)
            raise
        return self

    def __exit__(self, kind, value, tb):
        self.stop(failed=kind is not None)
        return False

    def start(self):
        if os.geteuid() != 0:
            raise Unavailable("the test cluster runs slurmd and slurmctld as root; not root here")
        ensure_installed()
        d = self.dir = pathlib.Path(tempfile.mkdtemp(prefix="epb_slurm_"))
        d.chmod(0o755)  # munged wants its socket's folder open to all
        for sub in ("state", "spool"):
            (d / sub).mkdir()
        self.conf = d / "slurm.conf"
        self.socket = d / "munge.sock"
        self.env = dict(os.environ, SLURM_CONF=str(self.conf))
        self.env.pop("SLURM_JOB_ID", None)
        key = d / "munge.key"
        subprocess.run(["mungekey", "--create", f"--keyfile={key}"], check=True, capture_output=True, timeout=30)
        key.chmod(0o600)
        self._daemon("munged", ["munged", "-F", f"--socket={self.socket}", f"--key-file={key}",
                                f"--log-file={d / 'munged.log'}", f"--pid-file={d / 'munged.pid'}",
                                f"--seed-file={d / 'munged.seed'}"], d / "munged.log")
        self._wait("munged: a credential made and read back", self._munge_ok, d / "munged.log", 30)
        self.conf.write_text(self.config())
        self._daemon("slurmctld", ["slurmctld", "-D", "-i", "-f", str(self.conf)], d / "slurmctld.log")
        self._wait("slurmctld: scontrol ping answers UP", self._ctld_up, d / "slurmctld.log", 60)
        self._daemon("slurmd", ["slurmd", "-D", "-f", str(self.conf), "-N", "localhost"], d / "slurmd.log")
        self._wait("the node idle in sinfo", self._node_idle, d / "slurmd.log", 60)
        print(f"slurm_cluster: munged, slurmctld, slurmd up (pids {self.procs['munged'].pid}, "
              f"{self.procs['slurmctld'].pid}, {self.procs['slurmd'].pid}); SLURM_CONF={self.conf}", flush=True)

    def config(self):
        """slurm.conf: this machine as one node (slurmd -C) on localhost."""
        node = subprocess.run(["slurmd", "-C"], capture_output=True, text=True, timeout=30, check=True).stdout
        words = [w for w in node.split("\n")[0].split() if not w.startswith(("NodeName=", "RealMemory="))]
        self.cpus = int(next(w for w in words if w.startswith("CPUs=")).split("=")[1])
        d = self.dir
        return "\n".join([
            "# a one-node cluster on localhost for epb-dem's cluster test (tests/slurm_cluster.py)",
            "ClusterName=epbtest",
            "SlurmctldHost=localhost",
            f"SlurmctldPort={free_port()}",
            f"SlurmdPort={free_port()}",
            "SlurmUser=root",
            "SlurmdUser=root",
            "AuthType=auth/munge",
            "CredType=cred/munge",
            f"AuthInfo=socket={self.socket}",
            f"StateSaveLocation={d / 'state'}",
            f"SlurmdSpoolDir={d / 'spool'}",
            f"SlurmctldPidFile={d / 'slurmctld.pid'}",
            f"SlurmdPidFile={d / 'slurmd.pid'}",
            f"SlurmctldLogFile={d / 'slurmctld.log'}",
            f"SlurmdLogFile={d / 'slurmd.log'}",
            "SlurmctldDebug=info",
            "SlurmdDebug=info",
            "ProctrackType=proctrack/linuxproc",
            "TaskPlugin=task/none",
            "SelectType=select/cons_tres",
            "SelectTypeParameters=CR_Core",
            "SchedulerType=sched/backfill",
            "SchedulerParameters=sched_interval=2",
            "JobAcctGatherType=jobacct_gather/none",
            "AccountingStorageType=accounting_storage/none",
            "JobCompType=jobcomp/none",
            "MpiDefault=none",
            "SwitchType=switch/none",
            "ReturnToService=2",
            # finished jobs stay in scontrol show job for an hour (no accounting)
            "MinJobAge=3600",
            "KillWait=5",
            "InactiveLimit=0",
            "SlurmctldTimeout=30",
            "SlurmdTimeout=60",
            f"NodeName=localhost NodeAddr=127.0.0.1 {' '.join(words)} State=UNKNOWN",
            "PartitionName=epb Nodes=localhost Default=YES MaxTime=INFINITE State=UP",
            ""])

    def _daemon(self, name, cmd, log):
        out = open(self.dir / f"{name}.out", "w")
        self.procs[name] = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, env=self.env,
                                            preexec_fn=_die_with_parent)
        out.close()

    def _wait(self, what, ok, log, timeout):
        end = time.time() + timeout
        while time.time() < end:
            for name, p in self.procs.items():
                if p.poll() is not None:
                    raise RuntimeError(f"slurm_cluster: {name} exited ({p.returncode}) while waiting for {what}:\n"
                                       + self.tail(name))
            if ok():
                return
            time.sleep(0.5)
        raise RuntimeError(f"slurm_cluster: no {what} after {timeout} s:\n" + self.tail(log.stem))

    def tail(self, name, n=15):
        text = ""
        for f in (self.dir / f"{name}.log", self.dir / f"{name}.out"):
            if f.exists():
                text += f"--- {f}\n" + "\n".join(f.read_text(errors="replace").splitlines()[-n:]) + "\n"
        return text

    def _munge_ok(self):
        enc = subprocess.run(["munge", "-n", "-S", str(self.socket)], capture_output=True, timeout=10)
        if enc.returncode != 0:
            return False
        dec = subprocess.run(["unmunge", "-S", str(self.socket)], input=enc.stdout, capture_output=True, timeout=10)
        return dec.returncode == 0

    def _ctld_up(self):
        p = self.run(["scontrol", "ping"], timeout=10)
        return p.returncode == 0 and "UP" in p.stdout

    def _node_idle(self):
        p = self.run(["sinfo", "-h", "-N", "-o", "%T"], timeout=10)
        return p.returncode == 0 and p.stdout.strip() == "idle"

    # -- use -----------------------------------------------------------------
    def run(self, cmd, timeout=60, **kw):
        """A command with this cluster's SLURM_CONF (text output captured)."""
        return subprocess.run(cmd, env=kw.pop("env", self.env), capture_output=True, text=True, timeout=timeout, **kw)

    def jobs(self, jobid):
        """`scontrol show job -o JOBID`: one dict per job (an array's every
        task), [] once Slurm has forgotten it."""
        p = self.run(["scontrol", "show", "job", "-o", str(jobid)], timeout=30)
        if p.returncode != 0:
            return []
        return [parse_record(line) for line in p.stdout.splitlines() if line.strip()]

    def wait_final(self, jobids, timeout, poll=2.0, on_poll=None):
        """Wait until every job of jobids (arrays included) is in a final
        state; returns {JobId: record}.  on_poll(records) is called at each
        look (the test's fault goes there)."""
        end = time.time() + timeout
        while True:
            records = [r for j in jobids for r in self.jobs(j)]
            if on_poll:
                on_poll(records)
            if records and all(r.get("JobState") in FINAL for r in records):
                return {r["JobId"]: r for r in records}
            if time.time() > end:
                states = ", ".join(f"{r.get('JobId')}({r.get('ArrayTaskId', '-')}) {r.get('JobState')}"
                                   for r in records)
                raise TimeoutError(f"jobs not finished after {timeout} s: {states}")
            time.sleep(poll)

    # -- stop ----------------------------------------------------------------
    def cluster_pids(self):
        """Processes of this cluster's jobs that may outlive slurmd (a job's
        slurmstepd and what it started carry this SLURM_CONF)."""
        want = f"SLURM_CONF={self.conf}".encode()
        own = {p.pid for p in self.procs.values()} | {os.getpid()}
        pids = []
        for env in pathlib.Path("/proc").glob("[0-9]*/environ"):
            try:
                if want in env.read_bytes().split(b"\0") and int(env.parent.name) not in own:
                    pids.append(int(env.parent.name))
            except OSError:
                continue
        return pids

    def stop(self, failed=False):
        if self.dir is None:
            return
        if self.procs.get("slurmctld") and self.procs["slurmctld"].poll() is None:
            with contextlib.suppress(Exception):
                ids = self.run(["squeue", "-h", "-o", "%A"], timeout=20).stdout.split()
                if ids:
                    self.run(["scancel", "--full", *ids], timeout=20)
                    end = time.time() + 30
                    while time.time() < end and self.run(["squeue", "-h", "-t", "R,CG", "-o", "%A"],
                                                         timeout=20).stdout.split():
                        time.sleep(1)
        for name in ("slurmd", "slurmctld", "munged"):
            p = self.procs.get(name)
            if p is None or p.poll() is not None:
                continue
            p.terminate()
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=10)
        for pid in self.cluster_pids():
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)
        print(f"slurm_cluster: stopped ({', '.join(f'{n} {p.pid}' for n, p in self.procs.items())})", flush=True)
        if failed or self.keep:
            print(f"slurm_cluster: its files kept in {self.dir}", flush=True)
        else:
            shutil.rmtree(self.dir, ignore_errors=True)
        self.dir = None


def stop_on_signals():
    """SIGTERM and SIGINT end the process through SystemExit, so that a
    cluster's `with` block stops its daemons (ctest's timeout sends SIGTERM
    first)."""
    def handler(signum, frame):
        raise SystemExit(f"stopped by signal {signum}")
    signal.signal(signal.SIGTERM, handler)
    signal.signal(signal.SIGINT, handler)


def main():
    stop_on_signals()
    cmd = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [os.environ.get("SHELL", "/bin/sh")]
    try:
        with SlurmCluster() as c:
            rc = subprocess.run(cmd, env=c.env).returncode
    except Unavailable as e:
        sys.exit(f"slurm_cluster: {e}")
    sys.exit(rc)


if __name__ == "__main__":
    main()
