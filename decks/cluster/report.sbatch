#!/usr/bin/env bash
# The study's calibration (first realization only) and report, once every
# case is done (post/run_demo.py finds them finished and skips them).
#   sbatch -n RANKS decks/cluster/report.sbatch SCENE SEED [MILESTONES]
#SBATCH --job-name=epb-report
source "$(dirname "${BASH_SOURCE[0]}")/common.sh" 2>/dev/null || source "${EPB_ROOT:?set EPB_ROOT}/decks/cluster/common.sh"
scene="${1:?scene}"; seed="${2:-1}"; milestones="${3:-0.9,1.4,1.9,3.4}"
# EPB_CALIBRATION yes|no: the shear and slump tests (default: yes for seed 1)
calibration=--calibration; [ "$seed" = 1 ] || calibration=
case "${EPB_CALIBRATION:-}" in
  yes) calibration=--calibration ;; no) calibration= ;; "") ;;
  *) echo "epb cluster: EPB_CALIBRATION must be yes or no, got '$EPB_CALIBRATION'" >&2; exit 2 ;;
esac
study="$(study_dir "$scene" "$seed")"
EPB_LOGS="$study/tunnel_mu*/log.tunnel $study/calibration/*/log.* $study/ground/log.ground*"
run_chained "$PY" "$EPB_ROOT/post/run_demo.py" --exe "$EPB_EXE" --runs "$EPB_RUNS" --scene "$scene" --seed "$seed" \
  --cases 0.5,0.3,0.1,0 --milestones "$milestones" ${tunnel_vars[@]+"${tunnel_vars[@]}"} --np 1 --side-by-side "$EPB_NP" --report $calibration
