#!/usr/bin/env bash
# Submit one realization of the study to Slurm: the ground, then the four
# cases as an array (after the ground), then the report (after every case).
# Each job is requeued when its wall time nearly runs out and resumes from
# its restart files, so a paper-scale case may span any number of jobs.  A
# job that fails stops the chain: the jobs after it are cancelled
# (--kill-on-invalid-dep=yes), its output file ends with its log's ERROR line.
#
#   decks/cluster/submit_study.sh SCENE SEED RANKS [sbatch options, e.g. --time=24:00:00 -p PART]
#
# EPB_ROOT (the checkout, shared by the nodes) and EPB_RUNS (default
# EPB_ROOT/runs) as in common.sh; EPB_MILESTONES (default 0.9,1.4,1.9,3.4),
# EPB_RESTART_EVERY, EPB_TUNNEL_VARS, EPB_CALIBRATION (README.md).  The jobs'
# output files go to the study's slurm/ folder (an -o/-e of yours wins).
# Everything is checked before anything is queued.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
scene="${1:?usage: submit_study.sh SCENE SEED RANKS [sbatch options]}"; seed="${2:?seed}"; ranks="${3:?ranks}"
shift 3
if [ ! -f "$here/../common/scene_$scene.in" ]; then
  scenes=$(cd "$here/../common" && ls scene_*.in | sed 's/scene_\(.*\)\.in/\1/' | tr '\n' ' ')
  echo "submit_study.sh: no scene '$scene' (decks/common/scene_*.in: ${scenes% }); nothing queued" >&2; exit 2
fi
[[ "$seed" =~ ^[1-9][0-9]*$ && "$ranks" =~ ^[1-9][0-9]*$ ]] \
  || { echo "submit_study.sh: seed and ranks must be integers >= 1, got '$seed' '$ranks'; nothing queued" >&2; exit 2; }
ms="${EPB_MILESTONES:-0.9,1.4,1.9,3.4}"
[[ "$ms" =~ ^[0-9.]+(,[0-9.]+)*$ ]] \
  || { echo "submit_study.sh: EPB_MILESTONES must be numbers separated by commas, got '$ms'; nothing queued" >&2; exit 2; }
case "${EPB_CALIBRATION:-}" in yes|no|"") ;;
  *) echo "submit_study.sh: EPB_CALIBRATION must be yes or no, got '$EPB_CALIBRATION'; nothing queued" >&2; exit 2 ;;
esac
# Slurm itself: its commands, and a controller that answers
command -v sbatch >/dev/null 2>&1 \
  || { echo "submit_study.sh: no Slurm here (no sbatch on PATH): run it on the cluster's login node, or the study without Slurm: ./epb study $scene $seed" >&2; exit 2; }
if ! answer=$(timeout 30 sinfo -h -o %P 2>&1); then
  echo "submit_study.sh: no Slurm controller answers (sinfo: $(echo "$answer" | head -1)); nothing queued" >&2; exit 2
fi
test -x "${EPB_EXE:-$root/build/liggghts-epb}" \
  || { echo "submit_study.sh: no engine at ${EPB_EXE:-$root/build/liggghts-epb} (./epb build first); nothing queued" >&2; exit 2; }
runs="${EPB_RUNS:-$root/runs}"
mkdir -p "$runs" && runs="$(cd "$runs" && pwd)"  # the jobs' own working folder is another
if [ "$seed" = 1 ]; then study="$runs/$scene"; else study="$runs/${scene}_seed$seed"; fi
mkdir -p "$study/slurm"
# a submission refused half way (an sbatch option of yours, a limit) takes
# back the jobs it had queued
queued=()
trap '[ ${#queued[@]} = 0 ] || { scancel "${queued[@]}" 2>/dev/null || true
      echo "submit_study.sh: a submission refused; the jobs queued before it cancelled: ${queued[*]}" >&2; }' ERR
# --open-mode=append: a requeued job's output file keeps its earlier starts
common=(--parsable -n "$ranks" --signal=B:USR1@600 --kill-on-invalid-dep=yes --open-mode=append
        --export=ALL,EPB_ROOT="$root",EPB_RUNS="$runs")
g=$(sbatch "${common[@]}" --job-name="epb-ground-$scene-$seed" -o "$study/slurm/%x-%j.out" "$@" \
      "$here/ground.sbatch" "$scene" "$seed")
g="${g%%;*}"; queued+=("$g")  # --parsable prints "id" or "id;cluster"
c=$(sbatch "${common[@]}" --job-name="epb-case-$scene-$seed" -o "$study/slurm/%x-%A_%a.out" "$@" \
      --dependency=afterok:"$g" --array=0-3 "$here/case.sbatch" "$scene" "$seed" "$ms")
c="${c%%;*}"; queued+=("$c")
r=$(sbatch "${common[@]}" --job-name="epb-report-$scene-$seed" -o "$study/slurm/%x-%j.out" "$@" \
      --dependency=afterok:"$c" "$here/report.sbatch" "$scene" "$seed" "$ms")
r="${r%%;*}"
echo "submitted scene $scene seed $seed on $ranks ranks: ground $g, cases $c (array 0-3), report $r; output in $study/slurm"
