#!/usr/bin/env bash
# The study's calibration (first realization only) and report, once every
# case is done (post/run_demo.py finds them finished and skips them).
#   sbatch -n RANKS decks/cluster/report.sbatch SCENE SEED [MILESTONES]
#SBATCH --job-name=epb-report
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" 2>/dev/null || source "${EPB_ROOT:?set EPB_ROOT}/decks/cluster/common.sh"
scene="${1:?scene}"; seed="${2:-1}"; milestones="${3:-0.9,1.4,1.9,3.4}"
calibration=--calibration; [ "$seed" = 1 ] || calibration=
"$PY" "$EPB_ROOT/post/run_demo.py" --exe "$EPB_EXE" --runs "$EPB_RUNS" --scene "$scene" --seed "$seed" \
  --cases 0.5,0.3,0.1,0 --milestones "$milestones" ${tunnel_vars[@]+"${tunnel_vars[@]}"} --np 1 --side-by-side "$EPB_NP" --report $calibration
