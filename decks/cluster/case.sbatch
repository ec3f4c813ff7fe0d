#!/usr/bin/env bash
# One conditioning case of a study (post/run_demo.py --cases MU): an array
# job, one case per task (task 0..3: friction 0.5, 0.3, 0.1, 0); a task cut
# short by its wall time resumes from the case's newest restart file.
#   sbatch -n RANKS --array=0-3 decks/cluster/case.sbatch SCENE SEED [MILESTONES]
#   bash decks/cluster/case.sbatch SCENE SEED [MILESTONES]   (no array: every case, one after another)
#SBATCH --job-name=epb-case
#SBATCH --requeue
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" 2>/dev/null || source "${EPB_ROOT:?set EPB_ROOT}/decks/cluster/common.sh"
scene="${1:?scene}"; seed="${2:-1}"; milestones="${3:-0.9,1.4,1.9,3.4}"
frictions=(0.5 0.3 0.1 0)
study="$(study_dir "$scene" "$seed")"
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  cases="${frictions[$SLURM_ARRAY_TASK_ID]}"; EPB_LOGS="$study/tunnel_mu$cases/log.tunnel"
else
  cases=0.5,0.3,0.1,0; EPB_LOGS="$study/tunnel_mu*/log.tunnel"
fi
test -f "$study/ground/ground.restart" \
  || { echo "epb cluster: no ground for scene $scene seed $seed (decks/cluster/ground.sbatch first)" >&2; exit 2; }
run_chained "$PY" "$EPB_ROOT/post/run_demo.py" --exe "$EPB_EXE" --runs "$EPB_RUNS" --scene "$scene" --seed "$seed" \
  --cases "$cases" --milestones "$milestones" ${tunnel_vars[@]+"${tunnel_vars[@]}"} --np "$EPB_NP" --restart-every "${EPB_RESTART_EVERY:-20000}" \
  --no-plots
