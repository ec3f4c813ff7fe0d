#!/usr/bin/env bash
# Submit one realization of the study to Slurm: the ground, then the four
# cases as an array (after the ground), then the report (after every case).
# Each job is requeued when its wall time nearly runs out and resumes from
# its restart files, so a paper-scale case may span any number of jobs.
#
#   decks/cluster/submit_study.sh SCENE SEED RANKS [sbatch options, e.g. --time=24:00:00 -p PART]
#
# EPB_ROOT (the checkout, shared by the nodes) and EPB_RUNS (default
# EPB_ROOT/runs) as in common.sh; EPB_MILESTONES (default 0.9,1.4,1.9,3.4).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
scene="${1:?usage: submit_study.sh SCENE SEED RANKS [sbatch options]}"; seed="${2:?seed}"; ranks="${3:?ranks}"
shift 3
test -f "$here/../common/scene_$scene.in" || { echo "submit_study.sh: no scene '$scene' (decks/common/scene_*.in)" >&2; exit 2; }
[[ "$seed" =~ ^[1-9][0-9]*$ && "$ranks" =~ ^[1-9][0-9]*$ ]] \
  || { echo "submit_study.sh: seed and ranks must be integers >= 1, got '$seed' '$ranks'" >&2; exit 2; }
ms="${EPB_MILESTONES:-0.9,1.4,1.9,3.4}"
common=(--parsable -n "$ranks" --signal=B:USR1@600 --export=ALL,EPB_ROOT="$(cd "$here/../.." && pwd)" "$@")
g=$(sbatch "${common[@]}" --job-name="epb-ground-$scene-$seed" "$here/ground.sbatch" "$scene" "$seed")
g="${g%%;*}"  # --parsable prints "id" or "id;cluster"
c=$(sbatch "${common[@]}" --job-name="epb-case-$scene-$seed" --dependency=afterok:"$g" --array=0-3 \
      "$here/case.sbatch" "$scene" "$seed" "$ms")
c="${c%%;*}"
r=$(sbatch "${common[@]}" --job-name="epb-report-$scene-$seed" --dependency=afterok:"$c" \
      "$here/report.sbatch" "$scene" "$seed" "$ms")
r="${r%%;*}"
echo "submitted scene $scene seed $seed on $ranks ranks: ground $g, cases $c (array 0-3), report $r"
