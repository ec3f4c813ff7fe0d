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

# Run a command; when Slurm warns that the job's wall time is nearly over
# (sbatch --signal=B:USR1@SECONDS, set by submit_study.sh), stop it and put
# the job back in the queue: the next start resumes from the restart files
# the runs write (ground: one per layer; cases: every --restart-every steps).
# A requeued job keeps its id, so the jobs that depend on it still wait.
# The command runs in its own process group (setsid), so that the stop
# reaches every process under it (run_demo.py, its mpirun, the engines).
run_chained() {
  setsid "$@" &
  child=$!
  trap 'echo "epb cluster: wall time nearly over: stopping, requeue job ${SLURM_JOB_ID:-?}"
        kill -TERM -- "-$child" 2>/dev/null || true; wait "$child" || true
        if [ -n "${SLURM_JOB_ID:-}" ]; then scontrol requeue "$SLURM_JOB_ID"; fi
        exit 0' USR1
  wait "$child"
}
