# shellcheck shell=bash
# Shared by the job scripts of decks/cluster: where things are, and the
# restart chain.  Sourced, not run.
#   EPB_ROOT  the checkout (default: two folders above this file)
#   EPB_RUNS  where studies go (default: EPB_ROOT/runs)
#   EPB_NP    ranks per run (default: SLURM_NTASKS, else 1)
#   EPB_TUNNEL_VARS  deck variables of every case, NAME=VALUE ...
set -euo pipefail
EPB_ROOT="${EPB_ROOT:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
EPB_RUNS="${EPB_RUNS:-$EPB_ROOT/runs}"
EPB_NP="${EPB_NP:-${SLURM_NTASKS:-1}}"
EPB_EXE="${EPB_EXE:-$EPB_ROOT/build/liggghts-epb}"
PY="${PY:-/usr/bin/python3}"
# deck variables for every tunnel case, NAME=VALUE separated by spaces
# (e.g. "split=balanced"): post/run_demo.py --tunnel-var, for the cases and
# the report alike (a study is one set of variables)
tunnel_vars=()
for nv in ${EPB_TUNNEL_VARS:-}; do tunnel_vars+=(--tunnel-var "$nv"); done
# (arrays expand as ${a[@]+"${a[@]}"}: empty under set -u before bash 4.4 too)
test -x "$EPB_EXE" || { echo "epb cluster: no engine at $EPB_EXE (./epb build first)" >&2; exit 2; }

# the study folder of one realization, as post/run_demo.py names it
study_dir() {  # scene seed
  if [ "$2" = 1 ]; then echo "$EPB_RUNS/$1"; else echo "$EPB_RUNS/$1_seed$2"; fi
}

# mpirun as this job's user may run it: root (a container, a test cluster)
# needs Open MPI's --allow-run-as-root
mpirun_cmd=(mpirun)
if [ "$(id -u)" = 0 ]; then mpirun_cmd+=(--allow-run-as-root); fi

# On a failed run: the first ERROR line of the newest of the logs given
# (globs, e.g. the case's log.tunnel) into the job's output file, so that
# the chain's stop reads in one place (the jobs after it are cancelled:
# submit_study.sh gives them --kill-on-invalid-dep=yes).
job_failed() {  # exit-status log-glob ...
  local rc="$1" log line; shift
  log=$(ls -t "$@" 2>/dev/null | head -1 || true)
  line=$(grep -m1 '^ERROR' "$log" 2>/dev/null || true)
  echo "epb cluster: job ${SLURM_JOB_ID:-(no Slurm)} failed (exit $rc)${log:+; $log}: ${line:-no ERROR line in the log}" >&2
  exit "$rc"
}

# Run a command; when Slurm warns that the job's wall time is nearly over
# (sbatch --signal=B:USR1@SECONDS, set by submit_study.sh), stop it and put
# the job back in the queue: the next start resumes from the restart files
# the runs write (ground: one per layer; cases: every --restart-every steps).
# A requeued job keeps its id, so the jobs that depend on it still wait.
# The command runs in its own process group (setsid), so that the stop
# reaches every process under it (run_demo.py, its mpirun, the engines).
# EPB_LOGS (globs) are the logs job_failed reads when the command fails.
run_chained() {
  setsid "$@" &
  child=$!
  trap 'echo "epb cluster: wall time nearly over: stopping, requeue job ${SLURM_JOB_ID:-?}"
        kill -TERM -- "-$child" 2>/dev/null || true; wait "$child" || true
        if [ -n "${SLURM_JOB_ID:-}" ]; then scontrol requeue "$SLURM_JOB_ID"; fi
        exit 0' USR1
  local rc=0
  wait "$child" || rc=$?
  if [ "$rc" != 0 ]; then job_failed "$rc" ${EPB_LOGS:-}; fi
}
